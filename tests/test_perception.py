"""The cueing judge: vestibular models, head motion, perceived-error metrics."""

import dataclasses
import json
import math
import pathlib

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sp7_drake.config import ParameterError
from sp7_drake.perception.head import head_motion
from sp7_drake.perception.judge import judge_cueing
from sp7_drake.perception.metrics import channel_metrics, judge
from sp7_drake.perception.models import MakePerception, canal, otolith, perceive
from sp7_drake.perception.params import PerceptionParams, load_perception_params
from sp7_drake.units import STANDARD_GRAVITY as G

REPO = pathlib.Path(__file__).resolve().parents[1]
DT = 1.0 / 125.0
PARAMS = PerceptionParams()
TELBAN = dataclasses.replace(PARAMS, model="telban_cardullo")
HEAD = 0.85


def wavy_poses(seconds=12.0, seed=0):
    """Smooth platform poses around the neutral pose (random sines on every axis)."""
    rng = np.random.default_rng(seed)
    t = np.arange(0, seconds, DT)
    pose = np.tile([0.0, 0.0, 0.4235, 0.0, 0.0, 0.0], (len(t), 1))
    amplitude = [0.02, 0.02, 0.01, 0.03, 0.03, 0.5]
    for j in range(6):
        f = rng.uniform(0.1, 1.0)
        pose[:, j] += amplitude[j] * np.sin(2 * np.pi * f * t) * np.minimum(t / 2.0, 1.0) ** 3
    return t, pose


def test_the_shipped_yaml_equals_the_defaults():
    assert load_perception_params(REPO / "params" / "perception.yaml") == PerceptionParams()


def test_bad_perception_yaml_names_the_field(tmp_path):
    path = tmp_path / "p.yaml"
    path.write_text("model: young_oman\nthresholds:\n  angular_velocity_deg_s: [3, -1, 2]\n")
    with pytest.raises(ParameterError, match=r"p.yaml:3: field 'thresholds.angular_velocity_deg_s\[1\]'"):
        load_perception_params(path)


@pytest.mark.parametrize("params", [PARAMS, TELBAN], ids=["young_oman", "telban_cardullo"])
def test_unit_gain_where_the_organs_sense_faithfully(params):
    assert abs(otolith(params).response(1e-6)[0]) == pytest.approx(1.0, rel=1e-4)
    mid = 1.0 if params.model == "young_oman" else 20.0
    assert abs(canal(params).response(mid)[0]) == pytest.approx(1.0, abs=0.07)
    assert abs(canal(params).response(1e-6)[0]) < 1e-3  # a constant rate fades


@pytest.mark.parametrize("params", [PARAMS, TELBAN], ids=["young_oman", "telban_cardullo"])
def test_drake_linear_system_equals_the_batch_filter(params):
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import LogVectorOutput, TrajectorySource
    from pydrake.trajectories import PiecewisePolynomial

    t, pose = wavy_poses(4.0)
    motion = head_motion(pose, DT, HEAD)
    departure = motion - [0, 0, G, 0, 0, 0]
    builder = DiagramBuilder()
    breaks = (np.arange(len(t) + 1) - 0.5) * DT
    source = builder.AddSystem(TrajectorySource(PiecewisePolynomial.ZeroOrderHold(
        breaks, np.vstack([departure, departure[-1:]]).T)))
    system = builder.AddSystem(MakePerception(params, DT))
    builder.Connect(source.get_output_port(), system.get_input_port())
    log = LogVectorOutput(system.get_output_port(), builder, DT)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    simulator.AdvanceTo(t[-1])
    drake = log.FindLog(simulator.get_context()).data().T
    batch = perceive(params, motion, DT)
    # The LinearSystem's output at t_k is its state (outputs with feedthrough D u_k):
    np.testing.assert_allclose(drake[:len(batch)], batch[:len(drake)], atol=1e-9)


def test_a_static_tilt_is_perceived_as_g_sin_theta():
    theta = math.radians(4.0)
    pose = np.tile([0.0, 0.0, 0.4235, 0.0, theta, 0.0], (int(150 / DT), 1))
    perceived = perceive(PARAMS, head_motion(pose, DT, HEAD), DT)
    np.testing.assert_allclose(perceived[-1, :3], [-G * math.sin(theta), 0.0,
                                                   G * math.cos(theta) - G], atol=1e-6)


def test_a_constant_rate_rotation_fades_with_the_canal_time_constant():
    """A yaw rate step of 20 deg/s: the Young & Oman canal's perceived rate follows
    b / (b - a) (exp(-a t) - exp(-b t)); after 1/a = 16 s it is down to 1/e."""
    a, b = PARAMS.young_oman.canal.a_rad_s, PARAMS.young_oman.canal.b_rad_s
    rate = math.radians(20.0)
    motion = np.tile([0.0, 0.0, G, 0.0, 0.0, rate], (int(40 / DT), 1))
    perceived = perceive(PARAMS, motion, DT)[:, 5] / rate
    t = np.arange(len(perceived)) * DT
    expected = b / (b - a) * (np.exp(-a * t) - np.exp(-b * t))
    np.testing.assert_allclose(perceived[200:], expected[200:], atol=2e-3)
    assert perceived[int(1 / a / DT)] == pytest.approx(math.exp(-1.0), abs=0.01)


def test_the_same_motion_on_the_platform_is_judged_perfect():
    t, pose = wavy_poses()
    vehicle = head_motion(pose, DT, HEAD)
    perception = judge_cueing(PARAMS, t, vehicle, pose, HEAD - PARAMS.head.height_above_seat_m)
    for name, m in perception.block["channels"].items():
        assert m["rms_error"] < 1e-12, name
        assert m["false_cue_percent"] == 0.0 and m["missing_cue_percent"] == 0.0
        assert m["correlation"] is None or m["correlation"] == pytest.approx(1.0)
    assert perception.block["overall_score_percent"] == pytest.approx(100.0)


@settings(max_examples=20)
@given(seed=st.integers(0, 1000))
def test_error_grows_with_a_gain_mismatch(seed):
    rng = np.random.default_rng(seed)
    v = np.cumsum(rng.normal(size=(600, 6)), axis=0) * 0.01
    errors = [judge(v, gain * v, PARAMS.thresholds, DT)["channels"]
              for gain in (1.0, 1.1, 1.5, 2.0, 3.0)]
    for name in errors[0]:
        rms = [e[name]["rms_error"] for e in errors]
        assert rms[0] == 0.0 and all(x < y for x, y in zip(rms, rms[1:])), (name, rms)


def test_metrics_do_not_depend_on_the_clock_and_are_symmetric():
    t, pose = wavy_poses()
    vehicle = head_motion(pose * [1.3, 0.8, 1, 0.7, 1.2, 1], DT, HEAD)
    a = judge_cueing(PARAMS, t, vehicle, pose, 0.1).block
    b = judge_cueing(PARAMS, t + 1e4, vehicle, pose, 0.1).block  # dt rounds in the 12th digit
    for name, m in a["channels"].items():
        for key, value in m.items():
            if value is None or isinstance(value, str):  # no lag, and why
                assert b["channels"][name][key] == value, key
            else:
                assert b["channels"][name][key] == pytest.approx(value, rel=1e-6, abs=1e-12), key
    rng = np.random.default_rng(1)
    x, y = rng.normal(size=500), rng.normal(size=500)
    forward, backward = channel_metrics(x, y, 0.1, DT), channel_metrics(y, x, 0.1, DT)
    assert forward.rms_error == backward.rms_error
    assert forward.correlation == pytest.approx(backward.correlation)


def test_a_signal_too_small_to_square_has_no_correlation():
    v = np.zeros(100)
    v[40] = 1e-320
    assert channel_metrics(v, v, 0.1, DT).correlation is None


def test_false_and_missing_cues_are_counted():
    v = np.r_[np.zeros(50), np.full(50, 1.0), np.zeros(100)]
    p = np.r_[np.zeros(100), np.full(50, -1.0), np.zeros(50)]
    m = channel_metrics(v, p, 0.17, DT)
    assert m.missing_cue_percent == pytest.approx(25.0)   # the vehicle's 50 samples, none felt
    assert m.false_cue_percent == pytest.approx(25.0)     # the platform's 50, vehicle at rest
    opposite = channel_metrics(v, -v, 0.17, DT)
    assert opposite.false_cue_percent == pytest.approx(25.0)
    assert opposite.missing_cue_percent == 0.0


def test_perceive_command_reproduces_the_run_and_refuses_bad_folders(tmp_path):
    from sp7_drake.cli.main import main

    run = tmp_path / "run"
    assert main(["mca", "--scenario", "lane_change", "--out", str(run)]) == 0
    judged = tmp_path / "judged"
    assert main(["perceive", str(run), "--out", str(judged)]) == 0
    block = json.loads((judged / "perception.json").read_text())
    summary = json.loads((run / "summary.json").read_text())["perception"]
    assert block["channels"] == summary["channels"]
    assert block["platform_motion"] == "the MCA reference (reference.csv)"
    (run / "reference.csv").write_text("\n".join(
        (run / "reference.csv").read_text().splitlines()[:-5]) + "\n")
    assert main(["perceive", str(run), "--out", str(tmp_path / "bad")]) == 2
    assert not (tmp_path / "bad").exists()
    bad = tmp_path / "p.yaml"
    bad.write_text("model: nope\n")
    assert main(["perceive", str(judged), "--perception", str(bad),
                 "--out", str(tmp_path / "bad2")]) == 2
    assert not (tmp_path / "bad2").exists()
