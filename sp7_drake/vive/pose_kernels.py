"""Pose vectors as compiled scalar kernels, for the per-sample systems (the plant's frames,
the motion compensation) that would otherwise build pydrake RigidTransforms each sample.

A pose (7) is [x, y, z] [m] and a quaternion [w, x, y, z] (Hamilton, as sp7_drake.frames),
X_AB read "frame B in frame A". Quaternions in are of any norm > 0; poses out are unit with
w >= 0, as sp7_drake.vive.device.transform_to_pose gives them.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def quat_product(aw, ax, ay, az, bw, bx, by, bz):
    """The Hamilton product a b as a tuple (w, x, y, z)."""
    return (aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw)


@njit(cache=True)
def rotate(w, x, y, z, vx, vy, vz):
    """R(q) v for a unit quaternion q = (w, x, y, z), as a tuple."""
    tx = 2.0 * (y * vz - z * vy)
    ty = 2.0 * (z * vx - x * vz)
    tz = 2.0 * (x * vy - y * vx)
    return (vx + w * tx + y * tz - z * ty,
            vy + w * ty + z * tx - x * tz,
            vz + w * tz + x * ty - y * tx)


@njit(cache=True)
def unit_positive(w, x, y, z):
    """q / |q| with w >= 0, as a tuple."""
    norm = math.sqrt(w * w + x * x + y * y + z * z)
    if w < 0.0:
        norm = -norm
    return w / norm, x / norm, y / norm, z / norm


@njit(cache=True)
def set_pose(out, px, py, pz, w, x, y, z) -> None:
    """out (7) = [p, q / |q| with w >= 0]."""
    out[0], out[1], out[2] = px, py, pz
    out[3], out[4], out[5], out[6] = unit_positive(w, x, y, z)


@njit(cache=True)
def compose(a, b, out) -> None:
    """out = X_a X_b (poses (7); a's quaternion unit)."""
    rx, ry, rz = rotate(a[3], a[4], a[5], a[6], b[0], b[1], b[2])
    w, x, y, z = quat_product(a[3], a[4], a[5], a[6], b[3], b[4], b[5], b[6])
    set_pose(out, a[0] + rx, a[1] + ry, a[2] + rz, w, x, y, z)


@njit(cache=True)
def invert_compose(a, b, out) -> None:
    """out = X_a^-1 X_b (poses (7); a's quaternion unit)."""
    rx, ry, rz = rotate(a[3], -a[4], -a[5], -a[6], b[0] - a[0], b[1] - a[1], b[2] - a[2])
    w, x, y, z = quat_product(a[3], -a[4], -a[5], -a[6], b[3], b[4], b[5], b[6])
    set_pose(out, rx, ry, rz, w, x, y, z)


@njit(cache=True)
def normalized(pose):
    """A copy of pose (7) with its quaternion unit, w >= 0."""
    out = np.empty(7)
    set_pose(out, pose[0], pose[1], pose[2], pose[3], pose[4], pose[5], pose[6])
    return out


@njit(cache=True)
def rotation_angle_between(a, b) -> float:
    """The angle [rad] of R_a^T R_b for poses a, b (7): arccos((trace - 1) / 2), clipped,
    of the matrix product, in pydrake's order of operations (view_error's formula)."""
    ra, rb = _matrix(a), _matrix(b)
    diagonal = np.zeros(3)
    for i in range(3):
        for k in range(3):
            diagonal[i] += ra[k, i] * rb[k, i]
    trace = diagonal[0] + diagonal[1] + diagonal[2]
    return math.acos(min(max((trace - 1.0) / 2.0, -1.0), 1.0))


@njit(cache=True)
def _matrix(pose):
    """R of the pose's quaternion (any norm > 0), as pydrake's RotationMatrix(Quaternion)."""
    w, x, y, z = pose[3], pose[4], pose[5], pose[6]
    scale = 2.0 / (w * w + x * x + y * y + z * z)
    sx, sy, sz = scale * x, scale * y, scale * z
    swx, swy, swz = sx * w, sy * w, sz * w
    sxx, sxy, sxz = sx * x, sy * x, sz * x
    syy, syz, szz = sy * y, sz * y, sz * z
    r = np.empty((3, 3))
    r[0, 0], r[0, 1], r[0, 2] = 1.0 - syy - szz, sxy - swz, sxz + swy
    r[1, 0], r[1, 1], r[1, 2] = sxy + swz, 1.0 - sxx - szz, syz - swx
    r[2, 0], r[2, 1], r[2, 2] = sxz - swy, syz + swx, 1.0 - sxx - syy
    return r


@njit(cache=True)
def rpy_quaternion(roll, pitch, yaw):
    """The unit quaternion (w, x, y, z) of RollPitchYaw: Rz(yaw) Ry(pitch) Rx(roll)."""
    cr, sr = math.cos(0.5 * roll), math.sin(0.5 * roll)
    cp, sp = math.cos(0.5 * pitch), math.sin(0.5 * pitch)
    cy, sy = math.cos(0.5 * yaw), math.sin(0.5 * yaw)
    return (cy * cp * cr + sy * sp * sr, cy * cp * sr - sy * sp * cr,
            cy * sp * cr + sy * cp * sr, sy * cp * cr - cy * sp * sr)
