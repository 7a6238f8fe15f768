"""The ViveDevice LeafSystem (the model: sp7_drake.vive.model) and pose helpers.

Pose vectors (7) are [x, y, z] [m] of the device frame in W, then its orientation as a unit
quaternion [w, x, y, z]. Velocity vectors (6) are [angular (3) rad/s, linear (3) m/s] of the
device frame in W, expressed in W (Drake's SpatialVelocity order).
"""

from __future__ import annotations

import math

import numpy as np
from pydrake.common.eigen_geometry import Quaternion
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.systems.framework import LeafSystem

from sp7_drake.vive import kernel
from sp7_drake.vive import model as vive_model
from sp7_drake.vive.params import DeviceParams, Mounts

IDENTITY_POSE = np.array([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0])
_NO_LOSS = -(1 << 40)


def rotation_of(quaternion_wxyz: np.ndarray) -> RotationMatrix:
    q = np.asarray(quaternion_wxyz, dtype=float)
    return RotationMatrix(Quaternion(q / np.linalg.norm(q)))


def pose_to_transform(pose: np.ndarray) -> RigidTransform:
    """Pose vector (7) -> RigidTransform."""
    pose = np.asarray(pose, dtype=float)
    return RigidTransform(rotation_of(pose[3:7]), pose[:3])


def transform_to_pose(x: RigidTransform) -> np.ndarray:
    """RigidTransform -> pose vector (7), quaternion with w >= 0."""
    q = x.rotation().ToQuaternion().wxyz()
    if q[0] < 0.0:
        q = -q
    return np.concatenate([x.translation(), q])


def mount_transform(xyz_m, rpy_deg) -> RigidTransform:
    return RigidTransform(RollPitchYaw(np.radians(rpy_deg)), np.asarray(xyz_m, dtype=float))


def tracker_mount(mounts: Mounts) -> RigidTransform:
    """X_PT: the tracker frame T in the platform frame P."""
    return mount_transform(mounts.tracker_in_platform_xyz_m, mounts.tracker_in_platform_rpy_deg)


def hmd_mount(mounts: Mounts) -> RigidTransform:
    """X_SH: the HMD frame H in the seat frame S."""
    return mount_transform(mounts.hmd_in_seat_xyz_m, mounts.hmd_in_seat_rpy_deg)


class ViveDevice(LeafSystem):
    """One Vive device, discrete at params.rate_hz (first sample at t = 0).

    Inputs: `true_pose` (7) and `true_velocity` (6) of the device frame in W (see the module
    docstring; PlantFrames provides both from a MultibodyPlant's state). Outputs (state output
    ports, so they hold from just after each sample): `measured_pose` (7) and `tracking` (1):
    1 while the output is a fresh sample, 0 while it holds the last valid one (a loss, or
    before the first sample has passed the delay line; then the pose is IDENTITY_POSE).

    Sample k is taken at t_k = offset_s + k / rate (offset_s default 0); it is
    vive_model.measure_samples of the true pose taken at t_k, so a run equals
    vive_model.measure_trajectory on the same samples, except that a lost sample holds the
    last valid one here (the trajectory tools see the grossly wrong pose the device reports).

    Latency: the delay line in the discrete state keeps the last n = round(latency * rate)
    true samples (pose and speed), so the sample taken at t_k is output at t_k + n / rate.
    Rounding to whole periods moves the latency by at most half a period (5 ms at 100 Hz),
    below the ~8 ms latency of the robot that gave the tables' ground truth; the latency is not
    measured in chapter 4 at all.

    An update is one compiled call (kernel.device_update) on the discrete state: [sample
    count, start of the last loss, the delay line], measured_pose, tracking.
    """

    def __init__(self, params: DeviceParams, seed: int, device_id: int, offset_s: float = 0.0):
        super().__init__()
        self._params, self._seed, self._id = params, int(seed), int(device_id)
        self._n = vive_model.delay_samples(params)
        self._model = (
            *vive_model.measurement_arrays(params, vive_model.DistortionField(params)),
            np.array([kernel.stream_key(self._seed, self._id, stream) for stream in
                      (vive_model.NOISE_STREAM, vive_model.GROSS_STREAM,
                       vive_model.GROSS_STREAM + 16, vive_model.LOSS_STREAM)], dtype=np.uint64),
            np.array([params.loss_knee_percent, params.loss_knee_speed_m_s,
                      params.loss_exponent_below, params.loss_exponent_above,
                      vive_model.loss_duration_samples(params)], dtype=float),
            self._n)
        self._pose_in = self.DeclareVectorInputPort("true_pose", 7)
        self._velocity_in = self.DeclareVectorInputPort("true_velocity", 6)
        memory = np.zeros(2 + 8 * (self._n + 1))
        memory[1] = _NO_LOSS
        self._memory = self.DeclareDiscreteState(memory)
        self._measured = self.DeclareDiscreteState(IDENTITY_POSE.copy())
        self._tracking = self.DeclareDiscreteState(1)
        self.DeclareStateOutputPort("measured_pose", self._measured)
        self.DeclareStateOutputPort("tracking", self._tracking)
        self.DeclarePeriodicDiscreteUpdateEvent(1.0 / params.rate_hz, offset_s, self._update)
        kernel.device_update(*self._model, IDENTITY_POSE, 0.0, memory.copy(),
                             IDENTITY_POSE.copy(), np.zeros(1))  # load the compiled kernel now

    @property
    def period_s(self) -> float:
        return 1.0 / self._params.rate_hz

    def _update(self, context, discrete_state):
        v = self._velocity_in.Eval(context)
        kernel.device_update(*self._model, self._pose_in.Eval(context),
                             math.sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5]),
                             discrete_state.get_mutable_value(self._memory),
                             discrete_state.get_mutable_value(self._measured),
                             discrete_state.get_mutable_value(self._tracking))
