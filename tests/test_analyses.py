"""Smoke tests of the analyses/ scripts: they run and their figures say what they claim."""

import importlib.util
import pathlib
import sys

import numpy as np

REPO = pathlib.Path(__file__).resolve().parents[1]


def load(name):
    spec = importlib.util.spec_from_file_location(name, REPO / "analyses" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # dataclasses resolve annotations through sys.modules
    spec.loader.exec_module(module)
    return module


def test_filter_response_matches_below_a_tenth_of_nyquist(tmp_path, params):
    module = load("filter_response")
    responses = module.channel_responses(params, points=200)
    assert len(responses) == 8
    for r in responses:
        assert r.max_db_error(0.1 * np.pi * params.sample_rate_hz) < 0.5, r.name
    module.main(["--out", str(tmp_path)])
    assert (tmp_path / "filter_response.png").stat().st_size > 10_000


def test_scenario_workspace_use_stays_inside_the_box(tmp_path):
    module = load("scenario_workspace_use")
    module.main(["--out", str(tmp_path)])
    rows = (tmp_path / "scenario_workspace_use.csv").read_text().splitlines()
    assert rows[0].startswith("input,surge,sway,heave,roll,pitch,yaw")
    assert len(rows) == 1 + 8  # seven scenarios and the X-Plane recording
    for row in rows[1:]:
        values = [float(v) for v in row.split(",")[1:]]
        assert all(0.0 <= v <= 100.0 + 1e-6 for v in values[:6]), row
        assert values[6] <= 3.0 + 1e-9 and values[7] <= 0.3 + 1e-6, row


def test_twin_acceptance_short_run(tmp_path):
    module = load("twin_acceptance")
    module.main(["--out", str(tmp_path), "--seconds", "1.5"])
    rows = (tmp_path / "twin_acceptance.csv").read_text().splitlines()
    assert len(rows) == 1 + 8
    for row in rows[1:]:
        cells = row.split(",")
        assert cells[-1] == "True", row  # tracking and limits met on every input


def test_generated_attacks_on_every_command_never_crash_nor_touch_outputs():
    """Mutated inputs for every command that reads a file or a number: each is accepted or
    rejected with exit 2 and one message, and a rejected run leaves no output behind."""
    counts, crashes = load("attack_cli").run_attacks(5, seed=7)
    assert crashes == []
    assert counts["crash"] == 0 and counts["outputs touched"] == 0
    assert counts["rejected cleanly"] > 20


def test_perceived_cueing_table_covers_every_input_and_channel():
    from sp7_drake.mca.params import ClassicalMcaParams
    from sp7_drake.perception.params import PerceptionParams

    rows = load("perceived_cueing").perceived_table(ClassicalMcaParams(), PerceptionParams())
    assert len(rows) == 8
    for row in rows:
        assert 0.0 <= row["score"] <= 100.0
        assert all(row[f"{c}_nrmse"] >= 0.0 for c in ("fx", "fy", "fz", "wx", "wy", "wz"))
    yaw = next(r for r in rows if r["input"] == "yaw_session")
    assert yaw["wz_r"] > 0.5  # turns are felt as turns


def test_tuning_presets_are_judged_and_comfort_is_the_quietest(tmp_path):
    module = load("tuning_presets")
    module.main(["--out", str(tmp_path)])
    sets, motions, table = module.preset_table()
    assert sets == ["shipped", "xplane", "car", "comfort"] and len(motions) == 8
    assert np.all(np.isfinite(table)) and np.all(table[..., 1] <= 100.0 + 1e-6)
    comfort, car = sets.index("comfort"), sets.index("car")
    assert np.all(table[comfort, :, 1] < table[car, :, 1])  # less of the box on every motion
    assert (tmp_path / "tuning_presets.csv").read_text().startswith("set,motion,")


def test_identify_drives_quick_recovers_the_shipped_seat_loop(tmp_path):
    result = load("identify_drives").main(["--out", str(tmp_path), "--quick"])
    fit = result["servo_fit"]["parameters"]
    assert 1.6 < fit["velocity_feedforward"] < 2.0  # the real axis leads: feed-forward > 1
    assert result["servo_fit"]["rms_deg"] < 0.05
    assert result["shipped_seat"]["rms_deg"] < 0.05
    assert "pid_fit" not in result  # the quick mode skips the slow fits
    assert (tmp_path / "identification.json").stat().st_size > 100
    assert (tmp_path / "identification.png").stat().st_size > 10_000


def test_yaw_overshoot_quick_grows_with_speed_and_the_twin_agrees(tmp_path):
    result = load("yaw_overshoot").main(["--out", str(tmp_path), "--quick",
                                         "--twin-check", "45", "0"])
    ramps = sorted((r for r in result["table"] if r["profile"] == "ramp"),
                   key=lambda r: (r["hold_s"], r["speed_deg_s"]))
    for slower, faster in zip(ramps, ramps[1:]):
        if slower["hold_s"] == faster["hold_s"] and slower["hold_s"] > 0:
            assert faster["overshoot_deg"] > slower["overshoot_deg"]
    check = result["twin_check"]
    assert abs(check["model_deg"] - check["twin_deg"]) < 0.1, check
    assert check["rms_difference_deg"] < 0.1, check
    assert (tmp_path / "yaw_overshoot.csv").read_text().startswith("profile,speed_deg_s")


def test_mpc_cueing_quick_judges_every_cueing_inside_the_box(tmp_path):
    result = load("mpc_cueing").main(["--out", str(tmp_path), "--quick"])
    rows = result["rows"]
    assert {r["cueing"] for r in rows} == {"classical", "autotuned", "mpc", "mpc-preview"}
    assert {r["input"] for r in rows if r["held_out"]} == {"car_flight_mix"}
    for r in rows:
        assert r["outside_box"] == 0, r
        assert r["tilt_rate_deg_s"] <= 3.0 + 1e-6 and r["tilt_acceleration_deg_s2"] <= 0.3 + 1e-6
    means = result["means"]
    assert means["mpc-preview"]["specific_force"] < means["classical"]["specific_force"]
    assert (tmp_path / "mpc_cueing.png").stat().st_size > 10_000
