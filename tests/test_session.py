"""The controller's session logic: replies, targets made safe, rejections with reasons, the
watchdog; and random datagrams never break it."""

import math
import struct

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from conftest import examples
from sp7_drake.live.protocol import (ZERO_POSE, Command, CommandReply, EeTargets,
                                     JointTargets, decode_frame, encode_frame)
from sp7_drake.live.session import (JITTER_S, ControllerSession, Home, Reply, SessionLimits,
                                    Target)

LIMITS = SessionLimits(lower=(-0.05, -0.05, 0.396, -math.radians(5), -math.radians(5), -math.pi),
                       upper=(0.05, 0.05, 0.451, math.radians(5), math.radians(5), math.pi),
                       speed=(0.25, 0.25, 0.25, math.radians(30), math.radians(30), math.pi))
CLIENT, OTHER = ("127.0.0.1", 18003), ("127.0.0.1", 40000)


def ee(packet_id, pose, twist=(0.0,) * 6):
    return encode_frame(packet_id, Command.EE_TARGETS, EeTargets(pose, twist).payload())


def connected():
    session = ControllerSession(LIMITS)
    (reply,) = session.receive(encode_frame(17, Command.CONNECT), CLIENT, 0.0)
    return session, reply


def test_connect_is_answered_as_the_lab_clients_expect():
    session, reply = connected()
    assert isinstance(reply, Reply) and reply.destination == CLIENT and len(reply.data) == 190
    frame = decode_frame(reply.data)
    assert (frame.packet_id, frame.command) == (17, Command.CMD_REPLY)
    assert CommandReply.from_payload(frame.payload) == CommandReply(Command.CONNECT, 0)
    assert struct.unpack_from("<Hi", reply.data, 10) == (1, 0)
    assert session.events[-1].kind == "connected"
    # A second client is told it cannot connect; the first stays.
    (refusal,) = session.receive(encode_frame(3, Command.CONNECT), OTHER, 0.1)
    assert CommandReply.from_payload(decode_frame(refusal.data).payload).code == -1
    assert session.client == CLIENT


def test_targets_are_executed_only_from_the_client_inside_the_box_and_speed_limits():
    session = ControllerSession(LIMITS)
    assert session.receive(ee(1, ZERO_POSE), CLIENT, 0.0) == []
    assert "not the connected client" in session.events[-1].detail
    session, _ = connected()
    (target,) = session.receive(ee(2, (0.01, 0.0, 0.42, 0.0, 0.01, 0.2)), CLIENT, 1.0)
    assert isinstance(target, Target) and target.packet_id == 2
    assert np.allclose(target.pose, (0.01, 0.0, 0.42, 0.0, 0.01, 0.2), atol=1 / 65536)
    (target,) = session.receive(ee(3, (0.3, 0.0, 0.42, 0.5, 0.01, 0.2)), CLIENT, 2.0)
    assert target.pose[0] == 0.05 and target.pose[3] == LIMITS.upper[3]
    assert session.events[-1].kind == "clamped" and "x, roll" in session.events[-1].detail
    # 10 ms later a jump of 90 mm: at most 0.25 m/s * (0.01 s + the jitter allowance) is
    # let through.
    (target,) = session.receive(ee(4, (-0.04, 0.0, 0.42, 0.0, 0.01, 0.2)), CLIENT, 2.01)
    assert math.isclose(target.pose[0], 0.05 - 0.25 * (0.01 + JITTER_S), abs_tol=1e-12)
    assert "faster than the speed limits" in session.events[-1].detail
    (joints,) = session.receive(encode_frame(5, Command.JOINT_TARGETS, JointTargets(
        (0.1,) * 7, (0.0,) * 7).payload()), CLIENT, 2.02)
    assert joints.positions[6] == np.float64(6553 / 65536)


def test_reset_halt_zero_and_disconnect_send_the_platform_home():
    for command in (Command.RESET, Command.HALT, Command.ZERO, Command.DISCONNECT):
        session, _ = connected()
        reply, home = session.receive(encode_frame(9, command), CLIENT, 1.0)
        assert CommandReply.from_payload(decode_frame(reply.data).payload) == \
            CommandReply(command, 0)
        assert isinstance(home, Home) and home.reason == command.name
    assert session.client is None


def test_the_watchdog_ends_a_silent_session():
    session, _ = connected()
    session.receive(encode_frame(2, Command.ALIVE), CLIENT, 1.5)
    assert session.tick(3.4) == []
    (home,) = session.tick(3.6)
    assert isinstance(home, Home) and home.reason == "watchdog" and session.client is None
    assert session.receive(ee(3, ZERO_POSE), CLIENT, 3.7) == []


def test_malformed_frames_are_rejected_with_their_reason():
    session, _ = connected()
    assert session.receive(encode_frame(1, Command.ALIVE) + bytes(6), CLIENT, 0.1) == []
    assert "GCC" in session.events[-1].detail
    assert session.receive(b"\x00" * 190, CLIENT, 0.2) == []
    assert "bad magic" in session.events[-1].detail
    assert session.receive(encode_frame(1, Command.MOTION_DATA), CLIENT, 0.3) == []
    assert session.counts == {"accepted": 1, "rejected": 3}


@settings(max_examples=examples(300))
@given(st.lists(st.one_of(
    st.binary(max_size=260),
    st.builds(lambda pid, cmd, payload: encode_frame(pid, cmd, payload),
              st.integers(0, 2**32 - 1), st.sampled_from(list(Command)),
              st.binary(max_size=180)),
    st.builds(lambda pid, pose: ee(pid, pose), st.integers(0, 2**32 - 1),
              st.lists(st.floats(-30000, 30000), min_size=6, max_size=6))),
    min_size=1, max_size=40), st.lists(st.sampled_from([CLIENT, OTHER]), min_size=40,
                                       max_size=40))
def test_random_datagrams_never_break_the_session(datagrams, sources):
    session = ControllerSession(LIMITS)
    session.receive(encode_frame(0, Command.CONNECT), CLIENT, 0.0)
    for i, data in enumerate(datagrams):
        for action in session.receive(data, sources[i], 0.01 * (i + 1)):
            if isinstance(action, Target):
                assert np.all(np.array(action.pose) >= np.array(LIMITS.lower))
                assert np.all(np.array(action.pose) <= np.array(LIMITS.upper))
    assert session.counts["accepted"] + session.counts["rejected"] == 1 + len(datagrams)
    # Still answering: a CONNECT from the client (or, after a disconnect, anyone) is accepted.
    (reply,) = [a for a in session.receive(encode_frame(99, Command.CONNECT), CLIENT, 9.0)
                if isinstance(a, Reply)]
    assert decode_frame(reply.data).packet_id == 99
