"""Probing the live programs from outside, on loopback: free ports to start them on, and
waiting until `sp7 serve-twin` answers or `sp7 cue` is connected (tests and benchmarks)."""

from __future__ import annotations

import contextlib
import socket
import struct
import threading
import time

from sp7_drake.live.protocol import Command, decode_frame, encode_frame

LOOPBACK = "127.0.0.1"


def free_ports(count: int) -> list[int]:
    """count distinct free UDP ports on the loopback interface."""
    socks = []
    try:
        for _ in range(count):
            s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
            s.bind((LOOPBACK, 0))
            socks.append(s)
        return [s.getsockname()[1] for s in socks]
    finally:
        for s in socks:
            s.close()


@contextlib.contextmanager
def udp_socket(timeout: float = 1.0):
    """A UDP socket bound to a free loopback port, receiving with timeout [s]; closed after."""
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind((LOOPBACK, 0))
    s.settimeout(timeout)
    try:
        yield s
    finally:
        s.close()


def wait_for_controller(port: int, timeout: float = 120.0) -> None:
    """Until a CONNECT to the controller on loopback port is answered (then DISCONNECT, so
    that the session is free for the real client). Raises TimeoutError after timeout [s]."""
    deadline = time.monotonic() + timeout
    with udp_socket(0.2) as s:
        while time.monotonic() < deadline:
            s.sendto(encode_frame(1, Command.CONNECT), (LOOPBACK, port))
            try:
                data, _ = s.recvfrom(256)
            except socket.timeout:
                continue
            if decode_frame(data).command == Command.CMD_REPLY:
                s.sendto(encode_frame(2, Command.DISCONNECT), (LOOPBACK, port))
                time.sleep(0.05)
                return
    raise TimeoutError(f"no controller answered on port {port} within {timeout} s")


def control(port: int, word: bytes, timeout: float = 1.0) -> bytes | None:
    """Send a control word to `sp7 cue` on loopback port; its reply, or None after timeout."""
    with udp_socket(timeout) as s:
        s.sendto(word, (LOOPBACK, port))
        try:
            return s.recvfrom(256)[0]
        except socket.timeout:
            return None


def wait_for_motion_data(control_port: int, timeout: float = 120.0) -> None:
    """Until `sp7 cue` on control_port reports MOTION_DATA received (it is connected).
    Raises TimeoutError after timeout [s]."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        reply = control(control_port, b"STAT", 0.3)
        if reply and int(reply.split()[-1]) > 0:
            return
        time.sleep(0.1)
    raise TimeoutError(f"the cueing manager on port {control_port} did not connect")


UNKNOWN_COMMAND = struct.pack("<IIH", 0x41545353, 7, 0x7777).ljust(190, b"\0")
"""A frame of the right size and magic with an unknown command: junk a listener must read."""


def burst(port: int, count: int, payload: bytes = UNKNOWN_COMMAND) -> float:
    """Send count datagrams to the loopback port as fast as one socket can; the rate reached
    [datagrams/s]."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        start = time.perf_counter()
        for _ in range(count):
            try:
                s.sendto(payload, (LOOPBACK, port))
            except (BlockingIOError, ConnectionError):
                pass
        return count / max(time.perf_counter() - start, 1e-9)


def flood(port: int, seconds: float, stop: threading.Event, rates: list,
          payload: bytes = UNKNOWN_COMMAND) -> None:
    """Flood the loopback port with payload for seconds (or until stop is set), as fast as
    one socket can; the rate reached [datagrams/s] is appended to rates."""
    sent, start = 0, time.perf_counter()
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        while not stop.is_set() and time.perf_counter() - start < seconds:
            for _ in range(1000):
                try:
                    s.sendto(payload, (LOOPBACK, port))
                except (BlockingIOError, ConnectionError):
                    pass
            sent += 1000
    rates.append(sent / max(time.perf_counter() - start, 1e-9))


def connect_latency(port: int, every_s: float = 0.005, timeout_s: float = 10.0) -> float:
    """Seconds until a CONNECT to the controller on loopback port (resent every every_s) is
    answered with a CMD_REPLY, inf after timeout_s; a session it got is given back with
    DISCONNECT."""
    start = time.perf_counter()
    packet = 100
    with udp_socket(every_s) as s:
        while time.perf_counter() - start < timeout_s:
            s.sendto(encode_frame(packet, Command.CONNECT), (LOOPBACK, port))
            packet += 1
            try:
                while True:
                    data, _ = s.recvfrom(256)
                    if decode_frame(data).command == Command.CMD_REPLY:
                        latency = time.perf_counter() - start
                        s.sendto(encode_frame(packet, Command.DISCONNECT), (LOOPBACK, port))
                        return latency
            except socket.timeout:
                continue
    return float("inf")
