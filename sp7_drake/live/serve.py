"""`sp7 serve-twin`: the twin speaks the controller's side of the SP7 protocol, paced to the
wall clock.

One loop, one thread: wait for a datagram or the next command period, feed every datagram
to the session (sp7_drake.live.session: replies, targets clamped into the box and the speed
limits, home on RESET/HALT/ZERO/DISCONNECT and the watchdog), advance the twin one command
period (sp7_drake.live.controller_twin), stream MOTION_DATA to the connected client every
MOTION_PERIOD_S and log. The deadline monitor: the command period ending at simulated time
T may be computed from wall time T on (the clock runs from the server's start) and is due
by T + period; a later finish counts its plant steps as late and is logged as an event.
"""

from __future__ import annotations

import contextlib
import dataclasses
import gc
import json
import math
import pathlib
import select
import struct
import time

import numpy as np

from sp7_drake.live.controller_twin import ControllerTwin, TwinStatus
from sp7_drake.live.logs import CsvStream, endpoint_text, event_columns
from sp7_drake.live.protocol import (Command, ControllerState, FrameError, MotionData,
                                     MotionState, ZERO_POSE, encode_frame, from_q16,
                                     to_q16)
from sp7_drake.live.session import (WATCHDOG_S, ControllerSession, Event, Home, JointTarget,
                                    Reply, SessionLimits, Target)
from sp7_drake.live.udp import bound_socket, drain, send
from sp7_drake.mca.params import box_bounds, envelope_si
from sp7_drake.mca.summary import POSE_AXES
from sp7_drake.mechanism.geometry import leg_vectors
from sp7_drake.mechanism.kinematics import forward_kinematics
from sp7_drake.outputs import json_safe

MOTION_PERIOD_S = 0.0125
"""MOTION_DATA period of the real controller [s] (80 Hz, docs/sp7_protocol.md section 6)."""
HOME_TOLERANCE = 1e-5
"""Distance [m, rad] per axis within which the platform target counts as at the zero pose."""
WARM_UP_S = 0.2
"""Simulated time the twin runs at rest before it serves [s] (its clock starts there)."""
DATAGRAMS_PER_PASS = 64
"""Datagrams handled between two looks at the clock (the rest wait in the socket)."""
NEW_TARGET_S = 0.1
"""How long after a target MOTION_DATA reports NEW_EE_TARGET / NEW_JOINT_TARGET [s]."""


@dataclasses.dataclass(frozen=True)
class ServeOptions:
    bind: tuple[str, int] = ("127.0.0.1", 18004)
    duration_s: float | None = None     # None: until stopped
    watchdog_s: float = WATCHDOG_S
    log_rate_hz: float = 125.0
    command_rate_hz: float = 250.0
    scheduling: str = "normal"          # what the process runs at (reported in the summary)


class TwinServer:
    """Build with the pipeline parts and an output folder (the staging folder), then run."""

    def __init__(self, parts, options: ServeOptions, out: pathlib.Path, meshcat=None,
                 clock=time.monotonic):
        self.options = options
        self.parts = parts
        self.clock = clock
        self.twin = ControllerTwin(parts, options.command_rate_hz, meshcat)
        lower, upper = box_bounds(parts.commanded_mca.workspace)
        speed, _ = envelope_si(parts.commanded_mca.envelope)
        self.session = ControllerSession(
            SessionLimits(tuple(lower), tuple(upper), tuple(speed)), options.watchdog_s)
        self._legs = leg_vectors(parts.geometry)
        # Compile the forward kinematics now, not at the first JOINT_TARGETS of a session.
        forward_kinematics(self._legs, np.zeros((1, 7)), np.array(ZERO_POSE))
        self._box = box_bounds(parts.mca.workspace)   # the prescribed box, judged on the true pose
        self.out = out
        # The socket and logs opened so far are closed if a later one cannot be opened.
        with contextlib.ExitStack() as opened:
            self.sock = opened.enter_context(bound_socket(options.bind, "--bind"))
            self._platform = CsvStream(out / "platform.csv", ("t",) + POSE_AXES)
            opened.callback(self._platform.close)
            self._joints = CsvStream(out / "joints.csv", (
                "t", *[f"q{j}" for j in range(7)], *[f"qd{j}" for j in range(7)],
                *[f"qref{j}" for j in range(7)], *[f"qdref{j}" for j in range(7)],
                *[f"tau{j}" for j in range(7)], "ik_status"))
            opened.callback(self._joints.close)
            self._targets = CsvStream(out / "targets.csv", (
                "t", "packet_id", "command", "source", "outcome",
                *[f"v{i}" for i in range(14)]))
            opened.callback(self._targets.close)
            self._events = CsvStream(out / "events.csv", event_columns())
            opened.callback(self._events.close)
            self._opened = opened.pop_all()
        self._events_logged = 0
        self.counts = {"datagrams": 0, "targets": 0, "motion_data_sent": 0, "replies": 0,
                       "home_requests": 0}
        self.late_steps = 0
        self.steps = 0
        self.worst_lateness_s = 0.0
        self._echo = struct.pack("<6i6i", *to_q16(ZERO_POSE), *[0] * 6)
        self._last_target_kind: Command | None = None
        self._last_target_t = -math.inf
        self._homing = False
        self._goal = np.array(ZERO_POSE)
        self._previous_fk: tuple[np.ndarray, float] | None = None
        self._max_beyond = np.full(6, -np.inf)
        self.started_monotonic = None

    # --- datagrams -------------------------------------------------------------------
    def handle(self, data: bytes, source, now: float) -> None:
        self.counts["datagrams"] += 1
        first_event = len(self.session.events)
        actions = self.session.receive(data, source, now)
        for action in actions:
            if isinstance(action, Reply):
                send(self.sock, action.data, action.destination)
                self.counts["replies"] += 1
            elif isinstance(action, Target):
                self._execute(action.pose, action.twist, now)
                self._note_target(data, Command.EE_TARGETS, now)
            elif isinstance(action, JointTarget):
                self._joint_target(action, data, source, now)
            elif isinstance(action, Home):
                self.counts["home_requests"] += 1
                self._go_home(now)
        self._log_target(source, now, actions, first_event)
        self._flush_events()

    def _joint_target(self, action: JointTarget, data, source, now) -> None:
        poses, converged, _ = forward_kinematics(
            self._legs, np.array(action.positions)[None, :], self._goal)
        if not converged[0] or not np.all(np.isfinite(poses[0])):
            self.session.reject(now, "joint targets without a forward-kinematics solution",
                                source)
            return
        pose = self.session.limit_pose(poses[0], now, source)
        twist = np.zeros(6)
        if self._previous_fk is not None and 0.0 < now - self._previous_fk[1] < 0.1:
            twist = (pose - self._previous_fk[0]) / (now - self._previous_fk[1])
        self._previous_fk = (pose, now)
        self._execute(pose, twist, now)
        self._note_target(data, Command.JOINT_TARGETS, now)

    def _execute(self, pose, twist, now) -> None:
        self.counts["targets"] += 1
        self._homing = False
        self._goal = np.array(pose, dtype=float)
        self.twin.set_goal(pose, twist, now)

    def _note_target(self, data, kind, now) -> None:
        # The real controller echoes the first 48 bytes of the last target's payload.
        self._echo = bytes(data[10:58])
        self._last_target_kind, self._last_target_t = kind, now

    def _go_home(self, now) -> None:
        self._homing = True
        self._previous_fk = None
        self._goal = np.array(ZERO_POSE)
        self.twin.set_goal(ZERO_POSE, np.zeros(6), now)

    def _log_target(self, source, now, actions, first_event) -> None:
        frame = self.session.last_frame
        if frame is None or frame.command not in (Command.EE_TARGETS, Command.JOINT_TARGETS):
            return
        executed = any(isinstance(a, (Target, JointTarget)) for a in actions)
        clamped = any(e.kind == "clamped" for e in self.session.events[first_event:])
        outcome = "rejected" if not executed else ("clamped" if clamped else "executed")
        count = 12 if frame.command == Command.EE_TARGETS else 14
        values = from_q16(struct.unpack_from(f"<{count}i", frame.payload))
        self._targets.row([now, frame.packet_id, Command(frame.command).name,
                           endpoint_text(source), outcome,
                           *values, *[""] * (14 - count)])

    def _flush_events(self) -> None:
        for event in self.session.events:
            self._events.row([event.t, event.kind, event.detail, endpoint_text(event.source)])
        self._events_logged += len(self.session.events)
        self.session.events.clear()

    # --- the loop --------------------------------------------------------------------
    def motion_data(self, status: TwinStatus, now_ms: int) -> bytes:
        if self._homing and np.all(np.abs(status.platform_target[:6] - ZERO_POSE)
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
        data = MotionData(
            sys_state=int(ControllerState.RUNNING), motion_state=int(motion),
            drive_state=tuple(int(f) & 0xFFFF for f in status.drive_flags),
            jpos=tuple(status.joint_positions), jvel=tuple(status.joint_velocities),
            ik_state=0 if status.ik_status == 0 else 1, fk_state=0,
            jposref=tuple(status.joint_references[:7]),
            jvelref=tuple(status.joint_references[7:]),
            positions=tuple(echo[:6]), velocities=tuple(echo[6:]))
        return encode_frame(now_ms, Command.MOTION_DATA, data.payload())

    def _log(self, status: TwinStatus) -> None:
        self._platform.row([status.t, *status.platform_pose])
        self._joints.row([status.t, *status.joint_positions, *status.joint_velocities,
                          *status.joint_references, *status.actuation, status.ik_status])
        lower, upper = self._box
        self._max_beyond = np.maximum(self._max_beyond, np.maximum(
            status.platform_pose - upper, lower - status.platform_pose))

    def run(self, stop=lambda: False) -> dict:
        """Serve until stop() is true or the duration is over; returns the summary."""
        period = 1.0 / self.options.command_rate_hz
        steps_per_period = max(1, round(period / self.parts.plant_options.time_step_s))
        log_period = 1.0 / self.options.log_rate_hz
        # What was built lives as long as the run: keep the cyclic collector off it, so its
        # passes stay short (a full pass over the built twin took 0.17 s here, 3 us after).
        # Warm up at rest before the clock starts (first calls compile and allocate), so
        # that the first served periods meet their deadlines.
        self.twin.advance_to(WARM_UP_S)
        self.motion_data(self.twin.status(), 0)
        gc.freeze()
        start = self.clock() - self.twin.time()   # simulated time = time since start
        self.started_monotonic = start
        next_sim = self.twin.time() + period
        next_motion, next_log = next_sim, next_sim
        wall_start = time.perf_counter()
        try:
            while not stop():
                now = self.clock() - start
                if self.options.duration_s is not None and \
                        now - WARM_UP_S >= self.options.duration_s:
                    break
                wait = next_sim - now
                if wait > 0:
                    select.select([self.sock], [], [], wait)
                # A bounded share per pass, so a flood cannot starve the twin.
                for data, source in drain(self.sock, DATAGRAMS_PER_PASS):
                    self.handle(data, source, self.clock() - start)
                now = self.clock() - start
                for action in self.session.tick(now):
                    if isinstance(action, Home):
                        self.counts["home_requests"] += 1
                        self._go_home(now)
                self._flush_events()
                if now < next_sim:
                    continue
                self.twin.advance_to(next_sim)
                done = self.clock() - start
                self.steps += steps_per_period
                lateness = done - (next_sim + period)
                if lateness > 0:
                    self.late_steps += steps_per_period
                    self.worst_lateness_s = max(self.worst_lateness_s, lateness)
                    self.session.events.append(Event(done, "late", (
                        f"the period ending at {next_sim:.4f} s finished "
                        f"{1e3 * lateness:.2f} ms after its deadline")))
                status = None
                while next_log <= next_sim + 1e-9:
                    status = status or self.twin.status()
                    self._log(status)
                    next_log += log_period
                if self.session.client is not None and done >= next_motion:
                    status = status or self.twin.status()
                    try:
                        frame = self.motion_data(status, int(done * 1000))
                    except FrameError as e:   # never expected: the values are the twin's
                        self.session.events.append(Event(done, "not_sent",
                                                         f"MOTION_DATA: {e}"))
                    else:
                        if send(self.sock, frame, self.session.client):
                            self.counts["motion_data_sent"] += 1
                    next_motion = max(next_motion + MOTION_PERIOD_S, done)
                next_sim += period
        finally:
            wall = time.perf_counter() - wall_start
            self.close()
        return self.summary(wall)

    def close(self) -> None:
        """Close the socket and finish the logs."""
        self._opened.close()

    def summary(self, wall_s: float) -> dict:
        simulated = self.twin.time()
        beyond = self._max_beyond
        axes_scale = np.array([1e3] * 3 + [math.degrees(1.0)] * 3)
        return json_safe({
            "bind": f"{self.options.bind[0]}:{self.options.bind[1]}",
            "clock_origin_monotonic_s": self.started_monotonic,
            "simulated_s": simulated, "wall_s": wall_s,
            "plant_step_s": self.parts.plant_options.time_step_s,
            "loop_model": self.parts.plant_options.loop_model,
            "command_rate_hz": self.options.command_rate_hz,
            "scheduling": self.options.scheduling,
            "deadline": {"steps": self.steps, "late_steps": self.late_steps,
                         "late_share": self.late_steps / self.steps if self.steps else 0.0,
                         "worst_lateness_ms": 1e3 * self.worst_lateness_s},
            "datagrams": self.counts["datagrams"],
            "session": dict(self.session.counts),
            "targets_executed": self.counts["targets"],
            "targets_logged": self._targets.rows,
            "replies_sent": self.counts["replies"],
            "motion_data_sent": self.counts["motion_data_sent"],
            "home_requests": self.counts["home_requests"],
            "events": self._events_logged,
            "true_pose_beyond_box_mm_deg": dict(zip(POSE_AXES, (beyond * axes_scale).tolist())),
            "true_pose_inside_box": bool(np.all(beyond <= 0.0)),
        })


def write_summary(out: pathlib.Path, summary: dict) -> None:
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
