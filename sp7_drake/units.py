"""Unit conversions used at the edges (CLI, YAML fields ending in _deg / _mm, plots).

Everything inside the package is SI: m, rad, s, m/s^2, rad/s.
"""

import math

STANDARD_GRAVITY = 9.80665
"""Standard gravity [m/s^2] (ISO 80000-3)."""

DEG = math.pi / 180.0
"""One degree in radians."""

MM = 1e-3
"""One millimetre in metres."""


def deg_to_rad(value_deg):
    """Degrees -> radians (works on floats and numpy arrays)."""
    return value_deg * DEG


def rad_to_deg(value_rad):
    """Radians -> degrees (works on floats and numpy arrays)."""
    return value_rad / DEG


def mm_to_m(value_mm):
    """Millimetres -> metres."""
    return value_mm * MM


def m_to_mm(value_m):
    """Metres -> millimetres."""
    return value_m / MM
