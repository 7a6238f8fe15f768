"""Datagram intake within a budget per period: what a live loop reads, handles and sheds, so
that no burst or flood, whatever its rate, takes the time its clock needs.

Per period (the twin's command period, the cue's MCA tick) the loop calls ``serve()`` on
every pass and ``new_period()`` when the period advances. ``serve()`` reads what waits, and
counts every moment of it (reading included) against the period:

- until ``budget_s`` is used, every datagram is handled;
- beyond it, a datagram that ``is_priority`` says matters (a CONNECT, the connected peer's)
  is still handled; every other datagram is read and dropped, counted in ``shed``;
- at ``total_s`` reading stops for the period (the rest waits in the socket; the kernel drops
  what overflows its buffer);
- once a period had to shed, the intake is overloaded: the following periods handle only
  priority datagrams and shed the rest for their whole total_s, until the socket is found
  empty. A backlog then drains at the rate of reading alone.

So a period spends at most total_s (plus one datagram's handling) on datagrams, however many
arrive and of whatever kind, and a CONNECT queued behind any backlog is reached as the
backlog is shed.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Iterable

READ_CHUNK = 64
"""Datagrams asked of the socket at a time."""


@dataclasses.dataclass(frozen=True)
class IntakeLimits:
    """budget_s: time per period in which every datagram is handled [s]; total_s: time per
    period the intake may take in all, priority datagrams and shedding included [s]."""

    budget_s: float = 2e-3
    total_s: float = 2.5e-3

    def __post_init__(self):
        if not 0 < self.budget_s <= self.total_s:
            raise ValueError(f"intake limits need 0 < budget_s <= total_s, got {self}")


class DatagramIntake:
    """receive(limit) yields at most limit waiting (data, source) pairs without blocking;
    handle(data, source) acts on one; is_priority(data, source) says whether it must be
    handled even beyond the budget; clock() is the loop's clock [s]."""

    def __init__(self, receive: Callable[[int], Iterable], handle: Callable,
                 is_priority: Callable[[bytes, tuple], bool], clock: Callable[[], float],
                 limits: IntakeLimits = IntakeLimits()):
        self._receive, self._handle, self._is_priority = receive, handle, is_priority
        self._clock, self.limits = clock, limits
        self.handled = 0
        self.shed = 0
        self.shed_periods = 0      # periods in which anything was shed
        self.most_used_s = 0.0     # the most intake time any period took [s]
        self.overloaded = False
        self.new_period()

    def new_period(self) -> None:
        self._used = 0.0
        self._shed_this_period = False

    def serve(self) -> None:
        """Read and handle or shed what waits, within this period's limits."""
        limits = self.limits
        budget = 0.0 if self.overloaded else limits.budget_s
        while self._used < limits.total_s:
            start = self._clock()
            read = 0
            for data, source in self._receive(READ_CHUNK):
                read += 1
                used = self._used + (self._clock() - start)
                if used < budget:
                    self._handle(data, source)
                    self.handled += 1
                elif self._is_priority(data, source):
                    self._handle(data, source)
                    self.handled += 1
                else:
                    self.shed += 1
                    self.overloaded = True
                    if not self._shed_this_period:
                        self._shed_this_period = True
                        self.shed_periods += 1
                if used >= limits.total_s:
                    break
            else:
                if read < READ_CHUNK:   # the socket is empty: the backlog is gone
                    self.overloaded = False
                    self._account(start)
                    return
            self._account(start)

    def _account(self, start: float) -> None:
        self._used += self._clock() - start
        self.most_used_s = max(self.most_used_s, self._used)

    def summary(self) -> dict:
        return {"handled": self.handled, "shed": self.shed, "shed_periods": self.shed_periods,
                "most_ms_in_a_period": 1e3 * self.most_used_s,
                "budget_ms_per_period": 1e3 * self.limits.budget_s,
                "total_ms_per_period": 1e3 * self.limits.total_s}
