"""Table statistics of error magnitudes (sp7_drake.tracking.statistics) and their CDF figure."""

import math

import matplotlib.pyplot as plt
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from sp7_drake.tracking.plots import cdf_figure, ecdf
from sp7_drake.tracking.statistics import ErrorStatistics, error_statistics

magnitudes = arrays(np.float64, st.integers(2, 300),
                    elements=st.floats(0.0, 1e3, allow_subnormal=False))


def matlab_prctile(e: np.ndarray, p: float) -> float:
    """MATLAB prctile: sorted value i sits at percentile 100 (i - 0.5) / N, linear in
    between, clamped at the ends."""
    x = np.sort(e)
    at = 100.0 * (np.arange(1, x.size + 1) - 0.5) / x.size
    return float(np.interp(p, at, x))


def test_integers_0_to_100_have_closed_form_statistics():
    s = error_statistics(np.arange(101.0)[::-1])  # order must not matter
    assert s.n == 101
    assert s.mean == pytest.approx(50.0, abs=1e-12)
    assert s.variance == pytest.approx(101 * 102 / 12, rel=1e-12)  # 858.5
    assert s.rmse == pytest.approx(math.sqrt(100 * 201 / 6), rel=1e-12)
    # Hazen: the p-th percentile sits at rank N p / 100 + 1/2 (1-based), clamped to [1, N].
    assert s.e50 == pytest.approx(50.0, abs=1e-12)   # rank 51
    assert s.e95 == pytest.approx(95.45, abs=1e-12)  # rank 96.45
    assert s.e997 == pytest.approx(100.0, abs=1e-12)  # rank 101.197 -> clamped
    assert (s.max, s.min) == (100.0, 0.0)


def test_constant_sample():
    s = error_statistics(np.full(40, 0.25))
    assert s == ErrorStatistics(n=40, rmse=0.25, e50=0.25, e95=0.25, e997=0.25, mean=0.25,
                                variance=0.0, max=0.25, min=0.25)


def test_two_point_sample():
    s = error_statistics([3.0, 1.0])
    assert (s.n, s.mean, s.variance, s.max, s.min) == (2, 2.0, 2.0, 3.0, 1.0)
    assert s.rmse == pytest.approx(math.sqrt(5.0), rel=1e-15)
    assert s.e50 == 2.0            # rank 1.5
    assert s.e95 == s.e997 == 3.0  # ranks 2.4 and 2.494 clamp to the largest


@given(magnitudes)
def test_rmse_mean_variance_identity(e):
    s = error_statistics(e)
    scale = max(float(np.max(e)), 1e-300) ** 2
    assert s.rmse**2 == pytest.approx(s.mean**2 + s.variance * (s.n - 1) / s.n,
                                      rel=1e-9, abs=1e-12 * scale)
    assert s.min <= s.e50 <= s.e95 <= s.e997 <= s.max


@given(magnitudes)
def test_percentiles_are_matlab_prctile(e):
    s = error_statistics(e)
    for p, value in ((50.0, s.e50), (95.0, s.e95), (99.7, s.e997)):
        assert value == pytest.approx(matlab_prctile(e, p), rel=1e-12, abs=1e-9)


def test_as_dict_scales_values_and_variance_squared():
    s = error_statistics(np.array([1e-3, 2e-3, 4e-3]))
    mm = s.as_dict(1e3)
    assert mm["n"] == 3 and isinstance(mm["n"], int)
    assert mm["mean"] == pytest.approx(7 / 3, rel=1e-12)
    assert mm["max"] == pytest.approx(4.0) and mm["min"] == pytest.approx(1.0)
    assert mm["variance"] == pytest.approx(s.variance * 1e6, rel=1e-12)
    assert set(mm) == {"n", "rmse", "e50", "e95", "e997", "mean", "variance", "max", "min"}
    assert s.as_dict() == {k: getattr(s, k) for k in mm}


@pytest.mark.parametrize("errors, words", [
    ([1.0, -0.1, 2.0], "errors[1] is negative"),
    ([1.0, 2.0, math.nan], "errors[2] is not finite"),
    ([math.inf, 1.0], "errors[0] is not finite"),
    ([1.0], "at least 2"),
    ([], "at least 2"),
    ([[1.0, 2.0], [3.0, 4.0]], "1-D"),
])
def test_refuses_bad_samples(errors, words):
    with pytest.raises(ValueError, match=words.replace("[", r"\[").replace("]", r"\]")):
        error_statistics(errors)


def test_ecdf_steps_from_zero_to_one():
    x, f = ecdf([2.0, 1.0, 3.0, 2.0])
    np.testing.assert_array_equal(x, [1.0, 1.0, 2.0, 2.0, 3.0])
    np.testing.assert_array_equal(f, [0.0, 0.25, 0.5, 0.75, 1.0])
    x, f = ecdf(np.random.default_rng(0).random(10**6))
    assert x.size <= 20001 and f[0] == 0.0 and f[-1] == 1.0 and np.all(np.diff(f) > 0)


def test_cdf_figure_draws_each_series_limits_and_clip():
    rng = np.random.default_rng(1)
    fig = cdf_figure({"tracker": rng.random(500) * 12, "hmd": rng.random(300)},
                     "Position error [mm]", "Static accuracy",
                     limits={"delta_avg": 3.0, "delta_max": 10.0}, x_max=10.0)
    try:
        ax = fig.axes[0]
        labels = [line.get_label() for line in ax.get_lines()]
        assert labels == ["tracker", "hmd", "delta_avg = 3", "delta_max = 10"]
        assert ax.get_xlim() == (0.0, 10.0) and ax.get_ylim() == (0.0, 1.0)
        assert ax.get_ylabel() == "Cumulative probability"
        assert ax.get_lines()[2].get_xdata()[0] == 3.0
        assert ax.get_lines()[2].get_linestyle() == "--"
        assert ax.get_legend() is not None
    finally:
        plt.close(fig)
    with pytest.raises(ValueError, match="'bad'"):
        cdf_figure({"bad": np.array([])}, "x", "t")
