"""Discrete washout filters by the bilinear transform s <- 2 Fs (z - 1) / (z + 1) (eq. 2.1).

The coefficient formulas are those of thesis eqs. 2.2-2.7 with the printing errors fixed:
eq. 2.2's numerator is (1 - 3 z^-1 + 3 z^-2 - z^-3); eq. 2.6's C_L ends in "+ 3" and
D_L = k1 - k2 + k3 - 1. With alpha, beta, gamma the elementary symmetric polynomials of the
poles and k1 = alpha / (2 Fs), k2 = beta / (4 Fs^2), k3 = gamma / (8 Fs^3):

    A = 1 + k1 + k2 + k3,  B = -3 - k1 + k2 + 3 k3,  C = 3 - k1 - k2 + 3 k3,  D = -1 + k1 - k2 + k3

Every function returns (b, a) with a[0] == 1, numerator and denominator in powers of z^-1,
the convention of scipy.signal.
"""

from __future__ import annotations

import numpy as np


def _check_poles(poles_rad_s, order: int, fs_hz: float) -> np.ndarray:
    poles = np.asarray(poles_rad_s, dtype=float)
    if poles.shape != (order,):
        raise ValueError(f"expected {order} poles, got {poles.shape}")
    if not np.all(np.isfinite(poles)) or np.any(poles <= 0.0):
        raise ValueError(f"poles must be finite and > 0 rad/s, got {poles.tolist()}")
    if not fs_hz > 0.0:
        raise ValueError(f"sample rate must be > 0 Hz, got {fs_hz}")
    return poles


def _third_order_denominator(poles_rad_s, fs_hz: float) -> tuple[np.ndarray, float]:
    """A, B, C, D of eqs. 2.2 / 2.6 (not yet divided by A) and k3."""
    p1, p2, p3 = _check_poles(poles_rad_s, 3, fs_hz)
    alpha, beta, gamma = p1 + p2 + p3, p1 * p2 + p2 * p3 + p3 * p1, p1 * p2 * p3
    k1, k2, k3 = alpha / (2 * fs_hz), beta / (4 * fs_hz**2), gamma / (8 * fs_hz**3)
    den = np.array([1 + k1 + k2 + k3, -3 - k1 + k2 + 3 * k3, 3 - k1 - k2 + 3 * k3,
                    -1 + k1 - k2 + k3])
    return den, k3


def highpass3_coefficients(poles_rad_s, fs_hz: float) -> tuple[np.ndarray, np.ndarray]:
    """H_f(s) = s^3 / ((s+a)(s+b)(s+c)) (eq. 1.7) -> discrete (b, a) (eq. 2.2, corrected)."""
    den, _ = _third_order_denominator(poles_rad_s, fs_hz)
    return np.array([1.0, -3.0, 3.0, -1.0]) / den[0], den / den[0]


def lowpass3_coefficients(poles_rad_s, fs_hz: float) -> tuple[np.ndarray, np.ndarray]:
    """L_f(s) = abc / ((s+a)(s+b)(s+c)) (eq. 1.9) -> discrete (b, a) (eq. 2.6, corrected)."""
    den, k3 = _third_order_denominator(poles_rad_s, fs_hz)
    return k3 * np.array([1.0, 3.0, 3.0, 1.0]) / den[0], den / den[0]


def highpass2_coefficients(poles_rad_s, fs_hz: float) -> tuple[np.ndarray, np.ndarray]:
    """H_w(s) = s^2 / ((s+a)(s+b)) (eq. 1.8) -> discrete (b, a) (eq. 2.4)."""
    a_r, b_r = _check_poles(poles_rad_s, 2, fs_hz)
    k1, k2 = (a_r + b_r) / (2 * fs_hz), a_r * b_r / (4 * fs_hz**2)
    big_a = 1 + k1 + k2
    den = np.array([big_a, -2 + 2 * k2, 1 - k1 + k2])
    num = np.array([1.0, -2.0, 1.0])
    return num / big_a, den / big_a


def continuous_highpass(poles_rad_s) -> tuple[np.ndarray, np.ndarray]:
    """(num, den) of s^n / prod(s + p_i) in descending powers of s."""
    poles = np.asarray(poles_rad_s, dtype=float)
    num = np.zeros(len(poles) + 1)
    num[0] = 1.0
    return num, np.poly(-poles)


def continuous_lowpass(poles_rad_s) -> tuple[np.ndarray, np.ndarray]:
    """(num, den) of prod(p_i) / prod(s + p_i) in descending powers of s."""
    poles = np.asarray(poles_rad_s, dtype=float)
    return np.array([np.prod(poles)]), np.poly(-poles)


def nyquist_rad_s(fs_hz: float) -> float:
    """Nyquist frequency [rad/s]."""
    return np.pi * fs_hz
