"""Joint rates from the platform reference's twist (the IK's velocity part)."""

from __future__ import annotations

import numpy as np
from numba import njit

from sp7_drake.mechanism.geometry import LegVectors
from sp7_drake.mechanism.kinematics import angular_velocity_map, jacobians


@njit(cache=True)
def joint_rates(legs: LegVectors, pose: np.ndarray, twist: np.ndarray,
                cranks: np.ndarray) -> np.ndarray:
    """Joint rates (7) [rad/s] for task pose (6) moving with task rates twist (6) =
    (vx, vy, vz [m/s], roll_rate, pitch_rate, yaw_rate [rad/s]) at crank angles (6).

    The hexapod moves with v and w_W = E(roll, pitch, 0) (roll_rate, pitch_rate, 0); then
    J_x [v; w] = diag(j_q) q_dot. The seat rate is the yaw rate.
    """
    hexapod = pose.copy()
    hexapod[5] = 0.0
    jx, jq = jacobians(legs, hexapod, cranks)
    e = angular_velocity_map(pose[3], pose[4], 0.0)
    xdot = np.empty(6)
    for j in range(3):
        xdot[j] = twist[j]
        xdot[3 + j] = e[j, 0] * twist[3] + e[j, 1] * twist[4]
    out = np.empty(7)
    for i in range(6):
        acc = 0.0
        for j in range(6):
            acc += jx[i, j] * xdot[j]
        out[i] = acc / jq[i]
    out[6] = twist[5]
    return out


def task_rates(legs: LegVectors, pose: np.ndarray, cranks: np.ndarray,
               rates: np.ndarray) -> np.ndarray:
    """The inverse of joint_rates: task rates (6) = (vx, vy, vz [m/s], roll_rate,
    pitch_rate, yaw_rate [rad/s]) of task pose (6) at crank angles (6) moving with joint
    rates (7) (crank_0..5, seat_yaw [rad/s]). The hexapod's own yaw rate, zero for rates
    that joint_rates could give, is added to the seat's."""
    pose = np.asarray(pose, dtype=float).copy()
    pose[5] = 0.0
    jx, jq = jacobians(legs, pose, np.ascontiguousarray(cranks, dtype=float))
    velocity = np.linalg.solve(jx, jq * np.asarray(rates[:6], dtype=float))
    e = angular_velocity_map(pose[3], pose[4], 0.0)
    euler = np.linalg.solve(e, velocity[3:6])
    return np.concatenate([velocity[0:3], euler[0:2], [euler[2] + float(rates[6])]])
