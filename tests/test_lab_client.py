"""The lab's C++ client (re-written from the protocol notes: tests/lab_client.py) connects to
`sp7 serve-twin`, streams after its grace period, and is taken home when it stops."""

import numpy as np

from lab_client import GRACE_TICKS, LabClient, capture_like_pose
from live_processes import LOOPBACK, csv_rows, free_ports, sp7_process, stop, summary


def test_the_lab_client_connects_streams_and_is_sent_home(tmp_path):
    (port,) = free_ports(1)
    out = tmp_path / "server"
    with sp7_process("serve-twin", "--bind", f"{LOOPBACK}:{port}", "--duration", "300",
                     "--out", out) as server:
        client = LabClient((LOOPBACK, port), capture_like_pose)
        try:
            for _ in range(240):            # the server may still be starting: CONN again
                client.control("CONN")
                client.run(0.5)
                if client.state == "CONNECTED":
                    break
            assert client.state == "CONNECTED", client.log
            assert client.control("STRT") == "OK"
            client.run(11.0, plugin_until=4.0)  # stream 4 s, then the plugin watchdog
            client.control("DISC")
            client.run(2.5)                     # the server takes the platform home
        finally:
            client.close()
        code, err = stop(server)
    assert code == 0, err
    assert "Connected OK" in client.log and "START SESSION" in client.log
    assert "END SESSION" in client.log
    sent = [s for s in client.sent if s[2] == "EE_TARGETS"]
    # Grace: 103 ticks (~1.7 s) of filtering before the first target.
    first_target = sent[0][0]
    session_start = next(s[0] for s in client.sent if s[2] == "ALIVE")
    assert first_target - session_start > 0.9 * GRACE_TICKS * 0.016667 - 0.5
    received = csv_rows(out / "targets.csv")
    assert len(received) == len(sent) > 100
    assert {int(r["packet_id"]) for r in received} == {s[1] for s in sent}
    assert all(r["outcome"] in ("executed", "clamped") for r in received)
    s = summary(out)
    assert s["true_pose_inside_box"]
    # After its RESET the client stops ALIVE: the watchdog ends the session, and the DISC
    # that follows is the one datagram refused (stale payloads in ALIVE/RESET are ignored).
    events = csv_rows(out / "events.csv")
    rejected = [e["detail"] for e in events if e["kind"] == "rejected"]
    assert s["session"]["rejected"] == 1 and rejected[0].startswith("DISCONNECT from")
    assert any(e["kind"] == "disconnected" and "watchdog" in e["detail"] for e in events)
    motion = np.diff(client.motion_data)
    assert len(client.motion_data) > 400 and 0.011 < np.median(motion) < 0.014
    assert "home" in [e["kind"] for e in events]
    platform = np.loadtxt(out / "platform.csv", delimiter=",", skiprows=1)
    assert platform[:, 3].max() > 0.43                    # it followed the client
    # The first target jumps from 0.401 m to 0.4473 m: the platform moves there no faster
    # than the motion envelope's heave speed (0.25 m/s).
    heave_rate = np.diff(platform[:, 3]) / np.diff(platform[:, 0])
    assert np.abs(heave_rate).max() < 0.25 * 1.1
    assert abs(platform[-1, 3] - 0.401) < 1e-3            # and went home to the zero pose
    assert np.all(np.abs(platform[-1, [1, 2, 4, 5, 6]]) < 1e-3)
