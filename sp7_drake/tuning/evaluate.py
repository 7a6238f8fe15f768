"""Judging many MCA parameter sets on a few motions at once: the batch MCA (one compiled pass
per chunk of sets) and the cueing judge's vestibular models, reduced to the figures tuning
needs.

The perceived error of a set on a motion is the judge's overall error without its clipping
(sp7_drake.perception.metrics, overall score): 100 * mean over the six channels of the
normalised RMS error, plus the mean false-cue share [%]. It equals 100 - score whenever the
score is above 0, and keeps a slope where the score would stop at 0, so an optimiser can
follow it. A set's figure over several motions is the mean of its per-motion figures.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np

from sp7_drake.mca.batch import run_batch
from sp7_drake.mca.packing import pack
from sp7_drake.mca.params import ClassicalMcaParams, TILT_AXES
from sp7_drake.mca.summary import POSE_AXES, tilt_rates, workspace_use
from sp7_drake.motion.signal import rest_motion
from sp7_drake.perception.head import head_motion
from sp7_drake.perception.metrics import false_and_missing, rms_errors, thresholds_si
from sp7_drake.perception.models import CHANNELS, perceive
from sp7_drake.perception.params import PerceptionParams

CHUNK = 32
"""Parameter sets run through the batch MCA together (bounds the memory: 32 sets x 60 s at
125 Hz hold 23 MB of reference)."""
TAIL_S = 3.0
"""Rest appended to every motion [s], so that a set is also judged on its washout."""


@dataclasses.dataclass(frozen=True)
class JudgedMotion:
    """A motion ready for judging: the MCA input at the sets' rate (rest tail included) and
    what the person in the vehicle perceives."""

    name: str
    values: np.ndarray     # (K, 6) specific force [m/s^2], angular velocity [rad/s], in V
    perceived: np.ndarray  # (K, 6) the vehicle's perceived departures from rest
    dt: float              # [s]


def judged_motion(name: str, values: np.ndarray, sample_rate_hz: float,
                  perception: PerceptionParams, tail_s: float = TAIL_S) -> JudgedMotion:
    values = np.vstack([np.asarray(values, float),
                        rest_motion(int(round(tail_s * sample_rate_hz)))])
    dt = 1.0 / sample_rate_hz
    return JudgedMotion(name, values, perceive(perception, values, dt), dt)


@dataclasses.dataclass(frozen=True)
class Evaluation:
    """One parameter set's figures over the motions (means of per-motion figures, peaks of
    per-motion peaks)."""

    perceived_error: float              # [%], module docstring
    normalised_rms_error: np.ndarray    # (6,) per channel of CHANNELS, mean over motions
    false_cue_percent: np.ndarray       # (6,)
    peak_workspace_use_percent: np.ndarray  # (6,) per pose axis of POSE_AXES
    peak_tilt_deg: float
    peak_tilt_rate_deg_s: float
    peak_tilt_acceleration_deg_s2: float
    violations: tuple[str, ...]         # limits the reference broke (box, tilt rate/accel)

    def row(self) -> dict[str, float]:
        """Flat figures for a CSV row."""
        out = {"perceived_error_percent": self.perceived_error}
        out.update({f"nrmse_{c}": float(v) for c, v in zip(CHANNELS, self.normalised_rms_error)})
        out.update({f"false_cue_{c}_percent": float(v)
                    for c, v in zip(CHANNELS, self.false_cue_percent)})
        out.update({f"workspace_{a}_percent": float(v)
                    for a, v in zip(POSE_AXES, self.peak_workspace_use_percent)})
        out.update({"peak_workspace_use_percent": float(self.peak_workspace_use_percent.max()),
                    "peak_tilt_deg": self.peak_tilt_deg,
                    "peak_tilt_rate_deg_s": self.peak_tilt_rate_deg_s,
                    "peak_tilt_acceleration_deg_s2": self.peak_tilt_acceleration_deg_s2,
                    "violations": len(self.violations)})
        return out


def channel_errors(vehicle: np.ndarray, platform: np.ndarray, thresholds: np.ndarray):
    """(normalised RMS error (6,), false-cue share [%] (6,)) of perceived signals (K, 6),
    the same figures as sp7_drake.perception.metrics.channel_metrics."""
    _, normalised = rms_errors(vehicle, platform, thresholds)
    false = np.array([false_and_missing(vehicle[:, j], platform[:, j], thresholds[j])[0].mean()
                      for j in range(vehicle.shape[1])])
    return normalised, 100.0 * false


def perceived_error(normalised: np.ndarray, false_percent: np.ndarray) -> float:
    """The tuning cost [%] of one motion (module docstring)."""
    return float(100.0 * np.mean(normalised) + np.mean(false_percent))


def evaluate(param_sets: Sequence[ClassicalMcaParams], motions: Sequence[JudgedMotion],
             perception: PerceptionParams, head_above_platform_m: float) -> list[Evaluation]:
    """Every set's Evaluation over motions (all at the sets' sample rate, which must be one)."""
    rates = {p.sample_rate_hz for p in param_sets}
    if len(rates) != 1:
        raise ValueError(f"the sets must share one sample rate, got {sorted(rates)}")
    thresholds = thresholds_si(perception.thresholds)
    per_set = [[] for _ in param_sets]
    for start in range(0, len(param_sets), CHUNK):
        chunk = list(param_sets[start:start + CHUNK])
        packed = pack(chunk)
        for motion in motions:
            out = run_batch(packed, motion.values)
            for i, params in enumerate(chunk):
                per_set[start + i].append(_judge_one(
                    params, out.platform_reference[i], out.tilt[i], motion, perception,
                    thresholds, head_above_platform_m))
    return [_combine(parts) for parts in per_set]


def _judge_one(params, reference, tilt, motion, perception, thresholds, head_m):
    head = head_motion(reference[:, 0:6], motion.dt, head_m)
    normalised, false = channel_errors(motion.perceived, perceive(perception, head, motion.dt),
                                       thresholds)
    use = workspace_use(params, reference[:, 0:6]).max(axis=0)
    rate, acceleration = tilt_rates(tilt, params.dt)
    rate_limit = np.radians([getattr(params.tilt, a).rate_limit_deg_s for a in TILT_AXES])
    accel_limit = np.radians([getattr(params.tilt, a).acceleration_limit_deg_s2
                              for a in TILT_AXES])
    violations = []
    if np.any(use > 100.0 + 1e-9):
        violations.append(f"{motion.name}: workspace {use.max():.2f} %")
    if np.any(np.abs(rate).max(axis=0) > rate_limit * (1 + 1e-9)):
        violations.append(f"{motion.name}: tilt rate")
    if np.any(np.abs(acceleration).max(axis=0) > accel_limit * (1 + 1e-6)):
        violations.append(f"{motion.name}: tilt acceleration")
    return (perceived_error(normalised, false), normalised, false, use,
            float(np.degrees(np.abs(tilt).max())), float(np.degrees(np.abs(rate).max())),
            float(np.degrees(np.abs(acceleration).max())), violations)


def _combine(parts) -> Evaluation:
    return Evaluation(
        perceived_error=float(np.mean([p[0] for p in parts])),
        normalised_rms_error=np.mean([p[1] for p in parts], axis=0),
        false_cue_percent=np.mean([p[2] for p in parts], axis=0),
        peak_workspace_use_percent=np.max([p[3] for p in parts], axis=0),
        peak_tilt_deg=max(p[4] for p in parts),
        peak_tilt_rate_deg_s=max(p[5] for p in parts),
        peak_tilt_acceleration_deg_s2=max(p[6] for p in parts),
        violations=tuple(v for p in parts for v in p[7]))


def evaluate_mpc(param_sets: Sequence, motions: Sequence[JudgedMotion],
                 perception: PerceptionParams, head_above_platform_m: float,
                 kind: str = "mpc", mca: ClassicalMcaParams | None = None) -> list[Evaluation]:
    """Every MPC parameter set's (sp7_drake.mpc.params.MpcParams) Evaluation over motions:
    each run through the MPC cueing's Diagram (kind "mpc" or "mpc-preview", the classical
    set mca giving the box, envelope and tilt limits it shares) and judged as evaluate
    judges the classical sets."""
    from sp7_drake.mca.pipeline import Cueing
    from sp7_drake.mca.simulate import simulate_mca

    mca = mca if mca is not None else ClassicalMcaParams()
    thresholds = thresholds_si(perception.thresholds)
    out = []
    for params in param_sets:
        cueing = Cueing(kind, params, perception, head_above_platform_m)
        parts = []
        for motion in motions:
            if abs(motion.dt - mca.dt) > 1e-12:
                raise ValueError(f"{motion.name}: sampled every {motion.dt} s, the MCA "
                                 f"every {mca.dt} s")
            run = simulate_mca(mca, motion.values, cueing=cueing)
            parts.append(_judge_one(mca, run.platform_reference, run.tilt, motion, perception,
                                    thresholds, head_above_platform_m))
        out.append(_combine(parts))
    return out
