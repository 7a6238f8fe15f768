"""Motion compensation: HMD relative to the platform from the tracker and from FK."""

import math

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.systems.analysis import Simulator

from sp7_drake.mca.params import neutral_pose
from sp7_drake.mechanism.geometry import Sp7Geometry, leg_vectors
from sp7_drake.mechanism.kinematics import REACHABLE, inverse_kinematics
from sp7_drake.twin.compensation import (MotionCompensation, compensate_fk,
                                            compensate_tracker, relative_pose, seat_in_platform,
                                            view_error)
from sp7_drake.vive.device import hmd_mount, tracker_mount, transform_to_pose
from sp7_drake.vive.params import Mounts

GEOMETRY = Sp7Geometry()
LEGS = leg_vectors(GEOMETRY)
HOME = np.array([0.0, 0.0, GEOMETRY.home_height_m, 0.0, 0.0, 0.0])
X_PT = tracker_mount(Mounts())
X_SH = hmd_mount(Mounts())


def scene(task_pose):
    """True X_WP, X_WT, X_WH (RigidTransforms) and the IK joints (7) of a task pose."""
    joints, status = inverse_kinematics(LEGS, task_pose)
    assert np.all(status == REACHABLE)
    x, y, z, roll, pitch, yaw = task_pose
    X_WP = RigidTransform(RollPitchYaw(roll, pitch, 0.0), [x, y, z])
    X_WH = X_WP.multiply(seat_in_platform(LEGS, yaw)).multiply(X_SH)
    return X_WP, X_WP.multiply(X_PT), X_WH, joints[0]


POSES = [np.array(neutral_pose()),
         np.array([0.03, -0.02, 0.43, 0.06, -0.04, 0.8]),
         np.array([-0.04, 0.05, 0.41, -0.08, 0.07, -2.5])]


@pytest.mark.parametrize("task_pose", POSES)
def test_noise_free_inputs_give_zero_view_error(task_pose):
    X_WP, X_WT, X_WH, joints = scene(task_pose)
    truth = relative_pose(transform_to_pose(X_WP), transform_to_pose(X_WH))
    a = compensate_tracker(transform_to_pose(X_WT), transform_to_pose(X_WH), X_PT)
    b, pose, converged = compensate_fk(LEGS, joints, transform_to_pose(X_WH), HOME)
    assert converged
    for estimate in (a, b):
        position, angle = view_error(estimate, truth)
        assert position < 1e-9 and angle < 1e-7
    # FK recovers the platform pose exactly (hexapod yaw 0, the seat carries the yaw).
    assert np.allclose(pose, [*task_pose[:5], 0.0], atol=1e-10)


def test_seat_reference_uses_the_seat_angle():
    X_WP, _, X_WH, joints = scene(POSES[1])
    X_WS = X_WP.multiply(seat_in_platform(LEGS, POSES[1][5]))
    truth = relative_pose(transform_to_pose(X_WS), transform_to_pose(X_WH))
    b, _, converged = compensate_fk(LEGS, joints, transform_to_pose(X_WH), HOME, "seat")
    assert converged
    assert np.allclose(b[:3], X_SH.translation(), atol=1e-9)
    assert max(view_error(b, truth)) < 1e-7


def test_known_offsets_are_reported():
    X_WP, X_WT, X_WH, joints = scene(POSES[1])
    truth = relative_pose(transform_to_pose(X_WP), transform_to_pose(X_WH))
    shift = np.array([0.003, -0.004, 0.0])                     # 5 mm tracker position error
    tracker = transform_to_pose(RigidTransform(X_WT.rotation(), X_WT.translation() + shift))
    a = compensate_tracker(tracker, transform_to_pose(X_WH), X_PT)
    position, angle = view_error(a, truth)
    assert position == pytest.approx(0.005, abs=1e-12) and angle < 1e-9
    tilt = math.radians(0.5)                                    # HMD orientation error
    hmd = transform_to_pose(RigidTransform(
        X_WH.rotation().multiply(RotationMatrix.MakeXRotation(tilt)), X_WH.translation()))
    a = compensate_tracker(transform_to_pose(X_WT), hmd, X_PT)
    b, _, _ = compensate_fk(LEGS, joints, hmd, HOME)
    for estimate in (a, b):
        position, angle = view_error(estimate, truth)
        assert position < 1e-9 and angle == pytest.approx(tilt, abs=1e-9)
    crank_error = joints.copy()                                 # a crank reads 0.01 rad off
    crank_error[0] += 0.01
    b, _, converged = compensate_fk(LEGS, crank_error, transform_to_pose(X_WH), HOME)
    assert converged and view_error(b, truth)[0] > 1e-4


def test_system_outputs_and_warm_start():
    system = MotionCompensation(LEGS, X_PT, period_s=0.01,
                                home_height_m=GEOMETRY.home_height_m)
    context = system.CreateDefaultContext()
    X_WP, X_WT, X_WH, joints = scene(POSES[2])
    inputs = {"tracker_pose": transform_to_pose(X_WT), "hmd_pose": transform_to_pose(X_WH),
              "joint_angles": joints, "true_reference_pose": transform_to_pose(X_WP),
              "true_hmd_pose": transform_to_pose(X_WH)}
    for name, value in inputs.items():
        system.GetInputPort(name).FixValue(context, value)
    simulator = Simulator(system, context)
    simulator.AdvanceTo(0.015)        # two updates: the second one warm-started
    error = system.GetOutputPort("view_error").Eval(context)
    assert np.all(np.abs(error) < 1e-7)
    assert system.GetOutputPort("fk_converged").Eval(context)[0] == 1.0
    truth = relative_pose(inputs["true_reference_pose"], inputs["true_hmd_pose"])
    for name in ("hmd_in_reference_tracker", "hmd_in_reference_fk"):
        assert np.allclose(system.GetOutputPort(name).Eval(context), truth, atol=1e-9)
    guess = context.get_discrete_state(0).get_value()
    assert np.allclose(guess, [*POSES[2][:5], 0.0], atol=1e-10)
    with pytest.raises(ValueError, match="reference"):
        MotionCompensation(LEGS, X_PT, 0.01, reference="head")


def _random_pose(rng) -> np.ndarray:
    q = rng.normal(size=4)
    return np.r_[rng.uniform(-1.0, 1.0, 3), q / np.linalg.norm(q) * rng.uniform(0.5, 2.0)]


def test_compiled_pose_maths_equal_drakes_transforms():
    """The compiled functions against RigidTransform algebra (the equations of the module
    docstring written with pydrake), on random poses of any quaternion norm."""
    from sp7_drake.vive.device import pose_to_transform

    rng = np.random.default_rng(11)
    for _ in range(200):
        tracker, hmd, reference = (_random_pose(rng) for _ in range(3))
        X_CT = RigidTransform(RollPitchYaw(rng.normal(size=3)), rng.normal(size=3))
        expected = transform_to_pose(pose_to_transform(tracker).multiply(
            X_CT.inverse()).InvertAndCompose(pose_to_transform(hmd)))
        np.testing.assert_allclose(compensate_tracker(tracker, hmd, X_CT), expected,
                                   rtol=0, atol=1e-12)
        expected = transform_to_pose(pose_to_transform(reference).InvertAndCompose(
            pose_to_transform(hmd)))
        np.testing.assert_allclose(relative_pose(reference, hmd), expected, rtol=0, atol=1e-12)
        a, b = pose_to_transform(tracker), pose_to_transform(hmd)
        r = a.rotation().InvertAndCompose(b.rotation()).matrix()
        angle = np.arccos(np.clip((np.trace(r) - 1.0) / 2.0, -1.0, 1.0))
        np.testing.assert_allclose(view_error(tracker, hmd), (
            np.linalg.norm(a.translation() - b.translation()), angle), rtol=0, atol=1e-12)


@pytest.mark.parametrize("reference", ["platform", "seat"])
def test_compiled_fk_compensation_equals_drakes_transforms(reference):
    from pydrake.math import RollPitchYaw as Rpy
    from sp7_drake.mechanism.kinematics import hexapod_fk
    from sp7_drake.vive.device import pose_to_transform

    rng = np.random.default_rng(12)
    for task_pose in POSES:
        _, _, X_WH, joints = scene(task_pose)
        joints = joints + rng.normal(0.0, 0.01, 7)
        hmd = transform_to_pose(X_WH)
        got, pose, converged = compensate_fk(LEGS, joints, hmd, HOME, reference)
        fk, _, ok = hexapod_fk(LEGS, joints[:6].copy(), HOME.copy())
        X_WC = RigidTransform(Rpy(*fk[3:6]), fk[:3])
        if reference == "seat":
            X_WC = X_WC.multiply(seat_in_platform(LEGS, joints[6]))
        assert converged == ok and np.array_equal(pose, fk)
        np.testing.assert_allclose(got, transform_to_pose(X_WC.InvertAndCompose(
            pose_to_transform(hmd))), rtol=0, atol=1e-12)


def test_one_system_step_equals_the_functions():
    rng = np.random.default_rng(13)
    system = MotionCompensation(LEGS, X_PT, period_s=0.01,
                                home_height_m=GEOMETRY.home_height_m)
    context = system.CreateDefaultContext()
    X_WP, X_WT, X_WH, joints = scene(POSES[1])
    inputs = {"tracker_pose": _random_pose(rng), "hmd_pose": _random_pose(rng),
              "joint_angles": joints + rng.normal(0.0, 0.01, 7),
              "true_reference_pose": _random_pose(rng), "true_hmd_pose": _random_pose(rng)}
    for name, value in inputs.items():
        system.GetInputPort(name).FixValue(context, value)
    updated = system.EvalUniquePeriodicDiscreteUpdate(context)
    a = compensate_tracker(inputs["tracker_pose"], inputs["hmd_pose"], X_PT)
    b, pose, converged = compensate_fk(LEGS, inputs["joint_angles"], inputs["hmd_pose"], HOME)
    truth = relative_pose(inputs["true_reference_pose"], inputs["true_hmd_pose"])
    assert converged
    expected = [pose, a, b, [*view_error(a, truth), *view_error(b, truth)], [1.0]]
    for group, values in enumerate(expected):
        np.testing.assert_array_equal(updated.get_vector(group).get_value(), values)
