"""A held-out motion: a car drive followed by a flight, built from manoeuvres that none of the
built-in scenarios holds, for judging a cueing (or a tuning) on motion it was not designed or
tuned on.

Designed like the built-in scenarios (sp7_drake.motion.scenarios): kinematic acceleration in V
(x forward, y left, z up) and Euler angle rates turned into body rates, smooth raised-cosine
onsets, gravity tilted in with the attitude integrated from the rates; 64.5 s, at rest for
1.5 s at both ends (level to 0.01 deg at the end):

- car, 0-29 s: a launch at +3.5 m/s^2 with 1 deg of squat; a long right-hand curve at 20 m/s
  (-4 m/s^2 lateral for 5 s, yaw rate a_y / v, body roll 0.6 deg per m/s^2); a chicane
  (+-5 m/s^2 lobes of 1 s); a speed bump (vertical +-6 m/s^2 lobes of 0.12 s with a pitch
  kick); braking at -5 m/s^2 for 2.5 s with 1.2 deg of dive.
- flight, 29-64 s: turbulence (seeded Gaussian noise through a second-order 1 Hz low-pass:
  vertical 0.8 m/s^2 RMS, lateral 0.3 m/s^2, roll rate 2 deg/s, pitch rate 1 deg/s, faded in
  and out over 2 s); a coordinated right turn (roll to 25 deg in 4 s, at up to 10 deg/s, 8 s
  of turn, roll back; the pilot keeps the ball centred: no lateral specific force, the load factor
  1 / cos(roll) along z, the yaw rate g tan(roll) / V at 60 m/s); a landing flare (pitch up
  4 deg and back, +1.5 m/s^2 vertical) and a touchdown (a vertical +5 m/s^2 lobe of 0.25 s, then
  roll-out braking at -2.5 m/s^2).
"""

from __future__ import annotations

import math

import numpy as np
import scipy.signal

from sp7_drake.motion.profiles import plateau, plateau_rate, pulse, pulse_rate
from sp7_drake.motion.recording import specific_force_of
from sp7_drake.motion.signal import MotionSignal
from sp7_drake.units import DEG, STANDARD_GRAVITY

DURATION_S = 64.5
NAME = "car_flight_mix"
AX, AY, AZ, WX, WY, WZ = range(6)


def _car(t: np.ndarray) -> np.ndarray:
    """Kinematic acceleration [m/s^2] and Euler angle rates (roll, pitch, heading) [rad/s]."""
    out = np.zeros((len(t), 6))
    launch = dict(t0=1.5, rise=0.6, hold=2.4, fall=0.6)
    out[:, AX] += 3.5 * plateau(t, **launch)
    out[:, WY] += -1.0 * DEG * plateau_rate(t, **launch)        # squat: nose up
    v = 20.0
    curve = dict(t0=6.5, rise=1.2, hold=5.0, fall=1.2)
    ay = -4.0 * plateau(t, **curve)
    out[:, AY] += ay
    out[:, WZ] += ay / v
    out[:, WX] += 0.6 * DEG * -4.0 * plateau_rate(t, **curve)   # rolls outward (left side down)
    lobe = 1.0
    chicane = 5.0 * (pulse(t, 15.5, lobe) - pulse(t, 15.5 + lobe, lobe))
    out[:, AY] += chicane
    out[:, WZ] += chicane / v
    out[:, WX] += 0.6 * DEG * 5.0 * (pulse_rate(t, 15.5, lobe) - pulse_rate(t, 15.5 + lobe, lobe))
    bump = 0.12
    out[:, AZ] += 6.0 * (pulse(t, 19.5, bump) - pulse(t, 19.5 + bump, bump))
    out[:, WY] += 3.0 * DEG * (pulse(t, 19.5 + bump, bump) - pulse(t, 19.5 + 2 * bump, bump))
    brake = dict(t0=22.0, rise=0.5, hold=2.5, fall=0.4)
    out[:, AX] += -5.0 * plateau(t, **brake)
    out[:, WY] += 1.2 * DEG * plateau_rate(t, **brake)          # dive: nose down
    return out


def _turbulence(t: np.ndarray, fs: float, seed: int) -> np.ndarray:
    out = np.zeros((len(t), 6))
    rng = np.random.default_rng(seed)
    b, a = scipy.signal.butter(2, min(1.0, 0.4 * fs), fs=fs)
    fade = plateau(t, t0=29.5, rise=2.0, hold=8.0, fall=2.0)
    for column, rms in ((AZ, 0.8), (AY, 0.3), (WX, 2.0 * DEG), (WY, 1.0 * DEG)):
        noise = scipy.signal.lfilter(b, a, rng.standard_normal(len(t)))
        gust = rms * noise / max(np.std(noise), 1e-12) * fade
        if column in (WX, WY):  # no net attitude change: the airframe ends level
            gust -= fade * np.sum(gust) / np.sum(fade)
        out[:, column] = gust
    return out


def _turn_roll(t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The turn's roll angle [rad] and roll rate [rad/s] (positive: right side down)."""
    shape = dict(t0=42.0, rise=4.0, hold=8.0, fall=4.0)
    bank = 25.0 * DEG
    return bank * plateau(t, **shape), bank * plateau_rate(t, **shape)


def car_flight_mix(fs: float, seed: int = 7) -> MotionSignal:
    """The held-out motion sampled at fs [Hz] (t = k / fs, 0..DURATION_S) as the MCA's input:
    specific force [m/s^2] and angular velocity [rad/s] in V. seed: the turbulence's."""
    fs = float(fs)
    if not (math.isfinite(fs) and fs >= 10.0):
        raise ValueError(f"fs must be a finite number >= 10 Hz, got {fs!r}")
    t = np.arange(int(math.floor(DURATION_S * fs)) + 1) / fs
    kinematic = _car(t) + _turbulence(t, fs, seed)
    roll, roll_rate = _turn_roll(t)
    kinematic[:, WX] += roll_rate
    flare = dict(t0=58.5, rise=0.8, hold=1.2, fall=0.6)
    kinematic[:, WY] += -4.0 * DEG * pulse_rate(t, 58.5, 3.0)  # nose up and down again
    kinematic[:, AZ] += 1.5 * plateau(t, **flare)
    kinematic[:, AZ] += 5.0 * pulse(t, 61.0, 0.25)
    kinematic[:, AX] += -2.5 * plateau(t, t0=61.2, rise=0.4, hold=1.0, fall=0.4)
    # the coordinated turn's heading rate (negative: to the right)
    kinematic[:, WZ] += -STANDARD_GRAVITY * np.tan(roll) / 60.0
    rates = body_rates(kinematic[:, 3:], 1.0 / fs)
    force = specific_force_of(t, kinematic[:, :3], rates)
    # The coordinated turn: the ball centred (no lateral specific force), the load factor
    # 1 / cos(roll) along the body's z.
    turning = np.abs(roll) > 0.0
    force[turning, 1] = 0.0
    force[turning, 2] = STANDARD_GRAVITY / np.cos(roll[turning])
    return MotionSignal(t=t, values=np.hstack([force, rates]), fs=fs, source=NAME)


def body_rates(euler_rates: np.ndarray, dt: float) -> np.ndarray:
    """Body angular velocity (K, 3) [rad/s] of Z-Y-X Euler angle rates (roll, pitch,
    heading) (K, 3) [rad/s] from a level start: heading turns about the world's vertical, so
    a rolled or pitched body sees it on more than one axis."""
    roll_rate, pitch_rate, heading_rate = euler_rates.T
    roll = np.cumsum(roll_rate) * dt
    pitch = np.cumsum(pitch_rate) * dt
    return np.column_stack([
        roll_rate - heading_rate * np.sin(pitch),
        pitch_rate * np.cos(roll) + heading_rate * np.cos(pitch) * np.sin(roll),
        -pitch_rate * np.sin(roll) + heading_rate * np.cos(pitch) * np.cos(roll)])
