"""Can the drives follow every reference the MCA may send? The torque and speed the motion
envelope (ClassicalMcaParams.envelope) can ask of each drive anywhere in the box.

At a pose x at rest the torque the actuators must deliver for a task acceleration a is
affine in a: tau(x, a) = tau_hold(x) + T(x) a, with tau_hold the holding torques (gravity,
closed loops) and column j of T(x) the torque per unit acceleration of pose axis j, solved
from the plant's mass matrix (rotor inertia included) and loop constraints:
M vdot_j = B T_j + J_c^T lambda, vdot_j the generalised acceleration of that task
acceleration. With |a_j| <= A_j (the envelope) the worst case is
|tau_hold,i(x)| + sum_j |T_ij(x)| A_j, and the worst joint speed sum_j |J_ij(x)| V_j with J
the IK's rate map. Both are evaluated at every corner of the box (yaw 0: the seat's yaw does
not move the hexapod) and at the centres of its faces.

What the sum leaves out (velocity-product terms, the position loops' transients) is kept
for by allowing the envelope only DEMAND_SHARE of each limit.
"""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np

from sp7_drake.config import Problem
from sp7_drake.drives.joint_drives import drive_arrays, set_reflected_inertia
from sp7_drake.drives.params import ActuatorParams
from sp7_drake.mca.params import (
    POSE_AXES, ClassicalMcaParams, box_si, envelope_si, neutral_pose)
from sp7_drake.mechanism.geometry import Sp7Geometry, leg_vectors
from sp7_drake.mechanism.kinematics import REACHABLE, inverse_kinematics
from sp7_drake.mechanism.plant import PlantOptions

DEMAND_SHARE = 0.75
"""Largest share of a drive's torque and speed limits the envelope may ask for [-]."""
_STEP = 1e-6  # finite-difference step of the task pose [m, rad]


@dataclasses.dataclass(frozen=True)
class DriveDemand:
    """The worst demand of the envelope on each drive (crank_0..5, seat_yaw)."""

    torque_nm: np.ndarray         # (7,) worst |tau_hold| + sum |T| A
    torque_limit_nm: np.ndarray   # (7,)
    speed_rad_s: np.ndarray       # (7,) worst sum |J| V
    speed_limit_rad_s: np.ndarray
    worst_pose: np.ndarray        # (6,) where the largest torque share occurs
    poses: int                    # poses evaluated

    @property
    def torque_share(self) -> float:
        return float(np.max(self.torque_nm / self.torque_limit_nm))

    @property
    def speed_share(self) -> float:
        return float(np.max(self.speed_rad_s / self.speed_limit_rad_s))

    def problems(self, share: float = DEMAND_SHARE) -> list[Problem]:
        """Why the drives could not follow the envelope (empty when they can)."""
        out = []
        if self.torque_share > share:
            out.append(Problem("envelope", f"needs up to {self.torque_share:.0%} of a drive's "
                               f"torque limit (at most {share:.0%}): lower the accelerations "
                               "or strengthen the drives"))
        if self.speed_share > share:
            out.append(Problem("envelope", f"needs up to {self.speed_share:.0%} of a drive's "
                               f"speed limit (at most {share:.0%}): lower the speeds"))
        return out

    def line(self) -> str:
        """One line for a run's log."""
        return (f"motion envelope: at most {self.torque_share:.0%} of the drives' torque and "
                f"{self.speed_share:.0%} of their speed limits anywhere in the box")


def box_poses(params: ClassicalMcaParams) -> np.ndarray:
    """(P, 6) the corners of the box (yaw 0), the centres of its faces and its centre."""
    box = box_si(params.workspace)
    lo = np.array([box[a][0] for a in POSE_AXES[:5]])
    hi = np.array([box[a][1] for a in POSE_AXES[:5]])
    centre = np.array(neutral_pose(params))[:5]
    poses = [np.where(np.array(c), hi, lo) for c in itertools.product((0, 1), repeat=5)]
    for j in range(5):
        for end in (lo, hi):
            face = centre.copy()
            face[j] = end[j]
            poses.append(face)
    poses.append(centre)
    return np.column_stack([np.array(poses), np.zeros(len(poses))])


class _PlantAtPose:
    """The plant's positions at a task pose (the IK's joints, every loop closed)."""

    def __init__(self, geometry: Sp7Geometry, actuators: ActuatorParams,
                 options: PlantOptions):
        from pydrake.systems.framework import DiagramBuilder

        from sp7_drake.mechanism.plant import AddSp7Plant

        self.legs = leg_vectors(geometry)
        self.plant, _, _ = AddSp7Plant(DiagramBuilder(), geometry, options)
        self.context = self.plant.CreateDefaultContext()
        set_reflected_inertia(self.plant, self.context, actuators)

    def positions(self, pose: np.ndarray) -> np.ndarray:
        from sp7_drake.mechanism.plant import set_joint_pose

        joints, status = inverse_kinematics(self.legs, pose)
        if np.any(status != REACHABLE):
            raise ValueError(f"pose {np.round(pose, 4).tolist()} of the box is not reachable")
        set_joint_pose(self.plant, self.context, pose, joints[0])
        return self.plant.GetPositions(self.context).copy()


def torque_map(model: _PlantAtPose, pose: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(tau_hold (7,) [N m], T (7, 6) [N m per m/s^2 or rad/s^2]) at pose, at rest."""
    from sp7_drake.mechanism.plant import _loop_jacobian, holding_torques

    columns = []
    for j in range(6):
        step = np.zeros(6)
        step[j] = _STEP
        qdot = (model.positions(pose + step) - model.positions(pose - step)) / (2 * _STEP)
        columns.append(qdot)
    model.positions(pose)
    plant, context = model.plant, model.context
    hold, _ = holding_torques(plant, context)
    matrix = np.hstack([plant.MakeActuationMatrix(), _loop_jacobian(plant, context).T])
    mass = plant.CalcMassMatrix(context)
    per_axis = np.empty((plant.num_actuators(), 6))
    for j, qdot in enumerate(columns):
        vdot = plant.MapQDotToVelocity(context, qdot)
        solution = np.linalg.lstsq(matrix, mass @ vdot, rcond=None)[0]
        per_axis[:, j] = solution[:plant.num_actuators()]
    return hold, per_axis


def rate_map(legs, pose: np.ndarray) -> np.ndarray:
    """(7, 6) joint rates [rad/s] per unit task rate (m/s, rad/s of RollPitchYaw) at pose."""
    from sp7_drake.mechanism.rates import joint_rates

    joints, _ = inverse_kinematics(legs, pose)
    pose = np.ascontiguousarray(pose, dtype=float)
    cranks = np.ascontiguousarray(joints[0, :6])
    return np.column_stack([joint_rates(legs, pose, np.eye(6)[j].copy(), cranks)
                            for j in range(6)])


def unreachable_box_poses(params: ClassicalMcaParams, geometry: Sp7Geometry) -> np.ndarray:
    """(U, 6) the poses of box_poses(params) that the mechanism of geometry cannot reach
    (empty when the whole box is reachable at its corners, faces and centre)."""
    poses = box_poses(params)
    _, status = inverse_kinematics(leg_vectors(geometry), poses)
    return poses[np.any(status != REACHABLE, axis=1)]


def drive_demand(params: ClassicalMcaParams, geometry: Sp7Geometry,
                 actuators: ActuatorParams, options: PlantOptions = PlantOptions()
                 ) -> DriveDemand:
    """The worst torque and speed the envelope of params asks of each drive in its box."""
    speeds, accelerations = map(np.array, envelope_si(params.envelope))
    model = _PlantAtPose(geometry, actuators, options)
    limits = drive_arrays(actuators)
    torque = np.zeros(7)
    speed = np.zeros(7)
    worst_share, worst_pose = -1.0, None
    poses = box_poses(params)
    for pose in poses:
        hold, per_axis = torque_map(model, pose)
        demand = np.abs(hold) + np.abs(per_axis) @ accelerations
        share = float(np.max(demand / limits.torque_limit))
        if share > worst_share:
            worst_share, worst_pose = share, pose
        torque = np.maximum(torque, demand)
        speed = np.maximum(speed, np.abs(rate_map(model.legs, pose)) @ speeds)
    return DriveDemand(torque, limits.torque_limit.copy(), speed, limits.speed_limit.copy(),
                       worst_pose, len(poses))
