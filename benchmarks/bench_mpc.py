"""How fast the model-predictive cueing runs at 125 Hz on one core: the per-sample step (QP
set-up from the state, solve, plan update) of `mpc` and `mpc-preview` on the X-Plane
recording, the whole MCA Diagram's real-time factor with each cueing (the classical one in
the same run, for the ratio), and the QP solver itself: DAQP (the one used, a persistent
workspace warm-started from the last active set) against OSQP (the `osqp` package, one
persistent workspace, warm-started) on the very same QPs.

Targets: step median <= 2 ms, p99 <= 6 ms; `sp7 mca --cueing mpc` >= 5x real time.

Run: .venv/bin/python benchmarks/bench_mpc.py [--seconds S] (S: only the first S s)
"""

import argparse
import os
import pathlib
import platform
import time

import numpy as np
import osqp

from sp7_drake.mca.params import ClassicalMcaParams
from sp7_drake.mca.pipeline import Cueing
from sp7_drake.mca.simulate import simulate_mca
from sp7_drake.mechanism.geometry import Sp7Geometry
from sp7_drake.motion.readers import read_motion
from sp7_drake.motion.signal import resample
from sp7_drake.mpc.params import MpcParams
from sp7_drake.mpc.qp import stacked
from sp7_drake.perception.params import PerceptionParams

REPO = pathlib.Path(__file__).resolve().parents[1]
RECORDING = REPO / "examples" / "xplane_flight.csv"


def osqp_on(controller, problems) -> tuple[np.ndarray, dict]:
    """Wall time [s] of OSQP on the recorded problems (q, l, u) of controller, and its
    statuses (default tolerances, the problems' own scaling)."""
    p, a = stacked(controller.parts, controller._scale, controller._row_scale)
    solver = osqp.OSQP()
    q, low, high = problems[0]
    solver.setup(p, q, a, np.maximum(low, -1e30), np.minimum(high, 1e30), verbose=False,
                 polishing=False, warm_starting=True, max_iter=4000)
    times, statuses = [], {}
    for q, low, high in problems:
        solver.update(q=q, l=np.maximum(low, -1e30), u=np.minimum(high, 1e30))
        start = time.perf_counter()
        result = solver.solve(raise_error=False)
        times.append(time.perf_counter() - start)
        statuses[result.info.status] = statuses.get(result.info.status, 0) + 1
    return np.asarray(times), statuses


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=None,
                        help="only the recording's first S seconds")
    args = parser.parse_args(argv)
    mca, perception = ClassicalMcaParams(), PerceptionParams()
    head = Sp7Geometry().seat_height_m + perception.head.height_above_seat_m
    motion = resample(read_motion(RECORDING, "xplane-sp7"), mca.sample_rate_hz).values
    if args.seconds is not None:
        motion = motion[:int(args.seconds * mca.sample_rate_hz)]
    duration = len(motion) * mca.dt
    print(f"machine: {platform.node()} ({platform.processor() or platform.machine()}, "
          f"{os.cpu_count()} cores); {RECORDING.name}: {duration:.1f} s at "
          f"{mca.sample_rate_hz:g} Hz")
    classical = simulate_mca(mca, motion)
    print(f"classical MCA Diagram: {classical.realtime_factor:.0f}x real time")
    figures = {"duration_s": duration, "classical_realtime": classical.realtime_factor}
    for kind in ("mpc", "mpc-preview"):
        run = simulate_mca(mca, motion, cueing=Cueing(kind, MpcParams(), perception, head))
        steps = run.mpc["step_ms"]
        print(f"{kind}: step median {steps['p50']:.2f} ms, p90 {steps['p90']:.2f}, p99 "
              f"{steps['p99']:.2f}, max {steps['max']:.2f} ms; iterations median "
              f"{run.mpc['iterations']['median']:.0f}, max {run.mpc['iterations']['max']}; "
              f"fallbacks {run.mpc['fallbacks']}; the Diagram {run.realtime_factor:.1f}x real "
              f"time ({run.realtime_factor / classical.realtime_factor:.2f} of the classical)")
        figures[kind] = {"step_ms": steps, "realtime": run.realtime_factor,
                         "fallbacks": run.mpc["fallbacks"],
                         "time_limit_exits": run.mpc["statuses"].get("time limit", 0)}
    # The solvers on the same QPs: re-run the causal MPC outside the Diagram, keeping them.
    from sp7_drake.mpc.controller import MpcController

    controller = MpcController(MpcParams(), mca, perception, head)
    state = controller.initial_state()
    problems = []
    for sample in motion:
        state = controller.step(state, sample)
        problems.append(tuple(np.copy(v) for v in controller.last_problem))
    osqp_s, statuses = osqp_on(controller, problems)
    solve = controller.statistics.solve
    print(f"QP ({controller.hessian.shape[0]} variables, {len(controller._lower0)} rows) on "
          f"{len(problems)} problems: DAQP median {1e3 * solve.percentile(50):.3f} ms, p99 "
          f"{1e3 * solve.percentile(99):.3f} ms; OSQP median {1e3 * np.median(osqp_s):.2f} "
          f"ms, p99 {1e3 * np.percentile(osqp_s, 99):.2f} ms ({statuses}); OSQP / DAQP "
          f"{np.median(osqp_s) / solve.percentile(50):.0f}x")
    figures["daqp_ms"] = 1e3 * solve.percentile(50)
    figures["osqp_ms"] = 1e3 * float(np.median(osqp_s))
    return figures


if __name__ == "__main__":
    main()
