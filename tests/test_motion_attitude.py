"""Attitude integration used by the X-Plane mapping, against scipy's rotations."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from sp7_drake.frames import quat_to_matrix, rotation_about_z
from sp7_drake.motion.attitude import (LEVEL_TIME_CONSTANT_S, cumulative_quat_product, fit_heading,
                                      integrate_body_rates, level_referenced_attitude,
                                      tilt_drift_bound)


def to_scipy(q_wxyz: np.ndarray) -> Rotation:
    return Rotation.from_quat(np.asarray(q_wxyz)[..., [1, 2, 3, 0]])


@given(seed=st.integers(0, 2**32 - 1), n=st.integers(1, 300))
def test_prefix_scan_equals_the_sequential_product(seed, n):
    rng = np.random.default_rng(seed)
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    scan = cumulative_quat_product(q)
    running = to_scipy(q[0])
    for k in range(n):
        if k:
            running = running * to_scipy(q[k])
        np.testing.assert_allclose(quat_to_matrix(scan[k]), running.as_matrix(), atol=1e-12)


@given(seed=st.integers(0, 2**32 - 1))
def test_constant_body_rate_gives_the_exact_rotation_on_uneven_time(seed):
    rng = np.random.default_rng(seed)
    t = np.cumsum(rng.uniform(0.001, 0.05, size=400))
    omega = rng.normal(size=3) * 1.5
    rot = integrate_body_rates(t, np.tile(omega, (t.shape[0], 1)))
    expected = Rotation.from_rotvec(np.outer(t - t[0], omega)).as_matrix()
    np.testing.assert_allclose(rot, expected, atol=1e-10)


def test_body_rates_compose_in_the_body_frame():
    """Yaw 90 deg left, then pitch 90 deg about the *new* y axis (nose down): the
    nose ends pointing down and the left wing (body y) to world -x. Composing in
    the world frame instead would leave the nose along world +y."""
    t = np.array([0.0, 1.0, 1.0 + 1e-9, 2.0])
    half_pi = math.pi / 2
    omega = np.array([[0, 0, half_pi], [0, 0, half_pi], [0, half_pi, 0], [0, half_pi, 0]])
    rot = integrate_body_rates(t, omega)
    nose = rot[-1] @ np.array([1.0, 0.0, 0.0])
    np.testing.assert_allclose(nose, [0.0, 0.0, -1.0], atol=1e-6)
    np.testing.assert_allclose(rot[-1] @ np.array([0.0, 1.0, 0.0]), [-1.0, 0.0, 0.0], atol=1e-6)


@given(seed=st.integers(0, 2**32 - 1), psi=st.floats(-3.1, 3.1))
def test_fit_heading_recovers_the_heading_offset(seed, psi):
    rng = np.random.default_rng(seed)
    rot = Rotation.from_euler("ZYX", rng.uniform([-3, -0.5, -1], [3, 0.5, 1], size=(200, 3))).as_matrix()
    speed = rng.uniform(5.0, 50.0, size=200)
    velocity = (rotation_about_z(psi) @ (rot[:, :, 0] * speed[:, None]).T).T
    assert math.isclose(fit_heading(rot, velocity), psi, abs_tol=1e-9)


def test_fit_heading_of_a_vehicle_that_never_moves_is_zero():
    assert fit_heading(np.tile(np.eye(3), (5, 1, 1)), np.zeros((5, 3))) == 0.0



def tilt_deg(rotations: np.ndarray) -> np.ndarray:
    """Angle between the body's z axis and the vertical [deg], (K,)."""
    return np.degrees(np.arccos(np.clip(rotations[:, 2, 2], -1.0, 1.0)))


@given(st.floats(0.01, 0.5), st.floats(0.0, 2 * math.pi), st.floats(-0.3, 0.3))
def test_a_gyroscope_bias_tilts_the_level_referenced_attitude_at_most_its_bound(
        bias_deg_s, direction, yaw_rate):
    """A stop of 300 s read by a biased gyroscope (any direction, the vehicle turning or not):
    the tilt stays below bias * tau, where plain integration grows to bias * 300 s."""
    t = np.arange(0.0, 300.0, 0.02)
    bias = math.radians(bias_deg_s) * np.array([math.cos(direction), math.sin(direction), 0.0])
    rates = np.tile(bias, (t.size, 1))
    rates[:, 2] += yaw_rate
    bound = math.degrees(tilt_drift_bound(math.radians(bias_deg_s)))
    assert tilt_deg(level_referenced_attitude(t, rates)).max() <= 1.02 * bound
    if yaw_rate == 0.0:
        assert tilt_deg(integrate_body_rates(t, rates))[-1] > 10.0 * bound


def test_the_level_referenced_attitude_keeps_a_short_tilt_and_a_flat_turn():
    """A 5 deg pitch over 2 s is kept within 5 % of the gyroscope's; a turn on the level stays
    level; the heading follows the yaw rate exactly."""
    t = np.arange(0.0, 40.0, 0.01)
    rates = np.zeros((t.size, 3))
    rates[(t >= 10.0) & (t < 12.0), 1] = math.radians(2.5)
    rates[(t >= 14.0) & (t < 16.0), 1] = -math.radians(2.5)
    peak = tilt_deg(level_referenced_attitude(t, rates)).max()
    assert peak == pytest.approx(tilt_deg(integrate_body_rates(t, rates)).max(), rel=0.05)
    turn = np.zeros((t.size, 3))
    turn[:, 2] = 0.3
    rotations = level_referenced_attitude(t, turn)
    assert tilt_deg(rotations).max() < 1e-6
    heading = np.unwrap(np.arctan2(rotations[:, 1, 0], rotations[:, 0, 0]))
    np.testing.assert_allclose(heading, 0.3 * t, atol=1e-9)
    assert LEVEL_TIME_CONSTANT_S > 2 * 5.0   # longer than any cue's tilt (the MCA's band)
