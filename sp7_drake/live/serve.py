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
import sys
import time

import numpy as np

from sp7_drake.live.controller import TwinController
from sp7_drake.live.controller_twin import TwinStatus
from sp7_drake.live.deadline import DeadlineMonitor
from sp7_drake.live.logs import CsvStream, PerSecondLimit, endpoint_text, event_columns
from sp7_drake.live.intake import DatagramIntake, IntakeLimits
from sp7_drake.live.protocol import FRAME_SIZE, Command, FrameError
from sp7_drake.live.session import WATCHDOG_S, Event
from sp7_drake.live.udp import bound_socket, drain, send
from sp7_drake.mca.params import box_bounds
from sp7_drake.mca.summary import POSE_AXES
from sp7_drake.outputs import json_safe

MOTION_PERIOD_S = 0.0125
"""MOTION_DATA period of the real controller [s] (80 Hz, docs/sp7_protocol.md section 6)."""
WARM_UP_S = 0.2
"""Simulated time the twin runs at rest before it serves [s] (its clock starts there)."""
INTAKE_LIMITS = IntakeLimits(budget_s=1.5e-3, total_s=2e-3)
"""Per command period (4 ms): datagrams handled for 2 ms, then shed (but for CONNECTs and the
client's) up to 2.5 ms in all (sp7_drake.live.intake); the twin's period takes 0.5 ms."""
REJECTIONS_LOGGED_PER_S = 20
"""Rejected datagrams logged one by one per second (events.csv, targets.csv); the others of
that second are counted in one line."""
_CONNECT = struct.pack("<H", Command.CONNECT)
HEXAPOD_AXES = 5
"""The box verdict's axes: x, y, z, roll, pitch (the seat's yaw has no end stop)."""


@dataclasses.dataclass(frozen=True)
class ServeOptions:
    bind: tuple[str, int] = ("127.0.0.1", 18004)
    duration_s: float | None = None     # None: until stopped
    watchdog_s: float = WATCHDOG_S
    log_rate_hz: float = 125.0
    command_rate_hz: float = 250.0
    scheduling: str = "normal"          # what the process runs at (reported in the summary)


def _warn_on_stderr(text: str) -> None:
    print(f"serve-twin: warning: {text}", file=sys.stderr, flush=True)


class TwinServer:
    """Build with the pipeline parts and an output folder (the staging folder), then run."""

    def __init__(self, parts, options: ServeOptions, out: pathlib.Path, meshcat=None,
                 clock=time.monotonic, warn=None):
        self.options = options
        self.parts = parts
        self.clock = clock
        self.controller = TwinController(parts, options.command_rate_hz, options.watchdog_s,
                                         meshcat)
        self.twin = self.controller.twin
        self.session = self.controller.session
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
        self._rejections = PerSecondLimit(REJECTIONS_LOGGED_PER_S)
        self._rejected_targets = PerSecondLimit(REJECTIONS_LOGGED_PER_S)   # targets.csv
        self.counts = {"datagrams": 0, "motion_data_sent": 0, "replies": 0}
        self._start = 0.0
        self.intake = DatagramIntake(lambda limit: drain(self.sock, limit),
                                     lambda data, source: self.handle(
                                         data, source, self.clock() - self._start),
                                     self._is_priority, self.clock, INTAKE_LIMITS)
        self.deadline = DeadlineMonitor(warn or _warn_on_stderr)
        self.started_monotonic = None

    # --- datagrams -------------------------------------------------------------------
    def _is_priority(self, data: bytes, source) -> bool:
        """A CONNECT, or a datagram of the connected client: handled beyond the budget."""
        return source == self.session.client or (
            len(data) == FRAME_SIZE and data[8:10] == _CONNECT)

    def handle(self, data: bytes, source, now: float) -> None:
        self.counts["datagrams"] += 1
        handled = self.controller.handle(data, source, now)
        for reply in handled.replies:
            send(self.sock, reply.data, reply.destination)
            self.counts["replies"] += 1
        if handled.target is not None:
            record = handled.target
            if record.outcome != "rejected" or self._rejected_targets.allow(now):
                self._targets.row([now, record.packet_id, record.command,
                                   endpoint_text(source), record.outcome, *record.values,
                                   *[""] * (14 - len(record.values))])
        self._flush_events()

    def _flush_events(self, finish: bool = False) -> None:
        for event in self.session.events:
            if event.kind == "rejected" and not self._rejections.allow(event.t):
                continue
            self._unlogged_rejections()
            self._events.row([event.t, event.kind, event.detail, endpoint_text(event.source)])
            self._events_logged += 1
        self.session.events.clear()
        self._unlogged_rejections(finish)

    def _unlogged_rejections(self, finish: bool = False) -> None:
        """One line per past second for its rejections that were counted, not logged."""
        for row in self._rejections.summary_rows(finish):
            self._events.row(row)
            self._events_logged += 1

    # --- the loop --------------------------------------------------------------------
    def motion_data(self, status: TwinStatus, now_ms: int) -> bytes:
        return self.controller.motion_data(status, now_ms)

    def _log(self, status: TwinStatus) -> None:
        self._platform.row([status.t, *status.platform_pose])
        self._joints.row([status.t, *status.joint_positions, *status.joint_velocities,
                          *status.joint_references, *status.actuation, status.ik_status])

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
        self.started_monotonic = self._start = start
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
                # Within the period's budget, so a flood cannot starve the twin.
                self.intake.serve()
                now = self.clock() - start
                self.controller.tick(now)
                self._flush_events()
                if now < next_sim:
                    continue
                self.twin.advance_to(next_sim)
                done = self.clock() - start
                lateness = done - (next_sim + period)
                self.deadline.record(next_sim, steps_per_period, lateness)
                if lateness > 0:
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
                self.intake.new_period()
        finally:
            wall = time.perf_counter() - wall_start
            self.deadline.finish(self.twin.time())
            self._flush_events(finish=True)
            self.close()
        return self.summary(wall)

    def close(self) -> None:
        """Close the socket and finish the logs."""
        self._opened.close()

    def summary(self, wall_s: float) -> dict:
        simulated = self.twin.time()
        lowest, highest = self.twin.true_pose_range()   # at every plant step
        lower, upper = self._box
        beyond = np.maximum(highest - upper, lower - lowest)
        axes_scale = np.array([1e3] * 3 + [math.degrees(1.0)] * 3)
        return json_safe({
            "bind": f"{self.options.bind[0]}:{self.options.bind[1]}",
            "clock_origin_monotonic_s": self.started_monotonic,
            "simulated_s": simulated, "wall_s": wall_s,
            "plant_step_s": self.parts.plant_options.time_step_s,
            "loop_model": self.parts.plant_options.loop_model,
            "command_rate_hz": self.options.command_rate_hz,
            "scheduling": self.options.scheduling,
            "deadline": self.deadline.summary(),
            "datagrams": self.counts["datagrams"],
            "shed": self.intake.shed,
            "intake": self.intake.summary(),
            "rejections_not_logged": self._rejections.unlogged_total,
            "rejected_targets_not_logged": self._rejected_targets.unlogged_total,
            "session": dict(self.session.counts),
            "targets_executed": self.controller.targets_executed,
            "targets_logged": self._targets.rows,
            "replies_sent": self.counts["replies"],
            "motion_data_sent": self.counts["motion_data_sent"],
            "home_requests": self.controller.home_requests,
            "events": self._events_logged,
            "true_pose_beyond_box_mm_deg": dict(zip(POSE_AXES[:HEXAPOD_AXES],
                                                    (beyond * axes_scale)[:HEXAPOD_AXES].tolist())),
            "true_pose_inside_box": bool(np.all(beyond[:HEXAPOD_AXES] <= 0.0)),
            "seat_yaw_range_deg": [math.degrees(lowest[5]), math.degrees(highest[5])],
            "verdicts_from": "every plant step (the true pose), not the logs",
        })


def write_summary(out: pathlib.Path, summary: dict) -> None:
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
