"""End to end on loopback: a plugin emulator -> `sp7 cue` -> `sp7 serve-twin`, against the
offline twin on the same input; the session as the protocol says; input loss washes out."""

import math
import time

import numpy as np
import pytest

from live_processes import (LOOPBACK, control, csv_rows, free_ports, sp7_process, stop,
                            summary, udp_socket, wait_for_controller, wait_for_motion_data)
from sp7_drake.live.compare import agreement, ideal_mca_input
from sp7_drake.live.emulator import plugin_datagrams, send_paced
from sp7_drake.mca.params import box_bounds, neutral_pose
from sp7_drake.motion.scenarios import make_scenario
from sp7_drake.twin.pipeline import load_pipeline_parts
from sp7_drake.twin.simulate import simulate_twin

PARTS = load_pipeline_parts()
FS = PARTS.mca.sample_rate_hz
TAIL_S = 8.0


@pytest.fixture(scope="module")
def loopback_run(tmp_path_factory):
    """One live run of the braking scenario (8 s at 60 Hz), then input loss."""
    out = tmp_path_factory.mktemp("live")
    controller, listen, ctl = free_ports(3)
    motion = make_scenario("braking", FS).values
    datagrams = plugin_datagrams(motion, FS)
    with sp7_process("serve-twin", "--bind", f"{LOOPBACK}:{controller}", "--duration", "300",
                     "--out", out / "server") as server:
        wait_for_controller(controller)
        with sp7_process("cue", "--listen", f"{LOOPBACK}:{listen}", "--control",
                         f"{LOOPBACK}:{ctl}", "--controller", f"{LOOPBACK}:{controller}",
                         "--duration", "300", "--out", out / "cue") as cue:
            wait_for_motion_data(ctl)
            with udp_socket(60.0) as operator:
                operator.sendto(b"STAT", (LOOPBACK, ctl))   # the manager now answers here
                assert operator.recvfrom(256)[0].startswith(b"msgReceived")
                sent = send_paced(datagrams, (LOOPBACK, listen))
                # The input stops: the manager washes out and says when the session ended.
                assert operator.recvfrom(256)[0] == b"ENDSESSION"
            assert control(ctl, b"QUIT") == b"OK"
            cue_code, cue_err = stop(cue, signal_it=False)   # QUIT ends it
        server_code, server_err = stop(server)
    assert cue_code == 0, cue_err
    assert server_code == 0, server_err
    return out, datagrams, sent, server_err


def kept_time(out) -> bool:
    """Whether both programs ran in real time: the twin's own verdict and the manager's
    late ticks (at most 1 %, the same rule). A busy machine can make either fail; then what
    is judged is that the twin said so, not how closely it followed."""
    cue = summary(out / "cue")
    return summary(out / "server")["deadline"]["kept_time"] and cue["late_tick_share"] <= 0.01


def test_the_live_platform_follows_the_offline_twin_or_says_it_could_not(loopback_run):
    out, datagrams, sent, server_err = loopback_run
    if not kept_time(out):
        if not summary(out / "server")["deadline"]["kept_time"]:
            assert "not keeping real time" in server_err, server_err[-2000:]
        return
    offline = simulate_twin(ideal_mca_input(datagrams, FS, TAIL_S), PARTS.commanded_mca,
                            PARTS.geometry, PARTS.actuators, PARTS.plant_options,
                            log_rate_hz=125.0, sensors=PARTS.sensors)
    live = np.loadtxt(out / "server" / "platform.csv", delimiter=",", skiprows=1)
    origin = summary(out / "server")["clock_origin_monotonic_s"]
    since_first = live[:, 0] + origin - sent[0]
    # From 2 s on: the first target ramps from the controller's zero pose (0.401 m) to the
    # MCA's neutral (0.4235 m); the offline twin starts at neutral.
    match = agreement(since_first, live[:, 1:], offline.t, offline.platform_pose, start_s=2.0)
    # Tolerance: what differs is timing (the resampling delay, the network, the
    # controller's 250 Hz follower) and Q16.16, so after the lag is taken out the two
    # platforms agree to a fraction of the 5 mm / 0.3 deg tracking targets.
    assert 0.0 <= match.lag_s <= 0.15, match
    assert np.all(match.rms[:3] < 1.5e-3), match
    assert np.all(match.rms[3:5] < math.radians(0.15)), match
    assert np.all(match.max[:3] < 5e-3), match


def test_the_session_runs_as_the_protocol_says(loopback_run):
    out, datagrams, _, _ = loopback_run
    cue, server = summary(out / "cue"), summary(out / "server")
    counts = cue["counts"]
    assert counts["plugin_datagrams"] == len(datagrams)
    assert counts["plugin_invalid"] == 0 and counts["plugin_stale"] == 0
    assert counts["sessions"] == 1 and counts["washouts"] == 1
    assert counts["alive_sent"] >= 10 and counts["reset_sent"] >= 1
    assert counts["motion_data"] > 0
    # Every target the manager sent reached the controller and was executed or clamped.
    sent = [r for r in csv_rows(out / "cue" / "sent.csv") if r["command"] == "EE_TARGETS"]
    received = csv_rows(out / "server" / "targets.csv")
    assert len(sent) == counts["targets_sent"] == len(received)
    assert {r["packet_id"] for r in sent} == {r["packet_id"] for r in received}
    assert all(r["outcome"] in ("executed", "clamped") for r in received)
    assert server["session"]["rejected"] == 0
    assert server["true_pose_inside_box"]
    # The lab's order: CONNECT first, then ALIVEs and targets, RESET, DISCONNECT last.
    commands = [r["command"] for r in csv_rows(out / "cue" / "sent.csv")]
    assert commands[0] == "CONNECT" and commands[-1] == "DISCONNECT"
    assert "RESET" in commands[commands.index("EE_TARGETS"):]
    # (a period that finished late is an event too, wherever a busy machine puts it)
    kinds = [r["kind"] for r in csv_rows(out / "server" / "events.csv") if r["kind"] != "late"]
    assert kinds[0] == "connected" and "home" in kinds and "disconnected" in kinds


def test_input_loss_washes_out_to_neutral_within_the_limits(loopback_run):
    out, _, _, _ = loopback_run
    reference = np.loadtxt(out / "cue" / "reference.csv", delimiter=",", skiprows=1)
    events = csv_rows(out / "cue" / "events.csv")
    washout = next(float(r["t"]) for r in events if r["kind"] == "washout")
    ended = next(float(r["t"]) for r in events if r["detail"].startswith("END SESSION"))
    assert ended > washout
    during = reference[reference[:, 0] >= washout]
    assert np.allclose(during[:, 1:7], [0, 0, 9.80665, 0, 0, 0])   # fed the vehicle at rest
    neutral = np.array(neutral_pose(PARTS.commanded_mca))
    assert np.all(np.abs(during[-1, 7:10] - neutral[:3]) < 1e-3)
    tilt = np.degrees(reference[:, -2:])
    rate = np.diff(tilt, axis=0) / (1.0 / FS)
    assert np.abs(rate).max() <= 3.0 + 1e-6
    poses = np.array([[float(r[f"v{i}"]) for i in range(6)]
                      for r in csv_rows(out / "cue" / "sent.csv") if r["command"] == "EE_TARGETS"])
    lower, upper = box_bounds(PARTS.mca.workspace)
    assert np.all(poses >= lower) and np.all(poses <= upper)
