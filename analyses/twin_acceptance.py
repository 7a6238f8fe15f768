"""The twin's acceptance figures on every built-in scenario and the lab's X-Plane recording:
tracking error (RMS and max, mm and deg), joint torque and speed peaks against their limits,
true workspace use (against the prescribed box; the MCA commands it shrunk by the default
tracking margin of diagrams/sp7_full.yaml), real-time factor.

Run: .venv/bin/python analyses/twin_acceptance.py [--step 0.002] [--loop massless_rods]
     [--seconds S] [--out DIR]
Writes DIR/twin_acceptance.csv (default DIR: outputs/analyses) and prints the table.
Targets: RMS <= 5 mm and <= 0.3 deg, no limit exceeded, the workspace never left.
"""

from __future__ import annotations

import argparse
import math
import pathlib

import numpy as np

from sp7_drake.mca.params import ClassicalMcaParams
from sp7_drake.mca.summary import workspace_use
from sp7_drake.mechanism.geometry import Sp7Geometry
from sp7_drake.mechanism.plant import PlantOptions
from sp7_drake.motion.readers import read_motion
from sp7_drake.motion.scenarios import list_scenarios, make_scenario
from sp7_drake.motion.signal import resample
from sp7_drake.drives.params import ActuatorParams
from sp7_drake.drives.joint_drives import drive_arrays
from sp7_drake.twin.config import TrackingMargin, commanded_params
from sp7_drake.twin.poses import tracking_errors
from sp7_drake.twin.simulate import simulate_twin

REPO = pathlib.Path(__file__).resolve().parents[1]
COLUMNS = ("input", "seconds", "rtf", "pos_rms_mm", "pos_max_mm", "ang_rms_deg", "ang_max_deg",
           "torque_use_percent", "speed_use_percent", "true_workspace_use_percent", "ok")


def acceptance(options: PlantOptions, seconds: float | None = None) -> list[tuple]:
    """One row per input (see COLUMNS)."""
    params, actuators = ClassicalMcaParams(), ActuatorParams()
    commanded = commanded_params(params, TrackingMargin())
    limits = drive_arrays(actuators)
    inputs = {i.name: make_scenario(i.name, 125.0).values for i in list_scenarios()}
    inputs["xplane_test3"] = resample(read_motion(REPO / "examples" / "xplane_flight.csv",
                                                  "xplane-sp7"),
                                      125.0).values
    rows = []
    for name, u in inputs.items():
        duration = min(seconds, len(u) / 125.0) if seconds else None
        run = simulate_twin(u, commanded, Sp7Geometry(), actuators, options, duration_s=duration)
        position, angle = tracking_errors(run.platform_reference[:, 0:6], run.platform_pose)
        torque = 100 * (np.abs(run.actuation).max(axis=0) / limits.torque_limit).max()
        speed = 100 * (np.abs(run.joint_state[:, 7:]).max(axis=0) / limits.speed_limit).max()
        use = workspace_use(params, run.platform_pose).max()
        pos_rms = 1e3 * math.sqrt(np.mean(position ** 2))
        ang_rms = math.degrees(math.sqrt(np.mean(angle ** 2)))
        ok = bool(pos_rms <= 5.0 and ang_rms <= 0.3 and torque <= 100 and speed <= 100
                  and use <= 100.0)
        rows.append((name, run.simulated_s, run.realtime_factor, pos_rms, 1e3 * position.max(),
                     ang_rms, math.degrees(angle.max()), torque, speed, use, ok))
    return rows


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--step", type=float, default=0.002)
    parser.add_argument("--loop", default="massless_rods", choices=("rods", "massless_rods"))
    parser.add_argument("--seconds", type=float, help="simulate at most this long per input")
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("outputs/analyses"))
    args = parser.parse_args(argv)
    rows = acceptance(PlantOptions(time_step_s=args.step, loop_model=args.loop), args.seconds)
    args.out.mkdir(parents=True, exist_ok=True)
    with open(args.out / "twin_acceptance.csv", "w") as f:
        f.write(",".join(COLUMNS) + "\n")
        for r in rows:
            f.write(",".join(str(v) if isinstance(v, (str, bool)) else f"{v:.4g}" for v in r) + "\n")
    print(f"{'input':14s} {'s':>6s} {'rtf':>6s} {'rms mm':>7s} {'max mm':>7s} {'rms deg':>8s} "
          f"{'max deg':>8s} {'torque%':>8s} {'speed%':>7s} {'box%':>6s}  ok")
    for r in rows:
        print(f"{r[0]:14s} {r[1]:6.1f} {r[2]:6.1f} {r[3]:7.2f} {r[4]:7.2f} {r[5]:8.3f} {r[6]:8.3f} "
              f"{r[7]:8.0f} {r[8]:7.0f} {r[9]:6.0f}  {r[10]}")
    print(f"wrote {args.out}/twin_acceptance.csv")


if __name__ == "__main__":
    main()
