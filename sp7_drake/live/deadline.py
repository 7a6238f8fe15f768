"""Whether a live twin keeps real time: its plant steps counted per second of simulated time,
a warning while it runs when a second had more than WARN_LATE_SHARE of them late, and the
verdict of the whole run.

A controller stand-in that cannot keep time gives its client motion that lags and jumps; the
client must hear it when it happens, not only in the last line of a summary.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable

WARN_LATE_SHARE = 0.01
"""A second with more than this share of its plant steps late is a late second."""
KEPT_TIME_LATE_SHARE = 0.01
"""The run kept time when at most this share of all its plant steps was late."""
WARN_EVERY_S = 10.0
"""Warnings at most this often [s of simulated time]; each says how many late seconds it covers."""


@dataclasses.dataclass
class _Second:
    index: int
    steps: int = 0
    late: int = 0
    worst_s: float = 0.0


class DeadlineMonitor:
    """Feed it every served period (record); warn(text) is called while it runs."""

    def __init__(self, warn: Callable[[str], None], window_s: float = 1.0):
        self._warn = warn
        self._window = window_s
        self.steps = 0
        self.late_steps = 0
        self.worst_lateness_s = 0.0
        self.late_seconds = 0
        self.seconds = 0
        self._second: _Second | None = None
        self._unreported = 0          # late seconds since the last warning
        self._unreported_worst = 0.0
        self._last_warning_t = -math.inf

    def record(self, t: float, steps: int, lateness_s: float) -> None:
        """One period of `steps` plant steps that ended at simulated time t [s], finished
        lateness_s [s] after its deadline (<= 0: on time)."""
        index = int(math.floor(t / self._window))
        if self._second is None:
            self._second = _Second(index)
        elif index != self._second.index:
            self._close_second(t)
            self._second = _Second(index)
        second = self._second
        second.steps += steps
        self.steps += steps
        if lateness_s > 0.0:
            second.late += steps
            second.worst_s = max(second.worst_s, lateness_s)
            self.late_steps += steps
            self.worst_lateness_s = max(self.worst_lateness_s, lateness_s)

    def _close_second(self, t: float) -> None:
        second = self._second
        self.seconds += 1
        if second.steps and second.late / second.steps > WARN_LATE_SHARE:
            self.late_seconds += 1
            self._unreported += 1
            self._unreported_worst = max(self._unreported_worst, second.worst_s)
            if t - self._last_warning_t >= WARN_EVERY_S:
                share = 100.0 * second.late / second.steps
                more = (f" ({self._unreported} such seconds since the last warning)"
                        if self._unreported > 1 else "")
                self._warn(f"not keeping real time: {share:.0f} % of the plant steps of the "
                           f"second ending at {t:.0f} s were late, the worst by "
                           f"{1e3 * self._unreported_worst:.1f} ms{more}; the client sees "
                           "delayed and jumping motion")
                self._last_warning_t = t
                self._unreported = 0
                self._unreported_worst = 0.0

    def finish(self, t: float) -> None:
        """Close the second under way at the end of the run (t [s]), warned as any other, so
        that a run that did not keep time has said so at least once."""
        if self._second is not None:
            self._close_second(t)
            self._second = None

    @property
    def late_share(self) -> float:
        return self.late_steps / self.steps if self.steps else 0.0

    @property
    def kept_time(self) -> bool:
        return self.late_share <= KEPT_TIME_LATE_SHARE

    def summary(self) -> dict:
        """summary.json's deadline block."""
        return {"steps": self.steps, "late_steps": self.late_steps,
                "late_share": self.late_share,
                "worst_lateness_ms": 1e3 * self.worst_lateness_s,
                "late_seconds": self.late_seconds, "seconds": self.seconds,
                "kept_time": self.kept_time,
                "rule": f"a second is late when more than {100 * WARN_LATE_SHARE:g} % of its "
                        f"plant steps are; the run kept time when at most "
                        f"{100 * KEPT_TIME_LATE_SHARE:g} % of all its steps were late"}
