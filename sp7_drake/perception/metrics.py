"""Perceived-error metrics: the person on the platform against the person in the vehicle.

Per channel (perceived specific force x, y, z, angular velocity roll, pitch, yaw, all as
departures from rest), with v the vehicle's perceived signal, p the platform's and T the
channel's perception threshold:

- rms_error: sqrt(mean((p - v)^2)) [m/s^2 or rad/s];
- normalised_rms_error: rms_error / max(rms(v), T): the error relative to what there was
  to feel (the threshold keeps a channel the vehicle hardly moves from dividing by ~0);
- correlation: Pearson's r of p and v (None when either is constant, or varies by less than
  floating point can square);
- lag_s: the delay of p behind v that maximises their cross-correlation (negative: p leads),
  searched within +-half the period of v's mean frequency (its power spectrum's centroid;
  between MIN_LAG_WINDOW_S and MAX_LAG_S), since a correlation repeats after a period; None,
  with lag_note saying why, when either is constant or the peak lies at the window's edge
  (the correlation still grows there: the signals do not tell a lag);
- false_cue_percent: share of samples where |p| > T and the vehicle's signal is below its
  threshold or of the opposite sign;
- missing_cue_percent: share of samples where |v| > T and |p| <= T.

Overall score [%]: the mean over the six channels of 100 * max(0, 1 - normalised_rms_error),
less the mean false-cue share: 100 for a platform that is felt exactly as the vehicle, 0
when the errors are as large as the motion itself.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import scipy.signal

from sp7_drake.perception.models import CHANNELS

MAX_LAG_S = 5.0
"""Longest lag searched by the cross-correlation [s]."""
MIN_LAG_WINDOW_S = 0.25
"""Shortest search window [s] (a fast signal's half period; a few samples at least)."""


@dataclasses.dataclass(frozen=True)
class ChannelMetrics:
    rms_error: float
    normalised_rms_error: float
    correlation: float | None
    lag_s: float | None
    false_cue_percent: float
    missing_cue_percent: float
    lag_note: str | None = None


def lag_of(reference: np.ndarray, delayed: np.ndarray, dt: float, max_lag_s: float) -> float:
    """Delay [s] (>= 0) that best aligns delayed with reference: argmax of their
    cross-correlation over [0, max_lag_s] (0 when either is constant)."""
    a, b = reference - reference.mean(), delayed - delayed.mean()
    if not (np.any(a) and np.any(b)):
        return 0.0
    max_shift = min(int(max_lag_s / dt), len(a) - 1)
    full = scipy.signal.correlate(b, a, mode="full", method="fft")  # [len(a) - 1 + s]: lag s
    centre = len(a) - 1
    return float(np.argmax(full[centre:centre + max_shift + 1])) * dt


def lag_window_s(reference: np.ndarray, dt: float) -> float:
    """Half the period of reference's mean frequency (the centroid of its power spectrum,
    its mean removed) [s], within [MIN_LAG_WINDOW_S, MAX_LAG_S]."""
    a = reference - reference.mean()
    power = np.abs(np.fft.rfft(a)) ** 2
    frequencies = np.fft.rfftfreq(len(a), dt)
    if power[1:].sum() <= 0.0:
        return MAX_LAG_S
    centroid = float((frequencies[1:] * power[1:]).sum() / power[1:].sum())
    return float(np.clip(0.5 / centroid, MIN_LAG_WINDOW_S, MAX_LAG_S))


def signed_lag(reference: np.ndarray, delayed: np.ndarray, dt: float) -> tuple[float | None, str | None]:
    """(lag [s], None) of delayed behind reference (negative: it leads) at the
    cross-correlation's peak within +-lag_window_s, or (None, why) when there is none."""
    a, b = reference - reference.mean(), delayed - delayed.mean()
    if not (np.any(a) and np.any(b)):
        return None, "a signal is constant"
    window = lag_window_s(reference, dt)
    shift = min(int(round(window / dt)), len(a) - 1)
    full = scipy.signal.correlate(b, a, mode="full", method="fft")  # [len(a) - 1 + s]: lag s
    centre = len(a) - 1
    part = full[centre - shift:centre + shift + 1]
    k = int(np.argmax(part)) - shift
    if shift > 0 and abs(k) == shift:
        return None, (f"the correlation peaks at the edge of its +-{window:.2f} s window: the "
                      "signals do not tell a lag")
    return round(k * dt, 9), None


def false_and_missing(vehicle: np.ndarray, platform: np.ndarray, threshold: float):
    """(false, missing) boolean masks (K,) of one channel."""
    felt_platform = np.abs(platform) > threshold
    felt_vehicle = np.abs(vehicle) > threshold
    opposite = np.sign(platform) != np.sign(vehicle)
    return felt_platform & (~felt_vehicle | opposite), felt_vehicle & ~felt_platform


def rms_errors(vehicle: np.ndarray, platform: np.ndarray, thresholds):
    """(RMS error, normalised RMS error) along axis 0 of perceived signals (K,) or (K, C)
    against thresholds (scalar or (C,)): the module docstring's rms_error and
    normalised_rms_error."""
    rms = np.sqrt(np.mean((platform - vehicle) ** 2, axis=0))
    return rms, rms / np.maximum(np.sqrt(np.mean(vehicle ** 2, axis=0)), thresholds)


def channel_metrics(vehicle: np.ndarray, platform: np.ndarray, threshold: float,
                    dt: float) -> ChannelMetrics:
    """The metrics of one channel (K,) each, sampled every dt [s]."""
    rms_error, normalised = (float(v) for v in rms_errors(vehicle, platform, threshold))
    correlation = None
    if np.ptp(vehicle) > 0.0 and np.ptp(platform) > 0.0:
        with np.errstate(invalid="ignore", divide="ignore"):
            r = float(np.corrcoef(vehicle, platform)[0, 1])
        correlation = r if np.isfinite(r) else None  # variances below the float range
    false, missing = false_and_missing(vehicle, platform, threshold)
    lag, lag_note = signed_lag(vehicle, platform, dt)
    return ChannelMetrics(
        rms_error=rms_error, normalised_rms_error=normalised, correlation=correlation,
        lag_s=lag, lag_note=lag_note,
        false_cue_percent=100.0 * float(false.mean()),
        missing_cue_percent=100.0 * float(missing.mean()))


def thresholds_si(thresholds) -> np.ndarray:
    """(6,) thresholds of CHANNELS in SI (m/s^2, rad/s)."""
    return np.r_[thresholds.specific_force_m_s2,
                 np.radians(thresholds.angular_velocity_deg_s)]


def overall_score(metrics: dict[str, ChannelMetrics]) -> float:
    """The documented overall score [%] (module docstring)."""
    fidelity = np.mean([100.0 * max(0.0, 1.0 - m.normalised_rms_error) for m in metrics.values()])
    false = np.mean([m.false_cue_percent for m in metrics.values()])
    return float(max(0.0, fidelity - false))


def judge(vehicle: np.ndarray, platform: np.ndarray, thresholds, dt: float) -> dict:
    """The perception block of a summary: per channel metrics and the overall score, for
    perceived signals (K, 6) of the vehicle and of the platform."""
    limits = thresholds_si(thresholds)
    per_channel = {name: channel_metrics(vehicle[:, j], platform[:, j], limits[j], dt)
                   for j, name in enumerate(CHANNELS)}
    return {"channels": {k: dataclasses.asdict(v) for k, v in per_channel.items()},
            "overall_score_percent": overall_score(per_channel),
            "thresholds": {"specific_force_m_s2": list(limits[:3]),
                           "angular_velocity_deg_s": [math.degrees(v) for v in limits[3:]]}}
