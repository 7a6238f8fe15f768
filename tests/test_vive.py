"""The Vive sensor model: parameters, noise statistics, repeatability, latency, loss; the
LeafSystem equals the trajectory model."""

import math
import pathlib

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.math import SpatialVelocity
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import SpatialInertia
from pydrake.systems.analysis import Simulator

from sp7_drake.config import ParameterError
from sp7_drake.vive import model as vive_model
from sp7_drake.vive.device import IDENTITY_POSE, ViveDevice, pose_to_transform
from sp7_drake.vive.params import (DeviceParams, ViveParams, check_vive_params,
                                           load_vive_params, problems_of)
from sp7_drake.vive.plant_frames import PlantFrames

SENSORS = pathlib.Path(__file__).resolve().parents[1] / "params" / "sp7_sensors.yaml"


def quiet(**changes) -> DeviceParams:
    """A device without noise, distortion or loss (timing as given)."""
    base = dict(position_sigma_mm=0.0, orientation_sigma_deg=0.0, position_gain_mm_per_m_s=0.0,
                orientation_gain_deg_per_m_s=0.0, distortion_position_mm=0.0,
                distortion_orientation_deg=0.0, loss_knee_percent=0.0)
    base.update(changes)
    return DeviceParams(**base)


def test_yaml_holds_the_defaults():
    assert load_vive_params(SENSORS) == ViveParams()
    assert problems_of(ViveParams()) == []


def test_bad_parameters_are_named(tmp_path):
    p = ViveParams()
    p.tracker.gross_error_m = [2.0, 1.0]
    p.hmd.rate_hz = 0.0
    fields = {q.field for q in problems_of(p)}
    assert fields == {"tracker.gross_error_m", "hmd.rate_hz"}
    with pytest.raises(ParameterError, match="hmd.rate_hz"):
        check_vive_params(p)
    f = tmp_path / "s.yaml"
    f.write_text("hmd:\n  position_sigma_mm: -1.0\n")
    with pytest.raises(ParameterError, match=r"s.yaml:2: field 'hmd.position_sigma_mm'"):
        load_vive_params(f)


def test_counter_based_normals_are_standard_and_order_free():
    n = vive_model.normals(7, 1, 0, np.arange(100_000), 6)
    assert np.all(np.abs(n.mean(axis=0)) < 4.0 / math.sqrt(n.shape[0]))
    assert np.allclose(n.std(axis=0), 1.0, atol=0.01)
    assert abs(np.corrcoef(n[:, 0], n[:, 1])[0, 1]) < 0.01
    backward = vive_model.normals(7, 1, 0, np.arange(99, -1, -1), 6)[::-1]
    assert np.array_equal(n[:100], backward)
    assert not np.array_equal(n[:10], vive_model.normals(8, 1, 0, np.arange(10), 6))
    assert not np.array_equal(n[:10], vive_model.normals(7, 2, 0, np.arange(10), 6))


@pytest.mark.parametrize("device", ["tracker", "controller", "hmd"])
@pytest.mark.parametrize("speed", [0.0, 0.4])
def test_white_noise_converges_to_its_sigma(device, speed):
    """Without distortion and loss, the per-axis error spread is sigma(v) (within 2 %)."""
    p = getattr(ViveParams(), device)
    p = DeviceParams(**{**p.__dict__, "distortion_position_mm": 0.0,
                        "distortion_orientation_deg": 0.0, "loss_knee_percent": 0.0,
                        "latency_s": 0.0})
    k = 40_000
    truth = np.tile(IDENTITY_POSE, (k, 1))
    reported, valid = vive_model.measure_trajectory(p, truth, np.full(k, speed), 3, 0)
    sp, sr = vive_model.sigmas(p, speed)
    assert valid.all()
    assert np.allclose(reported[:, :3].std(axis=0), sp, rtol=0.02)
    angles = 2.0 * reported[:, 4:7]              # small rotation vector = 2 q_xyz
    assert np.allclose(angles.std(axis=0), sr, rtol=0.02)
    assert np.all(np.abs(reported[:, :3].mean(axis=0)) < 4 * sp / math.sqrt(k))


def test_distortion_field_has_its_scale_and_correlation_length():
    p = quiet(distortion_position_mm=2.0, distortion_length_m=0.2, distortion_seed=5)
    field = vive_model.DistortionField(p)
    rng = np.random.default_rng(0)
    points = rng.uniform(-3.0, 3.0, (20_000, 3))
    d_p, _ = field(points)
    assert 1e3 * d_p.std() == pytest.approx(2.0, rel=0.2)
    near, _ = field(points + 0.01)
    far, _ = field(points + 1.0)
    # correlation exp(-|dp|^2 / 2L^2): ~1 at 1.7 cm, ~0 at 1.7 m (64 random features leave
    # a residual correlation of order 1/sqrt(64))
    assert np.corrcoef(d_p[:, 0], near[:, 0])[0, 1] > 0.95
    assert abs(np.corrcoef(d_p[:, 0], far[:, 0])[0, 1]) < 0.25
    assert np.array_equal(field(points[:5])[0], vive_model.DistortionField(p)(points[:5])[0])


def test_loss_share_follows_the_law_at_steady_speed():
    p = ViveParams().tracker
    k = 200_000
    for speed in (0.0, 0.15, 0.5):
        _, valid = vive_model.measure_trajectory(p, np.tile(IDENTITY_POSE, (k, 1)),
                                                 np.full(k, speed), 11, 0)
        expected = float(vive_model.loss_fraction(p, speed))
        lost = 1.0 - valid[vive_model.delay_samples(p):].mean()
        # losses last D samples, so the count of independent events is k * share / D
        events = max(k * expected / vive_model.loss_duration_samples(p), 1.0)
        assert abs(lost - expected) <= 4 * expected / math.sqrt(events) + 1e-12
    assert float(vive_model.loss_fraction(p, 0.0)) == 0.0
    assert np.all(np.diff(vive_model.loss_fraction(p, np.linspace(0, 2, 50))) >= 0.0)


def test_lost_samples_report_a_gross_error_within_its_range():
    p = ViveParams().tracker
    k = 20_000
    truth = np.tile(IDENTITY_POSE, (k, 1))
    reported, valid = vive_model.measure_trajectory(p, truth, np.full(k, 0.8), 2, 0)
    delay = vive_model.delay_samples(p)
    error = np.linalg.norm(reported[delay:, :3] - truth[delay:, :3], axis=1)
    lost = ~valid[delay:]
    assert lost.any()
    assert np.all(error[lost] >= p.gross_error_m[0] - 0.05)
    assert np.all(error[lost] <= p.gross_error_m[1] + 0.1)
    assert np.all(error[~lost] < 0.2)


def _run(system, pose_of_time, times, speed=0.0):
    """Simulate one ViveDevice with inputs fixed piecewise; outputs (pose, tracking) at times."""
    context = system.CreateDefaultContext()
    system.GetInputPort("true_velocity").FixValue(context, [0, 0, 0, speed, 0, 0])
    port = system.GetInputPort("true_pose").FixValue(context, pose_of_time(0.0))
    simulator = Simulator(system, context)
    out = []
    for t in times:
        simulator.AdvanceTo(t)
        out.append((system.GetOutputPort("measured_pose").Eval(context).copy(),
                    system.GetOutputPort("tracking").Eval(context)[0]))
        port.GetMutableData().set_value(pose_of_time(t))
    return out


def test_latency_is_whole_periods_and_exact():
    p = quiet(rate_hz=100.0, latency_s=0.03)
    assert vive_model.delay_samples(p) == 3
    a = IDENTITY_POSE.copy()
    b = IDENTITY_POSE.copy()
    b[0] = 0.1
    # Input A until 0.045 s, then B: the first sample of B is at 0.05 s, output from 0.08 s.
    times = [0.025, 0.035, 0.045, 0.075, 0.085]
    out = _run(ViveDevice(p, seed=1, device_id=0), lambda t: b if t >= 0.045 else a, times)
    assert out[0][1] == 0.0                      # 3 samples still in the delay line
    assert out[1][1] == 1.0 and np.allclose(out[1][0], a, atol=1e-15)
    assert np.allclose(out[3][0], a, atol=1e-15)
    assert np.allclose(out[4][0], b, atol=1e-15) and out[4][1] == 1.0


def test_zero_latency_is_sample_and_hold():
    out = _run(ViveDevice(quiet(latency_s=0.0), 1, 0), lambda t: IDENTITY_POSE, [0.005])
    assert out[0][1] == 1.0


def test_device_system_equals_the_trajectory_model_and_holds_on_loss():
    p = ViveParams().tracker
    k = 300
    truth = np.tile(IDENTITY_POSE, (k, 1))
    truth[:, 0] = np.linspace(0.0, 0.9, k)
    speed = 0.9
    reported, valid = vive_model.measure_trajectory(p, truth, np.full(k, speed), 3, 0)
    system = ViveDevice(p, 3, 0)
    context = system.CreateDefaultContext()
    system.GetInputPort("true_velocity").FixValue(context, [0, 0, 0, speed, 0, 0])
    port = system.GetInputPort("true_pose").FixValue(context, truth[0])
    simulator = Simulator(system, context)
    poses, flags = [], []
    for i in range(k):
        port.GetMutableData().set_value(truth[i])
        simulator.AdvanceTo(0.01 * i + 0.005)
        poses.append(system.GetOutputPort("measured_pose").Eval(context).copy())
        flags.append(system.GetOutputPort("tracking").Eval(context)[0] > 0.5)
    poses, flags = np.array(poses), np.array(flags)
    assert np.array_equal(flags, valid) and (~valid[2:]).any()
    assert np.allclose(poses[valid], reported[valid], atol=1e-15)
    for i in np.flatnonzero(~flags[1:]) + 1:      # a lost sample holds the last valid one
        assert np.array_equal(poses[i], poses[i - 1])


def _frames_of(system, plant, plant_context):
    context = system.CreateDefaultContext()
    system.GetInputPort("plant_state").FixValue(
        context, plant.get_state_output_port().Eval(plant_context))
    return system.GetOutputPort("frames").Eval(context)


def test_plant_frames_match_plant():
    plant = MultibodyPlant(0.0)
    body = plant.AddRigidBody("b", SpatialInertia.SolidBoxWithMass(1.0, 0.1, 0.1, 0.1))
    plant.Finalize()
    X_BF = RigidTransform(RollPitchYaw(0.1, 0.0, 0.2), [0.0, 0.2, 0.5])
    source = PlantFrames(plant, [("b", X_BF)])
    plant_context = plant.CreateDefaultContext()
    X_WB = RigidTransform(RollPitchYaw(0.3, -0.2, 1.0), [1.0, 2.0, 3.0])
    V_WB = SpatialVelocity(np.array([0.1, -0.4, 0.7]), np.array([0.5, 0.0, -0.2]))
    plant.SetFreeBodyPose(plant_context, body, X_WB)
    plant.SetFreeBodySpatialVelocity(plant_context, body, V_WB)
    frames = _frames_of(source, plant, plant_context)
    pose, velocity = frames[:7], frames[7:13]
    X_WF = X_WB.multiply(X_BF)
    assert np.allclose(pose[:3], X_WF.translation())
    assert pose[3] >= 0.0
    assert np.allclose(pose_to_transform(pose).rotation().matrix(), X_WF.rotation().matrix())
    w, v = np.array([0.1, -0.4, 0.7]), np.array([0.5, 0.0, -0.2])
    p_W = X_WB.rotation().multiply(X_BF.translation())
    assert np.allclose(velocity, np.concatenate([w, v + np.cross(w, p_W)]))


@pytest.mark.parametrize("loop_model", ["massless_rods", "rods"])
def test_plant_frames_on_sp7_equal_drakes_kinematics(loop_model):
    """Platform and seat frames from the state vector == the plant's own body poses and
    spatial velocities (the platform's quaternion left off unit length, as a discrete
    plant's state may hold it)."""
    from pydrake.systems.framework import DiagramBuilder
    from sp7_drake.mechanism.geometry import Sp7Geometry
    from sp7_drake.mechanism.plant import AddSp7Plant, PlantOptions

    plant, _, _ = AddSp7Plant(DiagramBuilder(), Sp7Geometry(), PlantOptions(2e-3, loop_model))
    X_SH = RigidTransform(RollPitchYaw(0.1, -0.2, 0.3), [0.05, -0.02, 0.75])
    X_PT = RigidTransform(RollPitchYaw(0.0, 0.3, -0.1), [0.25, 0.0, 0.02])
    frames = [("platform", RigidTransform()), ("platform", X_PT), ("seat", X_SH)]
    system = PlantFrames(plant, frames)
    plant_context = plant.CreateDefaultContext()
    rng = np.random.default_rng(5)
    for _ in range(50):
        plant.SetPositionsAndVelocities(plant_context,
                                        rng.normal(0.0, 1.0, plant.num_multibody_states()))
        got = _frames_of(system, plant, plant_context)
        for k, (name, X_BF) in enumerate(frames):
            body = plant.GetBodyByName(name)
            X_WB = plant.EvalBodyPoseInWorld(plant_context, body)
            V_WF = plant.EvalBodySpatialVelocityInWorld(plant_context, body).Shift(
                X_WB.rotation().multiply(X_BF.translation()))
            X_WF = X_WB.multiply(X_BF)
            row = got[13 * k:13 * (k + 1)]
            np.testing.assert_allclose(row[:3], X_WF.translation(), rtol=0, atol=1e-12)
            np.testing.assert_allclose(pose_to_transform(row[:7]).rotation().matrix(),
                                       X_WF.rotation().matrix(), rtol=0, atol=1e-12)
            assert row[3] >= 0.0 and abs(np.linalg.norm(row[3:7]) - 1.0) < 1e-15
            np.testing.assert_allclose(row[7:], V_WF.get_coeffs(), rtol=0, atol=1e-12)
    with pytest.raises(ValueError, match="crank_0"):
        PlantFrames(plant, [("crank_0", RigidTransform())])


def test_compiled_loss_probability_equals_the_model():
    from sp7_drake.vive import kernel

    speeds = np.r_[0.0, -1.0, 1e-300, 1e300, np.random.default_rng(2).uniform(0.0, 3.0, 2000)]
    for p in (ViveParams().tracker, ViveParams().controller, ViveParams().hmd,
              DeviceParams(loss_knee_percent=90.0, loss_exponent_below=0.5,
                           loss_exponent_above=3.0)):
        loss = np.array([p.loss_knee_percent, p.loss_knee_speed_m_s, p.loss_exponent_below,
                         p.loss_exponent_above, vive_model.loss_duration_samples(p)])
        got = [kernel.loss_start_probability(loss, s) for s in speeds]
        # bit for bit against one speed at a time (numpy's vectorised pow may round apart)
        assert got == [float(vive_model.loss_start_probability(p, s)) for s in speeds]
        np.testing.assert_allclose(got, vive_model.loss_start_probability(p, speeds),
                                   rtol=1e-14, atol=0)


def test_repeatable_system_run():
    p = ViveParams().tracker
    times = [0.005 + 0.01 * k for k in range(3, 40)]
    one = _run(ViveDevice(p, 2, 0), lambda t: IDENTITY_POSE, times, speed=0.3)
    two = _run(ViveDevice(p, 2, 0), lambda t: IDENTITY_POSE, times, speed=0.3)
    three = _run(ViveDevice(p, 3, 0), lambda t: IDENTITY_POSE, times, speed=0.3)
    assert all(np.array_equal(a[0], b[0]) and a[1] == b[1] for a, b in zip(one, two))
    assert not all(np.array_equal(a[0], b[0]) for a, b in zip(one, three))


def test_the_compiled_measurement_equals_the_vectorised_equations():
    """vive/kernel.py against the model's vectorised noise, field and gross errors."""
    from sp7_drake.frames import quat_multiply, quat_positive_w, rotvec_to_quat

    p = ViveParams().hmd
    rng = np.random.default_rng(4)
    k = 300
    truth = np.zeros((k, 7))
    truth[:, :3] = rng.uniform(-1.5, 1.5, (k, 3))
    q = rng.normal(size=(k, 4))
    truth[:, 3:] = q / np.linalg.norm(q, axis=1, keepdims=True)
    speeds, index = rng.uniform(0, 2, k), np.arange(k) + 1000
    lost, start = rng.random(k) < 0.3, np.arange(k) + 990
    field = vive_model.DistortionField(p)
    reported = vive_model.measure_samples(p, field, 7, 1, index, truth, speeds, lost, start)
    n = vive_model.normals(7, 1, vive_model.NOISE_STREAM, index, 6)
    sp, sr = vive_model.sigmas(p, speeds)
    d_p, d_r = field(truth[:, :3])
    position = truth[:, :3] + d_p + n[:, :3] * sp[:, None]
    rotation = d_r + n[:, 3:] * sr[:, None]
    g_p, g_r = vive_model.gross_errors(p, 7, 1, np.where(lost, start, 0))
    position = np.where(lost[:, None], position + g_p, position)
    rotation = np.where(lost[:, None], rotation + g_r, rotation)
    expected = np.hstack([position, quat_positive_w(quat_multiply(quat_positive_w(truth[:, 3:]),
                                                                  rotvec_to_quat(rotation)))])
    np.testing.assert_allclose(reported, expected, rtol=0, atol=1e-14)
