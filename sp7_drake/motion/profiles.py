"""Smooth time profiles (raised-cosine shapes) for synthetic motion.

Real vehicles do not jump: every shape here starts and ends with zero slope.
All functions take a time array ``t`` [s] (any shape) and return an array of
the same shape; they are exactly zero (or exactly their final value) outside
their support, so a scenario can be exactly at rest before and after.

Each shape has its exact time derivative (``*_rate``, [1/s]) and, where a
scenario needs it, its exact integral from -inf to t (``*_integral``, [s]).
"""

from __future__ import annotations

import numpy as np


def _phase(t, t0: float, duration: float) -> np.ndarray:
    if not duration > 0:
        raise ValueError(f"duration must be > 0 s, got {duration!r}")
    return np.clip((np.asarray(t, dtype=np.float64) - t0) / duration, 0.0, 1.0)


def _inside(t, t0: float, duration: float) -> np.ndarray:
    t = np.asarray(t, dtype=np.float64)
    return (t > t0) & (t < t0 + duration)


def ramp(t, t0: float, duration: float) -> np.ndarray:
    """Raised-cosine step: 0 before ``t0``, 1 after ``t0 + duration`` [-]."""
    return 0.5 - 0.5 * np.cos(np.pi * _phase(t, t0, duration))


def ramp_rate(t, t0: float, duration: float) -> np.ndarray:
    """d/dt of ``ramp`` [1/s]; peak ``pi / (2 * duration)`` at mid-ramp."""
    u = _phase(t, t0, duration)
    return np.where(_inside(t, t0, duration), 0.5 * np.pi / duration * np.sin(np.pi * u), 0.0)


def ramp_integral(t, t0: float, duration: float) -> np.ndarray:
    """Integral of ``ramp`` from -inf to t [s]: ``t - t0 - duration / 2`` after the ramp."""
    t = np.asarray(t, dtype=np.float64)
    u = _phase(t, t0, duration)
    during = duration * (0.5 * u - np.sin(np.pi * u) / (2.0 * np.pi))
    return np.where(t >= t0 + duration, t - t0 - 0.5 * duration, during)


def pulse(t, t0: float, duration: float) -> np.ndarray:
    """Raised-cosine (Hann) pulse 0 -> 1 -> 0 over ``[t0, t0 + duration]``; area ``duration / 2`` [-]."""
    return 0.5 - 0.5 * np.cos(2.0 * np.pi * _phase(t, t0, duration))


def pulse_rate(t, t0: float, duration: float) -> np.ndarray:
    """d/dt of ``pulse`` [1/s]; peak ``pi / duration``."""
    u = _phase(t, t0, duration)
    return np.where(_inside(t, t0, duration), np.pi / duration * np.sin(2.0 * np.pi * u), 0.0)


def plateau(t, t0: float, rise: float, hold: float, fall: float) -> np.ndarray:
    """Trapezoid with raised-cosine edges: 0 -> 1 over ``rise``, 1 for ``hold``, 1 -> 0 over ``fall`` [-].

    Area ``rise / 2 + hold + fall / 2`` [s]; ``hold`` may be 0.
    """
    return ramp(t, t0, rise) - ramp(t, t0 + rise + hold, fall)


def plateau_rate(t, t0: float, rise: float, hold: float, fall: float) -> np.ndarray:
    """d/dt of ``plateau`` [1/s]."""
    return ramp_rate(t, t0, rise) - ramp_rate(t, t0 + rise + hold, fall)


def plateau_integral(t, t0: float, rise: float, hold: float, fall: float) -> np.ndarray:
    """Integral of ``plateau`` from -inf to t [s]."""
    return ramp_integral(t, t0, rise) - ramp_integral(t, t0 + rise + hold, fall)
