"""What the long-running commands (`sp7 serve-twin`, `sp7 cue`) share: the range check of
their numeric options and a stop flag that SIGINT and SIGTERM raise (so that each loop ends
where it can write its outputs, instead of unwinding from wherever the signal landed)."""

from __future__ import annotations

import contextlib
import math
import signal

from sp7_drake.cli.errors import ArgumentError


def check_in_range(value, option: str, low: float = 0.0, high: float = math.inf) -> None:
    """Raises ArgumentError naming option unless value is None or finite in (low, high]."""
    if value is not None and not (math.isfinite(value) and low < value <= high):
        raise ArgumentError(f"{option} must lie in ({low:g}, {high:g}], got {value!r}")


@contextlib.contextmanager
def stop_on_signals():
    """Yield stop(): true once SIGINT or SIGTERM arrived (the handlers are restored after)."""
    flag = {"stop": False}

    def handler(_signum, _frame):
        flag["stop"] = True

    previous = {s: signal.signal(s, handler) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield lambda: flag["stop"]
    finally:
        for s, h in previous.items():
            signal.signal(s, h)
