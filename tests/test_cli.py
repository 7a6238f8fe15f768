"""The `sp7` command, end to end through subprocess (as a user runs it)."""

import csv
import json
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

from sp7_drake.mca.params import neutral_pose
from sp7_drake.mca.report import REFERENCE_COLUMNS
from conftest import sp7

REPO = pathlib.Path(__file__).resolve().parents[1]
XPLANE = REPO / "examples" / "xplane_flight.csv"




def test_mca_on_a_scenario_writes_every_output(tmp_path):
    out = tmp_path / "run"
    result = sp7("mca", "--scenario", "braking", "--out", out)
    assert result.returncode == 0, result.stderr
    with open(out / "reference.csv") as f:
        rows = list(csv.reader(f))
    assert tuple(rows[0]) == REFERENCE_COLUMNS
    data = np.array(rows[1:], dtype=float)
    summary = json.loads((out / "summary.json").read_text())
    assert data.shape == (summary["samples"], 15)
    np.testing.assert_allclose(np.diff(data[:, 0]), 1 / 125.0, rtol=1e-6)
    assert summary["inside_workspace"] is True
    assert summary["verdicts"] == {"reference_inside_workspace": True,
                                   "tilt_within_thresholds": True}
    assert summary["limits_respected"] is True
    assert "limits respected" in result.stdout
    assert set(summary["peak_workspace_use_percent"]) == {"surge", "sway", "heave", "roll",
                                                          "pitch", "yaw"}
    assert 0.0 < summary["peak_workspace_use_percent"]["surge"] <= 100.0
    for name in ("input_vs_reference.png", "tilt.png", "workspace_use.png"):
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no staging left


def test_mca_on_the_xplane_recording_reports_its_gaps(tmp_path):
    result = sp7("mca", XPLANE, "--format", "xplane-sp7", "--out", tmp_path / "x")
    assert result.returncode == 0, result.stderr
    gaps = json.loads((tmp_path / "x" / "summary.json").read_text())["input_gaps"]
    assert gaps["count"] == 3 and gaps["longest_s"] == pytest.approx(1.338066, abs=1e-6)
    assert gaps["gaps"][0] == [65.902931, 1.338066]
    assert result.stderr.count("input gap") == 1  # one line, however many gaps


def test_bad_input_exits_2_names_file_and_line_and_writes_nothing(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("t,ax,ay,az,wx,wy,wz\n0,0,0,0,0,0,0\n0.01,0,abc,0,0,0,0\n")
    out = tmp_path / "out"
    result = sp7("mca", bad, "--out", out)
    assert result.returncode == 2
    assert f"{bad}:3:" in result.stderr and "'ay'" in result.stderr
    assert not out.exists()
    assert list(tmp_path.iterdir()) == [bad]


def test_bad_parameter_file_exits_2_naming_the_field(tmp_path):
    params = tmp_path / "p.yaml"
    params.write_text("tilt:\n  roll:\n    rate_limit_deg_s: -3\n")
    result = sp7("mca", "--scenario", "braking", "--params", params, "--out", tmp_path / "o")
    assert result.returncode == 2
    assert "p.yaml:3: field 'tilt.roll.rate_limit_deg_s'" in result.stderr
    assert not (tmp_path / "o").exists()


def test_unknown_scenario_exits_2(tmp_path):
    result = sp7("mca", "--scenario", "nope", "--out", tmp_path / "o")
    assert result.returncode == 2 and "tunnel_pitch" in result.stderr


def test_scenarios_lists_every_builtin():
    result = sp7("scenarios")
    assert result.returncode == 0
    names = [line.split()[0] for line in result.stdout.splitlines()]
    assert names == ["tunnel_pitch", "takeoff", "braking", "lane_change", "roll_session",
                     "yaw_session", "sine_sweep"]


@pytest.mark.parametrize("args", [["--help"], ["mca", "--help"], ["scenarios", "--help"]])
def test_help_explains_with_units(args):
    result = sp7(*args)
    assert result.returncode == 0
    if args[0] == "mca":
        for word in ("m/s^2", "rad/s", "reference.csv", "summary.json", "--params"):
            assert word in result.stdout


def test_tail_appends_rest_and_the_platform_washes_out(tmp_path):
    result = sp7("mca", "--scenario", "lane_change", "--tail", "30", "--out", tmp_path / "o")
    assert result.returncode == 0, result.stderr
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert summary["duration_s"] == pytest.approx(8.0 + 30.0, abs=0.01)
    last = np.loadtxt(tmp_path / "o" / "reference.csv", delimiter=",", skiprows=1)[-1]
    np.testing.assert_allclose(last[1:4], neutral_pose()[:3], atol=1e-3)
    assert np.all(np.abs(last[4:7]) < np.radians(0.05))


@pytest.mark.parametrize("case", ["tail-inf", "out-is-file", "out-parent-is-file",
                                  "xplane-overflow", "span-too-long", "max-gap-zero"])
def test_unusable_arguments_exit_2_without_traceback_or_output(tmp_path, case):
    (tmp_path / "afile").write_text("x")
    native = tmp_path / "long.csv"
    native.write_text("t,ax,ay,az,wx,wy,wz\n0,0,0,0,0,0,0\n1e300,0,0,0,0,0,0\n")
    xplane = tmp_path / "xp.csv"
    xplane.write_text("t_s,ax,ay,az,vroll,vpitch,vyaw\n0,0,0,0,0,0,0\n1,1e308,0,0,0,0,0\n"
                      "2,0,0,0,0,0,0\n")
    out = tmp_path / "o"
    args, expect = {
        "tail-inf": (["--scenario", "braking", "--tail", "inf", "--out", out], "--tail"),
        "out-is-file": (["--scenario", "braking", "--out", tmp_path / "afile"], "not a folder"),
        "out-parent-is-file": (["--scenario", "braking", "--out", tmp_path / "afile" / "x"],
                               "not a folder"),
        "xplane-overflow": ([xplane, "--format", "xplane-sp7", "--out", out], f"{xplane}:3:"),
        "span-too-long": ([native, "--out", out], f"{native}: spans"),
        "max-gap-zero": ([native, "--max-gap", "0", "--out", out], "--max-gap"),
    }[case]
    before = sorted(p.name for p in tmp_path.iterdir())
    result = sp7("mca", *args)
    assert result.returncode == 2, result.stderr
    assert expect in result.stderr and "Traceback" not in result.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == before


def test_ik_then_fk_round_trips_and_an_unreachable_pose_names_line_and_leg(tmp_path):
    poses = tmp_path / "poses.csv"
    poses.write_text(f"t,x,y,z,roll,pitch,yaw\n0,0,0,{neutral_pose()[2]},0,0,0\n"
                     "0.1,0.02,-0.01,0.43,0.05,-0.08,1.0\n")
    assert sp7("ik", poses, "--out", tmp_path / "j.csv").returncode == 0
    assert sp7("fk", tmp_path / "j.csv", "--out", tmp_path / "p.csv").returncode == 0
    header = (tmp_path / "j.csv").read_text().splitlines()[0]
    assert header == "t,crank_0,crank_1,crank_2,crank_3,crank_4,crank_5,seat_yaw"
    back = np.loadtxt(tmp_path / "p.csv", delimiter=",", skiprows=1)
    np.testing.assert_allclose(back, np.loadtxt(poses, delimiter=",", skiprows=1), atol=1e-9)
    bad = tmp_path / "bad.csv"
    bad.write_text(poses.read_text() + "0.2,0,0,0.9,0,0,0\n")
    result = sp7("ik", bad, "--out", tmp_path / "never.csv")
    assert result.returncode == 2
    assert f"{bad}:4: pose not reachable: leg 0" in result.stderr
    assert not (tmp_path / "never.csv").exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


def test_fk_of_impossible_angles_exits_2_naming_the_line(tmp_path):
    joints = tmp_path / "j.csv"
    joints.write_text("t,crank_0,crank_1,crank_2,crank_3,crank_4,crank_5,seat_yaw\n"
                      "0,0,0,0,0,0,0,0\n0.1,1.5,-1.5,1.5,-1.5,1.5,-1.5,0\n")
    result = sp7("fk", joints, "--out", tmp_path / "p.csv")
    assert result.returncode == 2 and f"{joints}:3:" in result.stderr
    assert not (tmp_path / "p.csv").exists()


def test_workspace_check_through_the_command(tmp_path):
    result = sp7("workspace", "--check", "--out", tmp_path / "ws")
    assert result.returncode == 0, result.stderr
    assert "certificate proved" in result.stdout
    report = json.loads((tmp_path / "ws" / "workspace.json").read_text())
    assert report["ok"] is True and report["certificate"]["proved"] is True
    assert report["samples"]["out_of_reach"] == 0 and report["paths"]["ok"] is True
    for name in ("envelope.png", "margins.png"):
        assert (tmp_path / "ws" / name).stat().st_size > 10_000


def _imu_log(path: pathlib.Path, rate_hz: float = 100.0, seconds: float = 6.0) -> pathlib.Path:
    """A phone-style log: time in ms, specific force in g (gravity on z), rates in deg/s,
    an extra column; a 0.3 g surge pulse from 2 to 3 s."""
    rows = ["Time_ms,Acc_X,Acc_Y,Acc_Z,Gyro_X,Gyro_Y,Gyro_Z,Battery"]
    for k in range(int(seconds * rate_hz)):
        t = k / rate_hz
        rows.append(f"{1000 * t:.3f},{0.3 if 2 <= t < 3 else 0},0,1,0,0,{2 if t > 4 else 0},87")
    path.write_text("\n".join(rows) + "\n")
    return path


def test_mca_reads_a_mapped_recording_with_units(tmp_path):
    log = _imu_log(tmp_path / "imu.csv")
    result = sp7("mca", log, "--columns", "t=Time_ms,fx=Acc_X,fy=Acc_Y,fz=Acc_Z,wx=Gyro_X,"
                 "wy=Gyro_Y,wz=Gyro_Z", "--units", "time=ms,acceleration=g,rate=deg/s",
                 "--out", tmp_path / "o")
    assert result.returncode == 0, result.stderr
    assert "warning" not in result.stderr
    # the same motion written natively: s, m/s^2 without gravity, rad/s
    native = tmp_path / "native.csv"
    rows = ["t,ax,ay,az,wx,wy,wz"]
    for k in range(600):
        t = k / 100.0
        rows.append(f"{t!r},{0.3 * 9.80665 if 2 <= t < 3 else 0},0,0,0,0,"
                    f"{np.radians(2.0) if t > 4 else 0}")
    native.write_text("\n".join(rows) + "\n")
    assert sp7("mca", native, "--out", tmp_path / "n").returncode == 0
    ours = np.loadtxt(tmp_path / "o" / "reference.csv", delimiter=",", skiprows=1)
    theirs = np.loadtxt(tmp_path / "n" / "reference.csv", delimiter=",", skiprows=1)
    assert ours[:, 1].max() > 0.01     # the surge pulse moved the platform forward
    np.testing.assert_allclose(ours, theirs, rtol=1e-6, atol=1e-9)


def test_mapping_in_a_yaml_file_and_its_errors_name_the_line(tmp_path):
    log = _imu_log(tmp_path / "imu.csv")
    mapping = tmp_path / "map.yaml"
    mapping.write_text("columns:\n  t: Time_ms\n  fx: Acc_X\n  fy: Acc_Y\n  fz: Acc_Z\n"
                       "  wx: Gyro_X\n  wy: Gyro_Y\n  wz: Gyro_Z\nunits:\n  time: ms\n"
                       "  acceleration: g\n  rate: deg/s\n")
    assert sp7("mca", log, "--columns", mapping, "--out", tmp_path / "o").returncode == 0
    assert sp7("mca", log, "--columns", "t=Time_ms,fx=Acc_X,fy=Acc_Y,fz=Acc_Z,wx=Gyro_X,"
               "wy=Gyro_Y,wz=Gyro_Z", "--units", "time=ms,acceleration=g,rate=deg/s",
               "--out", tmp_path / "c").returncode == 0
    assert (tmp_path / "o" / "reference.csv").read_text() == \
        (tmp_path / "c" / "reference.csv").read_text()
    units_on_top = sp7("mca", log, "--columns", mapping, "--units", "time=ms", "--out",
                       tmp_path / "u")  # --units replaces only the units it names
    assert units_on_top.returncode == 0, units_on_top.stderr
    assert (tmp_path / "u" / "reference.csv").read_text() == \
        (tmp_path / "o" / "reference.csv").read_text()
    mapping.write_text("columns:\n  t: Time_ms\nunits:\n  time: hours\n")
    bad = sp7("mca", log, "--columns", mapping, "--out", tmp_path / "p")
    assert bad.returncode == 2 and "map.yaml:4: field 'units.time'" in bad.stderr
    assert not (tmp_path / "p").exists()


@pytest.mark.parametrize("argv, expect", [
    (["--columns", "t=Time_ms,fx=Acc_X"], "all three"),
    (["--columns", "t=Time_ms,fx=Acc_X,fy=Acc_Y,fz=Nope,wx=Gyro_X,wy=Gyro_Y,wz=Gyro_Z"],
     "missing column(s) 'Nope'"),
    (["--format", "native", "--units", "time=ms"], "--format native knows its own columns"),
    (["--format", "csv"], "needs --columns"),
    (["--mount", "sideways", "--columns", "t=Time_ms,fx=Acc_X,fy=Acc_Y,fz=Acc_Z,wx=Gyro_X,"
      "wy=Gyro_Y,wz=Gyro_Z"], "--mount"),
    (["--start", "10", "--end", "5"], "--end"),
])
def test_unusable_reading_options_exit_2(tmp_path, argv, expect):
    log = _imu_log(tmp_path / "imu.csv")
    result = sp7("mca", log, *argv, "--out", tmp_path / "o")
    assert result.returncode == 2 and expect in result.stderr, result.stderr
    assert "Traceback" not in result.stderr and not (tmp_path / "o").exists()


def test_a_10_hz_log_gives_no_gap_lines_and_a_low_rate_warning(tmp_path):
    log = _imu_log(tmp_path / "imu.csv", rate_hz=10.0, seconds=30.0)
    result = sp7("mca", log, "--columns", "t=Time_ms,fx=Acc_X,fy=Acc_Y,fz=Acc_Z,wx=Gyro_X,"
                 "wy=Gyro_Y,wz=Gyro_Z", "--units", "time=ms,acceleration=g,rate=deg/s",
                 "--out", tmp_path / "o")
    assert result.returncode == 0, result.stderr
    assert "input gap" not in result.stderr and result.stderr.count("below the 20 Hz") == 1
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert summary["input_gaps"]["count"] == 0


def test_simulate_speaks_like_mca_on_the_mca_pipeline(tmp_path):
    """A motion file as the argument, an excerpt, a tail, --duration equal to its length."""
    log = _imu_log(tmp_path / "imu.csv")
    mapping = ["--columns", "t=Time_ms,fx=Acc_X,fy=Acc_Y,fz=Acc_Z,wx=Gyro_X,wy=Gyro_Y,"
               "wz=Gyro_Z", "--units", "time=ms,acceleration=g,rate=deg/s"]
    mca_only = REPO / "diagrams" / "sp7_mca_only.yaml"
    result = sp7("simulate", mca_only, log, *mapping, "--start", "1", "--end", "4",
                 "--tail", "2", "--duration", "5", "--out", tmp_path / "s")
    assert result.returncode == 0, result.stderr
    summary = json.loads((tmp_path / "s" / "summary.json").read_text())
    assert summary["duration_s"] == pytest.approx(5.0, abs=0.01)
    assert summary["input_gaps"]["count"] == 0
    t = np.loadtxt(tmp_path / "s" / "reference.csv", delimiter=",", skiprows=1)[:, 0]
    assert t[0] == pytest.approx(1.0) and t[-1] == pytest.approx(6.0 - 1 / 125, abs=1e-6)
    same = sp7("mca", log, *mapping, "--start", "1", "--end", "4", "--tail", "2",
               "--out", tmp_path / "m")
    assert same.returncode == 0, same.stderr
    ours = (tmp_path / "s" / "reference.csv").read_text().splitlines()
    theirs = (tmp_path / "m" / "reference.csv").read_text().splitlines()
    assert ours == theirs[:len(ours)]
    too_long = sp7("simulate", mca_only, log, *mapping, "--duration", "7", "--out",
                   tmp_path / "n")
    assert too_long.returncode == 2 and "--duration" in too_long.stderr


def test_html_replay_alone_prints_no_live_view(tmp_path):
    html = tmp_path / "replay.html"
    result = sp7("simulate", "--scenario", "braking", "--duration", "0.5", "--html", html,
                 "--out", tmp_path / "run")
    assert result.returncode == 0, result.stderr
    assert "http" not in result.stdout + result.stderr and "Meshcat" not in result.stderr
    assert html.stat().st_size > 100_000


def test_epoch_milliseconds_give_a_readable_time_column(tmp_path):
    log = tmp_path / "epoch.csv"
    rows = ["Time_ms,Acc_X,Acc_Y,Acc_Z,Gyro_X,Gyro_Y,Gyro_Z"]
    rows += [f"{1.7e12 + 10 * k:.0f},0,0,1,0,0,0" for k in range(300)]
    log.write_text("\n".join(rows) + "\n")
    result = sp7("mca", log, "--columns", "t=Time_ms,fx=Acc_X,fy=Acc_Y,fz=Acc_Z,wx=Gyro_X,"
                 "wy=Gyro_Y,wz=Gyro_Z", "--units", "time=ms,acceleration=g", "--out",
                 tmp_path / "o")
    assert result.returncode == 0, result.stderr
    assert result.stderr.count("epoch time") == 1
    t = np.loadtxt(tmp_path / "o" / "reference.csv", delimiter=",", skiprows=1)[:, 0]
    np.testing.assert_allclose(np.diff(t), 1 / 125.0, atol=1e-6)
    assert t[0] == 0.0


@pytest.mark.parametrize("argv, expect", [
    (["simulate", "--scenario", "braking", "--duration", "0.001"], "at least 4 MCA samples"),
    (["diagram", "--depth", "-5"], "--depth must lie in [0, 100]"),
    (["diagram", "--depth", "1000000000000"], "--depth must lie in [0, 100]"),
    (["vive-eval", "--device", "tracker", "--reference", "none.csv", "--seed",
      "9223372036854775808"], "--seed must lie in [0, 2^63)"),
])
def test_out_of_range_arguments_exit_2_before_any_work(tmp_path, capsys, argv, expect):
    from sp7_drake.cli import main

    out = tmp_path / ("x.dot" if argv[0] == "diagram" else "o")
    assert main([*argv, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert expect in err and "Traceback" not in err
    assert not out.exists()


def test_a_measured_sample_outside_the_ground_truth_names_its_physical_line(tmp_path, capsys):
    from sp7_drake.cli import main

    def trajectory(path, times, blank_every=0):
        rows = ["t,x,y,z,qw,qx,qy,qz"]
        for k, t in enumerate(times):
            if blank_every and k % blank_every == 0:
                rows.append("")
            rows.append(f"{t!r},0.1,0.2,0.3,1,0,0,0")
        path.write_text("\n".join(rows) + "\n")
        return path

    truth = trajectory(tmp_path / "truth.csv", [0.1 * k for k in range(40)])
    measured = trajectory(tmp_path / "m.csv", [0.1 * k for k in range(39)] + [50.0],
                          blank_every=2)
    code = main(["vive-eval", "--device", "tracker", "--reference", str(truth),
                 "--measured", str(measured), "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err
    lines = measured.read_text().splitlines()
    assert code == 2 and f"m.csv:{lines.index('50.0,0.1,0.2,0.3,1,0,0,0') + 1}:" in err, err
    assert "np.float64" not in err and "t = 50.0 s" in err


@pytest.mark.parametrize("case, expect", [
    ("24h-in-52-bytes", "at most 14400 s (4 h)"),
    ("rate-1e7", "field 'sample_rate_hz': must lie in [10, 2000] Hz"),
    ("tail-1e9", "field 'tail_s': must lie in [0, 300] s"),
    ("trajectory-1e7-s", "at most 14400 s (4 h) can be evaluated"),
])
def test_resource_bombs_are_refused_naming_the_limit(tmp_path, capsys, case, expect):
    from sp7_drake.cli import main

    bomb = tmp_path / "bomb"
    if case == "24h-in-52-bytes":
        bomb.write_text("t,ax,ay,az,wx,wy,wz\n0,0,0,0,0,0,0\n86400,0,0,0,0,0,0\n")
        argv = ["mca", str(bomb)]
    elif case == "rate-1e7":
        bomb.write_text("sample_rate_hz: 1e7\n")
        argv = ["mca", "--scenario", "braking", "--params", str(bomb)]
    elif case == "tail-1e9":
        bomb.write_text("pipeline: mca\ntail_s: 1e9\n")
        argv = ["simulate", str(bomb.rename(tmp_path / "bomb.yaml"))]
    else:
        rows = ["t,x,y,z,qw,qx,qy,qz"] + [f"{1e7 * k / 39},0,0,0,1,0,0,0" for k in range(40)]
        bomb.write_text("\n".join(rows) + "\n")
        argv = ["vive-eval", "--device", "tracker", "--reference", str(bomb)]
    out = tmp_path / "o"
    assert main([*argv, "--out", str(out)]) == 2
    assert expect in capsys.readouterr().err
    assert not out.exists()


def test_out_folders_are_replaced_whole_by_their_own_command_only(tmp_path, capsys):
    from sp7_drake.cli import main

    out = tmp_path / "run"
    assert main(["mca", "--scenario", "braking", "--out", str(out)]) == 0
    (out / "stale.txt").write_text("from an earlier run")
    assert main(["mca", "--scenario", "braking", "--out", str(out)]) == 0
    assert not (out / "stale.txt").exists()  # the same command's folder is replaced whole
    before = sorted(p.name for p in out.iterdir())
    assert main(["simulate", str(REPO / "diagrams" / "sp7_mca_only.yaml"), "--out",
                 str(out)]) == 2
    assert "written by `sp7 mca`" in capsys.readouterr().err
    assert sorted(p.name for p in out.iterdir()) == before
    foreign = tmp_path / "mine"
    foreign.mkdir()
    (foreign / "summary.json").mkdir()  # a folder where a file is to go
    assert main(["mca", "--scenario", "braking", "--out", str(foreign)]) == 2
    assert main(["mca", "--scenario", "braking", "--out", str(foreign), "--force"]) == 0
    assert (foreign / "summary.json").is_file()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


def test_a_bad_html_destination_is_refused_before_the_run(tmp_path, capsys):
    from sp7_drake.cli import main

    (tmp_path / "afile").write_text("x")
    for html in (tmp_path, tmp_path / "afile" / "replay.html"):
        assert main(["simulate", "--scenario", "braking", "--html", str(html), "--out",
                     str(tmp_path / "o")]) == 2
        assert "--html" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_sigterm_leaves_no_staging_folder_and_no_output(tmp_path):
    import signal
    import time

    out = tmp_path / "run"
    process = subprocess.Popen([sys.executable, "-m", "sp7_drake.cli", "simulate",
                                "--scenario", "sine_sweep", "--out", str(out)],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               env={**os.environ, "MPLBACKEND": "Agg"})
    try:
        time.sleep(8.0)  # imports done, the simulation running (it needs minutes)
        process.send_signal(signal.SIGTERM)
        process.communicate(timeout=60)
    finally:
        process.kill()
        process.wait(timeout=30)
    assert process.returncode != 0
    assert not out.exists() and not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


def test_ik_output_with_epoch_times_is_accepted_by_fk(tmp_path):
    poses = tmp_path / "poses.csv"
    rows = ["t,x,y,z,roll,pitch,yaw"] + [
        f"{1.7e9 + 0.001 * k!r},0.01,0,{neutral_pose()[2]},0.02,0,{0.001 * k}" for k in range(50)]
    poses.write_text("\n".join(rows) + "\n")
    assert sp7("ik", poses, "--out", tmp_path / "j.csv").returncode == 0
    back = sp7("fk", tmp_path / "j.csv", "--out", tmp_path / "p.csv")
    assert back.returncode == 0, back.stderr
    ours = np.loadtxt(tmp_path / "p.csv", delimiter=",", skiprows=1)
    np.testing.assert_array_equal(ours[:, 0], np.loadtxt(poses, delimiter=",", skiprows=1)[:, 0])


def test_tilt_limits_hold_in_the_csv_at_1_khz(tmp_path):
    params = tmp_path / "fast.yaml"
    params.write_text("sample_rate_hz: 1000\n")
    result = sp7("mca", "--scenario", "braking", "--params", params, "--out", tmp_path / "o")
    assert result.returncode == 0, result.stderr
    tilt = np.loadtxt(tmp_path / "o" / "reference.csv", delimiter=",", skiprows=1)[:, 13:15]
    dt = 1e-3
    rate = np.diff(np.vstack([np.zeros((1, 2)), tilt]), axis=0) / dt
    acceleration = np.diff(np.vstack([np.zeros((1, 2)), rate]), axis=0) / dt
    assert np.degrees(np.abs(acceleration)).max() <= 0.3 * (1 + 1e-6)
    assert np.degrees(np.abs(rate)).max() <= 3.0 * (1 + 1e-9)
    assert np.degrees(np.abs(acceleration)).max() > 0.29  # the limiter was at work


def test_the_reference_verdicts_catch_a_tilt_beyond_its_threshold():
    from sp7_drake.mca.summary import reference_verdicts

    figures = {"inside_workspace": True,
               "peak_tilt_rate_deg_s": {"roll": 2.0, "pitch": 3.2},
               "tilt_rate_limit_deg_s": {"roll": 3.0, "pitch": 3.0},
               "peak_tilt_acceleration_deg_s2": {"roll": 0.1, "pitch": 0.1},
               "tilt_acceleration_limit_deg_s2": {"roll": 0.3, "pitch": 0.3}}
    assert reference_verdicts(figures) == {"reference_inside_workspace": True,
                                           "tilt_within_thresholds": False}
    figures["peak_tilt_rate_deg_s"]["pitch"] = 2.9
    figures["inside_workspace"] = False
    assert reference_verdicts(figures) == {"reference_inside_workspace": False,
                                           "tilt_within_thresholds": True}


def test_a_file_out_refuses_its_own_input_and_an_existing_file_without_force(tmp_path):
    poses = tmp_path / "poses.csv"
    poses.write_text("t,x,y,z,roll,pitch,yaw\n0,0,0,0.401,0,0,0\n0.1,0.01,0,0.401,0,0,0\n")
    before = poses.read_text()
    same = sp7("ik", poses, "--out", poses)
    assert same.returncode == 2 and "is this command's input" in same.stderr
    assert poses.read_text() == before
    joints = tmp_path / "joints.csv"
    joints.write_text("keep me")
    kept = sp7("ik", poses, "--out", joints)
    assert kept.returncode == 2 and "exists; give --force" in kept.stderr
    assert joints.read_text() == "keep me"
    replaced = sp7("ik", poses, "--out", joints, "--force")
    assert replaced.returncode == 0, replaced.stderr
    assert joints.read_text().startswith("t,crank_0")
    forced_onto_input = sp7("ik", poses, "--out", poses, "--force")
    assert forced_onto_input.returncode == 2 and poses.read_text() == before


def test_every_option_of_every_command_says_what_it_is():
    import argparse

    from sp7_drake.cli.main import build_parser
    from sp7_drake.cli.motion_input import FORMAT_HELP

    parser = build_parser()
    commands = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    silent, dangling = [], []
    for name, command in commands.choices.items():
        for action in command._actions:
            if isinstance(action, argparse._HelpAction):
                continue
            label = f"sp7 {name} {'/'.join(action.option_strings) or action.dest}"
            if not action.help:
                silent.append(label)
            elif "see below" in action.help and FORMAT_HELP not in (command.epilog or ""):
                dangling.append(label)
    assert silent == [] and dangling == []


def test_mca_takes_its_motion_file_as_input_too(tmp_path):
    result = sp7("mca", "--input", REPO / "examples" / "xplane_flight.csv",
                 "--format", "xplane-sp7", "--end", "72", "--out", tmp_path / "run")
    assert result.returncode == 0, result.stderr
    both = sp7("mca", "a.csv", "--input", "b.csv", "--out", tmp_path / "other")
    assert both.returncode == 2 and not (tmp_path / "other").exists()


def test_mca_and_simulate_keep_the_input_files_own_time(tmp_path):
    """One time convention: after --start both write the file's time stamps."""
    recording = REPO / "examples" / "xplane_flight.csv"
    first = {}
    for command in ("mca", "simulate"):
        out = tmp_path / command
        result = sp7(command, recording, "--format", "xplane-sp7", "--start", "70", "--end",
                     "72", "--out", out)
        assert result.returncode == 0, result.stderr
        t = np.loadtxt(out / "reference.csv", delimiter=",", skiprows=1, usecols=0)
        first[command] = (t[0], t[-1])
    assert 70.0 <= first["mca"][0] < 70.02 and 70.0 <= first["simulate"][0] < 70.02
    assert abs(first["mca"][1] - first["simulate"][1]) < 0.02
