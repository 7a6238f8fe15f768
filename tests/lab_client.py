"""The SP7 lab's C++ cueing client (MotionCueing, Cueing.h), re-written from its description
in docs/sp7_protocol.md (sections 4, 7, 11) to test a server against it: its state machine,
its timers, its quirks.

- one packet_id counter for every datagram; CONNECT once on "CONN", no retransmission; the
  reply accepted while WAITING_CONNECTED whatever its code;
- a 500 ms timer: "NO CONNECTION" after four ticks without a reply; ALIVE while connected;
  the plugin watchdog: eight ticks without a plugin datagram end the session with RESET;
- a 16.667 ms timer re-armed after each handler (so it drifts, ~59.5 Hz): while a plugin
  session runs, the first 103 ticks only filter, then EE_TARGETS every tick; the first
  target jumps straight to the filtered pose (no ramp from 0.401 m);
- the payload of CONNECT, ALIVE and RESET is not cleared: it carries the last EE target.
"""

from __future__ import annotations

import math
import socket
import time

import numpy as np

from sp7_drake.live.protocol import Command, EeTargets, FrameError, decode_frame, encode_frame

GRACE_TICKS = 103
TICK_S = 0.016667
TIMER_S = 0.5


class LabClient:
    def __init__(self, controller: tuple[str, int], pose_at):
        """pose_at(t) -> (pose (6), twist (6)): the client's filtered pose at session time t."""
        self.controller = controller
        self.pose_at = pose_at
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))
        self.sock.setblocking(False)
        self.state = "IDLE"
        self.started = False
        self.plugin_session = False
        self.packet_id = 0
        self.wait_count = 0
        self.plugin_counter = 0
        self.grace = 0
        self.session_t = 0.0
        self.stale_payload = bytes(range(180))   # stack garbage before the first target
        self.sent: list[tuple[float, int, str]] = []
        self.log: list[str] = []
        self.motion_data: list[float] = []

    def _send(self, command: Command, payload: bytes | None = None) -> None:
        data = encode_frame(self.packet_id, command,
                            self.stale_payload if payload is None else payload)
        self.sock.sendto(data, self.controller)
        self.sent.append((time.monotonic(), self.packet_id, command.name))
        self.packet_id += 1

    def control(self, word: str) -> str | None:
        if word == "CONN":
            self.wait_count = 4
            self._send(Command.CONNECT)
            self.state = "WAITING_CONNECTED"
            return None
        if word == "STRT":
            if self.started:
                return None
            if self.state == "CONNECTED":
                self.grace, self.started = GRACE_TICKS, True
                return "OK"
            return "NO"
        if word == "STOP":
            self.plugin_session = False
            if self.state == "CONNECTED":
                self._send(Command.RESET)
                self.state, self.started = "IDLE", False
                return "OK"
            return "NO"
        if word == "DISC":
            self._send(Command.DISCONNECT)
            self.plugin_session, self.state = False, "IDLE"
            return None
        raise ValueError(word)

    def plugin_datagram(self) -> None:
        if not self.started:
            return
        self.plugin_counter = 8
        if not self.plugin_session:
            self.plugin_session, self.session_t = True, 0.0
            self.log.append("START SESSION")

    def receive(self) -> None:
        while True:
            try:
                data, _ = self.sock.recvfrom(256)
            except BlockingIOError:
                return
            try:
                frame = decode_frame(data)
            except FrameError:
                self.log.append("# BAD MAGIC")
                continue
            if frame.command == Command.MOTION_DATA:
                self.motion_data.append(time.monotonic())
            elif frame.command == Command.CMD_REPLY and self.state == "WAITING_CONNECTED":
                self.state = "CONNECTED"
                self.log.append("Connected OK")

    def timer_500ms(self) -> None:
        if self.state == "WAITING_CONNECTED":
            if self.wait_count == 0:
                self.log.append("NO CONNECTION")
                self.state = "IDLE"
            self.wait_count -= 1
        elif self.state == "CONNECTED":
            self._send(Command.ALIVE)
        if self.plugin_session:
            self.plugin_counter -= 1
            if self.plugin_counter == 0:
                self.log.append("END SESSION")
                self._send(Command.RESET)
                self.state, self.started, self.plugin_session = "IDLE", False, False

    def timer_tick(self, dt: float) -> None:
        if not self.plugin_session:
            return
        self.session_t += dt
        if self.grace > 0:
            self.grace -= 1
            return
        pose, twist = self.pose_at(self.session_t)
        payload = EeTargets(tuple(pose), tuple(twist)).payload()
        self._send(Command.EE_TARGETS, payload)
        self.stale_payload = payload.ljust(180, b"\0")

    def run(self, seconds: float, plugin_until: float | None = None, plugin_rate=60.0,
            on_time=None) -> None:
        """Run the client's timers for seconds of wall time; a plugin streams from the start
        until plugin_until [s]; on_time(t) is called every loop (for control words)."""
        start = time.monotonic()
        next_500 = next_tick = next_plugin = start
        while (now := time.monotonic()) < start + seconds:
            self.receive()
            if on_time is not None:
                on_time(now - start)
            if plugin_until is not None and now - start < plugin_until and now >= next_plugin:
                self.plugin_datagram()
                next_plugin += 1.0 / plugin_rate
            if now >= next_500:
                self.timer_500ms()
                next_500 += TIMER_S
            if now >= next_tick:
                self.timer_tick(TICK_S)
                next_tick = time.monotonic() + TICK_S   # re-armed after the handler
            time.sleep(0.001)

    def close(self) -> None:
        self.sock.close()


def capture_like_pose(t: float):
    """The capture's shape: straight to z = 0.4473 m, then a slow heave and pitch motion."""
    pose = np.array([0.0, 0.0, 0.4473 - 0.01 * (1 - math.cos(t)), 0.0, 0.02 * math.sin(t), 0.0])
    twist = np.array([0.0, 0.0, -0.01 * math.sin(t), 0.0, 0.02 * math.cos(t), 0.0])
    return pose, twist
