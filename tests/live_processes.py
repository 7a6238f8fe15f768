"""Starting `sp7 serve-twin` and `sp7 cue` on free loopback ports for a test, talking to them,
and stopping them (every process is stopped, every socket closed, whatever the test does)."""

from __future__ import annotations

import contextlib
import csv
import json
import os
import pathlib
import signal
import subprocess
import sys

from sp7_drake.live.probes import (  # noqa: F401 (the tests' one place to take them from)
    LOOPBACK, control, free_ports, udp_socket, wait_for_controller, wait_for_motion_data)

ENV = {**os.environ, "MPLBACKEND": "Agg"}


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


def summary(folder: pathlib.Path) -> dict:
    return json.loads((folder / "summary.json").read_text())


def csv_rows(path: pathlib.Path) -> list[dict]:
    """The rows of a CSV file with a header, as dicts of strings."""
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def udp_receive_drops() -> int | None:
    """The kernel's count of UDP datagrams dropped for a full receive buffer (all sockets of
    the machine, Linux's /proc/net/snmp RcvbufErrors), or None where it cannot be read. A
    listener cannot count what never reached it: on a busy machine the tests allow that
    many (machine-wide, so an upper bound of this test's losses)."""
    try:
        with open("/proc/net/snmp") as snmp:
            lines = [line.split() for line in snmp if line.startswith("Udp:")]
        return int(lines[1][lines[0].index("RcvbufErrors")])
    except (OSError, ValueError, IndexError):
        return None
