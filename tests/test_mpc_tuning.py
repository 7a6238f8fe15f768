"""The tuning abstraction layer on the MPC's weights (sp7_drake.mpc.tuning), `sp7 tune --cueing
mpc` and `sp7 autotune --cueing mpc`."""

import json

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from sp7_drake.mca.params import ClassicalMcaParams
from sp7_drake.mca.pipeline import Cueing
from sp7_drake.mca.simulate import simulate_mca
from sp7_drake.mechanism.geometry import Sp7Geometry
from sp7_drake.motion.scenarios import make_scenario
from sp7_drake.mpc.params import AXIS_NAMES, MpcParams, load_mpc_params, problems_of
from sp7_drake.mpc.tuning import (AXIS_CHANNEL, INTENSITY, SMOOTHNESS, TRUTHFULNESS,
                                  MpcSearchSpace, abstraction_to_mpc, factor_at,
                                  mpc_params_yaml)
from sp7_drake.perception.params import PerceptionParams
from sp7_drake.tuning.abstraction import Abstraction, load_abstraction
from conftest import sp7

levels = st.floats(0.0, 100.0, allow_nan=False)


def test_the_centre_is_the_base_set_and_the_anchors_are_met():
    assert abstraction_to_mpc(Abstraction()) == MpcParams()
    base = MpcParams()
    base.perceived.fx = 3.0
    base.axes.yaw.washout = 2.0
    assert abstraction_to_mpc(Abstraction(), base) == base
    for anchors in (INTENSITY, SMOOTHNESS, TRUTHFULNESS):
        assert [factor_at(v, anchors) for v in (0.0, 50.0, 100.0)] == pytest.approx(anchors)


@given(axis=st.sampled_from(AXIS_NAMES), low=levels, high=levels)
def test_each_value_moves_its_weight_the_way_its_name_says(axis, low, high):
    low, high = sorted((low, high))
    centre = Abstraction()
    a = abstraction_to_mpc(centre.with_value(axis, "intensity", low))
    b = abstraction_to_mpc(centre.with_value(axis, "intensity", high))
    channel = AXIS_CHANNEL[axis]
    assert getattr(a.perceived, channel) <= getattr(b.perceived, channel)
    a = abstraction_to_mpc(centre.with_value(axis, "smoothness", low))
    b = abstraction_to_mpc(centre.with_value(axis, "smoothness", high))
    assert getattr(a.axes, axis).effort <= getattr(b.axes, axis).effort
    a = abstraction_to_mpc(centre.with_value(axis, "truthfulness", low))
    b = abstraction_to_mpc(centre.with_value(axis, "truthfulness", high))
    assert getattr(a.axes, axis).washout >= getattr(b.axes, axis).washout
    others = [o for o in AXIS_NAMES if o != axis]
    assert all(getattr(b.axes, o) == getattr(MpcParams().axes, o) for o in others)


@settings(max_examples=30)
@given(st.lists(levels, min_size=18, max_size=18))
def test_every_point_of_the_cube_is_a_valid_set_and_its_file_reads_back(tmp_path_factory,
                                                                        values):
    space = MpcSearchSpace()
    params = space.to_params(values)
    assert problems_of(params) == []
    path = tmp_path_factory.mktemp("mpc") / "mpc.yaml"
    path.write_text(mpc_params_yaml(params, Abstraction.from_vector(values), "a test"))
    assert load_mpc_params(path) == params


def _peak_sway_jerk_and_tilt(params: MpcParams) -> tuple[float, float]:
    mca, perception = ClassicalMcaParams(), PerceptionParams()
    head = Sp7Geometry().seat_height_m + perception.head.height_above_seat_m
    run = simulate_mca(mca, make_scenario("lane_change", mca.sample_rate_hz).values,
                       cueing=Cueing("mpc", params, perception, head))
    acceleration = np.diff(run.platform_reference[:, 1], 2) / mca.dt ** 2
    return float(np.abs(acceleration).max()), float(np.abs(run.tilt[:, 0]).max())


def test_a_smooth_sway_moves_the_platform_more_softly():
    """Smoothness 100 on sway multiplies its effort weight 1000x: the lane change is cued with
    a fraction of the lateral acceleration and tilt (measured 0.72 -> 0.12 m/s^2)."""
    shipped = _peak_sway_jerk_and_tilt(MpcParams())
    smooth = _peak_sway_jerk_and_tilt(abstraction_to_mpc(
        Abstraction().with_value("sway", "smoothness", 100.0)))
    assert smooth[0] < 0.5 * shipped[0]
    assert smooth[1] < shipped[1]


def test_sp7_tune_cueing_mpc_writes_the_weights_of_the_values(tmp_path):
    values = tmp_path / "values.yaml"
    values.write_text("sway: {intensity: 80, smoothness: 20, truthfulness: 65}\n")
    out = tmp_path / "mpc.yaml"
    result = sp7("tune", values, "--cueing", "mpc", "--out", out)
    assert result.returncode == 0, result.stderr
    assert load_mpc_params(out) == abstraction_to_mpc(load_abstraction(values))
    refused = sp7("tune", "--from", out, "--cueing", "mpc")
    assert refused.returncode == 2 and "--from reads classical" in refused.stderr


def test_sp7_autotune_cueing_mpc_writes_a_set_the_mpc_loads(tmp_path):
    out = tmp_path / "tuned"
    result = sp7("autotune", "--cueing", "mpc", "--scenario", "braking", "--holdout",
                 "lane_change", "--budget", "3", "--population", "2", "--workers", "1",
                 "--out", out)
    assert result.returncode == 0, result.stderr
    assert {"best_abstract.yaml", "best_mpc.yaml", "history.csv", "convergence.png",
            "holdout.png", "report.json"} <= {p.name for p in out.iterdir()}
    report = json.loads((out / "report.json").read_text())
    assert report["cueing"] == "mpc" and report["evaluations"] == 3
    tuning = report["tuning"]
    assert tuning["best_perceived_error_percent"] <= tuning["shipped_perceived_error_percent"]
    best = load_mpc_params(out / "best_mpc.yaml")
    assert best == abstraction_to_mpc(load_abstraction(out / "best_abstract.yaml"))
    run = sp7("mca", "--scenario", "braking", "--cueing", "mpc", "--mpc-params",
              out / "best_mpc.yaml", "--out", tmp_path / "run")
    assert run.returncode == 0, run.stderr


@pytest.mark.parametrize("extra, message", [
    (["--space", "full"], "--space full is the classical MCA's"),
    (["--mpc-params", "BAD"], "solver.max_iterations"),
])
def test_sp7_autotune_cueing_mpc_refuses_bad_input_and_writes_nothing(tmp_path, extra,
                                                                      message):
    bad = tmp_path / "bad.yaml"
    bad.write_text("solver:\n  max_iterations: 0\n")
    extra = [str(bad) if e == "BAD" else e for e in extra]
    out = tmp_path / "tuned"
    result = sp7("autotune", "--cueing", "mpc", "--scenario", "braking", "--budget", "2",
                 *extra, "--out", out)
    assert result.returncode == 2, result.stderr
    assert message in result.stderr
    assert not out.exists()


def test_sp7_tune_cueing_mpc_refuses_a_bad_base_naming_its_field(tmp_path):
    base = tmp_path / "base.yaml"
    base.write_text("perceived:\n  fx: 1.0\n  wy: -2.0\n")
    out = tmp_path / "mpc.yaml"
    result = sp7("tune", "--preset", "car", "--cueing", "mpc", "--base", base, "--out", out)
    assert result.returncode == 2
    assert "base.yaml:3" in result.stderr and "perceived.wy" in result.stderr
    assert not out.exists()
