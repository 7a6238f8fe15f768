"""Wall time and real-time factor of the MCA Diagram on 600 s of input at 125 Hz.

Run: .venv/bin/python benchmarks/bench_mca.py [--seconds 600] [--repeats 3]
Prints the build time, the simulation wall time and the real-time factor (simulated seconds
per wall second of Simulator.AdvanceTo), best of the repeats. Target: >= 300x.
"""

import argparse
import time

import numpy as np

from sp7_drake.mca.params import ClassicalMcaParams
from sp7_drake.mca.simulate import simulate_mca
from sp7_drake.motion.scenarios import make_scenario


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
    return {"seconds": seconds, "samples": len(u), "build_s": best.build_time_s,
            "wall_s": best.wall_time_s, "rtf": best.realtime_factor,
            "us_per_step": best.wall_time_s / len(u) * 1e6}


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
    print(f"(total benchmark time {time.perf_counter() - start:.1f} s)")


if __name__ == "__main__":
    main()
