"""The SP7 protocol's frames against byte strings built by hand from the specification."""

import struct

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from sp7_drake.live.plugin import (DatagramError, PluginSample, decode_control, decode_plugin,
                                   encode_plugin)
from sp7_drake.live.protocol import (FRAME_SIZE, Command, CommandReply, EeTargets, FrameError,
                                     JointTargets, MotionData, decode_frame, encode_frame,
                                     from_q16, to_q16)

MAGIC_BYTES = bytes.fromhex("53535441")  # "SSTA": 0x41545353 little-endian


def test_a_connect_frame_byte_by_byte():
    frame = encode_frame(5, Command.CONNECT)
    assert frame == MAGIC_BYTES + bytes.fromhex("05000000") + bytes.fromhex("0100") + bytes(180)
    assert len(frame) == FRAME_SIZE == 190
    decoded = decode_frame(frame)
    assert (decoded.packet_id, decoded.command) == (5, Command.CONNECT)


def test_ee_targets_offsets_and_q16_truncation():
    targets = EeTargets((0.01, -0.02, 0.401, -0.05, 0.0, 3.0), (0.1, -1e-6, 0.0, 0.0, 0.0, -0.5))
    frame = encode_frame(0x01020304, Command.EE_TARGETS, targets.payload())
    assert frame[4:8] == bytes.fromhex("04030201") and frame[8:10] == bytes.fromhex("0700")
    positions = struct.unpack_from("<6i", frame, 10)
    velocities = struct.unpack_from("<6i", frame, 34)
    assert positions[2] == 26279  # trunc(0.401 * 65536) = 26279.9 -> 26279, as the lab logs
    assert positions[0] == 655 and positions[1] == -1310  # toward zero: -1310.72 -> -1310
    assert positions[3] == -3276 and positions[5] == 196608
    assert velocities[1] == 0 and velocities[5] == -32768  # -1e-6 * 65536 = -0.07 -> 0
    assert frame[58:] == bytes(132)
    back = EeTargets.from_payload(decode_frame(frame).payload)
    assert back.positions[2] == pytest.approx(26279 / 65536)
    assert all(abs(a - b) < 1 / 65536 for a, b in zip(back.positions, targets.positions))


def test_joint_targets_carry_the_seventh_axis_at_offset_34():
    joints = JointTargets((0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 5.2355), (0.0,) * 6 + (1.0,))
    frame = encode_frame(1, Command.JOINT_TARGETS, joints.payload())
    assert struct.unpack_from("<i", frame, 34)[0] == int(5.2355 * 65536)
    assert struct.unpack_from("<i", frame, 38 + 24)[0] == 65536
    assert JointTargets.from_payload(frame[10:]).positions[6] == pytest.approx(5.2355, abs=2e-5)


def test_command_reply_layout():
    frame = encode_frame(42, Command.CMD_REPLY, CommandReply(Command.CONNECT, -1).payload())
    assert frame[8:10] == bytes.fromhex("ffff")
    assert frame[10:12] == bytes.fromhex("0100") and frame[12:16] == bytes.fromhex("ffffffff")
    assert len(frame) == 190
    assert CommandReply.from_payload(frame[10:]) == CommandReply(1, -1)


def test_motion_data_offsets():
    data = MotionData(2, 4, (2,) * 7, (1e-4,) * 7, (0.0,) * 7, 0, 1, (-7 / 65536,) * 7,
                      (0.0,) * 7, (0.0, 0.0, 0.401, 0.0, 0.0, 0.0), (0.0,) * 6)
    frame = encode_frame(126384, Command.MOTION_DATA, data.payload())
    assert struct.unpack_from("<HH", frame, 10) == (2, 4)
    assert struct.unpack_from("<7H", frame, 14) == (2,) * 7
    assert struct.unpack_from("<i", frame, 28)[0] == 6  # trunc(1e-4 * 65536) = 6.55 -> 6
    assert struct.unpack_from("<bb", frame, 84) == (0, 1)
    assert struct.unpack_from("<7i", frame, 86) == (-7,) * 7
    assert struct.unpack_from("<i", frame, 142 + 8)[0] == 26279
    assert len(frame) == 190
    back = MotionData.from_payload(frame[10:])
    assert back.positions[2] == pytest.approx(0.400985717773438)  # the real controller's echo


@pytest.mark.parametrize("data, reason", [
    (encode_frame(1, Command.ALIVE) + bytes(6), "196-byte frame: a client built with GCC"),
    (encode_frame(1, Command.ALIVE)[:100], "100-byte datagram"),
    (bytes.fromhex("53535442") + bytes(186), "bad magic 0x42545353"),
    (MAGIC_BYTES + bytes(4) + bytes.fromhex("0800") + bytes(180), "unknown command 0x0008"),
])
def test_bad_frames_are_refused_with_a_reason(data, reason):
    with pytest.raises(FrameError, match=reason):
        decode_frame(data)


def test_q16_refuses_what_does_not_fit():
    with pytest.raises(FrameError, match="not finite"):
        to_q16([np.nan])
    with pytest.raises(FrameError, match="does not fit"):
        to_q16([32768.0])
    with pytest.raises(FrameError, match="does not fit"):
        to_q16([-32768.0 - 1 / 65536])
    # the whole int32 range round-trips (a MOTION_DATA echo of any target does)
    extremes = np.array([-2**31, 2**31 - 1], dtype=np.int64)
    assert np.array_equal(to_q16(from_q16(extremes)), extremes)
    assert to_q16([-32767.99])[0] == -2147482992  # -2147482992.64 toward zero


@given(st.lists(st.floats(-32767.0, 32767.0), min_size=1, max_size=12))
def test_q16_is_truncation_toward_zero(values):
    q = to_q16(values)
    back = from_q16(q)
    assert np.all(np.abs(back) <= np.abs(values) + 1e-12)
    assert np.all(np.abs(np.asarray(values) - back) < 1 / 65536)


def test_plugin_datagrams_and_control_words():
    sample = PluginSample(12.5, (0.5, -9.8, 1.0), (1.0, 2.0, 3.0), (4.0, 5.0, 6.0), 70.0, 60000.0)
    data = encode_plugin(sample)
    assert len(data) == 76 and struct.unpack_from("<f", data, 0)[0] == 12.5
    assert decode_plugin(data) == decode_plugin(data[:48])
    assert decode_plugin(data).rates_deg_s == (4.0, 5.0, 6.0)
    with pytest.raises(DatagramError, match="47-byte"):
        decode_plugin(data[:47])
    with pytest.raises(DatagramError, match="80-byte"):
        decode_plugin(data + bytes(4))
    with pytest.raises(DatagramError, match=r"value 3 \(local_az\) is not finite"):
        decode_plugin(data[:12] + struct.pack("<f", float("inf")) + data[16:])
    with pytest.raises(DatagramError, match=r"value 8 \(Q\) = 1e\+06 lies beyond"):
        decode_plugin(data[:32] + struct.pack("<f", 1e6) + data[36:])
    assert decode_control(b"CONN\0") == "CONN" and decode_control(b"STRTxyz") == "STRT"
    with pytest.raises(DatagramError, match="unknown control word"):
        decode_control(b"conn")
