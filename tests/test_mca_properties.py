"""Named invariants of the classical MCA, over random vehicle motions (hypothesis).

The many-example invariants run on the batch twin, which a test here proves equal to the
Diagram; a few examples also run the Diagram itself.
"""

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from conftest import examples, mca_params, vehicle_motion
from sp7_drake.mca.batch import run_batch
from sp7_drake.mca.params import ClassicalMcaParams, box_bounds, neutral_position_m
from sp7_drake.mca.simulate import simulate_mca
from sp7_drake.mca.summary import tilt_rates
from sp7_drake.mca.washout import washout_time_bound
from sp7_drake.motion.signal import rest_motion

PARAMS = ClassicalMcaParams()
LOWER, UPPER = box_bounds(PARAMS.workspace)
WASHOUT_S = washout_time_bound(PARAMS)


def assert_inside_workspace(reference, params=PARAMS):
    lower, upper = box_bounds(params.workspace)
    assert np.all(np.isfinite(reference))
    pose = reference[..., 0:6]
    assert np.all(pose >= lower), (pose.min(axis=tuple(range(pose.ndim - 1))), lower)
    assert np.all(pose <= upper), (pose.max(axis=tuple(range(pose.ndim - 1))), upper)


def assert_tilt_within_limits(params, tilt, tilt_rate):
    rate, acceleration = tilt_rates(tilt, params.dt)
    for i, axis in enumerate(("roll", "pitch")):
        limits = getattr(params.tilt, axis)
        assert np.abs(rate[:, i]).max() <= math.radians(limits.rate_limit_deg_s) * (1 + 1e-9)
        assert np.abs(acceleration[:, i]).max() <= \
            math.radians(limits.acceleration_limit_deg_s2) * (1 + 1e-6) + 1e-9
        assert np.abs(tilt[:, i]).max() <= math.radians(limits.max_angle_deg) + 1e-12
        np.testing.assert_allclose(tilt_rate[:, i], rate[:, i], atol=1e-9)


@given(motion=vehicle_motion())
def test_reference_stays_inside_the_prescribed_workspace(motion):
    assert_inside_workspace(run_batch(PARAMS, motion).platform_reference[0])


@given(motion=vehicle_motion())
def test_tilt_rate_and_acceleration_stay_below_the_perception_threshold(motion):
    out = run_batch(PARAMS, motion)
    assert_tilt_within_limits(PARAMS, out.tilt[0], out.tilt_rate[0])


@settings(max_examples=examples(30))
@given(params=mca_params(), motion=vehicle_motion(max_seconds=10.0))
def test_any_valid_parameters_keep_workspace_and_tilt_limits(params, motion):
    """The guarantees hold for every parameter set validation accepts, not just the defaults."""
    out = run_batch(params, motion)
    assert_inside_workspace(out.platform_reference[0], params)
    assert_tilt_within_limits(params, out.tilt[0], out.tilt_rate[0])


@settings(max_examples=examples(10))
@given(params=mca_params(), motion=vehicle_motion(max_seconds=5.0))
def test_any_valid_parameters_wash_out_within_their_bound(params, motion):
    bound = washout_time_bound(params)
    rest = rest_motion(int(math.ceil(bound * params.sample_rate_hz)))
    last = run_batch(params, np.vstack([motion, rest])).platform_reference[0, -1]
    neutral = np.array([0.0, 0.0, params.neutral.heave_mm * 1e-3])
    assert np.all(np.abs(last[0:3] - neutral) <= 1e-3)
    assert np.all(np.abs(last[3:6]) <= math.radians(0.05))


@settings(max_examples=examples(15))
@given(motion=vehicle_motion(max_seconds=10.0))
def test_washout_returns_to_neutral_within_the_bound(motion):
    rest = rest_motion(int(math.ceil(WASHOUT_S * PARAMS.sample_rate_hz)))
    out = run_batch(PARAMS, np.vstack([motion, rest])).platform_reference[0, -1]
    neutral = np.array(neutral_position_m(PARAMS))
    assert np.all(np.abs(out[0:3] - neutral) <= 1e-3), out[0:3] - neutral
    assert np.all(np.abs(out[3:6]) <= math.radians(0.05)), np.degrees(out[3:6])


def test_washout_bound_is_not_vacuous():
    """A 10 s turn yaws the seat; a tenth of the bound after it the yaw has not washed out
    yet (the slow yaw washout sets the bound), so the property test above is not met
    trivially."""
    turn = rest_motion(10 * 125)
    turn[:, 5] = 0.5
    rest = rest_motion(int(0.1 * WASHOUT_S * 125))
    out = run_batch(PARAMS, np.vstack([turn, rest])).platform_reference[0]
    assert np.abs(out[-1, 5]) > math.radians(1.0)


@settings(max_examples=examples(12))
@given(motion=vehicle_motion(max_seconds=6.0))
def test_diagram_and_batch_twin_agree(motion):
    run = simulate_mca(PARAMS, motion)
    out = run_batch(PARAMS, motion)
    np.testing.assert_allclose(run.platform_reference, out.platform_reference[0], atol=1e-9)
    np.testing.assert_allclose(run.tilt, out.tilt[0], atol=1e-9)


@settings(max_examples=examples(5))
@given(motion=vehicle_motion(max_seconds=6.0))
def test_diagram_reference_stays_inside_the_workspace(motion):
    assert_inside_workspace(simulate_mca(PARAMS, motion).platform_reference)


@given(seed=st.integers(0, 2**32 - 1))
def test_batch_runs_many_parameter_sets_like_one_at_a_time(seed):
    rng = np.random.default_rng(seed)
    sets = []
    for _ in range(3):
        p = ClassicalMcaParams()
        p.scaling.surge.gain = float(rng.uniform(0.05, 0.5))
        p.translational.sway.highpass_poles_rad_s = list(rng.uniform(0.5, 8.0, 3))
        p.tilt.exact = bool(rng.integers(2))
        sets.append(p)
    motion = rest_motion(400) + rng.normal(size=(400, 6)) * [3, 3, 3, 0.4, 0.4, 0.4]
    together = run_batch(sets, motion).platform_reference
    for n, p in enumerate(sets):
        alone = run_batch(p, motion).platform_reference[0]
        np.testing.assert_array_equal(together[n], alone)


def test_response_is_causal_and_aligned():
    """An impulse at input sample 5 first shows in output row 5, not before."""
    u = rest_motion(50)
    u[5, 0] = 1.0
    ref = simulate_mca(PARAMS, u).platform_reference
    assert np.all(ref[:5, 6] == 0.0)
    assert ref[5, 6] > 0.0
