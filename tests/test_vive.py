"""The Vive sensor model: parameters, noise statistics, repeatability, latency, loss."""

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
from sp7_drake.systems.vive import (IDENTITY_POSE, FramePoseSource, ViveDevice, bias,
                                    delay_samples, loss_probability, measure, pose_to_transform,
                                    sample_noise, sigmas)
from sp7_drake.systems.vive_params import (DeviceParams, ViveParams, check_vive_params,
                                           load_vive_params, problems_of)

SENSORS = pathlib.Path(__file__).resolve().parents[1] / "diagrams" / "sp7_sensors.yaml"


def quiet(**changes) -> DeviceParams:
    """A device without noise or bias (loss and timing as given)."""
    base = dict(position_sigma_mm=0.0, orientation_sigma_deg=0.0, position_bias_sigma_mm=0.0,
                orientation_bias_sigma_deg=0.0, position_gain_mm_per_m_s=0.0,
                orientation_gain_deg_per_m_s=0.0)
    base.update(changes)
    return DeviceParams(**base)


def test_yaml_holds_the_defaults():
    assert load_vive_params(SENSORS) == ViveParams()
    assert problems_of(ViveParams()) == []


def test_bad_parameters_are_named(tmp_path):
    p = ViveParams()
    p.tracker.loss_probability = [0.0]
    p.hmd.rate_hz = 0.0
    fields = {q.field for q in problems_of(p)}
    assert fields == {"tracker.loss_probability", "hmd.rate_hz"}
    with pytest.raises(ParameterError, match="hmd.rate_hz"):
        check_vive_params(p)
    f = tmp_path / "s.yaml"
    f.write_text("hmd:\n  position_sigma_mm: -1.0\n")
    with pytest.raises(ParameterError, match=r"s.yaml:2: field 'hmd.position_sigma_mm'"):
        load_vive_params(f)


@pytest.mark.parametrize("device", ["tracker", "hmd"])
def test_static_noise_rmse_matches_table(device):
    """RMSE of the 3-D error over 20000 samples within 5 % of sigma*sqrt(3) = Table 4.3 RMSE."""
    p = getattr(ViveParams(), device)
    draws = [sample_noise(p, 7, 1, k, 0.0) for k in range(20000)]
    pos = np.array([d[0] for d in draws])
    ang = np.array([d[1] for d in draws])
    rmse_pos_mm = 1e3 * math.sqrt(np.mean(np.sum(pos**2, axis=1)))
    rmse_ang_deg = math.degrees(math.sqrt(np.mean(np.sum(ang**2, axis=1))))
    assert rmse_pos_mm == pytest.approx(p.position_sigma_mm * math.sqrt(3), rel=0.05)
    assert rmse_ang_deg == pytest.approx(p.orientation_sigma_deg * math.sqrt(3), rel=0.05)
    assert np.all(np.abs(pos.mean(axis=0)) < 4 * p.position_sigma_mm * 1e-3 / math.sqrt(20000))


def test_noise_grows_with_speed():
    p = ViveParams().tracker
    sp, sr = sigmas(p, 0.5)
    assert sp == pytest.approx((0.309 + 26.6 * 0.5) * 1e-3)
    pos = np.array([sample_noise(p, 3, 0, k, 0.5)[0] for k in range(5000)])
    assert math.sqrt(np.mean(pos**2)) == pytest.approx(sp, rel=0.05)


def test_same_seed_repeats_other_seed_differs_order_free():
    p = ViveParams().tracker
    forward = [sample_noise(p, 11, 0, k, 0.2) for k in range(50)]
    backward = [sample_noise(p, 11, 0, k, 0.2) for k in reversed(range(50))][::-1]
    for a, b in zip(forward, backward):
        assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1]) and a[2] == b[2]
    other_seed = sample_noise(p, 12, 0, 0, 0.2)
    other_device = sample_noise(p, 11, 1, 0, 0.2)
    assert not np.array_equal(forward[0][0], other_seed[0])
    assert not np.array_equal(forward[0][0], other_device[0])
    assert np.array_equal(bias(p, 11, 0)[0], bias(p, 11, 0)[0])
    assert not np.array_equal(bias(p, 11, 0)[0], bias(p, 12, 0)[0])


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
    assert delay_samples(p) == 3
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


def test_loss_holds_last_sample_and_follows_speed():
    p = ViveParams().tracker
    speed = 0.84472
    system = ViveDevice(p, seed=5, device_id=0)
    times = [0.005 + 0.01 * k for k in range(3, 400)]
    out = _run(system, lambda t: IDENTITY_POSE, times, speed=speed)
    flags = np.array([f for _, f in out])
    for (prev, _), (pose, flag) in zip(out, out[1:]):
        if flag == 0.0:
            assert np.array_equal(pose, prev)
        else:
            assert not np.array_equal(pose, prev)
    n = len(flags)
    expected = loss_probability(p, speed)
    assert expected == pytest.approx(0.337519)
    assert abs(np.mean(flags == 0.0) - expected) < 4 * math.sqrt(expected * (1 - expected) / n)
    # The pure function: the loss share at each speed of the table follows the table.
    for v, q in [(0.0, 0.0), (0.24759, 0.074551), (0.48401, 0.156401)]:
        lost = np.mean([sample_noise(p, 9, 0, k, v)[2] for k in range(4000)])
        assert abs(lost - q) <= 4 * math.sqrt(q * (1 - q) / 4000) + 1e-12


def test_measure_applies_bias_and_noise_in_device_frame():
    p = quiet(position_bias_sigma_mm=2.0)
    true = IDENTITY_POSE.copy()
    pose, lost = measure(p, 4, 0, 0, true, 0.0)
    assert not lost
    assert np.allclose(pose[:3], bias(p, 4, 0)[0]) and np.allclose(pose[3:], [1, 0, 0, 0])


def test_frame_pose_source_matches_plant():
    plant = MultibodyPlant(0.0)
    body = plant.AddRigidBody("b", SpatialInertia.SolidBoxWithMass(1.0, 0.1, 0.1, 0.1))
    plant.Finalize()
    X_BF = RigidTransform(RollPitchYaw(0.1, 0.0, 0.2), [0.0, 0.2, 0.5])
    source = FramePoseSource(plant, "b", X_BF)
    plant_context = plant.CreateDefaultContext()
    X_WB = RigidTransform(RollPitchYaw(0.3, -0.2, 1.0), [1.0, 2.0, 3.0])
    V_WB = SpatialVelocity(np.array([0.1, -0.4, 0.7]), np.array([0.5, 0.0, -0.2]))
    plant.SetFreeBodyPose(plant_context, body, X_WB)
    plant.SetFreeBodySpatialVelocity(plant_context, body, V_WB)
    context = source.CreateDefaultContext()
    source.GetInputPort("body_poses").FixValue(
        context, plant.get_body_poses_output_port().Eval(plant_context))
    source.GetInputPort("body_spatial_velocities").FixValue(
        context, plant.get_body_spatial_velocities_output_port().Eval(plant_context))
    pose = source.GetOutputPort("pose").Eval(context)
    velocity = source.GetOutputPort("velocity").Eval(context)
    X_WF = X_WB.multiply(X_BF)
    assert np.allclose(pose[:3], X_WF.translation())
    assert pose[3] >= 0.0
    assert np.allclose(pose_to_transform(pose).rotation().matrix(), X_WF.rotation().matrix())
    w, v = np.array([0.1, -0.4, 0.7]), np.array([0.5, 0.0, -0.2])
    p_W = X_WB.rotation().multiply(X_BF.translation())
    assert np.allclose(velocity, np.concatenate([w, v + np.cross(w, p_W)]))


def test_repeatable_system_run():
    p = ViveParams().tracker
    times = [0.005 + 0.01 * k for k in range(3, 40)]
    one = _run(ViveDevice(p, 2, 0), lambda t: IDENTITY_POSE, times, speed=0.3)
    two = _run(ViveDevice(p, 2, 0), lambda t: IDENTITY_POSE, times, speed=0.3)
    three = _run(ViveDevice(p, 3, 0), lambda t: IDENTITY_POSE, times, speed=0.3)
    assert all(np.array_equal(a[0], b[0]) and a[1] == b[1] for a, b in zip(one, two))
    assert not all(np.array_equal(a[0], b[0]) for a, b in zip(one, three))
