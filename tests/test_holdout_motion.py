"""The held-out car + flight motion (sp7_drake.motion.holdout)."""

import math

import numpy as np
import pytest

from sp7_drake.motion.holdout import DURATION_S, body_rates, car_flight_mix
from sp7_drake.units import STANDARD_GRAVITY

FS = 125.0


def test_it_starts_and_ends_at_rest_and_is_deterministic():
    motion = car_flight_mix(FS)
    rest = np.array([0.0, 0.0, STANDARD_GRAVITY, 0.0, 0.0, 0.0])
    rest_samples = int(1.5 * FS)
    assert motion.values.shape == (int(DURATION_S * FS) + 1, 6)
    assert np.allclose(motion.values[:rest_samples], rest, atol=1e-9)
    # ends level to 0.01 deg (the Euler angles are summed, the attitude integrated)
    assert np.allclose(motion.values[-rest_samples:], rest, atol=STANDARD_GRAVITY * 1.7e-4)
    assert np.allclose(motion.values[-rest_samples:], motion.values[-1], atol=1e-12)
    assert np.array_equal(car_flight_mix(FS).values, motion.values)
    assert not np.array_equal(car_flight_mix(FS, seed=8).values, motion.values)


def test_the_coordinated_turn_has_no_side_force_and_its_load_factor():
    motion = car_flight_mix(FS)
    k = int(50.0 * FS)  # in the turn's hold, 25 deg of bank
    assert motion.values[k, 1] == 0.0
    assert motion.values[k, 2] == pytest.approx(STANDARD_GRAVITY / math.cos(math.radians(25)))
    heading_rate = -STANDARD_GRAVITY * math.tan(math.radians(25)) / 60.0
    assert motion.values[k, 5] == pytest.approx(heading_rate * math.cos(math.radians(25)),
                                                rel=1e-3)


def test_body_rates_of_a_heading_change_while_rolled():
    euler = np.zeros((100, 3))
    euler[:50, 0] = math.radians(30.0)  # roll to 30 deg in 1 s at dt 0.02 ...
    euler[50:, 2] = 0.1                 # ... then turn at 0.1 rad/s
    rates = body_rates(euler, 0.02)
    assert rates[-1, 1] == pytest.approx(0.1 * math.sin(math.radians(30.0)))
    assert rates[-1, 2] == pytest.approx(0.1 * math.cos(math.radians(30.0)))


def test_it_refuses_a_rate_too_low_for_its_turbulence():
    with pytest.raises(ValueError, match="fs must be"):
        car_flight_mix(5.0)
