"""A gyroscope's bias, seen where the vehicle stands still (or moves straight at constant
speed): there the true angular velocity is zero, so what the gyroscope reads is its bias.

A still window is STILL_WINDOW_S long with the acceleration steady (each axis's standard
deviation below ACCELERATION_STD) and level (specific force within LEVEL_TOLERANCE of g and
along the most common steady direction; kinematic acceleration within LEVEL_TOLERANCE of 0)
and the rates steady (below RATE_STD): a steady turn is not still, its lateral acceleration
gives it away. The bias is the mean rate over every
still window. (A record that turns steadily for longer than it stands still or runs straight
would be misread: the note says over how many seconds the bias was seen.)
"""

from __future__ import annotations

import math

import numpy as np

from sp7_drake.units import STANDARD_GRAVITY

STILL_WINDOW_S = 1.0
ACCELERATION_STD = 0.05       # [m/s^2]
LEVEL_TOLERANCE = 0.3         # [m/s^2]
DIRECTION_TOLERANCE_DEG = 2.0
"""A still window's specific force is within this of the most common steady direction [deg]
(a 2 m/s^2 steady turn leans it 11 deg)."""
RATE_STD = math.radians(1.0)  # [rad/s]
WARN_BIAS = math.radians(0.2)
"""A bias above this [rad/s] on any axis is pointed out."""
CONSISTENCY = math.radians(0.2)
"""Largest spread of the still windows' mean rates [rad/s] that is still one bias."""
MIN_STILL_S = 2.0
"""Less standing still than this [s] tells no bias."""


def still_windows(t: np.ndarray, acceleration: np.ndarray, rates: np.ndarray,
                  specific_force: bool) -> np.ndarray:
    """Boolean mask (K,) of the samples inside still windows."""
    t = np.asarray(t, float)
    level = STANDARD_GRAVITY if specific_force else 0.0
    mask = np.zeros(len(t), dtype=bool)
    # only the windows that hold samples: a file's span may be far longer than its samples
    edges = t[0] + STILL_WINDOW_S * np.unique(np.floor((t - t[0]) / STILL_WINDOW_S))
    starts = np.searchsorted(t, edges)
    ends = np.searchsorted(t, edges + STILL_WINDOW_S)
    steady, directions = [], []
    for a, b in zip(starts, ends):
        if b - a < 3:
            continue
        acc, rate = acceleration[a:b], rates[a:b]
        mean = acc.mean(axis=0)
        if (np.all(acc.std(axis=0) < ACCELERATION_STD)
                and abs(np.linalg.norm(mean) - level) < LEVEL_TOLERANCE
                and np.all(rate.std(axis=0) < RATE_STD)):
            steady.append((a, b))
            directions.append(mean / max(np.linalg.norm(mean), 1e-12))
    if specific_force and steady:
        # Standing still (or driving straight), the specific force is gravity's reaction;
        # in a steady turn it leans over: keep the windows along the most common direction.
        reference = np.median(np.array(directions), axis=0)
        reference /= max(np.linalg.norm(reference), 1e-12)
        steady = [w for w, d in zip(steady, directions)
                  if float(d @ reference) > math.cos(math.radians(DIRECTION_TOLERANCE_DEG))]
    for a, b in steady:
        mask[a:b] = True
    return mask


def gyro_bias(t, acceleration, rates, specific_force: bool):
    """(bias (3,) [rad/s], seconds still) over the still windows, or (None, seconds) when
    they add up to less than MIN_STILL_S or do not agree (a bias is one constant: still
    windows whose mean rates differ by more than CONSISTENCY show a real rotation, e.g. a
    turn on the spot)."""
    t = np.asarray(t, float)
    rates = np.asarray(rates, float)
    mask = still_windows(t, acceleration, rates, specific_force)
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 0.0
    seconds = float(mask.sum() * dt)
    if seconds < MIN_STILL_S:
        return None, seconds
    window = np.floor((t - t[0]) / STILL_WINDOW_S)
    means = np.array([rates[mask & (window == w)].mean(axis=0)
                      for w in np.unique(window[mask])])
    if np.any(means.max(axis=0) - means.min(axis=0) > CONSISTENCY):
        return None, seconds
    return rates[mask].mean(axis=0), seconds
