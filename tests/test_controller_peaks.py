"""serve-twin's box verdict comes from every plant step of the controller twin, not from its
logs: the pose range it is judged on holds every pose the plant passed through, sampled or
not, and a log at any rate sees nothing outside it."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from sp7_drake.live.controller import TwinController
from sp7_drake.live.protocol import Command, EeTargets, ZERO_POSE, encode_frame
from sp7_drake.twin.pipeline import load_pipeline_parts

PARTS = load_pipeline_parts()
CLIENT = ("127.0.0.1", 40000)
CONTROLLER = TwinController(PARTS, 250.0)
CONTROLLER.handle(encode_frame(1, Command.CONNECT), CLIENT, 0.0)


@settings(max_examples=5, deadline=None)
@given(st.lists(st.floats(-0.08, 0.08), min_size=3, max_size=3),
       st.lists(st.floats(-0.15, 0.15), min_size=2, max_size=2))
def test_every_plant_step_lies_in_the_range_the_verdict_uses(offset, tilt):
    t0 = CONTROLLER.time()
    pose = np.array(ZERO_POSE) + np.array([*offset[:2], 0.02 + offset[2] / 4, *tilt, 0.0])
    CONTROLLER.handle(encode_frame(2, Command.EE_TARGETS, EeTargets(tuple(pose), (0.0,) * 6)
                                   .payload()), CLIENT, t0)
    step = PARTS.plant_options.time_step_s
    seen = []
    for k in range(1, int(0.6 / step) + 1):   # every plant step of 0.6 s
        CONTROLLER.advance_to(t0 + k * step)
        seen.append(CONTROLLER.status().platform_pose)
    lowest, highest = CONTROLLER.twin.true_pose_range()
    seen = np.array(seen)
    tolerance = 1e-12
    assert np.all(seen >= lowest - tolerance) and np.all(seen <= highest + tolerance)
    # the motion went toward the target: the range reflects what the plant did
    assert np.all(highest[:2] - lowest[:2] >= np.minimum(np.abs(offset[:2]), 0.01) * 0.5)
