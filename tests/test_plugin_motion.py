"""The plugin datagram's quantities turned into the MCA's input (specific force and angular
velocity in V = forward, left, up), for the lab's X-Plane and MSFS plugins."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from sp7_drake.live.plugin import (PLUGIN_LAYOUTS, PluginSample, decode_plugin, encode_plugin,
                                   plugin_sample, sample_attitude, vehicle_motion)
from sp7_drake.units import STANDARD_GRAVITY as GRAVITY

angles = st.floats(-80.0, 80.0)
values = st.floats(-30.0, 30.0)


def msfs(acceleration=(0.0, 0.0, 0.0), bank=0.0, pitch_down=0.0, heading=0.0,
         rates=(0.0, 0.0, 0.0)) -> np.ndarray:
    """The MCA input of an MSFS datagram built from its slots (angles [deg], rates [rad/s])."""
    sample = PluginSample(1.0, acceleration, (math.radians(bank), math.radians(pitch_down),
                                              math.radians(heading)), rates, 0.0, 0.0)
    return vehicle_motion(sample, sample_attitude(sample, "msfs"), "msfs")


def test_xplane_at_rest_level_feels_gravity_up():
    sample = PluginSample(1.0, (0.0, 0.0, 0.0), (0.0, 0.0, 123.0), (0.0, 0.0, 0.0), 0.0, 0.0)
    np.testing.assert_allclose(vehicle_motion(sample, sample_attitude(sample)),
                               [0, 0, GRAVITY, 0, 0, 0], atol=1e-12)


def test_msfs_signs_follow_its_left_handed_body_axes():
    g = GRAVITY
    np.testing.assert_allclose(msfs(heading=70.0), [0, 0, g, 0, 0, 0], atol=1e-12)
    # Bank is positive to the left: the left wing down, gravity's share pulls to the left.
    s, c = math.sin(math.radians(10)), math.cos(math.radians(10))
    np.testing.assert_allclose(msfs(bank=10.0), [0, -g * s, g * c, 0, 0, 0], atol=1e-12)
    # Pitch is positive nose down: the forward axis points down, gravity's share f_x < 0.
    s, c = math.sin(math.radians(5)), math.cos(math.radians(5))
    np.testing.assert_allclose(msfs(pitch_down=5.0), [-g * s, 0, g * c, 0, 0, 0], atol=1e-12)
    # The plugin sends -ACCELERATION BODY Z: forward acceleration of 2 m/s^2 arrives as -2.
    np.testing.assert_allclose(msfs(acceleration=(0.0, 0.0, -2.0)), [2, 0, g, 0, 0, 0],
                               atol=1e-12)
    # -ACCELERATION BODY X (positive right) is a leftward acceleration.
    np.testing.assert_allclose(msfs(acceleration=(1.5, 0.0, 0.0)), [0, 1.5, g, 0, 0, 0],
                               atol=1e-12)
    # Rates: ROTATION VELOCITY BODY Z (roll left), X (pitch down), -Y (yaw left).
    np.testing.assert_allclose(msfs(rates=(0.1, 0.2, 0.3)), [0, 0, g, -0.1, 0.2, 0.3],
                               atol=1e-12)


@pytest.mark.parametrize("layout", PLUGIN_LAYOUTS)
@given(roll=angles, pitch=angles, heading=st.floats(-180.0, 180.0),
       motion=st.lists(values, min_size=6, max_size=6))
def test_a_datagram_round_trip_gives_back_the_motion(layout, roll, pitch, heading, motion):
    from sp7_drake.live.plugin import attitude_rotation

    r_wv = attitude_rotation(roll, pitch, heading)
    motion = np.array(motion) * np.array([1, 1, 1, 0.1, 0.1, 0.1])
    sample = decode_plugin(encode_plugin(plugin_sample(5.0, motion, r_wv, layout=layout)))
    back = vehicle_motion(sample, sample_attitude(sample, layout), layout)
    np.testing.assert_allclose(back, motion, atol=2e-4 * (1 + np.abs(motion).max()))


def test_an_unknown_layout_is_refused():
    sample = PluginSample(1.0, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), 0.0, 0.0)
    with pytest.raises(ValueError, match="layout"):
        sample_attitude(sample, "dcs")
