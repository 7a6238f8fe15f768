"""Random and mutated datagrams at both live listeners (10^5 in all, bounded in time): no
crash, every datagram that reached it (the kernel's drops for a full buffer aside, which a
busy machine makes) counted as accepted or rejected with a reason, the server still
answers a CONNECT (a STAT) afterwards, no pose outside the box."""

import socket
import struct
import time

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from live_processes import (LOOPBACK, csv_rows, free_ports, sp7_process, stop, summary,
                            udp_receive_drops, udp_socket)
from sp7_drake.live.plugin import CONTROL_WORDS, PLUGIN_FLOATS
from sp7_drake.live.protocol import (Command, CommandReply, EeTargets, ReplyCode,
                                     decode_frame, encode_frame)
from sp7_drake.mca.params import box_bounds
from sp7_drake.twin.pipeline import load_pipeline_parts

BATCHES = 100          # x BATCH datagrams = 10^5 per listener
BATCH = 1000
TEMPLATES = 20         # hypothesis draws these per batch; expand() mutates them to BATCH
BURST = 25             # sent back to back, then a probe waits for the listener to catch up:
                       # few enough for the default socket buffer (a busy listener must not
                       # lose datagrams the kernel dropped, which it could never count)
PARTS = load_pipeline_parts()
LOWER, UPPER = box_bounds(PARTS.mca.workspace)


def _mutated(valid: st.SearchStrategy) -> st.SearchStrategy:
    """valid datagrams, and the same with a byte flipped, cut short or extended."""
    def mutate(data, how, at, value):
        at = at % max(len(data), 1)
        if how == 0:
            return data
        if how == 1:
            return data[:at] + bytes([value]) + data[at + 1:]
        if how == 2:
            return data[:at]
        return data + bytes([value]) * (at % 8 + 1)
    return st.builds(mutate, valid, st.integers(0, 3), st.integers(0, 400), st.integers(0, 255))


def expand(templates: list[bytes], seed: int, count: int) -> list[bytes]:
    """count datagrams from the drawn templates: each as drawn, or with random bytes
    changed, cut short, extended, or replaced by random bytes (seeded: reproducible)."""
    rng = np.random.default_rng(seed)
    out = []
    for i in range(count):
        data = bytearray(templates[i % len(templates)])
        how = rng.integers(0, 5)
        if how == 1 and data:
            for at in rng.integers(0, len(data), size=rng.integers(1, 4)):
                data[at] = int(rng.integers(0, 256))
        elif how == 2:
            data = data[:rng.integers(0, len(data) + 1)]
        elif how == 3:
            data += rng.integers(0, 256, size=rng.integers(1, 9), dtype=np.uint8).tobytes()
        elif how == 4:
            data = bytearray(rng.integers(0, 256, size=rng.integers(0, 300),
                                          dtype=np.uint8).tobytes())
        out.append(bytes(data))
    return out


FRAMES = st.builds(
    lambda packet_id, command, payload: encode_frame(packet_id, command, payload),
    st.integers(0, 2**32 - 1), st.sampled_from(list(Command)), st.binary(max_size=180))
TARGETS = st.builds(
    lambda packet_id, values: encode_frame(packet_id, Command.EE_TARGETS,
                                           struct.pack("<12i", *values)),
    st.integers(0, 2**32 - 1), st.lists(st.integers(-2**31, 2**31 - 1), min_size=12,
                                        max_size=12))
CONTROLLER_DATAGRAMS = st.one_of(st.binary(max_size=300), _mutated(FRAMES), _mutated(TARGETS))

PLUGIN_VALUES = st.lists(st.floats(width=32), min_size=PLUGIN_FLOATS, max_size=PLUGIN_FLOATS)
PLAUSIBLE = st.builds(   # plausible motion, at a time that may go backwards
    lambda t, a, r: struct.pack(f"<{PLUGIN_FLOATS}f", t, *a, 0, 0, 0, *r, *[0.0] * 9),
    st.floats(0, 1e4, width=32), st.lists(st.floats(-50, 50, width=32), min_size=3, max_size=3),
    st.lists(st.floats(-200, 200, width=32), min_size=3, max_size=3))
PLUGIN_DATAGRAMS = st.one_of(
    st.binary(max_size=120),
    _mutated(st.builds(lambda v: struct.pack(f"<{PLUGIN_FLOATS}f", *v), PLUGIN_VALUES)),
    _mutated(PLAUSIBLE))
WORDS = [w.encode() for w in CONTROL_WORDS if w != "QUIT"]
CONTROL_DATAGRAMS = st.one_of(st.binary(max_size=12),
                              st.builds(lambda w, tail: w + tail, st.sampled_from(WORDS),
                                        st.binary(max_size=4)))


_PLUGIN_CLOCK = [0.0]


def stamped(datagrams: list[bytes], seed: int, share: float = 0.7) -> list[bytes]:
    """share of the datagrams of the plugin's size get the next time of a 60 Hz clock, so
    that sessions run and the resampler sees a stream (disturbed by the others)."""
    rng = np.random.default_rng(seed)
    out = []
    for data in datagrams:
        if len(data) == 4 * PLUGIN_FLOATS and rng.random() < share:
            _PLUGIN_CLOCK[0] += 1.0 / 60.0
            data = struct.pack("<f", _PLUGIN_CLOCK[0]) + data[4:]
        out.append(data)
    return out


def _probe_connect(probe, port, sent, timeout=60.0) -> float:
    """Seconds until the server answers a CONNECT from probe (any code); a probe that got
    connected disconnects again, leaving the session to the fuzzers."""
    start = time.monotonic()
    probe.sendto(encode_frame(7, Command.CONNECT), (LOOPBACK, port))
    sent["probe"] += 1
    probe.settimeout(timeout)
    while True:
        data, _ = probe.recvfrom(256)
        frame = decode_frame(data)
        if frame.command == Command.CMD_REPLY and frame.packet_id == 7:
            latency = time.monotonic() - start
            if CommandReply.from_payload(frame.payload).code == ReplyCode.OK:
                probe.sendto(encode_frame(8, Command.DISCONNECT), (LOOPBACK, port))
                sent["probe"] += 1
            return latency


def _until_answered(ask, program: str, tries: int = 3000) -> None:
    """Call ask() (raising socket.timeout after ~0.1 s without an answer) until it returns:
    the program is up (it starts in a few seconds); TimeoutError after tries."""
    for _ in range(tries):
        try:
            ask()
            return
        except socket.timeout:
            continue
    raise TimeoutError(f"{program} did not answer within {tries * 0.1:g} s")


def rejections_logged(events: list[dict]) -> int:
    """The rejections events.csv accounts for: one per row logged one by one, and the count
    of each row that sums up a second's others (beyond the per-second limit)."""
    total = 0
    for e in events:
        if e["kind"] == "rejected":
            words = e["detail"].split()
            total += int(words[0]) if e["detail"].endswith("are)") and \
                words[1:3] == ["more", "datagrams"] else 1
    return total


def kernel_drops(before: int | None) -> int:
    """Datagrams the kernel dropped since before (0 where it does not say)."""
    after = udp_receive_drops()
    return after - before if before is not None and after is not None else 0


def test_the_controller_twin_survives_random_datagrams(tmp_path):
    drops_before = udp_receive_drops()
    (port,) = free_ports(1)
    out = tmp_path / "server"
    sent = {"fuzz": 0, "probe": 0, "startup": 0}
    with sp7_process("serve-twin", "--bind", f"{LOOPBACK}:{port}", "--duration", "600",
                     "--out", out) as server, udp_socket() as starter, \
            udp_socket() as probe, udp_socket() as fuzzer, udp_socket() as other:
        # The probes of the start go from their own socket: the answers to those the
        # server read late must not pass for the answers to the later probes.
        _until_answered(lambda: _probe_connect(starter, port, sent, timeout=0.1),
                        "serve-twin")
        sent["startup"], sent["probe"] = sent["probe"], 0
        sources = (fuzzer, other)

        @settings(max_examples=BATCHES, deadline=None, derandomize=True, database=None,
                  suppress_health_check=list(HealthCheck))
        @given(st.lists(CONTROLLER_DATAGRAMS, min_size=TEMPLATES, max_size=TEMPLATES),
               st.integers(0, 2**32 - 1))
        def batch(templates, seed):
            datagrams = expand(templates, seed, BATCH)
            for i in range(0, len(datagrams), BURST):
                # The fuzzer connects first, so its targets reach the twin (until a
                # mutated DISCONNECT or the other source's CONNECT changes that).
                fuzzer.sendto(encode_frame(0, Command.CONNECT), (LOOPBACK, port))
                sent["fuzz"] += 1
                for j, data in enumerate(datagrams[i:i + BURST]):
                    sources[j % 2].sendto(data, (LOOPBACK, port))
                    sent["fuzz"] += 1
                _probe_connect(probe, port, sent)

        batch()
        assert sent["fuzz"] == BATCHES * (BATCH + BATCH // BURST)
        # it still answers (no answer in 30 s raises); how fast is the machine's business
        _probe_connect(probe, port, sent, timeout=30.0)
        code, err = stop(server)
    assert code == 0, err
    s = summary(out)
    # Every datagram counted, each either accepted or rejected with a logged reason (of the
    # probes sent while the server was starting, the answered one and perhaps some before).
    dropped = kernel_drops(drops_before)
    # (handled or, beyond the intake's budget, shed and counted)
    received = s["datagrams"] + s["shed"]
    assert 2 - dropped <= received - sent["fuzz"] - sent["probe"] <= sent["startup"]
    assert s["session"]["accepted"] + s["session"]["rejected"] == s["datagrams"]
    events = csv_rows(out / "events.csv")
    rejected = [e for e in events if e["kind"] == "rejected"]
    assert rejections_logged(events) == s["session"]["rejected"]
    assert all(e["detail"] for e in rejected)
    assert s["targets_executed"] > 1000
    assert s["true_pose_inside_box"]
    platform = np.loadtxt(out / "platform.csv", delimiter=",", skiprows=1)
    hexapod = platform[:, 1:6]   # the seat's yaw (column 6) turns without end stops
    assert np.all(hexapod >= LOWER[:5]) and np.all(hexapod <= UPPER[:5])


def test_the_cueing_manager_survives_random_datagrams(tmp_path):
    drops_before = udp_receive_drops()
    listen, control, controller = free_ports(3)
    out = tmp_path / "cue"
    counts = {"plugin": 0, "control": 0, "stat": 0, "startup": 0}
    with udp_socket() as fake_controller:
        fake_controller.settimeout(0.0)
        targets = []

        def serve_controller():
            """Answer every CONNECT as the controller would; keep the targets."""
            while True:
                try:
                    data, source = fake_controller.recvfrom(256)
                except (BlockingIOError, socket.timeout):
                    return
                frame = decode_frame(data)
                if frame.command == Command.CONNECT:
                    fake_controller.sendto(encode_frame(frame.packet_id, Command.CMD_REPLY,
                                           CommandReply(Command.CONNECT, ReplyCode.OK)
                                           .payload()), source)
                elif frame.command == Command.EE_TARGETS:
                    targets.append(EeTargets.from_payload(frame.payload).positions)

        with sp7_process("cue", "--listen", f"{LOOPBACK}:{listen}", "--control",
                         f"{LOOPBACK}:{control}", "--controller",
                         f"{LOOPBACK}:{fake_controller.getsockname()[1]}", "--grace", "5",
                         "--duration", "600", "--out", out) as cue, \
                udp_socket() as starter, udp_socket() as operator, udp_socket() as plugin, \
                udp_socket() as words:

            def stat(timeout=10.0, sock=operator) -> float:
                """Seconds until the manager answers a STAT: it has read what came before
                (on one socket, one answer per STAT, so that no late answer to an earlier
                STAT lets the fuzz run ahead of the manager)."""
                start = time.monotonic()
                sock.sendto(b"STAT", (LOOPBACK, control))
                counts["stat"] += 1
                sock.settimeout(timeout)
                while not sock.recvfrom(256)[0].startswith(b"msgReceived"):
                    pass
                return time.monotonic() - start

            def answered():
                serve_controller()
                stat(0.1, sock=starter)
            _until_answered(answered, "sp7 cue")
            counts["startup"], counts["stat"] = counts["stat"], 0

            @settings(max_examples=BATCHES, deadline=None, derandomize=True, database=None,
                      suppress_health_check=list(HealthCheck))
            @given(st.lists(PLUGIN_DATAGRAMS, min_size=TEMPLATES, max_size=TEMPLATES),
                   st.lists(PLAUSIBLE, min_size=10, max_size=10), st.integers(0, 2**32 - 1),
                   st.lists(CONTROL_DATAGRAMS, min_size=5, max_size=5))
            def batch(templates, plausible, seed, control_words):
                # Half a valid stream, half fuzz, interleaved at random.
                stream = [plausible[i % len(plausible)] for i in range(BATCH // 2)]
                datagrams = expand(templates, seed, BATCH // 2) + stream
                order = np.random.default_rng(seed).permutation(len(datagrams))
                datagrams = stamped([datagrams[i] for i in order], seed)
                for i in range(0, len(datagrams), BURST):
                    for data in datagrams[i:i + BURST]:
                        plugin.sendto(data, (LOOPBACK, listen))
                        counts["plugin"] += 1
                    serve_controller()
                    stat()
                for word in control_words:
                    words.sendto(word, (LOOPBACK, control))
                    counts["control"] += 1
                serve_controller()

            batch()
            assert counts["plugin"] == BATCHES * BATCH
            stat(timeout=30.0)  # still answered (no answer in 30 s raises)
            operator.sendto(b"QUIT", (LOOPBACK, control))
            code, err = stop(cue, signal_it=False)
            serve_controller()
    assert code == 0, err
    intake = summary(out)["intake"]
    s = summary(out)["counts"]
    dropped = kernel_drops(drops_before)
    # handled or, beyond the intake's budget, shed and counted
    plugin = s["plugin_datagrams"] + intake["plugin"]["shed"]
    assert counts["plugin"] - dropped <= plugin <= counts["plugin"]
    # the control words, the STATs, QUIT, and of the STATs sent while the manager was
    # starting, the answered one and perhaps some before
    words = s["control_words"] + intake["control"]["shed"]
    assert 1 - dropped <= words - counts["control"] - counts["stat"] - 1 <= counts["startup"]
    resampled = summary(out)["resampler"]["accepted"]
    assert s["plugin_invalid"] + s["plugin_stale"] + s["plugin_ignored"] + resampled == \
        s["plugin_datagrams"]
    events = csv_rows(out / "events.csv")
    assert rejections_logged(events) == \
        s["plugin_invalid"] + s["control_invalid"] + s["controller_invalid"]
    assert resampled > 500 and s["sessions"] >= 5
    # It streamed targets between the fuzz (how many depends on how fast this machine runs
    # the batches: at 60 Hz, not per datagram) and the controller got what it sent.
    assert len(targets) > 20 and len(targets) >= 0.9 * s["targets_sent"] - dropped, \
        (len(targets), s["targets_sent"])
    poses = np.array(targets)
    assert np.all(poses >= LOWER) and np.all(poses <= UPPER)
