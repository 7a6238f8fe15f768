"""The controller twin under arbitrary targets: what no MCA sends but any client may (jumps to
corners of the box, random poses, the zero pose, random twists, switched at random), and how
far the true pose goes beyond the commanded and the prescribed box (tests and analyses)."""

from __future__ import annotations

import numpy as np

from sp7_drake.live.controller_twin import ControllerTwin
from sp7_drake.live.protocol import ZERO_POSE
from sp7_drake.mca.params import box_bounds

TWIST_SCALE = np.array([0.25, 0.25, 0.25, 0.5, 0.5, 3.0])   # [m/s, rad/s] per pose axis


def random_goal(rng: np.random.Generator, lower: np.ndarray, upper: np.ndarray):
    """(pose (6), twist (6)): a corner, a uniform pose, the zero pose, or a corner in the
    translations and tilts with a random yaw; half the time with a random twist."""
    mode = rng.integers(4)
    if mode == 1:
        pose = rng.uniform(lower, upper)
    elif mode == 2:
        pose = np.array(ZERO_POSE)
    else:
        pose = np.where(rng.random(6) < 0.5, lower, upper)
        if mode == 3:
            pose[5] = rng.uniform(lower[5], upper[5])
    twist = rng.uniform(-1.0, 1.0, 6) * TWIST_SCALE * rng.integers(2)
    return pose, twist


def excursions(parts, seed: int, seconds: float, switch_probability: float = 0.05,
               command_rate_hz: float = 250.0) -> tuple[np.ndarray, np.ndarray]:
    """Run the controller twin for seconds [s] of simulated time on random goals (a new one
    with switch_probability per command period); returns the largest excursion of the true
    pose beyond the commanded box and beyond the prescribed box, per pose axis (6) [m, rad]
    (negative: it stayed inside by that much)."""
    rng = np.random.default_rng(seed)
    commanded = box_bounds(parts.commanded_mca.workspace)
    prescribed = box_bounds(parts.mca.workspace)
    twin = ControllerTwin(parts, command_rate_hz)
    period = 1.0 / command_rate_hz
    t = twin.time()
    beyond_commanded = np.full(6, -np.inf)
    beyond_prescribed = np.full(6, -np.inf)
    for _ in range(int(seconds / period)):
        if rng.random() < switch_probability:
            twin.set_goal(*random_goal(rng, *commanded), t)
        t += period
        twin.advance_to(t)
        pose = twin.status().platform_pose
        for worst, (lower, upper) in ((beyond_commanded, commanded),
                                      (beyond_prescribed, prescribed)):
            np.maximum(worst, np.maximum(pose - upper, lower - pose), out=worst)
    return beyond_commanded, beyond_prescribed
