"""The MPC's solver statistics in constant memory (a live session runs for hours): durations
in log-spaced bins (percentiles to within one bin, 1 %), integer counts in bins of one."""

from __future__ import annotations

import numpy as np

DURATION_RANGE_S = (1e-6, 10.0)
DURATION_BINS = 1000
"""Log-spaced duration bins from 1 us to 10 s: each 1.6 % wide."""


class DurationHistogram:
    """record(seconds); percentile(q) [s] (the upper edge of the bin holding it), max [s]."""

    def __init__(self):
        low, high = DURATION_RANGE_S
        self._edges = np.geomspace(low, high, DURATION_BINS + 1)
        self._counts = np.zeros(DURATION_BINS + 2, dtype=np.int64)  # under, bins, over
        self.count = 0
        self.max = 0.0

    def record(self, seconds: float) -> None:
        self._counts[int(np.searchsorted(self._edges, seconds, side="right"))] += 1
        self.count += 1
        self.max = max(self.max, seconds)

    def percentile(self, q: float) -> float:
        if self.count == 0:
            return float("nan")
        rank = np.searchsorted(np.cumsum(self._counts), q / 100.0 * self.count, side="left")
        if rank == 0:
            return float(self._edges[0])
        return float(min(self._edges[min(rank, DURATION_BINS)], self.max))


class CountHistogram:
    """record(non-negative integer); median, mean, max."""

    def __init__(self):
        self._counts = np.zeros(16, dtype=np.int64)
        self.count = 0
        self.total = 0
        self.max = 0

    def record(self, value: int) -> None:
        value = int(value)
        if value >= len(self._counts):
            self._counts = np.concatenate([self._counts, np.zeros(value + 1, dtype=np.int64)])
        self._counts[value] += 1
        self.count += 1
        self.total += value
        self.max = max(self.max, value)

    @property
    def median(self) -> float:
        return float(np.searchsorted(np.cumsum(self._counts), 0.5 * self.count, side="left"))

    @property
    def mean(self) -> float:
        return self.total / self.count if self.count else float("nan")


class MpcStatistics:
    """Per sample: the wall time of the whole step and of the QP solve alone, the solver's
    iterations and status, the active constraints; fallbacks to the previous plan."""

    def __init__(self):
        self.step = DurationHistogram()
        self.solve = DurationHistogram()
        self.iterations = CountHistogram()
        self.active_constraints = CountHistogram()
        self.fallbacks = 0
        self.statuses: dict[str, int] = {}

    def summary(self) -> dict:
        """The `mpc` block of summary.json (times in ms)."""
        block = {"solves": int(self.step.count), "fallbacks": int(self.fallbacks),
                 "statuses": dict(self.statuses)}
        if self.step.count:
            block["step_ms"] = {f"p{q}": 1e3 * self.step.percentile(q) for q in (50, 90, 99)}
            block["step_ms"]["max"] = 1e3 * self.step.max
            block["solve_ms"] = {f"p{q}": 1e3 * self.solve.percentile(q) for q in (50, 99)}
            block["iterations"] = {"median": self.iterations.median,
                                   "max": int(self.iterations.max)}
            block["active_constraints"] = {"mean": self.active_constraints.mean,
                                           "max": int(self.active_constraints.max)}
        return block
