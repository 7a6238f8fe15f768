"""`sp7 replay`: a real controller log through the controller twin, against the real joints."""

import json
import math
import pathlib

import numpy as np
import pytest

from conftest import sp7
from sp7_drake.live.protocol import Q16, ZERO_POSE
from sp7_drake.mechanism.geometry import Sp7Geometry, leg_vectors
from sp7_drake.mechanism.kinematics import inverse_kinematics
from sp7_drake.replay.compare import compare
from sp7_drake.replay.log import ControllerLog, read_controller_log
from sp7_drake.replay.run import replay, targets_kind
from sp7_drake.twin.pipeline import load_pipeline_parts

REPO = pathlib.Path(__file__).resolve().parents[1]
DATA = REPO / "tests" / "data"
START = DATA / "SP7MotionData-20220601183017-start.log"
STOP = DATA / "SP7MotionData-20220601183017-stop.log"


@pytest.fixture(scope="module")
def parts():
    return load_pipeline_parts(REPO / "diagrams" / "sp7_full.yaml")


def _figures(log, run):
    return compare(log.t, run.q, log.q, log.qref, log.qdotref)


def test_the_stop_replays_as_the_real_seat_did(parts):
    """The ramp's end at 5 deg/s, the last target, the rate held 0.5 s: the twin's seat
    within the figures the whole session reaches (RMS <= 0.05 deg, overshoot within 0.2 deg
    of the real 0.99 deg), the cranks within 0.02 deg, the seat at the real 300 deg."""
    log = read_controller_log(STOP)
    run = replay(log, parts)
    assert run.kind == "joint" and run.targets_sent > 100
    figures = _figures(log, run)
    seat = figures["joints"]["seat_yaw"]
    assert seat["rms_deg"] <= 0.05, seat
    (stop,) = figures["stops"]
    assert stop["real_overshoot_deg"] == pytest.approx(0.99, abs=0.02)
    assert abs(stop["twin_overshoot_deg"] - stop["real_overshoot_deg"]) <= 0.2, stop
    assert seat["final_deg"]["twin"] == pytest.approx(299.975, abs=0.01)
    for j in range(6):
        assert figures["joints"][f"crank_{j}"]["rms_deg"] <= 0.02, figures["joints"]
    assert not [e for e in run.events if e.kind in ("clamped", "rejected", "disconnected")]


def test_the_ramp_start_leads_the_reference_as_the_real_seat_does(parts):
    log = read_controller_log(START)
    run = replay(log, parts)
    figures = _figures(log, run)
    (ramp,) = figures["ramps"]
    assert ramp["real_lead_deg"] == pytest.approx(0.39, abs=0.05)
    assert abs(ramp["twin_lead_deg"] - ramp["real_lead_deg"]) <= 0.05, ramp
    assert ramp["twin_start_rate_ratio"] > 1.3        # the start-up rate overshoot
    assert figures["joints"]["seat_yaw"]["rms_deg"] <= 0.05
    assert abs(figures["joints"]["seat_yaw"]["lag_s"]) < 0.02


def _ee_log(tmp_path) -> ControllerLog:
    """A hand-made EE session: the echo holds a pose stepping 20 mm in surge and 3 deg in
    roll; the references are the IK of it (what a controller with this geometry logs)."""
    n = 240
    t = np.arange(n) * 0.0125
    pose = np.tile(np.array(ZERO_POSE), (n, 1))
    pose[t >= 0.5, 0] = 0.02
    pose[t >= 0.5, 3] = math.radians(3.0)
    pose = np.trunc(pose * Q16) / Q16
    joints, _ = inverse_kinematics(leg_vectors(Sp7Geometry()), pose)
    return ControllerLog(str(tmp_path / "ee.log"), 1000.0 + np.round(t * 1000.0), joints,
                         np.zeros((n, 7)), joints, np.zeros((n, 7)), pose, np.zeros((n, 6)),
                         None, np.arange(n) + 2)


def test_an_ee_session_replays_as_ee_targets(tmp_path, parts):
    log = _ee_log(tmp_path)
    assert targets_kind(log) == "ee"
    run = replay(log, parts)
    assert run.kind == "ee" and run.targets_sent == 2
    np.testing.assert_allclose(run.q[-1], log.qref[-1], atol=math.radians(0.02))
    assert targets_kind(read_controller_log(STOP)) == "joint"


def test_the_command_writes_its_files_and_refuses_a_damaged_log(tmp_path):
    out = tmp_path / "replay"
    result = sp7("replay", STOP, "--out", out)
    assert result.returncode == 0, result.stderr
    assert "seat_yaw" in result.stdout and "overshoot real" in result.stdout
    summary = json.loads((out / "summary.json").read_text())
    assert summary["targets"] == "joint" and summary["frames"] == 560
    assert summary["joints"]["seat_yaw"]["rms_deg"] <= 0.05
    assert summary["drives"]["seat"]["law"] == "servo"
    header = (out / "joints.csv").read_text().splitlines()[0].split(",")
    assert header[:2] == ["t", "q1"] and "real_q7" in header and len(header) == 22
    data = np.loadtxt(out / "joints.csv", delimiter=",", skiprows=1)
    assert data.shape == (560, 22) and data[0, 0] == 0.0
    assert (out / "comparison.png").stat().st_size > 50_000

    damaged = tmp_path / "damaged.log"
    lines = STOP.read_text().splitlines()
    lines[40] = lines[40][:100]
    damaged.write_text("\n".join(lines) + "\n")
    out2 = tmp_path / "never"
    result = sp7("replay", damaged, "--out", out2)
    assert result.returncode == 2
    assert f"{damaged}:41: expected 41 or 42 fields" in result.stderr
    assert not out2.exists()
    assert not list(tmp_path.glob(".never*"))


def test_an_mca_pipeline_cannot_be_replayed(tmp_path):
    result = sp7("replay", STOP, "--diagram", REPO / "diagrams" / "sp7_mca_only.yaml",
                 "--out", tmp_path / "o")
    assert result.returncode == 2 and "pipeline: full" in result.stderr
    assert not (tmp_path / "o").exists()
