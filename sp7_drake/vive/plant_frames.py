"""PlantFrames: the true poses and velocities of frames fixed in SP7's moving bodies, from the
plant's state vector, one compiled call for all of them.

The platform is the plant's floating body (a quaternion floating joint from the world: its
positions are [qw, qx, qy, qz, x, y, z], its velocities [w_WP, v_WPo] in W) and the seat hangs
from it by the revolute seat_yaw joint, so the poses need no kinematics of the legs: X_WP is
in the state, X_WS = X_WP X_PF X_FM(theta) X_MS with the joint's fixed frames F (on P) and
M (on S). This reads a vector port where the plant's body_poses port would hand Python a
list of RigidTransforms (one per body) at each sample.

Pose vectors (7) [x, y, z, qw, qx, qy, qz] and velocity vectors (6) [w (3) rad/s, v (3) m/s]
of the frame in W, expressed in W, as sp7_drake.vive.device describes them.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from pydrake.math import RigidTransform
from pydrake.multibody.tree import RevoluteJoint
from pydrake.systems.framework import LeafSystem

from sp7_drake.vive.device import transform_to_pose
from sp7_drake.vive.pose_kernels import compose, rotate, set_pose

FRAME_SIZE = 13
"""Per frame in the `frames` output: pose (7), then velocity (6)."""


@njit(cache=True)
def _cross(a0, a1, a2, b0, b1, b2):
    return a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0


@njit(cache=True)
def frame_states(state, base_index, joint_index, joint_poses, axes, mounts, out) -> None:
    """out (13 N): pose and velocity of N frames from the plant state [q; v].

    base_index (2): where the floating body's positions and velocities start in state;
    joint_index (N, 2): the state indices of the revolute joint's angle and rate between
    the floating body and frame k's body, (-1, -1) for a frame on the floating body itself;
    joint_poses (N, 2, 7): X_PF and X_MB of that joint (F on the floating body P, M on the
    child B); axes (N, 3): its unit axis in F; mounts (N, 7): X_BF, frame k in its body B.
    """
    qs, vs = base_index[0], base_index[1]
    X_WP = np.empty(7)
    set_pose(X_WP, state[qs + 4], state[qs + 5], state[qs + 6], state[qs], state[qs + 1],
             state[qs + 2], state[qs + 3])
    w_WP = state[vs:vs + 3]
    v_WP = state[vs + 3:vs + 6]
    X_WB, X_WF, X_FB, X_PB, X_WJ = (np.empty(7), np.empty(7), np.empty(7), np.empty(7),
                                    np.empty(7))
    for k in range(mounts.shape[0]):
        w = w_WP.copy()
        rate, a_W = 0.0, np.zeros(3)
        if joint_index[k, 0] < 0:
            X_WB[:] = X_WP
        else:
            angle, rate = state[joint_index[k, 0]], state[joint_index[k, 1]]
            ax, ay, az = axes[k, 0], axes[k, 1], axes[k, 2]
            c, s = math.cos(0.5 * angle), math.sin(0.5 * angle)
            X_FM = np.array([0.0, 0.0, 0.0, c, ax * s, ay * s, az * s])
            compose(X_FM, joint_poses[k, 1], X_FB)
            compose(joint_poses[k, 0], X_FB, X_PB)
            compose(X_WP, X_PB, X_WB)
            compose(X_WP, joint_poses[k, 0], X_WJ)
            a_W[0], a_W[1], a_W[2] = rotate(X_WJ[3], X_WJ[4], X_WJ[5], X_WJ[6], ax, ay, az)
            w += rate * a_W
        compose(X_WB, mounts[k], X_WF)
        r0, r1, r2 = X_WF[0] - X_WP[0], X_WF[1] - X_WP[1], X_WF[2] - X_WP[2]
        vx, vy, vz = _cross(w_WP[0], w_WP[1], w_WP[2], r0, r1, r2)
        v = np.array([v_WP[0] + vx, v_WP[1] + vy, v_WP[2] + vz])
        if rate != 0.0:
            j0, j1, j2 = X_WF[0] - X_WJ[0], X_WF[1] - X_WJ[1], X_WF[2] - X_WJ[2]
            ux, uy, uz = _cross(a_W[0], a_W[1], a_W[2], j0, j1, j2)
            v[0] += rate * ux
            v[1] += rate * uy
            v[2] += rate * uz
        row = out[FRAME_SIZE * k:FRAME_SIZE * (k + 1)]
        row[0:7] = X_WF
        row[7:10] = w
        row[10:13] = v


def _quaternion_floating_body(plant, body):
    joint = _joint_of(plant, body)
    if joint is None or joint.type_name() != "quaternion_floating" or \
            not joint.parent_body().index() == plant.world_body().index():
        return None
    for frame in (joint.frame_on_parent(), joint.frame_on_child()):
        if not frame.GetFixedPoseInBodyFrame().IsExactlyIdentity():
            return None
    return joint


def _joint_of(plant, body):
    for index in plant.GetJointIndices():
        joint = plant.get_joint(index)
        if joint.child_body().index() == body.index():
            return joint
    return None


class PlantFrames(LeafSystem):
    """True pose and velocity of frames F fixed in bodies of a MultibodyPlant.

    frames: [(body name, X_BF)], each body the plant's quaternion floating body or a body
    joined to it by a revolute joint (module docstring; ValueError otherwise). Input
    `plant_state` ([q; v], the plant's state output port). Output `frames` (13 per frame, in
    order): pose (7), then velocity (6) [w_WB, v_WFo in W]; a Demultiplexer splits it into
    the `true_pose` and `true_velocity` ViveDevice expects.
    """

    def __init__(self, plant, frames: list[tuple[str, RigidTransform]]):
        super().__init__()
        n = len(frames)
        nq = plant.num_positions()
        self._joint_index = np.full((n, 2), -1, dtype=np.int64)
        self._joint_poses = np.zeros((n, 2, 7))
        self._axes = np.zeros((n, 3))
        self._mounts = np.array([transform_to_pose(X_BF) for _, X_BF in frames]).reshape(n, 7)
        base = None
        for k, (name, _) in enumerate(frames):
            body = plant.GetBodyByName(name)
            floating = _quaternion_floating_body(plant, body)
            if floating is None:
                joint = _joint_of(plant, body)
                if not isinstance(joint, RevoluteJoint) or \
                        _quaternion_floating_body(plant, joint.parent_body()) is None:
                    raise ValueError(f"body {name!r} is neither the plant's quaternion floating "
                                     "body nor joined to it by a revolute joint")
                floating = _quaternion_floating_body(plant, joint.parent_body())
                self._joint_index[k] = (joint.position_start(), nq + joint.velocity_start())
                self._joint_poses[k, 0] = transform_to_pose(
                    joint.frame_on_parent().GetFixedPoseInBodyFrame())
                self._joint_poses[k, 1] = transform_to_pose(
                    joint.frame_on_child().GetFixedPoseInBodyFrame().inverse())
                self._axes[k] = joint.revolute_axis()
            start = (floating.position_start(), nq + floating.velocity_start())
            if base is not None and start != base:
                raise ValueError("the frames' bodies hang from different floating bodies")
            base = start
        self._base = np.array(base, dtype=np.int64)
        self._state = self.DeclareVectorInputPort("plant_state", plant.num_multibody_states())
        self.DeclareVectorOutputPort("frames", FRAME_SIZE * n, self._calc)
        frame_states(np.ones(plant.num_multibody_states()), self._base, self._joint_index,
                     self._joint_poses, self._axes, self._mounts,
                     np.empty(FRAME_SIZE * n))  # load the compiled kernel now

    def _calc(self, context, output):
        frame_states(self._state.Eval(context), self._base, self._joint_index,
                     self._joint_poses, self._axes, self._mounts, output.get_mutable_value())
