"""Inverse and forward kinematics, Jacobians and singularity measures of the hexapod."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from conftest import prescribed_pose
from sp7_drake.mechanism.geometry import Sp7Geometry, leg_vectors
from sp7_drake.mechanism.kinematics import (
    BEYOND_LIMIT, OUT_OF_REACH, REACHABLE, crank_tip, forward_kinematics, inverse_kinematics,
    loop_residuals, singularity_measures)
from sp7_drake.mechanism.rates import joint_rates

LEGS = leg_vectors(Sp7Geometry())


def hexapod(pose):
    out = np.array(pose, dtype=float)
    out[5] = 0.0
    return out


def test_home_pose_has_every_crank_at_zero():
    joints, status = inverse_kinematics(LEGS, [0, 0, 0.401, 0, 0, 0])
    np.testing.assert_allclose(joints[0], 0.0, atol=1e-12)
    assert np.all(status == REACHABLE)
    assert LEGS.rod == pytest.approx(0.4869, abs=1e-4)


@given(pose=prescribed_pose())
def test_ik_closes_every_loop_in_the_prescribed_box(pose):
    joints, status = inverse_kinematics(LEGS, pose)
    assert np.all(status == REACHABLE)
    residual = loop_residuals(LEGS, hexapod(pose), joints[0, :6].copy())
    assert np.abs(residual).max() <= 1e-12
    assert joints[0, 6] == pose[5]


@given(pose=prescribed_pose())
def test_fk_of_ik_is_the_pose(pose):
    joints, _ = inverse_kinematics(LEGS, pose)
    found, converged, iterations = forward_kinematics(LEGS, joints, home_height=0.4)
    assert converged[0] and iterations[0] <= 10
    np.testing.assert_allclose(found[0], pose, atol=1e-9)


def test_fk_warm_start_needs_few_iterations():
    t = np.linspace(0, 2, 200)
    poses = np.column_stack([0.04 * np.sin(t), 0.03 * np.cos(t), 0.42 + 0.02 * np.sin(3 * t),
                             0.05 * np.sin(2 * t), 0.08 * np.cos(t), t])
    joints, _ = inverse_kinematics(LEGS, poses)
    found, converged, iterations = forward_kinematics(LEGS, joints, guess=poses[0])
    assert converged.all() and iterations[1:].max() <= 3
    np.testing.assert_allclose(found, poses, atol=1e-9)


def test_unreachable_pose_is_reported_per_leg_never_as_a_silent_angle():
    joints, status = inverse_kinematics(LEGS, [0, 0, 1.0, 0, 0, 0])
    assert np.all(status == OUT_OF_REACH) and np.all(np.isnan(joints[0, :6]))
    narrow = leg_vectors(Sp7Geometry(crank_limits_deg=[-2.0, 2.0]))
    joints, status = inverse_kinematics(narrow, [0, 0, 0.44, 0, 0, 0])
    assert np.all(status == BEYOND_LIMIT) and np.all(np.isfinite(joints))


def test_crank_tip_rises_with_positive_angle():
    for i in range(6):
        assert crank_tip(LEGS, i, 0.3)[2] > crank_tip(LEGS, i, 0.0)[2]


@given(pose=prescribed_pose(), twist=st.lists(st.floats(-0.5, 0.5), min_size=6, max_size=6))
def test_joint_rates_equal_the_derivative_of_ik(pose, twist):
    twist = np.array(twist)
    joints, _ = inverse_kinematics(LEGS, pose)
    rates = joint_rates(LEGS, pose, twist, joints[0, :6].copy())
    h = 1e-6
    plus, _ = inverse_kinematics(LEGS, pose + h * twist)
    minus, _ = inverse_kinematics(LEGS, pose - h * twist)
    np.testing.assert_allclose(rates, (plus[0] - minus[0]) / (2 * h), atol=1e-6)


def test_reach_boundary_is_a_type_one_singularity():
    """At the highest reachable heave the cranks line up with their rods: the transmission
    measure goes to 0 there (bisection on z to 1e-9 m), while home is far from it."""
    wide = leg_vectors(Sp7Geometry(crank_limits_deg=[-179.0, 179.0]))
    lo, hi = 0.4, 1.0
    while hi - lo > 1e-9:
        mid = 0.5 * (lo + hi)
        _, status = inverse_kinematics(wide, [0, 0, mid, 0, 0, 0])
        lo, hi = (mid, hi) if np.all(status == REACHABLE) else (lo, mid)
    joints, _ = inverse_kinematics(wide, [0, 0, lo, 0, 0, 0])
    edge, _, _ = singularity_measures(wide, hexapod([0, 0, lo, 0, 0, 0]), joints[0, :6].copy())
    home, _, cond_home = singularity_measures(wide, hexapod([0, 0, 0.4, 0, 0, 0]), np.zeros(6))
    assert edge.max() < 1e-3 and home.min() > 0.8 and cond_home < 10.0


@given(pose=prescribed_pose())
def test_prescribed_box_is_far_from_both_singularity_types(pose):
    joints, _ = inverse_kinematics(LEGS, pose)
    transmission, sigma_min, condition = singularity_measures(LEGS, hexapod(pose),
                                                              joints[0, :6].copy())
    assert transmission.min() > 0.5 and sigma_min > 0.2 and condition < 10
    assert math.isfinite(condition)
