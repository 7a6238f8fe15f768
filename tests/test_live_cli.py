"""Bad arguments to the live commands: exit 2 naming the argument, nothing written."""

import json
import socket

import pytest

from conftest import sp7
from live_processes import free_ports


@pytest.mark.parametrize("args, named", [
    (["serve-twin", "--bind", "localhost"], "--bind"),
    (["serve-twin", "--bind", "127.0.0.1:99999"], "--bind"),
    (["serve-twin", "--bind", "300.1.1.1:18004"], "--bind"),
    (["serve-twin", "--duration", "0"], "--duration"),
    (["serve-twin", "--duration", "nan"], "--duration"),
    (["serve-twin", "--watchdog", "-1"], "--watchdog"),
    (["serve-twin", "--time-step", "0.1"], "--time-step"),
    (["cue", "--listen", "127.0.0.1:5000", "--control", "127.0.0.1:5000"], "--control"),
    (["cue", "--controller", "127.0.0.1"], "--controller"),
    (["cue", "--input-timeout", "0"], "--input-timeout"),
    (["cue", "--grace", "-1"], "--grace"),
    (["cue", "--rate", "61"], "--rate"),
])
def test_bad_arguments_are_refused_before_anything_runs(tmp_path, args, named):
    result = sp7(*args, "--out", tmp_path / "out", timeout=120)
    assert result.returncode == 2, result.stderr
    assert named in result.stderr and "Traceback" not in result.stderr
    assert not (tmp_path / "out").exists()
    assert not list(tmp_path.iterdir())


def test_a_port_in_use_is_refused_and_nothing_is_written(tmp_path):
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as taken:
        taken.bind(("127.0.0.1", 0))
        port = taken.getsockname()[1]
        result = sp7("serve-twin", "--bind", f"127.0.0.1:{port}", "--duration", "1",
                     "--out", tmp_path / "out", timeout=300)
        # its other ports free ones: the defaults may be another test's (README's blocks)
        listen, controller = free_ports(2)
        cue = sp7("cue", "--control", f"127.0.0.1:{port}", "--listen", f"127.0.0.1:{listen}",
                  "--controller", f"127.0.0.1:{controller}", "--duration", "1", "--out",
                  tmp_path / "cue", timeout=300)
    assert result.returncode == 2 and "cannot listen there" in result.stderr
    assert cue.returncode == 2 and "--control" in cue.stderr
    assert not list(tmp_path.iterdir())


def test_the_plant_step_can_be_chosen(tmp_path):
    result = sp7("serve-twin", "--bind", "127.0.0.1:0", "--time-step", "0.001", "--duration",
                 "0.5", "--out", tmp_path / "out", timeout=300)
    assert result.returncode == 0, result.stderr
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["plant_step_s"] == 0.001
    # how many steps fit in 0.5 s of wall clock is the machine's business; their accounting not
    deadline = summary["deadline"]
    assert 0 < deadline["steps"] and 0 <= deadline["late_steps"] <= deadline["steps"]
    assert deadline["kept_time"] == (deadline["late_share"] <= 0.01)


def test_a_file_given_as_out_is_refused(tmp_path):
    (tmp_path / "file").write_text("x")
    result = sp7("serve-twin", "--duration", "1", "--out", tmp_path / "file", timeout=120)
    assert result.returncode == 2 and "--out" in result.stderr
    assert (tmp_path / "file").read_text() == "x"


def test_realtime_priority_is_taken_or_refused_with_the_reason(tmp_path):
    result = sp7("serve-twin", "--bind", "127.0.0.1:0", "--realtime", "--duration", "0.3",
                 "--out", tmp_path / "out", timeout=300)
    if result.returncode == 0:    # allowed here (root or CAP_SYS_NICE)
        summary = json.loads((tmp_path / "out" / "summary.json").read_text())
        assert summary["scheduling"] == "SCHED_FIFO 10"
    else:
        assert result.returncode == 2 and "--realtime" in result.stderr
        assert not list(tmp_path.iterdir())


def test_a_motion_file_given_as_the_diagram_is_refused_saying_so(tmp_path):
    motion = tmp_path / "motion.csv"
    motion.write_text("t,ax,ay,az,wx,wy,wz\n0,0,0,0,0,0,0\n")
    result = sp7("serve-twin", str(motion), "--duration", "1", "--out", tmp_path / "out",
                 timeout=120)
    assert result.returncode == 2 and "motion.csv" in result.stderr, result.stderr
    assert "Traceback" not in result.stderr and not (tmp_path / "out").exists()
