"""Figures of merit of an MCA run: workspace use, tilt rate and acceleration."""

from __future__ import annotations

import math

import numpy as np

from sp7_drake.mca.params import (
    POSE_AXES, TILT_AXES, ClassicalMcaParams, box_bounds, neutral_pose)


def workspace_use(params: ClassicalMcaParams, pose: np.ndarray) -> np.ndarray:
    """Use of each axis's room [%] at every sample, pose (K, 6) in W [m, rad].

    100 % means the boundary of the prescribed box on the side the platform is on, measured
    from the neutral pose.
    """
    lower, upper = box_bounds(params.workspace)
    return room_use(pose, np.array(neutral_pose(params)), lower, upper)


def room_use(pose: np.ndarray, neutral: np.ndarray, lower: np.ndarray,
             upper: np.ndarray) -> np.ndarray:
    """Use of each axis's room [%] of pose (..., 6) [m, rad]: 100 % is the box's boundary
    (lower, upper (6)) on the side the pose is on, measured from neutral (6)."""
    excursion = pose - neutral
    room = np.where(excursion >= 0.0, upper - neutral, neutral - lower)
    return 100.0 * np.abs(excursion) / room


def tilt_rates(tilt: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Backward-difference rate (K, 2) [rad/s] and acceleration (K, 2) [rad/s^2] of the
    tilt angles (K, 2), starting from rest (zero angle and rate before the first sample)."""
    padded = np.vstack([np.zeros((2, tilt.shape[1])), tilt])
    rate = np.diff(padded, axis=0) / dt
    acceleration = np.diff(rate, axis=0) / dt
    return rate[1:], acceleration


def summarize(params: ClassicalMcaParams, reference: np.ndarray, tilt: np.ndarray) -> dict:
    """Peak workspace use per axis [%], peak tilt rate [deg/s] and acceleration [deg/s^2] of
    the MCA's samples (reference (K, 12), tilt (K, 2) at its rate)."""
    use = workspace_use(params, reference[:, 0:6])
    rate, acceleration = tilt_rates(tilt, params.dt)
    return peaks_summary(params, use.max(axis=0, initial=0.0),
                         np.abs(rate).max(axis=0, initial=0.0),
                         np.abs(acceleration).max(axis=0, initial=0.0))


def peaks_summary(params: ClassicalMcaParams, use: np.ndarray, rate: np.ndarray,
                  acceleration: np.ndarray) -> dict:
    """summarize's figures from the peaks of the reference's room used (6) [%] and of the
    tilt's |rate| (2) [rad/s] and |acceleration| (2) [rad/s^2]."""
    out = {
        "peak_workspace_use_percent": {axis: float(use[j]) for j, axis in enumerate(POSE_AXES)},
        "peak_tilt_rate_deg_s": {axis: math.degrees(float(rate[i]))
                                 for i, axis in enumerate(TILT_AXES)},
        "peak_tilt_acceleration_deg_s2": {axis: math.degrees(float(acceleration[i]))
                                          for i, axis in enumerate(TILT_AXES)},
        "tilt_rate_limit_deg_s": {a: getattr(params.tilt, a).rate_limit_deg_s for a in TILT_AXES},
        "tilt_acceleration_limit_deg_s2": {a: getattr(params.tilt, a).acceleration_limit_deg_s2
                                           for a in TILT_AXES},
    }
    out["inside_workspace"] = bool(np.all(use <= 100.0 + 1e-9))
    out["verdicts"] = reference_verdicts(out)
    out["limits_respected"] = all(out["verdicts"].values())
    return out


def reference_verdicts(summary: dict) -> dict[str, bool]:
    """The limits a platform reference must keep, from summarize's figures: inside the
    prescribed box, the tilt's rate and acceleration within their thresholds (the names of
    the twin's verdicts, sp7_drake.twin.report)."""
    tilt_ok = all(summary["peak_tilt_rate_deg_s"][a] <= summary["tilt_rate_limit_deg_s"][a]
                  * (1 + 1e-6) and summary["peak_tilt_acceleration_deg_s2"][a]
                  <= summary["tilt_acceleration_limit_deg_s2"][a] * (1 + 1e-6)
                  for a in summary["peak_tilt_rate_deg_s"])
    return {"reference_inside_workspace": bool(summary["inside_workspace"]),
            "tilt_within_thresholds": bool(tilt_ok)}
