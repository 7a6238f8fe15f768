"""Attitude from body angular rates, vectorised (no loop over samples).

Quaternions are (w, x, y, z) arrays, Hamilton convention, and represent the
rotation from the body frame to the reference frame (``v_ref = R @ v_body``).
"""

from __future__ import annotations

import numpy as np


def quat_multiply(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Hamilton product ``p * q`` of (..., 4) quaternion arrays (w first)."""
    pw, px, py, pz = np.moveaxis(p, -1, 0)
    qw, qx, qy, qz = np.moveaxis(q, -1, 0)
    return np.stack(
        [
            pw * qw - px * qx - py * qy - pz * qz,
            pw * qx + px * qw + py * qz - pz * qy,
            pw * qy - px * qz + py * qw + pz * qx,
            pw * qz + px * qy - py * qx + pz * qw,
        ],
        axis=-1,
    )


def quat_to_matrix(q: np.ndarray) -> np.ndarray:
    """(..., 4) unit quaternions (w first) -> (..., 3, 3) rotation matrices."""
    w, x, y, z = np.moveaxis(q, -1, 0)
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        axis=-2,
    )


def rotvec_to_quat(rotvec: np.ndarray) -> np.ndarray:
    """(..., 3) rotation vectors [rad] -> (..., 4) unit quaternions (w first)."""
    angle = np.linalg.norm(rotvec, axis=-1)
    half = 0.5 * angle
    # sin(angle/2)/angle, with its limit 1/2 at angle -> 0 (series to 4th order).
    small = angle < 1e-4
    safe = np.where(small, 1.0, angle)
    scale = np.where(small, 0.5 - angle**2 / 48.0, np.sin(half) / safe)
    return np.concatenate([np.cos(half)[..., None], rotvec * scale[..., None]], axis=-1)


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


def rotation_about_z(angle: float) -> np.ndarray:
    """(3, 3) rotation by ``angle`` [rad] about the z axis (right-handed)."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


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
