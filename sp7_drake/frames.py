"""Frame and Euler-angle conventions, in one place.

Frames (Drake monogram notation): W base/world (floor under the platform centre, z up),
P moving platform, S seat after the yaw joint, H head/HMD, V vehicle body (x forward,
y left, z up, ISO 8855).

Orientation at every interface is Drake's RollPitchYaw: R_WS = Rz(yaw) Ry(pitch) Rx(roll).
The functions here are numba-compiled scalar kernels so that the MCA step functions can
inline them; tests check them against pydrake.math.RollPitchYaw.
"""

from __future__ import annotations

import math

from numba import njit


@njit(cache=True)
def rotate_by_rpy(roll: float, pitch: float, yaw: float, vx: float, vy: float, vz: float):
    """R v for R = Rz(yaw) Ry(pitch) Rx(roll) (Drake's RollPitchYaw), angles in rad.

    Returns the three components as a tuple (no allocation, for the per-sample kernels).
    """
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    x = cy * cp * vx + (cy * sp * sr - sy * cr) * vy + (cy * sp * cr + sy * sr) * vz
    y = sy * cp * vx + (sy * sp * sr + cy * cr) * vy + (sy * sp * cr - cy * sr) * vz
    z = -sp * vx + cp * sr * vy + cp * cr * vz
    return x, y, z


@njit(cache=True)
def rpy_rates_from_body_rates(roll: float, pitch: float, wx: float, wy: float, wz: float):
    """Euler-angle rates (roll_dot, pitch_dot, yaw_dot) [rad/s] of R = Rz Ry Rx from the
    angular velocity w [rad/s] expressed in the rotated (child) frame.

    This is Drake's RollPitchYaw.CalcRpyDtFromAngularVelocityInChild; it is singular at
    pitch = +-90 deg, far outside any platform workspace.
    """
    cr, sr = math.cos(roll), math.sin(roll)
    cp = math.cos(pitch)
    tp = math.tan(pitch)
    roll_dot = wx + sr * tp * wy + cr * tp * wz
    pitch_dot = cr * wy - sr * wz
    yaw_dot = (sr * wy + cr * wz) / cp
    return roll_dot, pitch_dot, yaw_dot
