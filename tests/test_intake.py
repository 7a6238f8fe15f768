"""The datagram intake on an injected clock: whatever the burst, a period spends at most its
budget on datagrams, sheds the rest with a count, and still reaches a CONNECT queued behind
20,000 frames within 100 ms of the period clock."""

import collections
import math
import struct

import pytest
from hypothesis import given
from hypothesis import strategies as st

from sp7_drake.live.intake import READ_CHUNK, DatagramIntake, IntakeLimits
from sp7_drake.live.protocol import Command, encode_frame

JUNK = struct.pack("<IIH", 0x41545353, 7, 0x7777).ljust(190, b"\0")
CONNECT = encode_frame(1, Command.CONNECT)
PERIOD_S = 0.004
LIMITS = IntakeLimits(budget_s=1e-3, total_s=1.5e-3)


class Bench:
    """A socket's queue, a clock that advances only by the costs of reading (read_s per
    datagram) and handling (handle_s per datagram), and a record of what was handled."""

    def __init__(self, queue, read_s: float, handle_s: float, limits=LIMITS):
        self.queue = collections.deque(queue)
        self.t = 0.0
        self.read_s, self.handle_s = read_s, handle_s
        self.handled = []
        self.intake = DatagramIntake(self.receive, self.handle, self.is_priority,
                                     lambda: self.t, limits)

    def receive(self, limit):
        for _ in range(limit):
            if not self.queue:
                return
            self.t += self.read_s
            yield self.queue.popleft()

    def handle(self, data, source):
        self.handled.append((data, self.t))   # when its handling started
        self.t += self.handle_s

    @staticmethod
    def is_priority(data, source):
        return data[8:10] == struct.pack("<H", Command.CONNECT)

    def period(self) -> float:
        """One period's intake: the clock time it took [s]."""
        start = self.t
        self.intake.new_period()
        self.intake.serve()
        return self.t - start


@given(burst=st.integers(0, 30_000), read_us=st.floats(0.5, 20.0),
       handle_us=st.floats(1.0, 200.0))
def test_no_burst_takes_more_than_the_periods_budget(burst, read_us, handle_us):
    bench = Bench([(JUNK, ("127.0.0.1", 9))] * burst, 1e-6 * read_us, 1e-6 * handle_us)
    periods = 0
    while bench.queue and periods < 100_000:
        used = bench.period()
        # One datagram read and handled may straddle the limit.
        assert used <= LIMITS.total_s + 1e-6 * (read_us + handle_us) + 1e-12
        periods += 1
    assert bench.intake.handled + bench.intake.shed == burst
    assert bench.intake.handled == len(bench.handled)


@pytest.mark.parametrize("handle_us", [5.0, 40.0, 200.0])
def test_a_connect_behind_20000_frames_is_handled_within_100_ms(handle_us):
    junk = [(JUNK, ("127.0.0.1", 9))] * 20_000
    bench = Bench([*junk, (CONNECT, ("127.0.0.1", 10))], 1.5e-6, 1e-6 * handle_us)
    for k in range(int(0.1 / PERIOD_S)):
        bench.period()
        if any(data == CONNECT for data, _ in bench.handled):
            break
    else:
        pytest.fail("the CONNECT was not handled within 100 ms")
    assert bench.intake.shed > 0 and bench.intake.shed_periods >= 1


def test_priority_datagrams_are_handled_beyond_the_budget_within_the_total():
    mixed = [(CONNECT if k % 2 else JUNK, ("127.0.0.1", 10)) for k in range(2000)]
    bench = Bench(mixed, 1e-6, 10e-6)
    used = bench.period()
    assert used <= LIMITS.total_s + 11e-6
    late = [data for data, t in bench.handled if t >= LIMITS.budget_s]
    assert late and all(data == CONNECT for data in late)   # beyond the budget: only CONNECT
    assert bench.intake.shed > 0 and bench.intake.overloaded
    before = len(bench.handled)
    bench.period()   # overloaded: only priority datagrams are handled
    assert all(data == CONNECT for data, _ in bench.handled[before:])
    assert len(bench.handled) > before


def test_the_overload_ends_when_the_socket_is_empty():
    bench = Bench([(JUNK, ("127.0.0.1", 9))] * 5000, 1.5e-6, 5e-6)
    while bench.queue:
        bench.period()
    bench.period()
    assert not bench.intake.overloaded
    bench.queue.extend([(JUNK, ("127.0.0.1", 9))] * 10)
    before = len(bench.handled)
    bench.period()
    assert len(bench.handled) == before + 10


def test_a_quiet_socket_is_all_handled():
    bench = Bench([(JUNK, ("127.0.0.1", 9))] * (READ_CHUNK + 3), 1e-6, 5e-6)
    bench.period()
    assert len(bench.handled) == READ_CHUNK + 3 and bench.intake.shed == 0


def test_limits_are_checked():
    with pytest.raises(ValueError):
        IntakeLimits(budget_s=2e-3, total_s=1e-3)
