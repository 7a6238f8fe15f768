"""Figures of merit of an MCA run: workspace use, tilt rate and acceleration."""

from __future__ import annotations

import math

import numpy as np

from sp7_drake.mca.params import (
    POSE_AXES, TILT_AXES, ClassicalMcaParams, box_si, neutral_pose)


def workspace_use(params: ClassicalMcaParams, pose: np.ndarray) -> np.ndarray:
    """Use of each axis's room [%] at every sample, pose (K, 6) in W [m, rad].

    100 % means the boundary of the prescribed box on the side the platform is on, measured
    from the neutral pose.
    """
    box = box_si(params.workspace)
    neutral = np.array(neutral_pose(params))
    use = np.empty_like(pose)
    for j, axis in enumerate(POSE_AXES):
        lo, hi = box[axis]
        excursion = pose[:, j] - neutral[j]
        room = np.where(excursion >= 0.0, hi - neutral[j], neutral[j] - lo)
        use[:, j] = 100.0 * np.abs(excursion) / room
    return use


def tilt_rates(tilt: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Backward-difference rate (K, 2) [rad/s] and acceleration (K, 2) [rad/s^2] of the
    tilt angles (K, 2), starting from rest (zero angle and rate before the first sample)."""
    padded = np.vstack([np.zeros((2, tilt.shape[1])), tilt])
    rate = np.diff(padded, axis=0) / dt
    acceleration = np.diff(rate, axis=0) / dt
    return rate[1:], acceleration


def summarize(params: ClassicalMcaParams, reference: np.ndarray, tilt: np.ndarray) -> dict:
    """Peak workspace use per axis [%], peak tilt rate [deg/s] and acceleration [deg/s^2]."""
    use = workspace_use(params, reference[:, 0:6])
    rate, acceleration = tilt_rates(tilt, params.dt)
    out = {
        "peak_workspace_use_percent": {axis: float(use[:, j].max(initial=0.0))
                                       for j, axis in enumerate(POSE_AXES)},
        "peak_tilt_rate_deg_s": {axis: math.degrees(float(np.abs(rate[:, i]).max(initial=0.0)))
                                 for i, axis in enumerate(TILT_AXES)},
        "peak_tilt_acceleration_deg_s2": {
            axis: math.degrees(float(np.abs(acceleration[:, i]).max(initial=0.0)))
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
