"""serve-twin's deadline monitor (sp7_drake.live.deadline): late seconds warned while it runs,
the run's verdict."""

from sp7_drake.live.deadline import DeadlineMonitor

PERIOD = 0.004   # 250 Hz command periods of 2 plant steps


def serve(monitor, seconds, late_every=None, lateness=0.003, start=0.0):
    """Record `seconds` of periods, every late_every-th one late by lateness [s]."""
    n = int(round(seconds / PERIOD))
    for k in range(n):
        t = start + (k + 1) * PERIOD
        late = late_every is not None and k % late_every == 0
        monitor.record(t, 2, lateness if late else -0.001)


def test_a_machine_that_keeps_time_is_never_warned_and_kept_time():
    warnings = []
    monitor = DeadlineMonitor(warnings.append)
    serve(monitor, 30.0, late_every=500)       # 0.2 % late, spread out
    assert warnings == []
    summary = monitor.summary()
    assert summary["kept_time"] and summary["late_seconds"] == 0
    assert summary["late_share"] == monitor.late_steps / monitor.steps < 0.01


def test_a_busy_machine_is_warned_while_it_runs_at_most_every_ten_seconds():
    warnings = []
    monitor = DeadlineMonitor(warnings.append)
    serve(monitor, 5.0)
    assert warnings == []
    serve(monitor, 25.0, late_every=3, lateness=0.0123, start=5.0)   # a third late
    assert 2 <= len(warnings) <= 3
    assert "not keeping real time: 33 %" in warnings[0] and "12.3 ms" in warnings[0]
    assert "such seconds since the last warning" in warnings[1]
    summary = monitor.summary()
    assert not summary["kept_time"]
    assert summary["late_seconds"] >= 23 and summary["worst_lateness_ms"] == 12.3


def test_one_late_burst_makes_a_late_second_but_the_run_kept_time():
    warnings = []
    monitor = DeadlineMonitor(warnings.append)
    serve(monitor, 2.0)
    serve(monitor, 0.1, late_every=1, start=2.0)      # a 100 ms stall
    serve(monitor, 120.0, start=2.1)
    assert len(warnings) == 1
    summary = monitor.summary()
    assert summary["late_seconds"] == 1 and summary["kept_time"]


def test_a_run_late_only_at_its_end_says_so_when_it_finishes():
    warnings = []
    monitor = DeadlineMonitor(warnings.append)
    serve(monitor, 3.0)
    serve(monitor, 0.5, late_every=1, start=3.0)
    assert warnings == []            # the late second is still under way
    monitor.finish(3.5)
    assert len(warnings) == 1 and monitor.summary()["late_seconds"] == 1
