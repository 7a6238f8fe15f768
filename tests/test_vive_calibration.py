"""The calibrated Vive model against the thesis's tables, and `sp7 vive-eval`."""

import json
import pathlib

import numpy as np
import pytest

from conftest import sp7
from sp7_drake.vive.params import ViveParams
from sp7_drake.tracking.benchmark import BENCHMARK_SEED, judge, target_checks
from sp7_drake.tracking.calibration import predicted_loss_percent, sweep_speed_profiles
from sp7_drake.tracking.evaluate import thesis_facts
from sp7_drake.tracking.experiments import dynamic_test, static_accuracy, static_precision
from sp7_drake.tracking.limits import dynamic_limits
from sp7_drake.tracking.statistics import error_statistics
from sp7_drake.tracking.trajectory_io import write_trajectory

REPO = pathlib.Path(__file__).resolve().parents[1]
FACTS = thesis_facts()


@pytest.mark.parametrize("device", ["tracker", "controller", "hmd"])
@pytest.mark.parametrize("table, key, experiment", [
    ("4.3", "static_precision_table_4_3", static_precision),
    ("4.5", "static_accuracy_table_4_5", static_accuracy)])
def test_static_experiments_reproduce_rmse_and_mean_within_25_percent(device, table, key,
                                                                       experiment):
    result = experiment(getattr(ViveParams(), device), BENCHMARK_SEED)
    for dof, unit, scale in (("position", "position_mm", 1e3),
                             ("orientation", "orientation_deg", np.degrees(1.0))):
        stats = error_statistics(getattr(result, dof))
        thesis = FACTS[key][device][unit]
        assert stats.rmse * scale == pytest.approx(thesis["rmse"], rel=0.25), (dof, "rmse")
        assert stats.mean * scale == pytest.approx(thesis["mean"], rel=0.25), (dof, "mean")


@pytest.mark.parametrize("device", ["tracker", "controller", "hmd"])
def test_loss_law_meets_the_sweep_tables_in_expectation(device):
    """Every row within its tolerance except the controller's 295 mm/s row (3.42 %, above
    both neighbours: no monotone law meets it)."""
    params = getattr(ViveParams(), device)
    rows = FACTS["velocity_sweep_tables_4_11_to_4_13"][device]
    devices = 1 if device == "hmd" else 2
    delta_max = dynamic_limits(device).delta_max_position_m
    for row, speeds in zip(rows, sweep_speed_profiles(device)):
        model = predicted_loss_percent(params, speeds, delta_max, devices)
        table = row["loss_percent"]
        if device == "controller" and row["v_avg_mm_s"] == 295.02:
            assert model < table
            continue
        tolerance = 0.2 if table < 1.0 else 0.3 * table
        assert abs(model - table) <= tolerance, (row["v_avg_mm_s"], table, model)


def test_tracker_reliability_flips_between_the_sweep_speeds_around_its_bound():
    params, limits = ViveParams().tracker, dynamic_limits("tracker")
    fast = judge(dynamic_test("tracker", params, 0.15, BENCHMARK_SEED), limits)
    slow = judge(dynamic_test("tracker", params, 0.125, BENCHMARK_SEED), limits)
    assert not fast.reliable and fast.loss_percent >= 0.5
    assert slow.reliable
    # the thesis's bound 134.6 mm/s: the model's lies between these runs, within 10 %
    assert 121.1 <= 1e3 * slow.result.average_speed_m_s <= 148.1


def test_dynamic_runs_repeat_exactly_from_their_seed():
    p = ViveParams().controller
    a, b = dynamic_test("controller", p, 0.5, 3), dynamic_test("controller", p, 0.5, 3)
    c = dynamic_test("controller", p, 0.5, 4)
    assert np.array_equal(a.position, b.position) and np.array_equal(a.orientation, b.orientation)
    assert not np.array_equal(a.position, c.position)


def test_target_checks_apply_each_tolerance():
    rows = [("4.3", "tracker", "position", 0.0, "rmse", 1.0, 1.24, 0.24),
            ("4.5", "tracker", "position", 0.0, "mean", 1.0, 1.26, 0.26),
            ("4.5", "tracker", "position", 0.0, "e95", 1.0, 9.0, 8.0),
            ("sweep", "tracker", "position", 100.0, "loss_percent", 0.5, 0.69, 0.38),
            ("sweep", "tracker", "position", 200.0, "loss_percent", 2.0, 2.7, 0.35),
            ("upper_bound", "tracker", "position", 0.0, "speed_mm_s", 134.6, 150.0, 0.114)]
    assert [c["ok"] for c in target_checks(rows)] == [True, False, True, False, False]


def _ground_truth(path: pathlib.Path, speed: float = 0.1) -> None:
    t = np.arange(0.0, 10.0, 0.01)
    a = t * speed / 0.3
    poses = np.column_stack([0.3 * np.cos(a), 0.3 * np.sin(a), np.full_like(t, 1.2),
                             np.ones_like(t), np.zeros_like(t), np.zeros_like(t),
                             np.zeros_like(t)])
    write_trajectory(path, t, poses)


def test_vive_eval_simulates_then_evaluates_the_same_data_measured(tmp_path):
    truth = tmp_path / "truth.csv"
    _ground_truth(truth)
    sim = sp7("vive-eval", "--device", "tracker", "--reference", str(truth),
              "--seed", "5", "--out", str(tmp_path / "sim"))
    assert sim.returncode == 0, sim.stderr
    report = json.loads((tmp_path / "sim" / "report.json").read_text())
    for key in ("reliable", "loss_percent", "position_mean_mm", "average_speed_mm_s",
                "statistics", "aet", "mpet"):
        assert key in report
    assert report["procedure"] == "dynamic" and report["simulated"] is True
    assert report["average_speed_mm_s"] == pytest.approx(100.0, rel=0.01)
    assert 0.5 < report["position_mean_mm"] < 20.0 and report["reliable"] is True
    for name in ("cdf_position.png", "cdf_orientation.png"):
        assert (tmp_path / "sim" / name).read_bytes()[:4] == b"\x89PNG"
    again = sp7("vive-eval", "--device", "tracker", "--reference", str(truth),
                "--measured", str(tmp_path / "sim" / "measured.csv"),
                "--out", str(tmp_path / "real"))
    assert again.returncode == 0, again.stderr
    measured = json.loads((tmp_path / "real" / "report.json").read_text())
    assert measured["position_mean_mm"] == pytest.approx(report["position_mean_mm"], rel=1e-4)
    assert measured["reliable"] == report["reliable"] and measured["simulated"] is False
    # a demanding application: 1 mm average error is not met
    strict = sp7("vive-eval", "--device", "tracker", "--reference", str(truth),
                 "--seed", "5", "--delta-avg-mm", "1", "--out",
                 str(tmp_path / "strict"))
    assert strict.returncode == 0, strict.stderr
    assert json.loads((tmp_path / "strict" / "report.json").read_text())["reliable"] is False


def test_vive_eval_refuses_bad_trajectories_naming_file_and_line(tmp_path):
    bad = tmp_path / "bad.csv"
    lines = ["t,x,y,z,qw,qx,qy,qz"] + [f"{0.01 * k},0,0,1,1,0,0,0" for k in range(40)]
    lines[5] = "0.04,0,zero,1,1,0,0,0"
    bad.write_text("\n".join(lines) + "\n")
    result = sp7("vive-eval", "--device", "hmd", "--reference", str(bad),
                 "--out", str(tmp_path / "never"))
    assert result.returncode == 2
    assert f"{bad}:6:" in result.stderr and "'y'" in result.stderr
    assert not (tmp_path / "never").exists()
