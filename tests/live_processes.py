"""Starting `sp7 serve-twin` and `sp7 cue` on free loopback ports for a test, talking to them,
and stopping them (every process is stopped, every socket closed, whatever the test does)."""

from __future__ import annotations

import contextlib
import json
import os
import pathlib
import signal
import socket
import subprocess
import sys
import time

from sp7_drake.live.protocol import Command, decode_frame, encode_frame

LOOPBACK = "127.0.0.1"
ENV = {**os.environ, "MPLBACKEND": "Agg"}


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
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind((LOOPBACK, 0))
    s.settimeout(timeout)
    try:
        yield s
    finally:
        s.close()


@contextlib.contextmanager
def sp7_process(*args):
    """Run `sp7 ARGS` in the background; on exit SIGINT it (it writes its outputs), then kill
    it if it has not ended within 60 s."""
    process = subprocess.Popen([sys.executable, "-m", "sp7_drake.cli", *map(str, args)],
                               env=ENV, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True)
    try:
        yield process
    finally:
        if process.poll() is None:
            process.send_signal(signal.SIGINT)
        try:
            _, err = process.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            process.kill()
            _, err = process.communicate()
        if process.returncode not in (0, None) and err:
            print(f"sp7 {' '.join(map(str, args))} ended with {process.returncode}:\n{err}",
                  file=sys.stderr)


def stop(process, timeout: float = 60.0, signal_it: bool = True) -> tuple[int, str]:
    """SIGINT process (unless signal_it is false: it ends by itself) and wait for it:
    (exit code, stderr)."""
    if signal_it and process.poll() is None:
        process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=timeout)
    return process.returncode, err


def wait_for_controller(port: int, timeout: float = 120.0) -> None:
    """Until a CONNECT to the server on port is answered (then DISCONNECT, so the port is
    free for the real client)."""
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
    """Send a control word to `sp7 cue`; its reply, or None."""
    with udp_socket(timeout) as s:
        s.sendto(word, (LOOPBACK, port))
        try:
            return s.recvfrom(256)[0]
        except socket.timeout:
            return None


def wait_for_motion_data(control_port: int, timeout: float = 120.0) -> None:
    """Until `sp7 cue` on control_port reports MOTION_DATA received (it is connected)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        reply = control(control_port, b"STAT", 0.3)
        if reply and int(reply.split()[-1]) > 0:
            return
        time.sleep(0.1)
    raise TimeoutError(f"the cueing manager on port {control_port} did not connect")


def summary(folder: pathlib.Path) -> dict:
    return json.loads((folder / "summary.json").read_text())
