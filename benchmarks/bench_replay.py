"""How long `sp7 replay` takes on the real yaw session (126 s, 10,089 frames), beside the
same controller twin standing at rest for as long (read at the same frames, no datagram):
their ratio is what replaying costs over simulating, measured in one run. Also the seat-axis
model of the identification (one evaluation over the session).

Target: the 126 s session in under 60 s. On this 2-core VM (December 2026): see the README.

Run: .venv/bin/python benchmarks/bench_replay.py [--seconds S] (S: only the first S s)
"""

import argparse
import os
import pathlib
import platform
import time

import numpy as np

from sp7_drake.drives.identification import (SEAT, joint_response, reference_events,
                                             seat_inertia_kg_m2)
from sp7_drake.drives.joint_drives import drive_arrays
from sp7_drake.live.controller import TwinController
from sp7_drake.replay.log import read_controller_log
from sp7_drake.replay.run import replay
from sp7_drake.twin.pipeline import load_pipeline_parts

REPO = pathlib.Path(__file__).resolve().parents[1]
SESSION = REPO / "data" / "sp7_controller_logs" / "SP7MotionData-20220601183017.log"


def at_rest(parts, t: np.ndarray) -> float:
    """Wall time [s] of the controller twin at rest advanced to and read at every time."""
    controller = TwinController(parts, 250.0)
    start = time.perf_counter()
    for tk in t[1:]:
        controller.advance_to(float(tk))
        controller.twin.joints()
    return time.perf_counter() - start


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--log", type=pathlib.Path, default=SESSION)
    parser.add_argument("--seconds", type=float, default=None,
                        help="replay only the log's first S seconds")
    args = parser.parse_args(argv)
    started = time.perf_counter()
    log = read_controller_log(args.log)
    read_s = time.perf_counter() - started
    if args.seconds is not None:
        log = log.excerpt(0, int(np.searchsorted(log.t, args.seconds)) + 1)
    parts = load_pipeline_parts(REPO / "diagrams" / "sp7_full.yaml")
    run = replay(log, parts)
    rest_s = at_rest(parts, log.t)
    events = reference_events(log.t, log.qref[:, SEAT], log.qdotref[:, SEAT])
    arrays = drive_arrays(parts.actuators)
    inertia = seat_inertia_kg_m2(parts.geometry, parts.actuators)
    joint_response(arrays, SEAT, inertia, *events, log.t, log.q[0, SEAT])
    model_start = time.perf_counter()
    joint_response(arrays, SEAT, inertia, *events, log.t, log.q[0, SEAT])
    model_s = time.perf_counter() - model_start
    duration = float(log.t[-1])
    figures = {"frames": log.frames, "simulated_s": duration, "read_s": read_s,
               "build_s": run.build_s, "replay_s": run.wall_s, "at_rest_s": rest_s,
               "replay_over_rest": run.wall_s / rest_s, "seat_model_ms": 1e3 * model_s}
    print(f"machine: {platform.node()} ({platform.processor() or platform.machine()}, "
          f"{os.cpu_count()} cores), plant step {parts.plant_options.time_step_s * 1e3:g} ms, "
          f"{parts.plant_options.loop_model}")
    print(f"{args.log.name}: {log.frames} frames, {duration:.1f} s")
    print(f"read {read_s:.2f} s; replay: build {run.build_s:.2f} s + {run.wall_s:.1f} s "
          f"({duration / run.wall_s:.1f}x real time); the same twin at rest "
          f"{rest_s:.1f} s ({duration / rest_s:.1f}x): replay / at rest "
          f"{figures['replay_over_rest']:.2f}")
    print(f"seat-axis model (identification), one evaluation: {figures['seat_model_ms']:.1f} ms")
    return figures


if __name__ == "__main__":
    main()
