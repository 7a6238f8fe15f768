"""How far the controller twin's true pose goes beyond the commanded and the prescribed box
under arbitrary targets (sp7_drake.live.stress): the figures behind the tracking margin's
controller part (diagrams/sp7_full.yaml).

The hexapod's five axes are held to the box. The seat's yaw is reported beside them but is not
a limit: the seat turns without end stops, and the real controller's seat loop (velocity
feed-forward kff = 1.78, position gain kpos = 8.39 /s, params/sp7_actuators.yaml) runs ahead
of a moving reference by (kff - 1) v / kpos, which the envelope's yaw speed makes large.

Run: .venv/bin/python analyses/stress_controller_twin.py [--runs 8] [--seconds 60]
"""

import argparse
import math

import numpy as np

from sp7_drake.live.stress import excursions
from sp7_drake.mca.params import POSE_AXES
from sp7_drake.twin.pipeline import load_pipeline_parts

SCALE = np.array([1e3] * 3 + [180.0 / math.pi] * 3)   # m, rad -> mm, deg


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=8)
    parser.add_argument("--seconds", type=float, default=60.0)
    args = parser.parse_args()
    parts = load_pipeline_parts()
    worst_c, worst_p = np.full(6, -np.inf), np.full(6, -np.inf)
    for seed in range(1, args.runs + 1):
        c, p = excursions(parts, seed, args.seconds)
        worst_c, worst_p = np.maximum(worst_c, c), np.maximum(worst_p, p)
        print(f"seed {seed}: beyond commanded " + " ".join(
            f"{a} {v:+.2f}" for a, v in zip(POSE_AXES, c * SCALE)))
    print("worst beyond the commanded box (mm, deg): " + ", ".join(
        f"{a} {v:+.2f}" for a, v in zip(POSE_AXES, worst_c * SCALE)))
    print("worst beyond the prescribed box (mm, deg; negative = inside): " + ", ".join(
        f"{a} {v:+.2f}" for a, v in zip(POSE_AXES, worst_p * SCALE)))
    inside = bool(np.all(worst_p[:5] < 0.0))
    print(f"hexapod (surge..pitch) inside the prescribed box: {inside}; seat yaw (no end stop) "
          f"up to {worst_c[5] * SCALE[5]:+.2f} deg beyond the commanded range")


if __name__ == "__main__":
    main()
