"""Built-in synthetic motion scenarios (deterministic, evenly sampled).

Every scenario is designed as vehicle motion in V (x forward, y left, z up; ISO 8855):
kinematic acceleration [m/s^2] and angular velocity [rad/s] (positive pitch rate = nose
down, positive yaw rate = turning left, positive roll rate = right side going down), and
delivered as the MCA's input, specific force and angular velocity: gravity is tilted into
the specific force with the attitude integrated from the rates (level start), so a vehicle
that has pitched feels gravity's share along x. Onsets are smooth (raised-cosine shapes from
``profiles``), and every scenario is exactly at rest (level, specific force (0, 0, g), no
rotation) for at least 1.5 s at both ends, so the washout back to neutral can be seen.
Steady motion (constant speed, steady climb) is the rest input. Peak values below are of
the exact shapes; sampled peaks can be slightly lower.

``make_scenario(name, fs)`` samples scenario ``name`` at ``t = k / fs`` for
``0 <= t <= duration_s``; ``list_scenarios()`` lists them.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Callable

import numpy as np

from sp7_drake.motion.profiles import (
    plateau,
    plateau_integral,
    plateau_rate,
    pulse,
    pulse_rate,
    ramp,
)
from sp7_drake.motion.recording import specific_force_of
from sp7_drake.motion.signal import MOTION_COLUMNS, MotionSignal
from sp7_drake.units import DEG

AX, AY, AZ, WX, WY, WZ = range(len(MOTION_COLUMNS))


@dataclasses.dataclass(frozen=True)
class ScenarioInfo:
    """One built-in scenario: ``name`` (for ``make_scenario``), a one-line
    ``description`` and its duration ``duration_s`` [s]."""

    name: str
    description: str
    duration_s: float


def _zeros(t: np.ndarray) -> np.ndarray:
    return np.zeros((t.shape[0], len(MOTION_COLUMNS)))


def tunnel_pitch(t: np.ndarray) -> np.ndarray:
    """A car ride through a tunnel whose road dips and rises (the SP7 thesis test), 32 s.

    Starts at 14 m/s on a level road. Pitch-rate pulses (Hann, 1.6 s each,
    each turning the car by 0.8 s x peak):
    nose down +15 deg/s at 3 s (the ramp into the tunnel, 12 deg down),
    level out -15 deg/s at 6.5 s; a dip inside the tunnel +10 / -20 / +10
    deg/s at 11 / 13 / 15 s; nose up -15 deg/s at 21 s (the climb out,
    12 deg up) and level +15 deg/s at 26 s. The driver brakes at -1.5 m/s^2
    from 2.5 s (ramps 0.8 s, 3 s in all: 14 -> 9.5 m/s) and accelerates at
    +1 m/s^2 from 19.5 s (4 s in all: -> 13.5 m/s). The car follows the
    road, so its vertical acceleration is a_z = -q V.
    Peaks: |a_x| 1.5 m/s^2, |a_z| 3.5 m/s^2, |q| 20 deg/s (0.35 rad/s).
    At rest 0..2.5 s and 27.6..32 s.
    """
    v0 = 14.0
    brake = dict(t0=2.5, rise=0.8, hold=2.2, fall=0.8)
    speed_up = dict(t0=19.5, rise=0.8, hold=3.2, fall=0.8)
    ax = -1.5 * plateau(t, **brake) + 1.0 * plateau(t, **speed_up)
    speed = v0 - 1.5 * plateau_integral(t, **brake) + 1.0 * plateau_integral(t, **speed_up)
    pulses = ((3.0, 15.0), (6.5, -15.0), (11.0, 10.0), (13.0, -20.0), (15.0, 10.0), (21.0, -15.0), (26.0, 15.0))
    q = sum(peak * DEG * pulse(t, start, 1.6) for start, peak in pulses)
    out = _zeros(t)
    out[:, AX] = ax
    out[:, AZ] = -q * speed
    out[:, WY] = q
    return out


def takeoff(t: np.ndarray) -> np.ndarray:
    """An airliner take-off from brake release to a steady climb, 48 s.

    Thrust up at 2 s (raised-cosine rise 2 s) to a forward acceleration of
    2.8 m/s^2, held through the 25 s ground roll (67 m/s, 130 kt, at
    rotation); rotation at 27 s: pitch rate -3 deg/s (nose up; 0.5 s ramps,
    3.5 s in all, 9 deg of pitch); lift-off: vertical acceleration pulse of
    2 m/s^2 (Hann, 28.5..35.5 s: 7 m/s of climb rate at about 80 m/s, a
    5 deg climb path); the forward acceleration falls to 1 m/s^2 after lift-off
    (29..32 s) and to 0 in the established climb (40..44 s).
    Peaks: a_x 2.8 m/s^2, a_z 2 m/s^2, |q| 3 deg/s (0.052 rad/s).
    At rest 0..2 s and 44..48 s.
    """
    # Written as differences of ramps so that a_x is exactly 0 after 44 s.
    settle = ramp(t, 40.0, 4.0)
    ax = 2.8 * (ramp(t, 2.0, 2.0) - settle) - 1.8 * (ramp(t, 29.0, 3.0) - settle)
    out = _zeros(t)
    out[:, AX] = ax
    out[:, AZ] = 2.0 * pulse(t, 28.5, 7.0)
    out[:, WY] = -3.0 * DEG * plateau(t, 27.0, 0.5, 2.5, 0.5)
    return out


_BRAKE_V0 = 100.0 / 3.6
_BRAKE_DECEL = 8.0
_BRAKE_RISE, _BRAKE_FALL, _BRAKE_T0 = 0.4, 0.3, 1.5
_BRAKE_HOLD = _BRAKE_V0 / _BRAKE_DECEL - 0.5 * (_BRAKE_RISE + _BRAKE_FALL)


def braking(t: np.ndarray) -> np.ndarray:
    """A car braking hard from 100 km/h to a stop, with the pitch dive, 8 s.

    Deceleration -8 m/s^2 from 1.5 s: raised-cosine onset 0.4 s (peak jerk
    31 m/s^3), held 3.12 s, released over 0.3 s exactly as the car stops at
    5.32 s (27.8 m/s -> 0). The body dives 2 deg nose down in proportion to the
    deceleration (0.25 deg per m/s^2; pitch rate peak +7.9 deg/s at the onset,
    -10.5 deg/s at the release) and rocks back 0.6 deg past level after the stop
    (Hann, 0.8 s, pitch rate peak 2.4 deg/s). The acceleration is horizontal in
    the world, so in the pitched body frame a_x = a cos(theta) and
    a_z = a sin(theta) (|a_z| <= 0.28 m/s^2).
    Peaks: |a_x| 8 m/s^2, |q| 10.5 deg/s (0.18 rad/s). At rest 0..1.5 s and 6.12..8 s.
    """
    shape = dict(t0=_BRAKE_T0, rise=_BRAKE_RISE, hold=_BRAKE_HOLD, fall=_BRAKE_FALL)
    t_stop = _BRAKE_T0 + _BRAKE_RISE + _BRAKE_HOLD + _BRAKE_FALL
    dive, rebound, rebound_time = 2.0 * DEG, 0.6 * DEG, 0.8
    accel = -_BRAKE_DECEL * plateau(t, **shape)
    theta = dive * plateau(t, **shape) - rebound * pulse(t, t_stop, rebound_time)
    q = dive * plateau_rate(t, **shape) - rebound * pulse_rate(t, t_stop, rebound_time)
    out = _zeros(t)
    out[:, AX] = accel * np.cos(theta)
    out[:, AZ] = accel * np.sin(theta)
    out[:, WY] = q
    return out


_LANE_V = 100.0 / 3.6
_LANE_ACCEL = 3.0
_LANE_WIDTH = 3.5
_LANE_LOBE = 0.5 * math.sqrt(8.0 * _LANE_WIDTH / _LANE_ACCEL)  # lateral offset = A T^2 / 8


def lane_change(t: np.ndarray) -> np.ndarray:
    """A car changing one lane to the left at 100 km/h, 8 s.

    Lateral acceleration one period of +3 then -3 m/s^2 (two Hann lobes of
    1.53 s from 2 s: a sine period with smooth onset) moving the car 3.5 m
    to the left and back to straight running; yaw rate r = a_y / V (no
    sideslip; peak 6.2 deg/s, heading back to 0 at the end); body roll
    outward 0.5 deg per m/s^2 (1.5 deg peak; roll rate peak 3.1 deg/s).
    Peaks: |a_y| 3 m/s^2, |r| 6.2 deg/s (0.108 rad/s), |p| 3.1 deg/s
    (0.054 rad/s). At rest 0..2 s and 5.06..8 s.
    """
    t0, lobe, roll_gain = 2.0, _LANE_LOBE, 0.5 * DEG
    ay = _LANE_ACCEL * (pulse(t, t0, lobe) - pulse(t, t0 + lobe, lobe))
    ay_rate = _LANE_ACCEL * (pulse_rate(t, t0, lobe) - pulse_rate(t, t0 + lobe, lobe))
    out = _zeros(t)
    out[:, AY] = ay
    out[:, WX] = roll_gain * ay_rate
    out[:, WZ] = ay / _LANE_V
    return out


_ROLL_FREQ = 0.5
_ROLL_BLOCKS = ((1.5, 5.0), (8.5, 10.0), (15.5, 15.0), (22.5, 20.0))  # (start s, peak deg/s)


def roll_session(t: np.ndarray) -> np.ndarray:
    """Roll oscillations of increasing amplitude for vestibular testing, 30 s.

    Four blocks of 3 cycles of a 0.5 Hz roll-rate sine (6 s each, starting at
    1.5, 8.5, 15.5, 22.5 s) with peaks 5, 10, 15, 20 deg/s (roll angle
    amplitude 1.6 .. 6.4 deg), each faded in and out over its first and last
    half cycle; each block returns the roll angle to exactly 0. No translation.
    Peak: |p| 20 deg/s (0.35 rad/s). At rest 0..1.5 s and 28.5..30 s.
    """
    cycles = 3
    block = cycles / _ROLL_FREQ
    half = 0.5 / _ROLL_FREQ
    p = np.zeros_like(t, dtype=np.float64)
    for start, peak in _ROLL_BLOCKS:
        tau = t - start
        envelope = plateau(tau, 0.0, half, block - 2.0 * half, half)
        p = p + peak * DEG * envelope * np.sin(2.0 * np.pi * _ROLL_FREQ * tau)
    out = _zeros(t)
    out[:, WX] = p
    return out


_YAW_TURNS = ((1.5, 90.0, 30.0), (7.5, -180.0, 45.0), (14.5, 270.0, 60.0), (22.0, -360.0, 60.0), (31.0, 180.0, 30.0))
_YAW_RAMP = 1.0


def yaw_session(t: np.ndarray) -> np.ndarray:
    """Yaw rotations (turns of 90..360 deg) for vestibular testing, 40 s.

    Five turns, each with 1 s raised-cosine start and stop: +90 deg at
    30 deg/s (from 1.5 s), -180 deg at 45 deg/s (7.5 s), +270 deg at 60 deg/s
    (14.5 s), -360 deg at 60 deg/s (22 s), +180 deg at 30 deg/s (31 s); 2 s
    still between turns, heading back to 0 at the end. Rotation about the
    vertical through the head, no translation.
    Peak: |r| 60 deg/s (1.05 rad/s). At rest 0..1.5 s and 38..40 s.
    """
    r = np.zeros_like(t, dtype=np.float64)
    for start, angle, rate in _YAW_TURNS:
        hold = abs(angle) / rate - _YAW_RAMP
        r = r + math.copysign(rate, angle) * DEG * plateau(t, start, _YAW_RAMP, hold, _YAW_RAMP)
    out = _zeros(t)
    out[:, WZ] = r
    return out


_SWEEP_F0, _SWEEP_F1 = 0.05, 5.0
_SWEEP_LEN, _SWEEP_PAUSE, _SWEEP_REST, _SWEEP_TAPER = 40.0, 2.0, 2.0, 2.0
_SWEEP_AMPLITUDE = (1.0, 1.0, 1.0, 10.0 * DEG, 10.0 * DEG, 10.0 * DEG)


@functools.cache
def _sweep_phase_deg() -> float:
    """Start phase [deg] of the chirp that makes the tapered sweep's integral 0.

    With ``s = w(tau) cos(phi(tau) + p)``, the integral is ``cos(p) A - sin(p) B``
    (``A = int w cos phi``, ``B = int w sin phi``), zero for ``p = atan2(A, B)``
    (+180 deg); the root nearest -90 deg (a sine start) is used. The integrals
    are taken on a fixed 1 ms grid, so the phase does not depend on fs.
    """
    tau = np.linspace(0.0, _SWEEP_LEN, int(_SWEEP_LEN * 1000) + 1)
    w = _sweep_taper(tau)
    a = np.trapezoid(w * _chirp(tau, 0.0), tau)
    b = np.trapezoid(w * _chirp(tau, 90.0), tau)  # cos(phi + 90 deg) = -sin(phi)
    p = math.degrees(math.atan2(a, -b))
    return min((p, p - 180.0, p + 180.0), key=lambda x: abs(x + 90.0))


def _chirp(tau, phase_deg: float) -> np.ndarray:
    import scipy.signal  # here: importing it costs ~1 s at every start of `sp7`

    return scipy.signal.chirp(tau, _SWEEP_F0, _SWEEP_LEN, _SWEEP_F1, method="logarithmic", phi=phase_deg)


def _sweep_taper(tau) -> np.ndarray:
    return plateau(tau, 0.0, _SWEEP_TAPER, _SWEEP_LEN - 2.0 * _SWEEP_TAPER, _SWEEP_TAPER)



def sine_sweep(t: np.ndarray) -> np.ndarray:
    """Logarithmic sine sweeps 0.05 -> 5 Hz on each of the six axes alone, 254 s.

    Axes in the order ax, ay, az, wx, wy, wz; each sweep lasts 40 s (start
    times 2, 44, 86, 128, 170, 212 s, 2 s still between them), amplitude
    1 m/s^2 on the linear axes and 10 deg/s (0.175 rad/s) on the angular axes,
    faded in and out over 2 s (raised cosine). ``scipy.signal.chirp``
    (logarithmic; 6.6 octaves, 6 s per octave) with its start phase chosen so
    that each sweep integrates to 0: the velocity (linear axes) or the angle
    (angular axes) is back to 0 after each sweep (angle excursions reach
    18 deg at the low end). Needs fs >= 20 Hz (4 samples per period at
    5 Hz). At rest 0..2 s and 252..254 s.
    """
    out = _zeros(t)
    for axis, amplitude in enumerate(_SWEEP_AMPLITUDE):
        start = _SWEEP_REST + axis * (_SWEEP_LEN + _SWEEP_PAUSE)
        tau = t - start
        inside = (tau >= 0.0) & (tau <= _SWEEP_LEN)
        tau_in = tau[inside]
        out[inside, axis] = amplitude * _sweep_taper(tau_in) * _chirp(tau_in, _sweep_phase_deg())
    return out


@dataclasses.dataclass(frozen=True)
class _Scenario:
    info: ScenarioInfo
    build: Callable[[np.ndarray], np.ndarray]
    min_fs: float = 0.0


def _entry(build, description: str, duration_s: float, min_fs: float = 0.0) -> _Scenario:
    return _Scenario(ScenarioInfo(build.__name__, description, duration_s), build, min_fs)


_SCENARIOS = {
    s.info.name: s
    for s in (
        _entry(tunnel_pitch, "car through a tunnel whose road dips and rises: pitch-rate pulses up to 20 deg/s", 32.0),
        _entry(takeoff, "airliner take-off: 2.8 m/s^2 ground roll for 25 s, rotation at 3 deg/s, climb", 48.0),
        _entry(braking, "car braking from 100 km/h to a stop at -8 m/s^2, with pitch dive and rebound", 8.0),
        _entry(lane_change, "car lane change to the left at 100 km/h: +-3 m/s^2 lateral, yaw and roll", 8.0),
        _entry(roll_session, "0.5 Hz roll-rate oscillations of 5, 10, 15, 20 deg/s (vestibular testing)", 30.0),
        _entry(yaw_session, "yaw turns of 90 to 360 deg at 30 to 60 deg/s with smooth starts", 40.0),
        _entry(
            sine_sweep,
            "log sine sweep 0.05 -> 5 Hz on each axis alone (1 m/s^2, 10 deg/s)",
            254.0,
            min_fs=20.0,
        ),
    )
}


def list_scenarios() -> list[ScenarioInfo]:
    """All built-in scenarios, in a fixed order."""
    return [s.info for s in _SCENARIOS.values()]


def make_scenario(name: str, fs: float) -> MotionSignal:
    """The built-in scenario ``name`` sampled at ``fs`` [Hz] as the MCA's input: specific
    force and angular velocity in V (``kinematic_scenario`` gives its designed kinematic
    acceleration; gravity is tilted in with the attitude integrated from the rates)."""
    kinematic = kinematic_scenario(name, fs)
    values = kinematic.values
    force = specific_force_of(kinematic.t, values[:, :3], values[:, 3:])
    return MotionSignal(t=kinematic.t, values=np.hstack([force, values[:, 3:]]),
                        fs=kinematic.fs, source=name)


def kinematic_scenario(name: str, fs: float) -> MotionSignal:
    """Sample the built-in scenario ``name`` at ``fs`` [Hz] as designed: kinematic
    acceleration (gravity not included) and angular velocity in V (columns
    ``KINEMATIC_COLUMNS``).

    The grid is ``t = k / fs`` for ``0 <= t <= duration_s`` (the last sample is
    within ``1 / fs`` of the duration). ``source`` is the scenario name.

    Raises:
        ValueError: unknown name (the message lists the names), fs not a
            positive finite number, or below the scenario's minimum rate.
    """
    try:
        scenario = _SCENARIOS[name]
    except (KeyError, TypeError):
        raise ValueError(f"unknown scenario {name!r}; known scenarios: {', '.join(_SCENARIOS)}") from None
    fs = float(fs)
    if not (math.isfinite(fs) and fs > 0):
        raise ValueError(f"fs must be a positive finite number of Hz, got {fs!r}")
    if fs < scenario.min_fs:
        raise ValueError(f"scenario {name!r} needs fs >= {scenario.min_fs:g} Hz, got {fs:g} Hz")
    duration = scenario.info.duration_s
    n = int(math.floor(duration * fs * (1.0 + 4.0 * np.finfo(float).eps))) + 1
    t = np.arange(n) / fs
    return MotionSignal(t=t, values=scenario.build(t), fs=fs, source=name)
