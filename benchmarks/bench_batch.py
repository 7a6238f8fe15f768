"""The batch twin: 1000 parameter sets x 60 s at 125 Hz in one call, on one core.

Run: .venv/bin/python benchmarks/bench_batch.py [--sets 1000] [--seconds 60]
Prints the time to pack the sets and to run them (best of 3). Target: <= 10 s in all.
"""

import argparse
import os
import time

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from sp7_drake.mca.batch import run_batch  # noqa: E402
from sp7_drake.mca.packing import pack  # noqa: E402
from sp7_drake.mca.params import ClassicalMcaParams  # noqa: E402
from sp7_drake.motion.scenarios import make_scenario  # noqa: E402


def random_sets(count: int, seed: int = 0) -> list[ClassicalMcaParams]:
    """Parameter sets spread around the defaults (gains, cut-offs, tilt budget)."""
    rng = np.random.default_rng(seed)
    sets = []
    for _ in range(count):
        p = ClassicalMcaParams()
        for axis in ("surge", "sway", "heave"):
            getattr(p.scaling, axis).gain = float(rng.uniform(0.05, 0.4))
            getattr(p.translational, axis).highpass_poles_rad_s = \
                [float(v) for v in rng.uniform(0.5, 8.0, 3)]
        for axis in ("roll", "pitch"):
            getattr(p.rotational, axis).highpass_poles_rad_s = \
                [float(v) for v in rng.uniform(0.5, 4.0, 2)]
            getattr(p.tilt, axis).max_angle_deg = float(rng.uniform(0.5, 4.0))
        sets.append(p)
    return sets


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sets", type=int, default=1000)
    parser.add_argument("--seconds", type=float, default=60.0)
    args = parser.parse_args()
    sets = random_sets(args.sets)
    u = make_scenario("takeoff", 125.0).values
    u = np.vstack([u] * int(np.ceil(args.seconds * 125 / len(u))))[: int(args.seconds * 125)]
    run_batch(sets[0], u[:10])  # compile and load the kernels once
    best_pack, best_run = float("inf"), float("inf")
    for _ in range(3):
        start = time.perf_counter()
        packed = pack(sets)
        packed_at = time.perf_counter()
        out = run_batch(packed, u)
        done = time.perf_counter()
        best_pack, best_run = min(best_pack, packed_at - start), min(best_run, done - packed_at)
    steps = args.sets * len(u)
    print(f"batch twin, {args.sets} parameter sets x {args.seconds:.0f} s at 125 Hz "
          f"({steps / 1e6:.1f} M instance-steps): pack {best_pack:.2f} s, run {best_run:.2f} s, "
          f"total {best_pack + best_run:.2f} s (target <= 10 s), "
          f"{best_run / steps * 1e9:.0f} ns per instance-step; output {out.platform_reference.shape}")


if __name__ == "__main__":
    main()
