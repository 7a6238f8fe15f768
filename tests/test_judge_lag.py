"""The cueing judge's lag: searched within the signal's band, None where it cannot be told."""

import numpy as np
import pytest

from sp7_drake.perception.metrics import MIN_LAG_WINDOW_S, lag_window_s, signed_lag

DT = 0.008
T = np.arange(0, 40, DT)


@pytest.mark.parametrize("delay_s", [0.0, 0.12, 0.4, -0.2])
def test_the_lag_of_a_delayed_or_leading_signal(delay_s):
    vehicle = np.sin(2 * np.pi * 0.5 * T) + 0.3 * np.sin(2 * np.pi * 0.9 * T + 1)
    platform = 0.6 * (np.sin(2 * np.pi * 0.5 * (T - delay_s))
                      + 0.3 * np.sin(2 * np.pi * 0.9 * (T - delay_s) + 1))
    lag, note = signed_lag(vehicle, platform, DT)
    assert note is None and lag == pytest.approx(delay_s, abs=DT)


def test_the_window_is_half_the_period_of_the_mean_frequency():
    assert lag_window_s(np.sin(2 * np.pi * 0.5 * T), DT) == pytest.approx(1.0, rel=0.02)
    assert lag_window_s(np.sin(2 * np.pi * 10 * T), DT) == MIN_LAG_WINDOW_S


def test_a_slow_motion_further_behind_than_the_window_tells_no_lag():
    """A 0.05 Hz motion 7 s behind (the window is capped at 5 s): the correlation still grows
    at the window's edge, where the judge used to report its limit as the lag."""
    t = np.arange(0, 120, DT)
    vehicle = np.sin(2 * np.pi * 0.05 * t)
    platform = 0.5 * np.sin(2 * np.pi * 0.05 * (t - 7.0))
    lag, note = signed_lag(vehicle, platform, DT)
    assert lag is None and "edge" in note


def test_a_constant_signal_has_no_lag():
    lag, note = signed_lag(np.zeros_like(T), np.sin(T), DT)
    assert lag is None and "constant" in note
