"""Task poses (x, y, z, roll, pitch, yaw) of the platform from logged plant states."""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from pydrake.math import RollPitchYaw


def task_poses_from_states(plant, states: np.ndarray) -> np.ndarray:
    """(K, 6) task poses from (K, nx) plant states: the platform's position in W [m] and
    roll-pitch-yaw [rad], with yaw = the hexapod's yaw + the seat joint angle (as FK reports)."""
    q0 = plant.GetBodyByName("platform").floating_positions_start()
    seat = plant.GetJointByName("seat_yaw").position_start()
    return _task_poses(np.ascontiguousarray(states, dtype=np.float64), q0, seat)


@njit(cache=True)
def _task_poses(states: np.ndarray, quaternion_start: int, seat_start: int) -> np.ndarray:
    out = np.empty((states.shape[0], 6))
    for k in range(states.shape[0]):
        out[k] = task_pose_of_state(states[k], quaternion_start, seat_start)
    return out


@njit(cache=True)
def task_pose_of_state(state: np.ndarray, quaternion_start: int, seat_start: int) -> np.ndarray:
    """The task pose (6) [m, rad] of a plant state: the platform's position, roll-pitch-yaw of
    its quaternion (w, x, y, z; Drake's RollPitchYaw to 1e-15 away from pitch +-90 deg, which
    the platform never nears), yaw = the hexapod's yaw + the seat joint angle. Compiled: the
    twin judges every plant step with it (sp7_drake.twin.peaks)."""
    q = state[quaternion_start:quaternion_start + 4]
    w, x, y, z = q / np.sqrt(np.sum(q * q))
    out = np.empty(6)
    out[0:3] = state[quaternion_start + 4:quaternion_start + 7]
    out[3] = math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    out[4] = math.asin(max(-1.0, min(1.0, 2.0 * (w * y - z * x))))
    out[5] = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z)) + state[seat_start]
    return out


def tracking_errors(reference: np.ndarray, actual: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Position error norm [m] and orientation error [rad] per sample between two (K, 6) task
    pose arrays; the orientation error is the angle of R_ref^T R_actual of the hexapod
    (roll, pitch) together with the wrapped yaw difference."""
    position = np.linalg.norm(actual[:, 0:3] - reference[:, 0:3], axis=1)
    tilt = np.empty(len(reference))
    for k in range(len(reference)):
        r_ref = RollPitchYaw(reference[k, 3], reference[k, 4], 0.0).ToRotationMatrix()
        r_act = RollPitchYaw(actual[k, 3], actual[k, 4], 0.0).ToRotationMatrix()
        tilt[k] = np.arccos(np.clip((np.trace((r_ref.transpose() @ r_act).matrix()) - 1) / 2,
                                    -1.0, 1.0))
    yaw = np.angle(np.exp(1j * (actual[:, 5] - reference[:, 5])))
    return position, np.hypot(tilt, yaw)
