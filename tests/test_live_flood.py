"""The live listeners flooded from one loopback sender at the highest rate it reaches: serve-twin
sheds what exceeds its budget (counted), still answers CONNECT, and its twin keeps serving;
`sp7 cue` flooded on its plugin port keeps its session alive; and the cue notices when the
controller stops serving its session and connects again.

Wall-clock figures (CONNECT within 100 ms after 20,000 frames, late steps) depend on the
machine and are measured by benchmarks/bench_flood.py; the budget itself is tested on an
injected clock (tests/test_intake.py). Here the bounds are the ones no load excuses."""

import collections
import threading
import time

from live_processes import (LOOPBACK, control, csv_rows, free_ports, sp7_process, stop,
                            summary, wait_for_controller, wait_for_motion_data)
from test_live_fuzz import rejections_logged
from sp7_drake.live.probes import burst, connect_latency, flood


def test_serve_twin_sheds_a_flood_and_still_answers_connect(tmp_path):
    (port,) = free_ports(1)
    out = tmp_path / "server"
    with sp7_process("serve-twin", "--bind", f"{LOOPBACK}:{port}", "--duration", "120",
                     "--out", out) as server:
        wait_for_controller(port)
        burst(port, 20_000)
        after_burst = connect_latency(port, timeout_s=10.0)
        halt, rates, probes = threading.Event(), [], []
        thread = threading.Thread(target=flood, args=(port, 3.0, halt, rates))
        thread.start()
        while thread.is_alive():
            probes.append(connect_latency(port, timeout_s=10.0))
            time.sleep(0.05)
        thread.join()
        code, err = stop(server)
    assert code == 0, err
    assert after_burst < 10.0 and len(probes) >= 3 and max(probes) < 10.0, (after_burst, probes)
    s = summary(out)
    assert s["shed"] > 0 and s["intake"]["shed_periods"] > 0   # the flood exceeded the budget
    assert s["session"]["accepted"] + s["session"]["rejected"] == s["datagrams"]
    assert s["true_pose_inside_box"]
    # How close to real time its twin stepped through the flood depends on the machine's
    # load (the flooder takes a core): bench_flood.py measures it; the probes above show it
    # kept serving.
    assert s["deadline"]["steps"] > 0
    # Rejections are logged at most 20 a second one by one, the rest summed up per second,
    # and every one is accounted for.
    events = csv_rows(out / "events.csv")
    one_by_one = collections.Counter(
        int(float(e["t"])) for e in events if e["kind"] == "rejected" and
        not e["detail"].endswith("are)"))
    assert one_by_one and max(one_by_one.values()) <= 20
    assert rejections_logged(events) == s["session"]["rejected"]


def test_a_flood_of_the_plugin_port_does_not_cost_the_cue_its_session(tmp_path):
    controller, listen, ctl = free_ports(3)
    with sp7_process("serve-twin", "--bind", f"{LOOPBACK}:{controller}", "--duration", "120",
                     "--out", tmp_path / "server") as server:
        wait_for_controller(controller)
        with sp7_process("cue", "--listen", f"{LOOPBACK}:{listen}", "--control",
                         f"{LOOPBACK}:{ctl}", "--controller", f"{LOOPBACK}:{controller}",
                         "--duration", "120", "--out", tmp_path / "cue") as cue:
            wait_for_motion_data(ctl)
            halt, rates = threading.Event(), []
            # 76 bytes: the plugin's 19 floats, all zero (t never increases: rejected)
            thread = threading.Thread(target=flood, args=(listen, 3.0, halt, rates,
                                                          b"\0" * 76))
            thread.start()
            answers = []
            while thread.is_alive():
                answers.append(control(ctl, b"STAT", 10.0))
                time.sleep(0.05)
            thread.join()
            assert control(ctl, b"QUIT", 10.0) == b"OK"
            cue_code, cue_err = stop(cue, signal_it=False)
        server_code, server_err = stop(server)
    assert cue_code == 0, cue_err
    assert server_code == 0, server_err
    assert answers and all(a and a.startswith(b"msgReceived") for a in answers)
    events = csv_rows(tmp_path / "server" / "events.csv")
    # ALIVE kept the session: serve-twin's 2 s watchdog never ended it
    assert not [e for e in events if "watchdog" in e["detail"]]
    c = summary(tmp_path / "cue")
    assert c["counts"]["controller_silences"] == 0
    assert c["counts"]["plugin_datagrams"] + c["intake"]["plugin"]["shed"] > 10_000


def test_the_cue_notices_a_controller_that_ended_its_session(tmp_path):
    """serve-twin's watchdog (0.3 s) ends the session between the cue's ALIVEs (0.5 s):
    MOTION_DATA stops, the cue says so and connects again, over and over."""
    controller, listen, ctl = free_ports(3)
    with sp7_process("serve-twin", "--bind", f"{LOOPBACK}:{controller}", "--watchdog", "0.3",
                     "--duration", "120", "--out", tmp_path / "server") as server:
        wait_for_controller(controller)
        with sp7_process("cue", "--listen", f"{LOOPBACK}:{listen}", "--control",
                         f"{LOOPBACK}:{ctl}", "--controller", f"{LOOPBACK}:{controller}",
                         "--duration", "5", "--out", tmp_path / "cue") as cue:
            cue_code, cue_err = stop(cue, timeout=120.0, signal_it=False)
        server_code, server_err = stop(server)
    assert cue_code == 0, cue_err
    assert server_code == 0, server_err
    c = summary(tmp_path / "cue")
    assert c["counts"]["controller_silences"] >= 2
    noticed = [e for e in csv_rows(tmp_path / "cue" / "events.csv")
               if e["kind"] == "controller_silent"]
    assert len(noticed) == c["counts"]["controller_silences"]
    assert "no MOTION_DATA" in noticed[0]["detail"]
    connects = [e for e in csv_rows(tmp_path / "server" / "events.csv")
                if e["kind"] == "connected"]
    assert len(connects) >= len(noticed)   # the first, and one after each notice but the last
