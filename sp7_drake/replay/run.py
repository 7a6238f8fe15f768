"""Replay a real controller log through the controller twin, offline, on a virtual clock.

The log's references become the datagrams a client would have sent, fed to the same
TwinController (session, target checks, follower, IK, drives, plant) that `sp7 serve-twin`
runs behind its socket: a CONNECT at t = 0, then each reference at its frame's time (the
time the controller reported it), ALIVE every 0.5 s in between as the lab's clients send it.
The twin starts where the real machine was at the log's first frame (its measured joints,
the seat's measured rate), and is read at every frame's time, beside the real joints.

Which targets: a JOINT_TARGETS session shows the target's joint values in MOTION_DATA's
echo (p1..p6 = axes 1..6, pdot1 = axis 7) and the controller's references equal them (at
that frame or the next); then each change of the references (qref, qdotref) is sent as
JOINT_TARGETS. Otherwise the echo holds EE targets (p1..p6 the pose, pdot1..pdot6 its
twist), and each change of the echo is sent as EE_TARGETS.
"""

from __future__ import annotations

import dataclasses
import struct
import time

import numpy as np

from sp7_drake.live.controller import TwinController
from sp7_drake.live.controller_twin import COMMAND_RATE_HZ
from sp7_drake.live.protocol import Q16, SEAT_RATE_SCALE, Command, encode_frame
from sp7_drake.mechanism.geometry import leg_vectors
from sp7_drake.mechanism.kinematics import forward_kinematics
from sp7_drake.replay.log import ControllerLog

KINDS = ("auto", "joint", "ee")
ALIVE_PERIOD_S = 0.5
CLIENT = ("127.0.0.1", 18003)
"""The source the replayed datagrams come from (nothing is sent: the replay has no socket)."""
ECHO_TOLERANCE = 1.5 / Q16
"""Echo and reference agree within this [rad] (both are Q16.16)."""


@dataclasses.dataclass(frozen=True, eq=False)
class ReplayRun:
    """The twin beside the log, one row per log frame."""

    log: ControllerLog
    kind: str                   # "joint" or "ee": the targets sent
    q: np.ndarray               # (N, 7) the twin's joints [rad]
    qdot: np.ndarray            # (N, 7) [rad/s]
    qref: np.ndarray            # (N, 14) the twin's joint references [rad, rad/s]
    targets_sent: int
    events: tuple               # the session's events (sp7_drake.live.session.Event)
    build_s: float
    wall_s: float

    @property
    def t(self) -> np.ndarray:
        return self.log.t


def _echo_joints(log: ControllerLog) -> np.ndarray:
    """(N, 7) the echo read as a joint target: p1..p6, then pdot1."""
    return np.column_stack([log.echo_positions, log.echo_velocities[:, 0]])


def targets_kind(log: ControllerLog) -> str:
    """"joint" if the echo holds the joint targets the references show (module docstring),
    else "ee"."""
    echo = _echo_joints(log)
    changed = np.flatnonzero(np.any(np.diff(echo, axis=0) != 0.0, axis=1)) + 1
    if changed.size == 0:
        changed = np.array([0])
    following = np.minimum(changed + 1, log.frames - 1)
    same = (np.all(np.abs(echo[changed] - log.qref[changed]) <= ECHO_TOLERANCE, axis=1)
            | np.all(np.abs(echo[changed] - log.qref[following]) <= ECHO_TOLERANCE, axis=1))
    return "joint" if same.mean() >= 0.5 else "ee"


def _q16(values) -> list[int]:
    """Q16.16 of values that are Q16.16 already (a log's): rounded, not truncated, so that
    a value printed with 15 digits keeps its integer."""
    return [int(v) for v in np.round(np.asarray(values, dtype=float) * Q16)]


def target_frames(log: ControllerLog, kind: str) -> np.ndarray:
    """The frames whose targets are sent: the first, then each change."""
    if kind == "joint":
        values = np.column_stack([log.qref, log.qdotref])
    else:
        values = np.column_stack([log.echo_positions, log.echo_velocities])
    change = np.ones(log.frames, dtype=bool)
    change[1:] = np.any(np.diff(values, axis=0) != 0.0, axis=1)
    return np.flatnonzero(change)


def target_datagram(log: ControllerLog, kind: str, frame: int, packet_id: int) -> bytes:
    if kind == "joint":
        payload = struct.pack("<7i7i", *_q16(log.qref[frame]), *_q16(log.qdotref[frame]))
        return encode_frame(packet_id, Command.JOINT_TARGETS, payload)
    payload = struct.pack("<6i6i", *_q16(log.echo_positions[frame]),
                          *_q16(log.echo_velocities[frame]))
    return encode_frame(packet_id, Command.EE_TARGETS, payload)


def replay(log: ControllerLog, parts, kind: str = "auto",
           command_rate_hz: float = COMMAND_RATE_HZ, progress=None) -> ReplayRun:
    """The twin of parts (a PipelineParts) driven by log's references (module docstring).
    progress(t, duration), if given, is called about once per simulated second."""
    if kind not in KINDS:
        raise ValueError(f"kind must be one of {KINDS}, got {kind!r}")
    kind = targets_kind(log) if kind == "auto" else kind
    started = time.perf_counter()
    controller = TwinController(parts, command_rate_hz)
    t = log.t
    packet_id = 1
    controller.handle(encode_frame(packet_id, Command.CONNECT), CLIENT, 0.0)
    poses, converged, _ = forward_kinematics(leg_vectors(parts.geometry), log.q[:1])
    if not converged[0]:
        raise ValueError(f"{log.path}: the first frame's joints {log.q[0]} have no "
                         "forward-kinematics solution on this geometry")
    controller.place(poses[0], float(log.qdot[0, 6]) / SEAT_RATE_SCALE, 0.0)
    built = time.perf_counter()
    sends = set(target_frames(log, kind).tolist())
    q, qdot, qref = (np.empty((log.frames, n)) for n in (7, 7, 14))
    last_sent, next_second = 0.0, 1.0
    for k in range(log.frames):
        if k:
            controller.advance_to(float(t[k]))
        q[k], qdot[k], qref[k] = controller.twin.joints()
        if k in sends:
            packet_id += 1
            controller.handle(target_datagram(log, kind, k, packet_id), CLIENT, float(t[k]))
            last_sent = t[k]
        elif t[k] - last_sent >= ALIVE_PERIOD_S:
            packet_id += 1
            controller.handle(encode_frame(packet_id, Command.ALIVE), CLIENT, float(t[k]))
            last_sent = t[k]
        controller.tick(float(t[k]))
        if progress is not None and t[k] >= next_second:
            progress(float(t[k]), float(t[-1]))
            next_second += 1.0
    done = time.perf_counter()
    return ReplayRun(log, kind, q, qdot, qref, len(sends), tuple(controller.session.events),
                     built - started, done - built)
