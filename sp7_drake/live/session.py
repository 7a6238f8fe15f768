"""The controller's side of an SP7 session as pure logic: datagrams in, replies, targets and
events out (no socket, no clock of its own: the caller passes the time).

What the lab's clients need (docs/sp7_protocol.md, sections 3, 6 and 12): a CMD_REPLY to CONNECT, DISCONNECT,
RESET, HALT, START, STOP and ZERO that echoes packet_id and the command, code 0 (ok) or -1
(unable), sent to the request's source; EE_TARGETS and JOINT_TARGETS from the connected client
drive the platform. What a person in the seat needs: nothing is executed as given unless it
is safe. Frames of the wrong size or magic, unknown commands, targets from anyone but the
connected client, targets outside the box (clamped into it) and jumps faster than the
platform's speed limits (clamped to them) are logged with the reason; a client silent for
longer than the watchdog, RESET, HALT and ZERO send the platform home (to the zero pose along
the twin's rate-limited path).

The seat turns without end stops (the real controller took it to 300 deg on JOINT_TARGETS):
a joint target's yaw is not clamped; an EE target's yaw is clamped into the box's yaw range
modulo a turn, taken on the turn nearest the last target (so the seat never unwinds a turn
on an EE target); home is the zero pose on the whole turn nearest the seat.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from sp7_drake.live.protocol import (Command, CommandReply, EeTargets, Frame, FrameError,
                                     JointTargets, ReplyCode, ZERO_POSE, decode_frame,
                                     encode_frame)

WATCHDOG_S = 2.0
"""Silence after which the session ends [s]: the lab's C# client declares the controller
lost after 2 s without a datagram, and both clients send ALIVE at least every 0.5 s."""
JITTER_S = 0.02
"""Arrival jitter [s] the speed check allows: two targets the network delivers together are
as far apart as the client meant, not a jump."""
_REPLIED = (Command.CONNECT, Command.DISCONNECT, Command.RESET, Command.HALT, Command.START,
            Command.STOP, Command.ZERO)


@dataclasses.dataclass(frozen=True)
class SessionLimits:
    """The box [min, max] per pose axis (x, y, z [m], roll, pitch, yaw [rad]) and the fastest
    a target may move per pose axis [m/s, rad/s]."""

    lower: tuple[float, ...]
    upper: tuple[float, ...]
    speed: tuple[float, ...]


@dataclasses.dataclass(frozen=True)
class Reply:
    data: bytes
    destination: tuple


@dataclasses.dataclass(frozen=True)
class Target:
    """A pose target to execute (already inside the box and the speed limits)."""

    pose: tuple[float, ...]
    twist: tuple[float, ...]
    packet_id: int


@dataclasses.dataclass(frozen=True)
class JointTarget:
    positions: tuple[float, ...]
    velocities: tuple[float, ...]
    packet_id: int


@dataclasses.dataclass(frozen=True)
class Home:
    """Bring the platform back to the zero pose (rate- and acceleration-limited): pose is the
    zero pose with the seat on its nearest whole turn."""

    reason: str
    pose: tuple[float, ...] = ZERO_POSE


def nearest_turn(yaw: float) -> float:
    """The whole turn (a multiple of 2 pi) nearest yaw [rad]."""
    return 2.0 * math.pi * round(yaw / (2.0 * math.pi))


def home_pose(yaw: float) -> np.ndarray:
    """The zero pose with the seat on the whole turn nearest yaw [rad]."""
    pose = np.array(ZERO_POSE)
    pose[5] = nearest_turn(yaw)
    return pose


@dataclasses.dataclass(frozen=True)
class Event:
    t: float
    kind: str       # "connected", "disconnected", "rejected", "clamped", "home", "command"
    detail: str
    source: tuple | None = None


class ControllerSession:
    """Feed datagrams with `receive(data, source, now)` and the clock with `tick(now)`; each
    returns the actions (Reply, Target, JointTarget, Home) and appends to `events`."""

    def __init__(self, limits: SessionLimits, watchdog_s: float = WATCHDOG_S):
        self.limits = limits
        self.watchdog_s = watchdog_s
        self.client: tuple | None = None
        self.last_heard: float | None = None
        self.events: list[Event] = []
        self.counts = {"accepted": 0, "rejected": 0}
        self.last_frame: Frame | None = None    # the last datagram received, if it decoded
        self._last_target: tuple[np.ndarray, float] | None = None
        self._home = np.array(ZERO_POSE)

    def place(self, pose, now: float) -> None:
        """The platform is at pose (6) at time now: targets are checked from there and home
        is the zero pose on the seat's nearest turn (a replay starting mid-session)."""
        pose = np.array(pose, dtype=float)
        self._last_target = (pose, now)
        self._home = home_pose(pose[5])

    def _homing(self, now: float, reason: str) -> Home:
        """Home from the last target (or the last home): the new last target."""
        yaw = self._last_target[0][5] if self._last_target is not None else self._home[5]
        self._home = home_pose(yaw)
        self._last_target = (self._home.copy(), now)
        return Home(reason, tuple(self._home))

    def _event(self, now, kind, detail, source=None):
        self.events.append(Event(now, kind, detail, source))

    def _reject(self, now, reason, source):
        self.counts["rejected"] += 1
        self._event(now, "rejected", reason, source)
        return []

    def receive(self, data: bytes, source: tuple, now: float) -> list:
        self.last_frame = None
        try:
            frame = decode_frame(data)
        except FrameError as e:
            return self._reject(now, str(e), source)
        self.last_frame = frame
        command = Command(frame.command)
        if command in (Command.CMD_REPLY, Command.MOTION_DATA):
            return self._reject(now, f"{command.name} is sent by the controller, not to it",
                                source)
        if command == Command.CONNECT:
            return self._connect(frame, source, now)
        if source != self.client:
            return self._reject(now, f"{command.name} from {source}, which is not the "
                                f"connected client ({self.client})", source)
        self.last_heard = now
        self.counts["accepted"] += 1
        actions: list = []
        if command in _REPLIED:
            actions.append(self._reply(frame, source, ReplyCode.OK))
            self._event(now, "command", command.name, source)
        if command == Command.DISCONNECT:
            self._event(now, "disconnected", "DISCONNECT", source)
            self.client = None
            actions.append(self._homing(now, "DISCONNECT"))
        elif command in (Command.RESET, Command.HALT, Command.ZERO):
            actions.append(self._homing(now, command.name))
            self._event(now, "home", command.name, source)
        elif command == Command.EE_TARGETS:
            actions += self._ee_target(frame, now, source)
        elif command == Command.JOINT_TARGETS:
            j = JointTargets.from_payload(frame.payload)
            actions.append(JointTarget(j.positions, j.velocities, frame.packet_id))
        return actions

    def _connect(self, frame, source, now):
        if self.client is not None and source != self.client:
            self.counts["rejected"] += 1
            self._event(now, "rejected", f"CONNECT from {source} while {self.client} is "
                        "connected", source)
            return [self._reply(frame, source, ReplyCode.UNABLE)]
        self.counts["accepted"] += 1
        if self.client is None:  # a new session starts from the platform's zero pose
            self._last_target = (self._home.copy(), now)
        self.client, self.last_heard = source, now
        self._event(now, "connected", "CONNECT", source)
        return [self._reply(frame, source, ReplyCode.OK)]

    @staticmethod
    def _reply(frame, source, code: ReplyCode) -> Reply:
        payload = CommandReply(frame.command, int(code)).payload()
        return Reply(encode_frame(frame.packet_id, Command.CMD_REPLY, payload), source)

    def _ee_target(self, frame, now, source):
        target = EeTargets.from_payload(frame.payload)
        pose = self.limit_pose(np.array(target.positions), now, source)
        return [Target(tuple(pose), tuple(target.velocities), frame.packet_id)]

    def limit_pose(self, pose: np.ndarray, now: float, source=None) -> np.ndarray:
        """An EE target's pose (6) clamped into the box (yaw modulo a turn, on the turn
        nearest the last target), then to the speed limits from the last executed target
        (each clamp logged); it becomes the last executed target."""
        lower, upper = np.array(self.limits.lower), np.array(self.limits.upper)
        inside = np.clip(pose, lower, upper)
        self._log_clamp(now, source, inside != pose)
        reference = self._last_target[0][5] if self._last_target is not None else self._home[5]
        inside[5] += nearest_turn(reference - inside[5])
        return self._speed_limited(inside, now, source)

    def limit_joint_pose(self, pose: np.ndarray, now: float, source=None) -> np.ndarray:
        """A joint target's task pose (6): the hexapod's axes clamped into the box, the
        seat's yaw as it is (no end stop), then the speed limits (each clamp logged); it
        becomes the last executed target."""
        lower, upper = np.array(self.limits.lower), np.array(self.limits.upper)
        inside = pose.copy()
        inside[:5] = np.clip(pose[:5], lower[:5], upper[:5])
        self._log_clamp(now, source, inside != pose)
        return self._speed_limited(inside, now, source)

    def _log_clamp(self, now, source, clamped: np.ndarray) -> None:
        if np.any(clamped):
            axes = [a for a, bad in zip("x y z roll pitch yaw".split(), clamped) if bad]
            self._event(now, "clamped", f"target outside the box in {', '.join(axes)}", source)

    def _speed_limited(self, pose: np.ndarray, now: float, source) -> np.ndarray:
        if self._last_target is not None:
            previous, then = self._last_target
            step = np.array(self.limits.speed) * (max(now - then, 0.0) + JITTER_S)
            limited = np.clip(pose, previous - step, previous + step)
            if np.any(limited != pose):
                self._event(now, "clamped", "target jumps faster than the speed limits", source)
            pose = limited
        self._last_target = (pose, now)
        return pose

    def reject(self, now: float, reason: str, source=None) -> None:
        """Count and log a datagram the caller could not execute after all (e.g. joint
        targets without a forward-kinematics solution)."""
        self.counts["accepted"] -= 1
        self._reject(now, reason, source)

    def tick(self, now: float) -> list:
        """The watchdog: a connected client silent for watchdog_s ends the session."""
        if self.client is not None and self.last_heard is not None and \
                now - self.last_heard > self.watchdog_s:
            self._event(now, "disconnected", f"watchdog: nothing for {self.watchdog_s:g} s",
                        self.client)
            self.client = None
            return [self._homing(now, "watchdog")]
        return []
