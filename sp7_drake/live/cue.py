"""`sp7 cue`: the cueing manager. Game plugin datagrams in (UDP :22608), the MCA Diagram run
live at its rate, EE_TARGETS (or JOINT_TARGETS) out to an SP7 controller (UDP :18004),
the lab's control words on UDP :22609.

One loop, one thread, paced by the MCA's ticks. The session with the controller: CONNECT
(retried every RETRY_S until a CMD_REPLY that echoes its packet_id), ALIVE every ALIVE_S while
connected, one packet_id counter for every datagram sent (as the lab's clients). A plugin
session starts with its first datagram while started; its first `grace` ticks only filter
(the lab's 103), then every tick sends a target. Every target passes the motion envelope
from the controller's zero pose (so the first one does not jump from 0.401 m to the MCA's
neutral) and is checked inside the prescribed box after Q16.16 truncation; none outside is
ever sent. Input lost for `input_timeout_s` (no valid datagram) washes out: the MCA is fed the
vehicle at rest, so it returns to neutral within its tilt and rate limits; then RESET ends
the session (the controller takes the platform home).

Control words (docs/sp7_protocol.md section 8): CONN (connect; "OK" once connected), STRT
("OK" if connected, else "NO"; nothing if already started), STOP (RESET; "OK", or "NO" when
not connected), DISC (DISCONNECT; unlike the lab's manager it also clears `started`), STAT
("msgReceived <n> motionDataReceived <m>"), QUIT ("OK", RESET and DISCONNECT if connected,
exit; the plugin's datagrams that came before it are read and counted first: they wait on
another socket, which this loop may not have read since). "ENDSESSION" goes to the last control sender when input loss ends a session.
"""

from __future__ import annotations

import contextlib
import dataclasses
import enum
import gc
import math
import pathlib
import select
import time

import numpy as np
from pydrake.systems.analysis import Simulator

from sp7_drake.live.follower import EnvelopeFollower, follower_limits
from sp7_drake.live.intake import DatagramIntake, IntakeLimits
from sp7_drake.live.logs import CsvStream, PerSecondLimit, endpoint_text, event_columns
from sp7_drake.live.plugin import (DatagramError, decode_control, decode_plugin,
                                   propagate_attitude, sample_attitude, vehicle_motion)
from sp7_drake.live.protocol import (Command, CommandReply, EeTargets, FrameError,
                                     JointTargets, ReplyCode, ZERO_POSE, decode_frame,
                                     encode_frame, from_q16, to_q16)
from sp7_drake.live.resampler import PluginResampler
from sp7_drake.live.udp import bound_socket, drain, send
from sp7_drake.mca.pipeline import make_cueing, mpc_of
from sp7_drake.mca.params import ClassicalMcaParams, box_bounds, envelope_si, neutral_pose
from sp7_drake.mca.summary import POSE_AXES
from sp7_drake.mechanism.geometry import Sp7Geometry, leg_vectors
from sp7_drake.mechanism.kinematics import inverse_kinematics
from sp7_drake.outputs import json_safe
from sp7_drake.units import REST_SPECIFIC_FORCE

ALIVE_S = 0.5
"""ALIVE period while connected [s] (the lab's C++ client)."""
RETRY_S = 0.5
"""CONNECT retry period [s]."""
GRACE_TICKS = 103
"""Ticks of a new session that only filter (the lab's gracePeriod)."""
WASHED_OUT = np.array([1e-3] * 3 + [math.radians(0.1)] * 3)
"""Distance of the reference from neutral [m, rad] below which the washout is complete."""
MAX_WASHOUT_S = 30.0
"""Longest a washout may run before RESET ends the session anyway [s]."""
CONTROLLER_SILENCE_S = 1.0
"""While connected, MOTION_DATA missing this long [s] after the session's stream began means
the controller no longer serves this session (its watchdog ended it, or it restarted): the
cue says so and connects again. The controller streams MOTION_DATA at 80 Hz; the lab's C#
client gives up after 2 s. A controller that never streams is not judged by it."""
REJECTIONS_LOGGED_PER_S = 20
"""Rejected datagrams logged one by one per second in events.csv; the rest of a second's are
counted in one line."""
PLUGIN_INTAKE = IntakeLimits(budget_s=1.5e-3, total_s=2.5e-3)
"""Per MCA tick (8 ms at 125 Hz): plugin datagrams handled for 1.5 ms, then shed (but for the
plugin session's own source) up to 2.5 ms in all (sp7_drake.live.intake)."""
LINK_INTAKE = IntakeLimits(budget_s=0.3e-3, total_s=0.6e-3)
"""The same for the controller's socket (its own datagrams count as priority) and the control
words' (every word does: the operator's); with the MPC's 4 ms a tick stays below 8 ms."""


class Link(enum.Enum):
    IDLE = "idle"
    CONNECTING = "connecting"
    CONNECTED = "connected"


@dataclasses.dataclass(frozen=True)
class CueOptions:
    listen: tuple[str, int] = ("127.0.0.1", 22608)
    control: tuple[str, int] = ("127.0.0.1", 22609)
    controller: tuple[str, int] = ("127.0.0.1", 18004)
    joint_targets: bool = False
    grace_ticks: int = GRACE_TICKS
    input_timeout_s: float = 0.5
    connect_tries: int = 0              # 0: retry until connected
    wait_for_control: bool = False      # False: connect and start on its own
    attitude: str = "plugin"            # "plugin" (fields 4-6) or "rates" (integrated)
    plugin: str = "xplane"              # the datagram's layout: "xplane" or "msfs"
    duration_s: float | None = None
    delay_s: float = 0.025


class LiveMca:
    """The MCA Diagram (classical, or the MPC of cueing: sp7_drake.mca.pipeline.Cueing)
    stepped one tick at a time with the sample it is given."""

    def __init__(self, params: ClassicalMcaParams, cueing=None):
        if cueing is not None and cueing.kind == "mpc-preview":
            raise ValueError("mpc-preview needs the motion's future: it runs offline only")
        self.dt = 1.0 / params.sample_rate_hz
        self.diagram = make_cueing(params, cueing)
        self.mpc = mpc_of(self.diagram)
        self.simulator = Simulator(self.diagram)
        self.context = self.simulator.get_mutable_context()
        self._input = self.diagram.GetInputPort("vehicle_motion")
        self._reference = self.diagram.GetOutputPort("platform_reference")
        self._tilt = self.diagram.GetOutputPort("tilt")
        self._input.FixValue(self.context, np.array([*REST_SPECIFIC_FORCE, 0.0, 0.0, 0.0]))
        self.simulator.Initialize()
        self.k = 0

    def step(self, motion: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The platform reference (12) and tilt (2) after the next sample of motion (6)."""
        self._input.FixValue(self.context, motion)
        # Stop half a sample after the update at k dt, so the outputs hold sample k.
        self.simulator.AdvanceTo((self.k + 0.5) * self.dt)
        self.k += 1
        return (self._reference.Eval(self.context).copy(), self._tilt.Eval(self.context).copy())


class CueManager:
    def __init__(self, params: ClassicalMcaParams, prescribed: ClassicalMcaParams,
                 options: CueOptions, out: pathlib.Path, geometry: Sp7Geometry | None = None,
                 clock=time.monotonic, cueing=None):
        self.params, self.options, self.clock = params, options, clock
        self.dt = 1.0 / params.sample_rate_hz
        self.mca = LiveMca(params, cueing)
        self.cueing = "classical" if cueing is None else cueing.kind
        self.neutral = np.array(neutral_pose(params))
        lower, upper = box_bounds(params.workspace)
        speed, acceleration = envelope_si(params.envelope)
        self._limits = follower_limits(speed, acceleration, lower, upper, self.dt)
        self._lower, self._upper = box_bounds(prescribed.workspace)
        self._legs = leg_vectors(geometry or Sp7Geometry())
        # Sockets and logs opened so far are closed if a later one cannot be opened.
        with contextlib.ExitStack() as opened:
            self.plugin_sock = opened.enter_context(bound_socket(options.listen, "--listen"))
            self.control_sock = opened.enter_context(bound_socket(options.control, "--control"))
            self.controller_sock = opened.enter_context(
                bound_socket(("127.0.0.1", 0), "the controller link"))
            self._sent = CsvStream(out / "sent.csv", (
                "t", "packet_id", "command", *[f"v{i}" for i in range(14)]))
            opened.callback(self._sent.close)
            self._reference = CsvStream(out / "reference.csv", (
                "t", "fx", "fy", "fz", "wx", "wy", "wz", *POSE_AXES,
                *[f"v{a}" for a in POSE_AXES], "tilt_roll", "tilt_pitch"))
            opened.callback(self._reference.close)
            self._events = CsvStream(out / "events.csv", event_columns())
            opened.callback(self._events.close)
            self._opened = opened.pop_all()
        self.resampler = PluginResampler(options.delay_s)
        self.resampler_totals: dict[str, int] = {}
        self.link = Link.IDLE
        self.started = False
        self.streaming = False     # a plugin session is active
        self.washing_out: float | None = None
        self.grace_left = 0
        self.packet_id = 0
        self.connect_id: int | None = None
        self.connect_tries = 0
        self.next_retry = math.inf
        self.next_alive = math.inf
        self.control_reply_to = None
        self.pending_conn_reply = None
        self.quit = False
        self._ramp: EnvelopeFollower | None = None
        self._previous_joints: np.ndarray | None = None
        self._attitude: np.ndarray | None = None
        self._last_plugin_t: float | None = None
        self.counts = {"plugin_datagrams": 0, "plugin_invalid": 0, "plugin_stale": 0,
                       "plugin_ignored": 0,
                       "control_words": 0, "control_invalid": 0, "controller_datagrams": 0,
                       "motion_data": 0, "controller_invalid": 0, "connect_sent": 0,
                       "alive_sent": 0, "targets_sent": 0, "reset_sent": 0,
                       "disconnect_sent": 0, "sessions": 0, "washouts": 0,
                       "late_ticks": 0, "ticks": 0, "clamped_targets": 0}
        self.counts.update({"controller_silences": 0, "refused_replies": 0})
        self.started_monotonic: float | None = None
        self._start = 0.0
        self._plugin_source = None
        self._last_motion_data: float | None = None   # this session's last MOTION_DATA
        self._targets_since_motion_data = 0
        self._rejections = PerSecondLimit(REJECTIONS_LOGGED_PER_S)
        self.intakes = {
            sock: DatagramIntake(lambda limit, s=sock: drain(s, limit), handler, priority,
                                 self.clock, limits)
            for sock, handler, priority, limits in (   # handlers looked up at each call
                (self.plugin_sock, lambda data, source: self.plugin_datagram(data, source),
                 lambda data, source: source == self._plugin_source, PLUGIN_INTAKE),
                (self.control_sock, lambda data, source: self._control(data, source),
                 lambda data, source: True, LINK_INTAKE),
                (self.controller_sock,
                 lambda data, source: self.controller_datagram(data, source),
                 lambda data, source: source == self.options.controller, LINK_INTAKE))}

    # --- helpers ---------------------------------------------------------------------
    def now(self) -> float:
        return self.clock() - self._start

    def event(self, kind: str, detail: str, source=None) -> None:
        now = self.now()
        if kind == "rejected" and not self._rejections.allow(now):
            return
        self._unlogged_rejections()
        self._events.row([now, kind, detail, endpoint_text(source)])

    def _unlogged_rejections(self, finish: bool = False) -> None:
        for row in self._rejections.summary_rows(finish):
            self._events.row(row)

    def _send_controller(self, command: Command, payload: bytes = b"", values=()) -> int:
        packet_id = self.packet_id
        self.packet_id = (self.packet_id + 1) & 0xFFFFFFFF
        if send(self.controller_sock, encode_frame(packet_id, command, payload),
                self.options.controller):
            self._sent.row([self.now(), packet_id, command.name, *values,
                            *[""] * (14 - len(values))])
        return packet_id

    # --- the controller link ---------------------------------------------------------
    def connect(self) -> None:
        if self.link == Link.CONNECTED:
            return
        self.link = Link.CONNECTING
        self.connect_tries = 0
        self.next_retry = self.now()

    def _retry_connect(self, now: float) -> None:
        if self.link != Link.CONNECTING or now < self.next_retry:
            return
        limit = self.options.connect_tries
        if limit and self.connect_tries >= limit:
            self.event("no_connection", f"no CMD_REPLY to {self.connect_tries} CONNECTs")
            self.link = Link.IDLE
            self.next_retry = math.inf
            return
        if self.connect_tries == 10:
            self.event("no_reply_yet", "no CMD_REPLY to 10 CONNECTs; still trying")
        self.connect_id = self._send_controller(Command.CONNECT)
        self.counts["connect_sent"] += 1
        self.connect_tries += 1
        self.next_retry = now + RETRY_S

    def disconnect(self) -> None:
        if self.link != Link.IDLE:
            self._send_controller(Command.DISCONNECT)
            self.counts["disconnect_sent"] += 1
        self.link = Link.IDLE
        self.started = False
        self._end_session("disconnect", reset=False)

    def controller_datagram(self, data: bytes, source) -> None:
        """One datagram from the controller (CMD_REPLY, MOTION_DATA)."""
        self.counts["controller_datagrams"] += 1
        try:
            frame = decode_frame(data)
        except FrameError as e:
            self.counts["controller_invalid"] += 1
            self.event("rejected", f"from the controller: {e}", source)
            return
        if frame.command == Command.MOTION_DATA:
            self.counts["motion_data"] += 1
            self._last_motion_data = self.now()
            self._targets_since_motion_data = 0
            return
        if frame.command != Command.CMD_REPLY:
            return
        reply = CommandReply.from_payload(frame.payload)
        if reply.code != ReplyCode.OK and not (self.link == Link.CONNECTING and
                                               reply.orig_command == Command.CONNECT):
            self.counts["refused_replies"] += 1
            name = Command(reply.orig_command).name if reply.orig_command in \
                Command._value2member_map_ else f"0x{reply.orig_command:04x}"
            self.event("refused", f"the controller answered {name} with code {reply.code}",
                       source)
        if self.link == Link.CONNECTING and reply.orig_command == Command.CONNECT and \
                frame.packet_id == self.connect_id:
            if reply.code == ReplyCode.OK:
                self.link = Link.CONNECTED
                self.next_alive = self.now() + ALIVE_S
                self._last_motion_data = None   # judged once this session's stream began
                self.next_retry = math.inf
                self.event("connected", f"CMD_REPLY to CONNECT {frame.packet_id}", source)
                if not self.options.wait_for_control:
                    self.started = True
                if self.pending_conn_reply is not None:
                    send(self.control_sock, b"OK", self.pending_conn_reply)
                    self.pending_conn_reply = None
            else:
                self.event("refused", f"CONNECT answered with code {reply.code}", source)

    # --- control words ---------------------------------------------------------------
    def _control(self, data: bytes, source) -> None:
        self.counts["control_words"] += 1
        try:
            word = decode_control(data)
        except DatagramError as e:
            self.counts["control_invalid"] += 1
            self.event("rejected", str(e), source)
            return
        self.control_reply_to = source
        self.event("control", word, source)
        reply = None
        if word == "CONN":
            if self.link == Link.CONNECTED:
                reply = b"OK"
            else:
                self.pending_conn_reply = source
                self.connect()
        elif word == "STRT":
            if not self.started:
                if self.link == Link.CONNECTED:
                    self.started = True
                    reply = b"OK"
                else:
                    reply = b"NO"
        elif word == "STOP":
            if self.link == Link.CONNECTED:
                self._end_session("STOP", reset=True)
                self.started = False
                reply = b"OK"
            else:
                reply = b"NO"
        elif word == "DISC":
            self.disconnect()
        elif word == "STAT":
            reply = (f"msgReceived {self.counts['controller_datagrams']} "
                     f"motionDataReceived {self.counts['motion_data']}").encode()
        elif word == "QUIT":
            reply = b"OK"
            self.quit = True
        if reply is not None:
            send(self.control_sock, reply, source)

    # --- the plugin stream -----------------------------------------------------------
    def plugin_datagram(self, data: bytes, source) -> None:
        """One datagram from the game plugin, received at self.now()."""
        self.counts["plugin_datagrams"] += 1
        try:
            sample = decode_plugin(data)
        except DatagramError as e:
            self.counts["plugin_invalid"] += 1
            self.event("rejected", str(e), source)
            return
        if not self.started:
            self.counts["plugin_ignored"] += 1   # as the lab's manager: not started
            return
        if self.options.attitude == "plugin" or self._attitude is None:
            self._attitude = sample_attitude(sample, self.options.plugin)
        elif self._last_plugin_t is not None and sample.t > self._last_plugin_t:
            omega = vehicle_motion(sample, self._attitude, self.options.plugin)[3:6]
            self._attitude = propagate_attitude(self._attitude, omega,
                                                sample.t - self._last_plugin_t)
        motion = vehicle_motion(sample, self._attitude, self.options.plugin)
        why = self.resampler.add(sample.t, motion, self.now())
        if why is not None:
            self.counts["plugin_stale"] += 1
            self.event("dropped", why, source)
            return
        self._last_plugin_t = sample.t
        if not self.streaming and self.washing_out is None:
            self._start_session(source)

    def _start_session(self, source) -> None:
        self.streaming = True
        self.counts["sessions"] += 1
        self.grace_left = self.options.grace_ticks
        self._ramp = EnvelopeFollower(self._limits, ZERO_POSE)
        self._previous_joints = None
        self._plugin_source = source
        self.event("session", "START SESSION", source)

    def _end_session(self, why: str, reset: bool) -> None:
        if reset and self.link == Link.CONNECTED:
            self._send_controller(Command.RESET)
            self.counts["reset_sent"] += 1
        if self.streaming or self.washing_out is not None:
            self.event("session", f"END SESSION ({why})")
        self.streaming = False
        self.washing_out = None
        self._ramp = None
        for name, count in self.resampler.counts.items():
            self.resampler_totals[name] = self.resampler_totals.get(name, 0) + count
        self.resampler = PluginResampler(self.options.delay_s)
        self._last_plugin_t = None
        self._attitude = None

    # --- one tick --------------------------------------------------------------------
    def _check_controller_stream(self, now: float) -> None:
        """Connected, but no MOTION_DATA for CONTROLLER_SILENCE_S: the controller ended the
        session (the targets sent since were refused). Say so, and connect again; the
        controller took the platform home, so targets start from there again."""
        if self.link != Link.CONNECTED or self._last_motion_data is None or \
                now - self._last_motion_data <= CONTROLLER_SILENCE_S:
            return
        self.counts["controller_silences"] += 1
        self.event("controller_silent", (
            f"no MOTION_DATA for {now - self._last_motion_data:.2f} s while connected: the "
            f"controller no longer serves this session ({self._targets_since_motion_data} "
            "targets sent since its last MOTION_DATA went unanswered); connecting again"))
        self.link = Link.IDLE
        self.connect()
        if self._ramp is not None:
            self._ramp = EnvelopeFollower(self._limits, ZERO_POSE)
            self._previous_joints = None

    def tick(self, now: float) -> None:
        self._check_controller_stream(now)
        self._retry_connect(now)
        if self.link == Link.CONNECTED and now >= self.next_alive:
            self._send_controller(Command.ALIVE)
            self.counts["alive_sent"] += 1
            self.next_alive += ALIVE_S
            if self.next_alive < now:
                self.next_alive = now + ALIVE_S
        rest = np.array([*REST_SPECIFIC_FORCE, 0.0, 0.0, 0.0])
        if self.streaming and self.washing_out is None and \
                now - self.resampler.last_arrival > self.options.input_timeout_s:
            self.washing_out = now
            self.counts["washouts"] += 1
            self.event("washout", f"no plugin datagram for {self.options.input_timeout_s:g} s")
        if self.washing_out is not None:
            motion = rest
        else:
            sampled = self.resampler.at(now) if self.streaming else None
            motion = rest if sampled is None else sampled
        reference, tilt = self.mca.step(motion)
        if not (self.streaming or self.washing_out is not None):
            return
        self._reference.row([now, *motion, *reference, *tilt])
        if self.washing_out is not None and (
                np.all(np.abs(reference[:6] - self.neutral) < WASHED_OUT)
                or now - self.washing_out > MAX_WASHOUT_S):
            self._end_session("input lost, washed out", reset=True)
            if self.control_reply_to is not None:
                send(self.control_sock, b"ENDSESSION", self.control_reply_to)
            return
        if self.grace_left > 0:
            self.grace_left -= 1
            return
        if self.link == Link.CONNECTED:
            self._send_target(self._ramp.step(reference[:6]))

    def _send_target(self, target: np.ndarray) -> None:
        pose, twist = target[:6], target[6:]
        if not np.all(np.isfinite(target)):
            self.event("not_sent", "the MCA's target is not finite")
            return
        inside = np.clip(pose, self._lower, self._upper)
        if np.any(inside != pose):
            self.counts["clamped_targets"] += 1
            self.event("clamped", "target outside the box (not sent as computed)")
        wire = from_q16(to_q16(inside))
        if np.any(wire < self._lower) or np.any(wire > self._upper):
            wire = np.clip(wire, self._lower, self._upper)
        if self.options.joint_targets:
            joints, ok = inverse_kinematics(self._legs, wire)
            if not bool(np.all(ok)):
                self.event("unreachable", "IK failed; target not sent")
                return
            q = joints[0]
            qd = np.zeros(7) if self._previous_joints is None else \
                (q - self._previous_joints) / self.dt
            self._previous_joints = q
            self._send_controller(Command.JOINT_TARGETS, JointTargets(tuple(q), tuple(qd))
                                  .payload(), values=(*q, *qd))
        else:
            self._send_controller(Command.EE_TARGETS, EeTargets(tuple(wire), tuple(twist))
                                  .payload(), values=(*wire, *twist))
        self.counts["targets_sent"] += 1
        self._targets_since_motion_data += 1

    # --- the loop --------------------------------------------------------------------
    def run(self, stop=lambda: False) -> dict:
        gc.freeze()   # as serve.py: the collector's passes skip what was built
        self.start_clock()
        if not self.options.wait_for_control:
            self.connect()
        next_tick = 0.0
        sockets = [self.plugin_sock, self.control_sock, self.controller_sock]
        try:
            while not stop() and not self.quit:
                now = self.now()
                if self.options.duration_s is not None and now >= self.options.duration_s:
                    break
                wait = next_tick - now
                readable = select.select(sockets, [], [], max(wait, 0.0))[0] \
                    if wait > 0 else sockets
                for sock in readable:   # each within its budget per tick
                    self.intakes[sock].serve()
                if self.quit:
                    for data, source in drain(self.plugin_sock):
                        self.plugin_datagram(data, source)
                    break
                now = self.now()
                if now < next_tick:
                    continue
                self.counts["ticks"] += 1
                if now > next_tick + self.dt:
                    self.counts["late_ticks"] += 1
                self.tick(now)
                for intake in self.intakes.values():
                    intake.new_period()
                next_tick += self.dt
                if next_tick < now - 1.0:  # a long stall: do not replay a second of ticks
                    next_tick = now
        finally:
            if self.link == Link.CONNECTED:
                self._end_session("the manager stops", reset=True)
                self.disconnect()
            self.close()
        return self.summary()

    def start_clock(self) -> None:
        """Time 0 of now(), tick() and the logs is the clock's present reading."""
        self._start = self.clock()
        self.started_monotonic = self._start

    def close(self) -> None:
        """Close the sockets and finish the logs (sent.csv, reference.csv, events.csv)."""
        self._unlogged_rejections(finish=True)
        self._opened.close()

    def summary(self) -> dict:
        return json_safe({
            "clock_origin_monotonic_s": self.started_monotonic,
            "rate_hz": self.params.sample_rate_hz,
            "listen": endpoint_text(self.options.listen),
            "control": endpoint_text(self.options.control),
            "controller": endpoint_text(self.options.controller),
            "targets": "JOINT_TARGETS" if self.options.joint_targets else "EE_TARGETS",
            "plugin": self.options.plugin, "attitude": self.options.attitude,
            "counts": dict(self.counts),
            "intake": {name: self.intakes[sock].summary() for name, sock in (
                ("plugin", self.plugin_sock), ("control", self.control_sock),
                ("controller", self.controller_sock))},
            "rejections_not_logged": self._rejections.unlogged_total,
            "resampler": {name: self.resampler_totals.get(name, 0) + count
                          for name, count in self.resampler.counts.items()},
            "sent_rows": self._sent.rows,
            "late_tick_share": self.counts["late_ticks"] / max(self.counts["ticks"], 1),
            "cueing": self.cueing,
            **({"mpc": self.mca.mpc.statistics.summary()} if self.mca.mpc is not None else {}),
        })
