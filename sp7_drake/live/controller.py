"""The controller twin's behaviour on the SP7 protocol, without a socket or a clock of its
own: datagrams in at the times the caller gives, replies and MOTION_DATA out, the twin
advanced by the caller. `sp7 serve-twin` (sp7_drake.live.serve) drives it from a UDP socket
on the wall clock, `sp7 replay` (sp7_drake.replay.run) from a controller log on a virtual
clock: one path for both.

What it copies from the real controller (data/sp7_controller_logs, docs/sp7_protocol.md):
JOINT_TARGETS move the seat without end stops and feed the target's rate forward; the
reference it reports (jposref, jvelref) is the last target as it arrived and its rate; home
is the zero pose with the cranks at 0; MOTION_DATA's seat rate is in the real controller's
unit (protocol.SEAT_RATE_SCALE). What it keeps on purpose: every target is checked (the
hexapod's axes clamped into the box, every axis to the speed limits) and the hexapod follows
it along the motion envelope, so no jump reaches the drives.
"""

from __future__ import annotations

import dataclasses
import math
import struct

import numpy as np

from sp7_drake.live.controller_twin import ControllerTwin, TwinStatus, controller_box
from sp7_drake.live.protocol import (SEAT_RATE_SCALE, Command, ControllerState, MotionData,
                                     MotionState, ZERO_POSE, encode_frame, from_q16, to_q16)
from sp7_drake.live.session import (WATCHDOG_S, ControllerSession, Home, JointTarget, Reply,
                                    SessionLimits, Target)
from sp7_drake.mca.params import envelope_si
from sp7_drake.mechanism.geometry import leg_vectors
from sp7_drake.mechanism.kinematics import forward_kinematics
from sp7_drake.mechanism.rates import task_rates

HOME_TOLERANCE = 1e-5
"""Distance [m, rad] per axis within which the platform target counts as at the zero pose."""
NEW_TARGET_S = 0.1
"""How long after a target MOTION_DATA reports NEW_EE_TARGET / NEW_JOINT_TARGET [s]."""


@dataclasses.dataclass(frozen=True)
class TargetRecord:
    """A target datagram as received: what targets.csv logs."""

    packet_id: int
    command: str
    outcome: str            # "executed", "clamped" or "rejected"
    values: tuple[float, ...]


@dataclasses.dataclass(frozen=True)
class Handled:
    """What one datagram caused: the replies to send and, for a target, its record."""

    replies: list[Reply]
    target: TargetRecord | None
    homed: bool


class TwinController:
    """Build with the pipeline parts; then `handle` datagrams, `tick` the watchdog,
    `advance_to` the twin and read `status` / `motion_data`."""

    def __init__(self, parts, command_rate_hz: float, watchdog_s: float = WATCHDOG_S,
                 meshcat=None):
        self.parts = parts
        self.twin = ControllerTwin(parts, command_rate_hz, meshcat)
        lower, upper = controller_box(parts.commanded_mca.workspace)
        speed, _ = envelope_si(parts.commanded_mca.envelope)
        self.session = ControllerSession(
            SessionLimits(tuple(lower), tuple(upper), tuple(speed)), watchdog_s)
        self._legs = leg_vectors(parts.geometry)
        # Compile the forward kinematics now, not at the first JOINT_TARGETS of a session.
        forward_kinematics(self._legs, np.zeros((1, 7)), np.array(ZERO_POSE))
        task_rates(self._legs, np.array(ZERO_POSE), np.zeros(6), np.zeros(7))
        self.targets_executed = 0
        self.home_requests = 0
        self._echo = struct.pack("<6i6i", *to_q16(ZERO_POSE), *[0] * 6)
        self._last_target_kind: Command | None = None
        self._last_target_t = -math.inf
        self._homing = False
        self._home = np.array(ZERO_POSE)
        self._goal = np.array(ZERO_POSE)

    # --- datagrams -------------------------------------------------------------------
    def handle(self, data: bytes, source, now: float) -> Handled:
        first_event = len(self.session.events)
        actions = self.session.receive(data, source, now)
        replies, homed = [], False
        for action in actions:
            if isinstance(action, Reply):
                replies.append(action)
            elif isinstance(action, Target):
                self._execute(action.pose, action.twist, now, joint_target=False)
                self._note_target(data, Command.EE_TARGETS, now)
            elif isinstance(action, JointTarget):
                self._joint_target(action, data, source, now)
            elif isinstance(action, Home):
                self.go_home(now, action.pose)
                homed = True
        return Handled(replies, self._record(actions, first_event), homed)

    def tick(self, now: float) -> bool:
        """The watchdog; True if it sent the platform home."""
        homed = False
        for action in self.session.tick(now):
            if isinstance(action, Home):
                self.go_home(now, action.pose)
                homed = True
        return homed

    def _joint_target(self, action: JointTarget, data, source, now) -> None:
        positions = np.array(action.positions)
        poses, converged, _ = forward_kinematics(self._legs, positions[None, :], self._goal)
        if not converged[0] or not np.all(np.isfinite(poses[0])):
            self.session.reject(now, "joint targets without a forward-kinematics solution",
                                source)
            return
        twist = task_rates(self._legs, poses[0], positions[:6], np.array(action.velocities))
        pose = self.session.limit_joint_pose(poses[0], now, source)
        if np.any(pose[:5] != poses[0][:5]):      # clamped: the hexapod's rates no longer apply
            twist[:5] = 0.0
        self._execute(pose, twist, now, joint_target=True)
        self._note_target(data, Command.JOINT_TARGETS, now)

    def _execute(self, pose, twist, now, joint_target: bool) -> None:
        self.targets_executed += 1
        self._homing = False
        self._goal = np.array(pose, dtype=float)
        self.twin.set_goal(pose, twist, now, joint_target)

    def _note_target(self, data, kind, now) -> None:
        # The real controller echoes the first 48 bytes of the last target's payload.
        self._echo = bytes(data[10:58])
        self._last_target_kind, self._last_target_t = kind, now

    def go_home(self, now: float, pose=ZERO_POSE) -> None:
        """To the zero pose (the seat on the whole turn pose gives) along the limited path."""
        self.home_requests += 1
        self._homing = True
        self._home = np.array(pose, dtype=float)
        self._goal = self._home.copy()
        self.twin.set_goal(self._home, np.zeros(6), now)

    def place(self, pose, seat_rate: float, now: float) -> None:
        """Before the first advance: the platform at pose (6), the seat turning at seat_rate
        [rad/s], as the session's last target (a replay that starts mid-session)."""
        self.twin.place(pose, seat_rate)
        self.session.place(pose, now)
        self._goal = np.array(pose, dtype=float)

    def _record(self, actions, first_event) -> TargetRecord | None:
        frame = self.session.last_frame
        if frame is None or frame.command not in (Command.EE_TARGETS, Command.JOINT_TARGETS):
            return None
        executed = any(isinstance(a, (Target, JointTarget)) for a in actions)
        rejected = any(e.kind == "rejected" for e in self.session.events[first_event:])
        clamped = any(e.kind == "clamped" for e in self.session.events[first_event:])
        outcome = "rejected" if not executed or rejected else \
            ("clamped" if clamped else "executed")
        count = 12 if frame.command == Command.EE_TARGETS else 14
        values = from_q16(struct.unpack_from(f"<{count}i", frame.payload))
        return TargetRecord(frame.packet_id, Command(frame.command).name, outcome,
                            tuple(values))

    # --- the twin --------------------------------------------------------------------
    def advance_to(self, t: float) -> None:
        self.twin.advance_to(t)

    def time(self) -> float:
        return self.twin.time()

    def status(self) -> TwinStatus:
        return self.twin.status()

    def motion_data(self, status: TwinStatus, now_ms: int) -> bytes:
        """The MOTION_DATA frame of status, packet_id now_ms (the controller's ms clock)."""
        if self._homing and np.all(np.abs(status.platform_target[:6] - self._home)
                                   < HOME_TOLERANCE):
            self._homing = False
        if self._homing:
            motion = MotionState.ZEROING
        elif self.session.client is not None and \
                status.t - self._last_target_t < NEW_TARGET_S and self._last_target_kind:
            motion = (MotionState.NEW_EE_TARGET if self._last_target_kind == Command.EE_TARGETS
                      else MotionState.NEW_JOINT_TARGET)
        else:
            motion = MotionState.IDLE
        echo = from_q16(struct.unpack("<12i", self._echo))
        rates = np.array(status.joint_velocities, dtype=float)
        rates[6] *= SEAT_RATE_SCALE
        data = MotionData(
            sys_state=int(ControllerState.RUNNING), motion_state=int(motion),
            drive_state=tuple(int(f) & 0xFFFF for f in status.drive_flags),
            jpos=tuple(status.joint_positions), jvel=tuple(rates),
            ik_state=0 if status.ik_status == 0 else 1, fk_state=0,
            jposref=tuple(status.joint_references[:7]),
            jvelref=tuple(status.joint_references[7:]),
            positions=tuple(echo[:6]), velocities=tuple(echo[6:]))
        return encode_frame(now_ms, Command.MOTION_DATA, data.payload())
