"""Task poses (x, y, z, roll, pitch, yaw) of the platform from logged plant states."""

from __future__ import annotations

import numpy as np
from pydrake.common.eigen_geometry import Quaternion
from pydrake.math import RollPitchYaw


def task_poses_from_states(plant, states: np.ndarray) -> np.ndarray:
    """(K, 6) task poses from (K, nx) plant states: the platform's position in W [m] and
    RollPitchYaw [rad], with yaw = the hexapod's yaw + the seat joint angle (as FK reports)."""
    platform = plant.GetBodyByName("platform")
    q0 = platform.floating_positions_start()
    seat = plant.GetJointByName("seat_yaw").position_start()
    out = np.empty((states.shape[0], 6))
    for k, x in enumerate(states):
        quaternion = x[q0:q0 + 4] / np.linalg.norm(x[q0:q0 + 4])
        rpy = RollPitchYaw(Quaternion(quaternion)).vector()
        out[k, 0:3] = x[q0 + 4:q0 + 7]
        out[k, 3:5] = rpy[0:2]
        out[k, 5] = rpy[2] + x[seat]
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
