"""The SP7 controller's UDP protocol, byte by byte (the lab's NetCmd::remote_command_t).

Every datagram between a client and the controller is one packed little-endian frame of
FRAME_SIZE = 190 bytes: uint32 magic (0x41545353, "SSTA" on the wire), uint32 packet_id,
uint16 command, then a 180-byte payload whose layout depends on the command:

  EE_TARGETS (7)     int32 positions[6] @10, velocities[6] @34: x, y, z [m], roll, pitch,
                     yaw [rad] and their rates, Q16.16
  JOINT_TARGETS (6)  int32 positions[7] @10, velocities[7] @38 [rad, rad/s], Q16.16
  CMD_REPLY (0xFFFF) uint16 orig_command @10, int32 code @12 (0 ok, -1 unable, -2 failed)
  MOTION_DATA (0xFFFE) uint16 sys_state @10, motion_state @12, drive_state[7] @14;
                     int32 jpos[7] @28, jvel[7] @56; int8 ik_state @84, fk_state @85;
                     int32 jposref[7] @86, jvelref[7] @114, positions[6] @142,
                     velocities[6] @166 (Q16.16)

Q16.16 is value * 65536 truncated toward zero (the clients' C++ and C# casts). The payload
of the other commands carries nothing (the lab's C++ client sends stale bytes there: they
are ignored). A build of the lab's header with GCC (whose packed attribute is ignored on the
typedef) sends 196-byte frames with shifted offsets: refused with a reason that says so.
Reference: docs/sp7_protocol.md (sections 2-6).
"""

from __future__ import annotations

import dataclasses
import enum
import struct

import numpy as np

MAGIC = 0x41545353
FRAME_SIZE = 190
PAYLOAD_SIZE = FRAME_SIZE - 10
GCC_FRAME_SIZE = 196
Q16 = 1 << 16
ZERO_POSE = (0.0, 0.0, 0.401, 0.0, 0.0, 0.0)
"""The controller's zero pose [m, rad] (the lab's filtering.h SP7_ZERO_POSE; the real
controller echoes it at rest): where a session starts and where the platform goes home."""
SEAT_RATE_SCALE = 625.3
"""The unit of MOTION_DATA's seat rate (jvel[6], the logs' qdot7): the real controller sends
625.3 (+-0.6) x rad/s, the mean qdot7 over the slope of q7 on its 5 deg/s ramp
(analyses/identify_drives.py). Its other rates are rad/s: the crank rates could not be
checked (the cranks never moved in the logs), the reference rates jvelref equal what the
client sent. The controller twin sends the same units, so that a client written against the
real controller reads it unchanged."""
_HEADER = struct.Struct("<IIH")
_EE = struct.Struct("<6i6i")
_JOINTS = struct.Struct("<7i7i")
_REPLY = struct.Struct("<Hi")
_MOTION = struct.Struct("<HH7H7i7ibb7i7i6i6i")
assert _MOTION.size == PAYLOAD_SIZE


class Command(enum.IntEnum):
    ALIVE = 0
    CONNECT = 1
    DISCONNECT = 2
    START = 3
    STOP = 4
    ZERO = 5
    JOINT_TARGETS = 6
    EE_TARGETS = 7
    RESET = 0xEFFE
    HALT = 0xEFFF
    MOTION_DATA = 0xFFFE
    CMD_REPLY = 0xFFFF


class ReplyCode(enum.IntEnum):
    OK = 0
    UNABLE = -1
    FAILED = -2


class MotionState(enum.IntEnum):
    HALTED = 0
    INIT = 1
    IDLE = 2
    NEW_JOINT_TARGET = 3
    NEW_EE_TARGET = 4
    ZEROING = 5


class ControllerState(enum.IntEnum):
    COLD = 0
    INIT = 1
    RUNNING = 2
    HALTED = 3


class FrameError(ValueError):
    """A datagram that is not a usable frame; the message is the reason (for a log line)."""


def to_q16(values) -> np.ndarray:
    """Q16.16 int32 of values [m, rad, m/s, rad/s]: value * 65536 truncated toward zero.
    FrameError if a value is not finite or does not fit int32 (value < -32768 or
    value >= 32768)."""
    v = np.asarray(values, dtype=float)
    if not np.all(np.isfinite(v)):
        raise FrameError("a value to encode is not finite")
    scaled = np.trunc(v * Q16)
    if np.any(scaled < -2**31) or np.any(scaled > 2**31 - 1):
        raise FrameError("a value to encode does not fit Q16.16 (-32768 <= value < 32768)")
    return scaled.astype(np.int32)


def from_q16(values) -> np.ndarray:
    return np.asarray(values, dtype=np.int64).astype(float) / Q16


@dataclasses.dataclass(frozen=True)
class Frame:
    packet_id: int
    command: int          # a Command value
    payload: bytes        # PAYLOAD_SIZE bytes


def encode_frame(packet_id: int, command: int, payload: bytes = b"") -> bytes:
    """The 190-byte datagram (payload zero-padded)."""
    if len(payload) > PAYLOAD_SIZE:
        raise FrameError(f"payload of {len(payload)} bytes exceeds {PAYLOAD_SIZE}")
    return _HEADER.pack(MAGIC, packet_id & 0xFFFFFFFF, int(command)) + \
        payload.ljust(PAYLOAD_SIZE, b"\0")


def decode_frame(data: bytes) -> Frame:
    """The frame of a datagram; FrameError with the reason for a wrong size, magic or
    command."""
    if len(data) != FRAME_SIZE:
        if len(data) == GCC_FRAME_SIZE:
            raise FrameError(f"{GCC_FRAME_SIZE}-byte frame: a client built with GCC from an "
                             f"unpacked net.h (its offsets are shifted); frames are "
                             f"{FRAME_SIZE} bytes")
        raise FrameError(f"{len(data)}-byte datagram; frames are {FRAME_SIZE} bytes")
    magic, packet_id, command = _HEADER.unpack_from(data)
    if magic != MAGIC:
        raise FrameError(f"bad magic 0x{magic:08x} (expected 0x{MAGIC:08x})")
    if command not in Command._value2member_map_:
        raise FrameError(f"unknown command 0x{command:04x}")
    return Frame(packet_id, command, bytes(data[10:]))


@dataclasses.dataclass(frozen=True)
class EeTargets:
    """positions: x, y, z [m], roll, pitch, yaw [rad]; velocities: their rates."""

    positions: tuple[float, ...]
    velocities: tuple[float, ...]

    def payload(self) -> bytes:
        return _EE.pack(*to_q16(self.positions), *to_q16(self.velocities))

    @classmethod
    def from_payload(cls, payload: bytes) -> EeTargets:
        values = from_q16(_EE.unpack_from(payload))
        return cls(tuple(values[:6]), tuple(values[6:]))


@dataclasses.dataclass(frozen=True)
class JointTargets:
    """positions: the six crank angles and the seat yaw [rad]; velocities [rad/s]."""

    positions: tuple[float, ...]
    velocities: tuple[float, ...]

    def payload(self) -> bytes:
        return _JOINTS.pack(*to_q16(self.positions), *to_q16(self.velocities))

    @classmethod
    def from_payload(cls, payload: bytes) -> JointTargets:
        values = from_q16(_JOINTS.unpack_from(payload))
        return cls(tuple(values[:7]), tuple(values[7:]))


@dataclasses.dataclass(frozen=True)
class CommandReply:
    orig_command: int
    code: int

    def payload(self) -> bytes:
        return _REPLY.pack(self.orig_command, self.code)

    @classmethod
    def from_payload(cls, payload: bytes) -> CommandReply:
        return cls(*_REPLY.unpack_from(payload))


@dataclasses.dataclass(frozen=True)
class MotionData:
    """The controller's status stream. Joint values [rad, rad/s] but jvel[6], the seat's
    rate, in units of 1/SEAT_RATE_SCALE rad/s; positions/velocities: the echoed target."""

    sys_state: int
    motion_state: int
    drive_state: tuple[int, ...]
    jpos: tuple[float, ...]
    jvel: tuple[float, ...]
    ik_state: int
    fk_state: int
    jposref: tuple[float, ...]
    jvelref: tuple[float, ...]
    positions: tuple[float, ...]
    velocities: tuple[float, ...]

    def payload(self) -> bytes:
        return _MOTION.pack(self.sys_state, self.motion_state, *self.drive_state,
                            *to_q16(self.jpos), *to_q16(self.jvel), self.ik_state,
                            self.fk_state, *to_q16(self.jposref), *to_q16(self.jvelref),
                            *to_q16(self.positions), *to_q16(self.velocities))

    @classmethod
    def from_payload(cls, payload: bytes) -> MotionData:
        v = _MOTION.unpack_from(payload)
        q = from_q16
        return cls(v[0], v[1], tuple(v[2:9]), tuple(q(v[9:16])), tuple(q(v[16:23])), v[23],
                   v[24], tuple(q(v[25:32])), tuple(q(v[32:39])), tuple(q(v[39:45])),
                   tuple(q(v[45:51])))
