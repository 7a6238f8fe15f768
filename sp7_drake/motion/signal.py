"""Motion signals: what the motion-cueing algorithm (MCA) takes as input.

A motion signal is the motion of the *vehicle* (car, aircraft), not of the
platform: the specific force at the occupant and the angular velocity, expressed in the
vehicle body frame V (ISO 8855: x forward, y left, z up; angular rates
right-handed about those axes, so a positive pitch rate is nose *down* and a
positive yaw rate turns left). Specific force is what an accelerometer reads: gravity's
reaction is included, so a vehicle parked on level ground reads (0, 0, +9.80665) m/s^2, one
parked nose-down on a slope theta reads (-g sin theta, 0, g cos theta), and a coordinated
turn reads no sideways force. Readers of kinematic acceleration convert it
(``sp7_drake.motion.recording``).

``RawMotion`` holds samples as read from a file (time stamps possibly uneven);
``MotionSignal`` holds evenly sampled data, made by ``resample``.
Both are frozen and hold read-only float64 copies of their arrays.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from sp7_drake.input_errors import MotionInputError

MOTION_COLUMNS = ("fx", "fy", "fz", "wx", "wy", "wz")
"""Column order of ``values``, the MCA's input: specific force [m/s^2] along x, y, z of V
(what an accelerometer at the occupant reads: (0, 0, +9.80665) at rest on level ground),
then body angular velocity [rad/s] about x, y, z of V."""
KINEMATIC_COLUMNS = ("ax", "ay", "az", "wx", "wy", "wz")
"""The same with kinematic acceleration (gravity not included) instead of specific force."""


def rest_motion(samples: int) -> np.ndarray:
    """(samples, 6) vehicle motion at rest on level ground (the MCA's input at rest)."""
    from sp7_drake.units import REST_SPECIFIC_FORCE

    out = np.zeros((samples, len(MOTION_COLUMNS)))
    out[:, 0:3] = REST_SPECIFIC_FORCE
    return out

MAX_DURATION_S = 4 * 3600.0
"""Longest input resample() accepts [s]: 4 h, longer than any simulator session."""
MAX_TAIL_S = 300.0
"""Longest rest a run may append after its input [s]: a washout settles within seconds, and
rest adds work without information (a tail of 1 h after two samples used to take 85 s and
0.9 GB)."""
MAX_GAP_S = 10.0
"""Longest step between two samples a run interpolates across [s]: beyond it the input
holds no information about the motion in between, and a ramp of minutes (or hours) would be
cued as if it had been measured. Such a file is refused; its parts can be run one by one with
--start/--end."""
MIN_SAMPLES = 3
"""Fewest samples a run's resampled input may have (the cueing judge differences the signal
twice)."""
MAX_SAMPLES = 2_000_000
"""Most samples resample() makes (4 h at 125 Hz is 1.8 M; the MCA's logs of them take about
0.3 GB), checked before anything is allocated."""


def _readonly(name: str, array, ndim: int) -> np.ndarray:
    out = np.array(array, dtype=np.float64)  # always a private copy
    if out.ndim != ndim:
        raise ValueError(f"{name} must be {ndim}-D, got shape {out.shape}")
    if not np.all(np.isfinite(out)):
        raise ValueError(f"{name} contains NaN or inf")
    out.flags.writeable = False
    return out


def _check_time_and_values(t: np.ndarray, values: np.ndarray) -> None:
    if values.shape != (t.shape[0], len(MOTION_COLUMNS)):
        raise ValueError(
            f"values must have shape ({t.shape[0]}, {len(MOTION_COLUMNS)}) to match t, "
            f"got {values.shape}"
        )
    if t.shape[0] >= 2 and not np.all(np.diff(t) > 0):
        raise ValueError("t must be strictly increasing")


@dataclasses.dataclass(frozen=True, eq=False)
class RawMotion:
    """Motion samples as read from a file.

    Attributes:
        t: (K,) time [s], strictly increasing, possibly unevenly spaced.
        values: (K, 6) columns ``MOTION_COLUMNS``: specific force [m/s^2] and angular
            velocity [rad/s] of the vehicle in the body frame V (x forward, y left, z up).
        source: file path or scenario name, for messages and plots.
        notes: what the reader dropped or assumed, in words (shown to the user once).
    """

    t: np.ndarray
    values: np.ndarray
    source: str
    notes: tuple[str, ...] = ()

    def __post_init__(self):
        t = _readonly("t", self.t, 1)
        values = _readonly("values", self.values, 2)
        _check_time_and_values(t, values)
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "values", values)


@dataclasses.dataclass(frozen=True)
class Gap:
    """A step between two consecutive raw time stamps longer than the threshold.

    Attributes:
        t_start: raw time stamp before the gap [s].
        t_end: raw time stamp after the gap [s] (``t_end - t_start`` is the step).
    """

    t_start: float
    t_end: float

    @property
    def duration_s(self) -> float:
        """Length of the gap [s]."""
        return self.t_end - self.t_start


@dataclasses.dataclass(frozen=True, eq=False)
class MotionSignal:
    """Evenly sampled motion, ready for the MCA.

    Attributes:
        t: (K,) time [s], ``t[k] = t0 + k / fs`` where ``t0`` is the first raw
            time stamp (the original time base is kept).
        values: (K, 6) as in ``RawMotion`` (columns ``MOTION_COLUMNS``).
        fs: sample rate [Hz].
        source: file path or scenario name.
        gaps: steps of the raw time base longer than the resampling threshold;
            the samples inside a gap are interpolated, not measured.
        gap_threshold_s: that threshold [s] (inf for synthetic motion).
        median_step_s: the raw time base's median step [s] (nan for synthetic motion).
    """

    t: np.ndarray
    values: np.ndarray
    fs: float
    source: str
    gaps: tuple[Gap, ...] = ()
    gap_threshold_s: float = math.inf
    median_step_s: float = math.nan

    def __post_init__(self):
        if not (math.isfinite(self.fs) and self.fs > 0):
            raise ValueError(f"fs must be a positive finite number of Hz, got {self.fs!r}")
        t = _readonly("t", self.t, 1)
        values = _readonly("values", self.values, 2)
        _check_time_and_values(t, values)
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "values", values)
        object.__setattr__(self, "fs", float(self.fs))
        object.__setattr__(self, "gaps", tuple(self.gaps))

    @property
    def specific_force(self) -> np.ndarray:
        """(K, 3) specific force in V [m/s^2] (read-only view)."""
        return self.values[:, :3]

    @property
    def omega(self) -> np.ndarray:
        """(K, 3) angular velocity in V [rad/s] (read-only view)."""
        return self.values[:, 3:]

    @property
    def duration_s(self) -> float:
        """``t[-1] - t[0]`` [s]."""
        return float(self.t[-1] - self.t[0])


GAP_STEPS = 3.0
"""Default gap threshold, in median steps of the file: a step longer than 3 of its usual ones
means samples are missing (jitter of a logger rarely reaches 2)."""


def check_runnable(raw: RawMotion, fs: float) -> None:
    """MotionInputError unless raw can be run at fs [Hz]: resampled, it holds at least
    MIN_SAMPLES samples, and no step between its samples exceeds MAX_GAP_S."""
    t = raw.t
    span = float(t[-1] - t[0]) if t.size else 0.0
    if not span <= MAX_DURATION_S:
        raise MotionInputError(raw.source, None, f"spans {span:g} s; at most {MAX_DURATION_S:g} s "
                               "(4 h) can be resampled (cut an excerpt with --start/--end)")
    steps = np.diff(t)
    if steps.size:
        longest = int(np.argmax(steps))
        if steps[longest] > MAX_GAP_S:
            raise MotionInputError(raw.source, None, f"a gap of {steps[longest]:.6g} s "
                                   f"without samples after t = {t[longest]:.6g} s: at most "
                                   f"{MAX_GAP_S:g} s is interpolated (run the parts on either "
                                   "side with --start/--end)")
    if int(math.floor(span * fs * (1.0 + 4.0 * np.finfo(float).eps))) + 1 < MIN_SAMPLES:
        raise MotionInputError(raw.source, None, f"spans {span:.3g} s: at {fs:g} Hz that is "
                               f"fewer than the {MIN_SAMPLES} samples a run needs (at least "
                               f"{(MIN_SAMPLES - 1) / fs:g} s)")


def resample(raw: RawMotion, fs: float, max_gap_s: float | None = None) -> MotionSignal:
    """Resample raw motion onto an even time grid by linear interpolation.

    The grid is ``t0 + k / fs`` for every ``k >= 0`` that keeps the grid inside
    ``[t0, t_last]`` (``t0``/``t_last`` = first/last raw time stamp), so the
    first sample is the first raw sample and the grid never extrapolates; the
    last grid point lies less than ``1 / fs`` before ``t_last``.

    Each grid value is the straight line between the two raw samples around it
    (exact for signals that are affine in time). Steps between consecutive raw
    time stamps longer than ``max_gap_s`` are reported in ``MotionSignal.gaps``;
    across such a gap the interpolation is linear too (a ramp between the last
    sample before and the first after it): nothing was measured there, so use
    ``gaps`` to mark or discard those samples.

    Args:
        raw: the samples to resample (at least 2).
        fs: sample rate of the result [Hz], > 0.
        max_gap_s: a raw step longer than this [s] is reported as a gap (> 0;
            ``math.inf`` reports none); None: GAP_STEPS times the file's median step.

    Raises:
        ValueError: fs or max_gap_s not positive, or fewer than 2 raw samples.
        MotionInputError: the input spans more than MAX_DURATION_S.
    """
    fs = float(fs)
    t_raw, v_raw = raw.t, raw.values
    if t_raw.shape[0] < 2:
        raise ValueError(f"resampling needs at least 2 samples, {raw.source} has {t_raw.shape[0]}")
    median_step = float(np.median(np.diff(t_raw)))
    max_gap_s = GAP_STEPS * median_step if max_gap_s is None else float(max_gap_s)
    if not (math.isfinite(fs) and fs > 0):
        raise ValueError(f"fs must be a positive finite number of Hz, got {fs!r}")
    if not max_gap_s > 0:  # also rejects NaN
        raise ValueError(f"max_gap_s must be > 0 s, got {max_gap_s!r}")

    t0 = t_raw[0]
    span = t_raw[-1] - t0
    if not span <= MAX_DURATION_S:
        raise MotionInputError(raw.source, None, f"spans {span:g} s; at most {MAX_DURATION_S:g} s "
                               "(4 h) can be resampled (cut an excerpt with --start/--end)")
    if span * fs > MAX_SAMPLES:
        raise MotionInputError(raw.source, None, f"spans {span:g} s, {span * fs:.3g} samples "
                               f"at {fs:g} Hz; at most {MAX_SAMPLES:,} samples can be resampled "
                               "(cut an excerpt with --start/--end)")
    # The relative tolerance absorbs rounding in span * fs, so a grid point
    # that falls on the last raw time stamp is kept.
    n = int(math.floor(span * fs * (1.0 + 4.0 * np.finfo(float).eps))) + 1

    t = t0 + np.arange(n) / fs

    # Segment index i with t_raw[i] <= t < t_raw[i+1] (the last segment is closed).
    i = np.clip(np.searchsorted(t_raw, t, side="right") - 1, 0, t_raw.shape[0] - 2)
    t_lo, t_hi = t_raw[i], t_raw[i + 1]
    w = np.clip((t - t_lo) / (t_hi - t_lo), 0.0, 1.0)[:, None]
    values = (1.0 - w) * v_raw[i] + w * v_raw[i + 1]  # exact at both ends of a segment

    steps = np.diff(t_raw)
    gaps = tuple(Gap(float(t_raw[k]), float(t_raw[k + 1])) for k in np.flatnonzero(steps > max_gap_s))
    return MotionSignal(t=t, values=values, fs=fs, source=raw.source, gaps=gaps,
                        gap_threshold_s=max_gap_s, median_step_s=median_step)
