"""Smooth profiles: exact zeros outside their support, rates and integrals consistent."""

import numpy as np
import pytest

from sp7_drake.motion import profiles as pr

T = np.linspace(-1.0, 6.0, 70001)
DT = T[1] - T[0]


def numeric_rate(y):
    return np.gradient(y, DT)


def numeric_integral(y):
    return np.concatenate([[0.0], np.cumsum(0.5 * (y[1:] + y[:-1]) * DT)])


@pytest.mark.parametrize(("shape", "rate", "args"), [
    (pr.ramp, pr.ramp_rate, (0.5, 1.5)),
    (pr.pulse, pr.pulse_rate, (0.5, 1.5)),
    (pr.plateau, pr.plateau_rate, (0.5, 0.4, 2.0, 0.7)),
    (pr.plateau, pr.plateau_rate, (0.5, 0.4, 0.0, 0.7)),
])
def test_rate_is_the_derivative(shape, rate, args):
    np.testing.assert_allclose(rate(T, *args), numeric_rate(shape(T, *args)), atol=1e-3)


@pytest.mark.parametrize(("shape", "integral", "args"), [
    (pr.ramp, pr.ramp_integral, (0.5, 1.5)),
    (pr.plateau, pr.plateau_integral, (0.5, 0.4, 2.0, 0.7)),
])
def test_integral_is_the_antiderivative(shape, integral, args):
    np.testing.assert_allclose(integral(T, *args), numeric_integral(shape(T, *args)), atol=1e-7)


def test_shapes_are_exactly_flat_outside_their_support():
    before, after = T < 0.5, T > 0.5 + 1.5
    for f in (pr.ramp, pr.ramp_rate, pr.pulse, pr.pulse_rate):
        assert np.all(f(T[before], 0.5, 1.5) == 0.0)
    assert np.all(pr.ramp(T[after], 0.5, 1.5) == 1.0)
    assert np.all(pr.pulse(T[after], 0.5, 1.5) == 0.0)
    assert np.all(pr.plateau(T[T > 0.5 + 3.1], 0.5, 0.4, 2.0, 0.7) == 0.0)


def test_areas_and_peaks():
    assert numeric_integral(pr.pulse(T, 0.5, 1.5))[-1] == pytest.approx(0.75, abs=1e-9)
    assert numeric_integral(pr.plateau(T, 0.5, 0.4, 2.0, 0.7))[-1] == pytest.approx(2.55, abs=1e-9)
    assert pr.ramp_rate(T, 0.5, 1.5).max() == pytest.approx(np.pi / 3.0, rel=1e-6)
    assert pr.pulse_rate(T, 0.5, 1.5).max() == pytest.approx(np.pi / 1.5, rel=1e-6)


def test_rejects_non_positive_duration():
    with pytest.raises(ValueError, match="duration"):
        pr.ramp(T, 0.0, 0.0)
