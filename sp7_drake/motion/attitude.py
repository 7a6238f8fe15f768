"""Attitude from body angular rates, vectorised (no loop over samples).

Quaternions follow sp7_drake.frames: (w, x, y, z) arrays, Hamilton convention,
representing the rotation from the body frame to the reference frame
(``v_ref = R @ v_body``).
"""

from __future__ import annotations

import math

import numpy as np

from sp7_drake.frames import quat_multiply, quat_to_matrix, rotvec_to_quat


def cumulative_quat_product(q: np.ndarray) -> np.ndarray:
    """Running products ``q[0] * q[1] * ... * q[k]`` for every k, (K, 4) -> (K, 4).

    A parallel prefix scan (Hillis-Steele): ceil(log2 K) vectorised passes
    instead of K sequential multiplications. Quaternion multiplication is
    associative, so the result is the sequential product up to rounding; the
    output is renormalised to unit length.
    """
    out = np.array(q, dtype=np.float64)
    n = 1
    while n < out.shape[0]:
        out[n:] = quat_multiply(out[:-n], out[n:])
        n *= 2
    return out / np.linalg.norm(out, axis=-1, keepdims=True)


def integrate_body_rates(t: np.ndarray, omega_body: np.ndarray) -> np.ndarray:
    """Attitude history from body-frame angular velocity.

    Each step ``k -> k+1`` rotates the body by the rotation vector
    ``0.5 * (omega[k] + omega[k+1]) * (t[k+1] - t[k])`` about body axes
    (mean rate over the step; exact when the rate is constant over the step,
    second-order accurate otherwise).

    Args:
        t: (K,) time [s], increasing.
        omega_body: (K, 3) angular velocity [rad/s] in the body frame.

    Returns:
        (K, 3, 3) rotation matrices body -> reference frame; the reference
        frame is the body frame at ``t[0]`` (``R[0]`` is the identity).
    """
    t = np.asarray(t, dtype=np.float64)
    omega_body = np.asarray(omega_body, dtype=np.float64)
    dt = np.diff(t)[:, None]
    steps = rotvec_to_quat(0.5 * (omega_body[1:] + omega_body[:-1]) * dt)
    identity = np.array([[1.0, 0.0, 0.0, 0.0]])
    return quat_to_matrix(cumulative_quat_product(np.concatenate([identity, steps])))


def fit_heading(rotations: np.ndarray, velocity: np.ndarray, forward: int = 0) -> float:
    """Heading offset that best points the vehicle's nose along its velocity.

    Finds the angle ``psi`` [rad] about the reference z axis (vertical)
    maximising ``sum_k |v_k| * (Rz(psi) @ R_k @ e_fwd) . v_k`` over the
    horizontal (x, y) components: the least-squares (Wahba / Procrustes)
    rotation about z between the nose directions weighted by speed and the
    velocities, in closed form.

    Args:
        rotations: (K, 3, 3) body -> reference rotations, known up to a heading.
        velocity: (K, 3) vehicle velocity in the reference frame [m/s].
        forward: index of the body axis that points forward (0 = x).

    Returns:
        ``psi`` in (-pi, pi]; 0 when the vehicle never moves horizontally.
    """
    nose = rotations[:, :, forward] * np.linalg.norm(velocity, axis=1)[:, None]
    cross = np.sum(nose[:, 0] * velocity[:, 1] - nose[:, 1] * velocity[:, 0])
    dot = np.sum(nose[:, 0] * velocity[:, 0] + nose[:, 1] * velocity[:, 1])
    return float(np.arctan2(cross, dot))


LEVEL_TIME_CONSTANT_S = 20.0
"""Time constant [s] with which an attitude integrated from a gyroscope alone is pulled back
to level (level_referenced_attitude): a bias of b rad/s tilts it by at most b * 20 s."""


def tilt_drift_bound(bias_rad_s: float, time_constant_s: float = LEVEL_TIME_CONSTANT_S) -> float:
    """The largest tilt [rad] a constant gyroscope bias [rad/s] leaves in
    level_referenced_attitude: its steady state, bias * time constant (small angles)."""
    return abs(bias_rad_s) * time_constant_s


def level_referenced_attitude(t: np.ndarray, omega_body: np.ndarray,
                              time_constant_s: float = LEVEL_TIME_CONSTANT_S) -> np.ndarray:
    """Attitude from body rates alone with its tilt drift bounded: a complementary filter whose
    low-frequency reference is the level (a vehicle's mean attitude), for recordings that
    carry neither gravity nor an attitude.

    The proportional Mahony filter (Mahony, Hamel and Pflimlin, IEEE TAC 2008) with its
    accelerometer replaced by the vertical: each step rotates the body by
    ``(omega + (e_z x up_B) / tau) dt``, ``up_B`` the estimated vertical in body axes, so the
    tilt is the gyroscope's above 1 / tau (1 / 20 s) and level below; a bias b leaves at most
    b * tau of tilt (tilt_drift_bound) instead of b * t growing without end. Slopes held
    longer than tau read as level. (The maintained AHRS packages fuse a measured gravity,
    which these recordings lack, and step at a fixed rate; this one steps on the file's own
    times.)

    Args:
        t: (K,) time [s], increasing.
        omega_body: (K, 3) angular velocity [rad/s] in the body frame.
        time_constant_s: tau [s].

    Returns:
        (K, 3, 3) rotations body -> reference, starting at the identity (level, heading 0).
    """
    t = np.asarray(t, dtype=np.float64)
    omega = np.asarray(omega_body, dtype=np.float64)
    gain = 1.0 / time_constant_s
    mean_rates = 0.5 * (omega[1:] + omega[:-1])
    steps = np.diff(t)
    out = np.empty((t.size, 4))
    w, x, y, z = 1.0, 0.0, 0.0, 0.0
    out[0] = (w, x, y, z)
    for k, ((ox, oy, oz), dt) in enumerate(zip(mean_rates.tolist(), steps.tolist()), start=1):
        up_x, up_y = 2.0 * (x * z - w * y), 2.0 * (y * z + w * x)   # R^T e_z, x and y
        ox, oy = ox - gain * up_y, oy + gain * up_x                 # + (e_z x up_B) / tau
        norm = math.sqrt(ox * ox + oy * oy + oz * oz)
        half = 0.5 * norm * dt
        s = math.sin(half) / norm if norm > 0.0 else 0.5 * dt
        c = math.cos(half)
        sx, sy, sz = s * ox, s * oy, s * oz
        w, x, y, z = (w * c - x * sx - y * sy - z * sz, w * sx + x * c + y * sz - z * sy,
                      w * sy - x * sz + y * c + z * sx, w * sz + x * sy - y * sx + z * c)
        n = math.sqrt(w * w + x * x + y * y + z * z)
        w, x, y, z = w / n, x / n, y / n, z / n
        out[k] = (w, x, y, z)
    return quat_to_matrix(out)
