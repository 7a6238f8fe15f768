"""Wall time and real-time factor of the MCA Diagram on 600 s of input at 125 Hz.

Run: .venv/bin/python benchmarks/bench_mca.py [--seconds 600] [--repeats 3]
Prints the build time, the simulation wall time and the real-time factor (simulated seconds
per wall second of Simulator.AdvanceTo), best of the repeats. Target: >= 300x. Then the same
with the cueing judge (head motion, vestibular models, metrics: sp7_drake.perception) on the
run's output: target >= 100x for the MCA and the judge together. Beside them, in the same
run, the Diagram's C++ replica (sp7_drake.benchmarking): the MCA's time over the replica's is a
ratio that travels between machines, and says how much of a step is our Python.
"""

import argparse
import time

import numpy as np

from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from sp7_drake.benchmarking import cpp_replica, python_leaves
from sp7_drake.mca.params import ClassicalMcaParams
from sp7_drake.mca.pipeline import MakeMcaPipeline, motion_source
from sp7_drake.mca.simulate import simulate_mca
from sp7_drake.mechanism.geometry import Sp7Geometry
from sp7_drake.motion.scenarios import make_scenario
from sp7_drake.perception.judge import judge_cueing
from sp7_drake.perception.params import PerceptionParams


def replica_wall_s(params: ClassicalMcaParams, u: np.ndarray) -> float:
    """Wall time [s] of the MCA Diagram's C++ replica (sp7_drake.benchmarking: same shape,
    state sizes and loggers, Drake C++ systems only) on the same input."""
    dt = 1.0 / params.sample_rate_hz
    mca = next(s for s in MakeMcaPipeline(params, u[:2]).diagram.GetSystems()
               if s.get_name() == "mca")
    builder = DiagramBuilder()
    source = builder.AddSystem(motion_source(u, dt))
    replica = builder.AddSystem(cpp_replica(mca, dt))
    builder.Connect(source.get_output_port(), replica.get_input_port(0))
    for i in range(replica.num_output_ports()):
        LogVectorOutput(replica.get_output_port(i), builder, dt)
    simulator = Simulator(builder.Build())
    simulator.Initialize()
    start = time.perf_counter()
    simulator.AdvanceTo((len(u) + 0.25) * dt)
    return time.perf_counter() - start


def measure(seconds: float, repeats: int) -> dict:
    params = ClassicalMcaParams()
    fs = params.sample_rate_hz
    # A real-looking input: the built-in scenarios back to back, repeated to the length.
    pieces = [make_scenario(name, fs).values for name in
              ("tunnel_pitch", "takeoff", "braking", "lane_change", "roll_session",
               "yaw_session", "sine_sweep")]
    u = np.vstack(pieces)
    u = np.vstack([u] * int(np.ceil(seconds * fs / len(u))))[: int(seconds * fs)]
    simulate_mca(params, u[:100])  # compile and load the kernels once
    runs = [simulate_mca(params, u) for _ in range(repeats)]
    best = min(runs, key=lambda r: r.wall_time_s)
    replica_s = min(replica_wall_s(params, u) for _ in range(repeats))
    judge_s = []
    for _ in range(repeats):
        start = time.perf_counter()
        judge_cueing(PerceptionParams(), best.t, best.vehicle_motion,
                     best.platform_reference[:, :6], Sp7Geometry().seat_height_m)
        judge_s.append(time.perf_counter() - start)
    return {"seconds": seconds, "samples": len(u), "build_s": best.build_time_s,
            "wall_s": best.wall_time_s, "rtf": best.realtime_factor,
            "us_per_step": best.wall_time_s / len(u) * 1e6, "judge_s": min(judge_s),
            "rtf_with_judge": seconds / (best.wall_time_s + min(judge_s)),
            "replica_s": replica_s, "replica_rtf": seconds / replica_s,
            "python": python_leaves(next(s for s in MakeMcaPipeline(params, u[:2]).diagram
                                         .GetSystems() if s.get_name() == "mca"))}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=600.0)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    start = time.perf_counter()
    r = measure(args.seconds, args.repeats)
    print(f"MCA Diagram, {r['seconds']:.0f} s at 125 Hz ({r['samples']} steps): "
          f"build {r['build_s']:.3f} s, simulate {r['wall_s']:.3f} s, "
          f"{r['us_per_step']:.1f} us/step, real-time factor {r['rtf']:.0f}x (target >= 300x)")
    print(f"same run, the Diagram's C++ replica (same shape and state sizes, Drake C++ systems "
          f"only): {r['replica_s']:.3f} s, {r['replica_rtf']:.0f}x; the MCA takes "
          f"{r['wall_s'] / r['replica_s']:.2f}x its time: the Python of "
          f"{', '.join(r['python'])} is {100 * (1 - r['replica_s'] / r['wall_s']):.0f} % "
          "of the step")
    print(f"cueing judge on the same run: {r['judge_s']:.3f} s; MCA + judge "
          f"{r['rtf_with_judge']:.0f}x real time (target >= 100x)")
    print(f"(total benchmark time {time.perf_counter() - start:.1f} s)")


if __name__ == "__main__":
    main()
