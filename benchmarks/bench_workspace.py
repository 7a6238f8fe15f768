"""The whole-box check of the prescribed workspace and its certificate, default geometry.

Run: .venv/bin/python benchmarks/bench_workspace.py [--repeat 3] [--sigma-min 0.2]
Prints the time of the dense sample check (9^5 grid + corners + 20000 random poses), of the
straight-path check (316 segments x 200 steps) and of the certificate over the whole box (best
of --repeat, after one warm-up call that loads or compiles the kernels), and the envelope map.
Target: check + certificate <= 60 s on 2 cores. numba uses every core unless NUMBA_NUM_THREADS
says otherwise.
"""

import argparse
import time

import numba

from sp7_drake.mechanism.certificate import certify_box
from sp7_drake.mechanism.geometry import Sp7Geometry, leg_vectors
from sp7_drake.mechanism.workspace import (Margins, check_box, check_straight_paths,
                                           load_boxes, reachable_envelope)


def best_time(function, repeat: int) -> tuple[float, object]:
    """(best wall time [s] over repeat calls, the last result)."""
    best, result = float("inf"), None
    for _ in range(repeat):
        start = time.perf_counter()
        result = function()
        best = min(best, time.perf_counter() - start)
    return best, result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--sigma-min", type=float, default=Margins().sigma_min,
                        help="sigma_min margin to certify (default 0.2; tighter costs more)")
    args = parser.parse_args()
    legs = leg_vectors(Sp7Geometry())
    boxes = load_boxes()
    box = boxes["prescribed"]
    margins = Margins(sigma_min=args.sigma_min)
    start = time.perf_counter()
    check_box(legs, box, margins, grid_points=2, random_points=1)
    certify_box(legs, box, margins, counts=(1, 1, 1, 1, 1), max_cells=10)
    warm = time.perf_counter() - start
    t_box, report = best_time(lambda: check_box(legs, box, margins), args.repeat)
    t_paths, paths = best_time(lambda: check_straight_paths(legs, box, margins), args.repeat)
    t_cert, cert = best_time(lambda: certify_box(legs, box, margins), args.repeat)
    t_env, _ = best_time(lambda: reachable_envelope(legs, box.centre, boxes["entire_envelope"],
                                                    margins), args.repeat)
    print(f"{numba.get_num_threads()} threads; kernels loaded/compiled in {warm:.1f} s")
    print(f"samples     {t_box:6.2f} s  ({report.poses} poses, {'ok' if report.ok else 'FAILED'})")
    print(f"paths       {t_paths:6.2f} s  ({paths.paths} x {paths.steps} steps, "
          f"{'ok' if paths.ok else 'FAILED'})")
    print(f"certificate {t_cert:6.2f} s  ({cert.cells_evaluated} cells, {cert.levels} levels, "
          f"{'proved' if cert.proved else 'NOT proved'}: sigma_min >= {cert.sigma_min:.3f})")
    print(f"whole-box check + certificate {t_box + t_paths + t_cert:.2f} s (target <= 60 s); "
          f"envelope map {t_env:.2f} s")


if __name__ == "__main__":
    main()
