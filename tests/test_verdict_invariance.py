"""The twin's verdicts and peaks come from every step of their own time base, not from the
logs: the same run logged at any rate is judged the same (a held signal differenced at another
rate measured the hold; a peak between two logged samples was missed)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sp7_drake.drives.params import ActuatorParams
from sp7_drake.mca.params import ClassicalMcaParams
from sp7_drake.mca.summary import summarize, workspace_use
from sp7_drake.mechanism.geometry import Sp7Geometry
from sp7_drake.mechanism.plant import PlantOptions
from sp7_drake.motion.scenarios import make_scenario
from sp7_drake.twin.report import twin_summary
from sp7_drake.twin.simulate import simulate_twin

PARAMS = ClassicalMcaParams()
DRIVES = ActuatorParams()
PLANT = PlantOptions(time_step_s=2e-3, loop_model="massless_rods")
MOTION = make_scenario("braking", PARAMS.sample_rate_hz).values
DURATION_S = 3.0
JUDGED = ("verdicts", "limits_respected", "peak_true_workspace_use_percent",
          "reference_peak_workspace_use_percent", "peak_tilt_rate_deg_s",
          "peak_tilt_acceleration_deg_s2", "joint_torque_peak_nm", "joint_speed_peak_rad_s")


def run_at(log_rate_hz: float):
    run = simulate_twin(MOTION, PARAMS, Sp7Geometry(), DRIVES, PLANT, duration_s=DURATION_S,
                        log_rate_hz=log_rate_hz)
    return run, twin_summary(PARAMS, DRIVES, run)


AT_MCA_RATE = run_at(PARAMS.sample_rate_hz)


@settings(max_examples=3, deadline=None)
@given(st.one_of(st.sampled_from([1.0, 1000.0]), st.floats(2.0, 500.0)))
def test_the_same_run_logged_at_any_rate_is_judged_the_same(log_rate_hz):
    _, reference = AT_MCA_RATE
    run, summary = run_at(log_rate_hz)
    for key in JUDGED:
        assert summary[key] == reference[key], (key, log_rate_hz)
    # and no logged sample goes beyond the peaks (each logged value is one of a step's)
    assert np.all(np.abs(run.actuation).max(axis=0) <= np.array(
        list(summary["joint_torque_peak_nm"].values())) + 1e-12)
    use = workspace_use(PARAMS, run.platform_pose).max(axis=0)
    assert np.all(use <= np.array(list(summary["peak_true_workspace_use_percent"].values()))
                  + 1e-9)


def test_logged_at_the_mca_rate_the_logs_give_the_same_reference_peaks():
    run, summary = AT_MCA_RATE
    from_logs = summarize(PARAMS, run.platform_reference, run.tilt)
    for key in ("peak_tilt_rate_deg_s", "peak_tilt_acceleration_deg_s2"):
        for axis, value in from_logs[key].items():
            assert summary[key][axis] == pytest.approx(value, rel=1e-9, abs=1e-12), (key, axis)
    for axis, value in from_logs["peak_workspace_use_percent"].items():
        assert summary["reference_peak_workspace_use_percent"][axis] == \
            pytest.approx(value, rel=1e-9, abs=1e-12)
    assert summary["peak_tilt_acceleration_deg_s2"]["pitch"] > 0.1   # the braking tilts


@settings(max_examples=50, deadline=None)
@given(st.lists(st.floats(-0.6, 0.6), min_size=2, max_size=2), st.floats(-3.1, 3.1),
       st.floats(0.5, 2.0), st.floats(-10.0, 10.0))
def test_the_compiled_task_pose_is_drakes_roll_pitch_yaw(tilt, yaw, scale, seat):
    """The kernel that judges every plant step against Drake's RollPitchYaw (an unnormalised
    quaternion, any seat angle)."""
    from pydrake.math import RollPitchYaw

    from sp7_drake.twin.poses import task_pose_of_state

    rpy = RollPitchYaw(tilt[0], tilt[1], yaw)
    state = np.r_[scale * rpy.ToQuaternion().wxyz(), 0.1, -0.2, 0.4, seat]
    pose = task_pose_of_state(state, 0, 7)
    assert np.allclose(pose[0:3], [0.1, -0.2, 0.4], atol=0, rtol=0)
    assert np.allclose(pose[3:6], [tilt[0], tilt[1], yaw + seat], atol=1e-12)
