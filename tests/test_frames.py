"""The rotation convention and its Euler-rate transform, against Drake and finite differences."""

import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from pydrake.math import RollPitchYaw, RotationMatrix

from sp7_drake.frames import rotate_by_rpy, rpy_rates_from_body_rates

angle30 = st.floats(-math.radians(30), math.radians(30))
angle = st.floats(-math.pi, math.pi)
rate = st.floats(-5.0, 5.0)


def rpy_matrix(rpy):
    return RotationMatrix(RollPitchYaw(rpy)).matrix()


@given(roll=angle, pitch=st.floats(-1.5, 1.5), yaw=angle, v=st.tuples(rate, rate, rate))
def test_rotation_is_drakes_roll_pitch_yaw(roll, pitch, yaw, v):
    expected = rpy_matrix([roll, pitch, yaw]) @ np.array(v)
    np.testing.assert_allclose(rotate_by_rpy(roll, pitch, yaw, *v), expected, atol=1e-12)


@given(rpy=st.tuples(angle30, angle30, angle), w=st.tuples(rate, rate, rate))
def test_euler_rates_equal_derivative_of_rotation(rpy, w):
    """With rpy_dot from the transform, R(rpy + h rpy_dot) ~ R(rpy) exp([w]x h): the body
    angular velocity recovered by central differences equals w."""
    rpy = np.array(rpy)
    rpy_dot = np.array(rpy_rates_from_body_rates(rpy[0], rpy[1], *w))
    h = 1e-6
    r_dot = (rpy_matrix(rpy + h * rpy_dot) - rpy_matrix(rpy - h * rpy_dot)) / (2 * h)
    w_hat = rpy_matrix(rpy).T @ r_dot
    w_recovered = np.array([w_hat[2, 1], w_hat[0, 2], w_hat[1, 0]])
    np.testing.assert_allclose(w_recovered, w, atol=1e-6)


@given(rpy=st.tuples(angle30, angle30, angle), w=st.tuples(rate, rate, rate))
def test_euler_rates_equal_drakes(rpy, w):
    expected = RollPitchYaw(np.array(rpy)).CalcRpyDtFromAngularVelocityInChild(np.array(w))
    np.testing.assert_allclose(rpy_rates_from_body_rates(rpy[0], rpy[1], *w), expected,
                               atol=1e-12)
