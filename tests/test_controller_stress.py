"""The controller twin following arbitrary targets (what a client may send, which no MCA
does): the hexapod's true pose stays inside the prescribed box (the follower's envelope and
the tracking margin together). The seat's yaw is not held to the box here: the seat has no end
stop, and the real controller's seat loop leads its reference by (kff - 1) v / kpos (up to
~17 deg at the envelope's 180 deg/s; analyses/stress_controller_twin.py measures it)."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from conftest import examples
from sp7_drake.live.stress import excursions
from sp7_drake.twin.pipeline import load_pipeline_parts

PARTS = load_pipeline_parts()


@settings(max_examples=examples(3), deadline=None)
@given(seed=st.integers(0, 2**32 - 1), switch=st.sampled_from([0.02, 0.05, 0.2]))
def test_true_pose_stays_inside_the_prescribed_box_under_arbitrary_targets(seed, switch):
    beyond_commanded, beyond_prescribed = excursions(PARTS, seed, 8.0, switch)
    assert np.all(beyond_prescribed[:5] < 0.0), (beyond_prescribed, seed, switch)
    assert beyond_commanded[:3].max() > -0.02   # the platform was driven to the boundary
