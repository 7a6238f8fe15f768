"""The peaks a twin run is judged on, taken at every step of their own time base.

The verdicts of `sp7 simulate` (the reference and the true pose inside the box, the tilt below
its thresholds, every drive below its torque and speed limits) do not depend on how often the
run is logged: RunPeaks keeps running peaks in its state, of the MCA's own samples (the
reference pose's range and the tilt's backward-difference rate and acceleration, exactly as
sp7_drake.mca.summary.tilt_rates differences them) and of every plant step (the true pose's
range, |torque| and |speed| of each drive). Differencing a held signal logged at another rate
would measure the hold, not the motion; a peak between two logged samples would be missed.
The pose ranges are kept rather than the room used, so that any box can judge them (the
prescribed one judges a run commanded inside a smaller one).
"""

from __future__ import annotations

import numpy as np
from numba import njit
from pydrake.systems.framework import BasicVector, LeafSystem

from sp7_drake.mca.params import ClassicalMcaParams, box_bounds, neutral_pose
from sp7_drake.mca.summary import room_use
from sp7_drake.twin.poses import task_pose_of_state

MCA_PEAKS = 20     # tilt, rate, peak |rate|, peak |acceleration| (2 each), pose min, max (6)
PLANT_PEAKS = 26   # peak |torque|, peak |speed| (7 each), true pose min, max (6 each)


def tilt_step(state: np.ndarray, tilt: np.ndarray, dt: float) -> np.ndarray:
    """(tilt, rate, peak |rate|, peak |acceleration|) (8) after one more tilt sample (2)
    [rad]: backward differences over dt [s], from rest (state: the same eight before)."""
    previous, previous_rate = state[0:2], state[2:4]
    rate = (tilt - previous) / dt
    acceleration = (rate - previous_rate) / dt
    return np.concatenate([tilt, rate, np.maximum(state[4:6], np.abs(rate)),
                           np.maximum(state[6:8], np.abs(acceleration))])


@njit(cache=True)
def widened(pose_range: np.ndarray, pose: np.ndarray) -> np.ndarray:
    """(min (6), max (6)) of pose_range (12) widened to hold pose (6)."""
    return np.concatenate((np.minimum(pose_range[0:6], pose),
                           np.maximum(pose_range[6:12], pose)))


@njit(cache=True)
def plant_step(peaks: np.ndarray, actuation: np.ndarray, joint_state: np.ndarray,
               state: np.ndarray, quaternion_start: int, seat_start: int) -> np.ndarray:
    """The plant's peaks (PLANT_PEAKS) after one more step: |torque| (7) [N m] of actuation,
    |speed| (7) [rad/s] of joint_state's rates (7..13), the range of the task pose of the
    plant state."""
    out = np.empty(PLANT_PEAKS)
    out[0:7] = np.maximum(peaks[0:7], np.abs(actuation))
    out[7:14] = np.maximum(peaks[7:14], np.abs(joint_state[7:14]))
    out[14:26] = widened(peaks[14:26], task_pose_of_state(state, quaternion_start, seat_start))
    return out


class RunPeaks(LeafSystem):
    """Inputs platform_reference (12), tilt (2), actuation (7), joint_state (14, rates in
    7..13), plant_state (nx); output peaks (MCA_PEAKS + PLANT_PEAKS, named_peaks names
    them): the MCA's, read half a sample after each MCA update (params.dt), and the plant's,
    read at every step of step_s and, on the output, at the present state too (so that the
    run's last state counts). The pose ranges start at start_pose (6; default the MCA's
    neutral pose), where the run starts."""

    def __init__(self, params: ClassicalMcaParams, plant, step_s: float, start_pose=None):
        super().__init__()
        self._dt = params.dt
        neutral = np.array(neutral_pose(params) if start_pose is None else start_pose,
                           dtype=float)
        platform = plant.GetBodyByName("platform")
        self._q0 = platform.floating_positions_start()
        self._seat = plant.GetJointByName("seat_yaw").position_start()
        self._reference = self.DeclareVectorInputPort("platform_reference", 12)
        self._tilt = self.DeclareVectorInputPort("tilt", 2)
        self._actuation = self.DeclareVectorInputPort("actuation", 7)
        self._joints = self.DeclareVectorInputPort("joint_state", 14)
        self._state = self.DeclareVectorInputPort("plant_state", plant.num_multibody_states())
        self._mca = self.DeclareDiscreteState(np.concatenate([np.zeros(8), neutral, neutral]))
        self._plant = self.DeclareDiscreteState(np.concatenate([np.zeros(14), neutral, neutral]))
        self.DeclarePeriodicDiscreteUpdateEvent(self._dt, 0.5 * self._dt, self._mca_sample)
        self.DeclarePeriodicDiscreteUpdateEvent(step_s, 0.0, self._plant_step)
        self.DeclareVectorOutputPort("peaks", MCA_PEAKS + PLANT_PEAKS, self._peaks)

    def _mca_sample(self, context, discrete_state) -> None:
        state = context.get_discrete_state(self._mca).get_value()
        tilt = tilt_step(state[0:8], self._tilt.Eval(context), self._dt)
        pose_range = widened(state[8:20], self._reference.Eval(context)[0:6])
        discrete_state.get_mutable_vector(self._mca).SetFromVector(
            np.concatenate([tilt, pose_range]))

    def _plant_now(self, state: np.ndarray, context) -> np.ndarray:
        return plant_step(state, self._actuation.Eval(context), self._joints.Eval(context),
                          self._state.Eval(context), self._q0, self._seat)

    def _plant_step(self, context, discrete_state) -> None:
        state = context.get_discrete_state(self._plant).get_value()
        discrete_state.get_mutable_vector(self._plant).SetFromVector(
            self._plant_now(state, context))

    def _peaks(self, context, output: BasicVector) -> None:
        plant = self._plant_now(context.get_discrete_state(self._plant).get_value(), context)
        output.SetFromVector(np.concatenate([context.get_discrete_state(self._mca).get_value(),
                                             plant]))


def named_peaks(peaks: np.ndarray, params: ClassicalMcaParams) -> dict[str, np.ndarray]:
    """RunPeaks' output by name, the room used judged against params's box: tilt_rate,
    tilt_acceleration (2) [rad/s, rad/s^2], reference_use, true_use (6) [%], torque (7)
    [N m], speed (7) [rad/s]."""
    lower, upper = box_bounds(params.workspace)
    neutral = np.array(neutral_pose(params))

    def peak_use(pose_range: np.ndarray) -> np.ndarray:
        return np.maximum(room_use(pose_range[0:6], neutral, lower, upper),
                          room_use(pose_range[6:12], neutral, lower, upper))

    plant = peaks[MCA_PEAKS:]
    return {"tilt_rate": peaks[4:6], "tilt_acceleration": peaks[6:8],
            "reference_use": peak_use(peaks[8:20]), "torque": plant[0:7],
            "speed": plant[7:14], "true_use": peak_use(plant[14:26])}
