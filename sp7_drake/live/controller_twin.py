"""The twin standing in for the SP7 controller: target follower -> controller twin (IK ->
drives -> plant -> sensors), advanced by the caller to the wall clock.

The follower (sp7_drake.live.follower) runs at the twin's command rate in the commanded box
(the prescribed box shrunk by the pipeline's tracking margin, widened to take in the
controller's zero pose, 1 mm below it in heave; yaw unbounded: the seat turns without end
stops) with the MCA's motion envelope as its speed and acceleration limits, so whatever
targets arrive, the reference the drives get is one they can follow inside the box.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from sp7_drake.drives.joint_drives import drive_arrays
from sp7_drake.live.follower import TargetFollower, follower_limits, goal_vector
from sp7_drake.live.protocol import ZERO_POSE
from sp7_drake.mca.params import box_bounds, envelope_si
from sp7_drake.twin.builder import AddTwinViewers, MakeSp7Twin
from sp7_drake.twin.peaks import MCA_PEAKS, RunPeaks
from sp7_drake.twin.pipeline import PipelineParts
from sp7_drake.twin.poses import task_poses_from_states
from sp7_drake.twin.simulate import initial_state

COMMAND_RATE_HZ = 250.0
"""The controller twin's IK and follower rate [Hz] (targets arrive at ~60 Hz)."""
HOME_ALLOWANCE_M = 5e-4
"""How far below the zero pose the controller twin still takes heave targets [m]: the real
controller's own references at home (its IK of the Q16.16 zero pose, -7/65536 rad per crank)
lie 14 to 30 um below 0.401 m."""
YAW_BOUND_RAD = 32768.0
"""The seat's yaw range in the follower [rad]: the most a Q16.16 field carries (~5200
turns), i.e. no end stop."""


def controller_box(commanded_workspace) -> tuple[np.ndarray, np.ndarray]:
    """(lower, upper) (6) the controller twin holds targets in: the commanded box with its
    heave range taken down to just below the controller's zero pose (0.401 m, 5 mm inside the
    prescribed box: the controller's home, and where its clients start)."""
    lower, upper = (np.array(b, dtype=float) for b in box_bounds(commanded_workspace))
    home = np.array(ZERO_POSE)
    home[2] -= HOME_ALLOWANCE_M
    return np.minimum(lower, home), np.maximum(upper, ZERO_POSE)


def follower_box(commanded_workspace) -> tuple[np.ndarray, np.ndarray]:
    """(lower, upper) (6) of the controller twin's follower: controller_box with yaw
    +-YAW_BOUND_RAD (no end stop)."""
    lower, upper = controller_box(commanded_workspace)
    lower[5], upper[5] = -YAW_BOUND_RAD, YAW_BOUND_RAD
    return lower, upper


@dataclasses.dataclass(frozen=True)
class TwinStatus:
    """What the controller reports (MOTION_DATA) and logs, at one instant."""

    t: float                       # simulated time [s]
    platform_pose: np.ndarray      # (6) true task pose [m, rad], yaw incl. the seat
    platform_target: np.ndarray    # (12) the follower's output (the IK's reference)
    joint_positions: np.ndarray    # (7) [rad]
    joint_velocities: np.ndarray   # (7) [rad/s]
    joint_references: np.ndarray   # (14) IK angles [rad] and rates [rad/s]
    ik_status: int                 # failing-leg bit mask, 0 = reachable
    actuation: np.ndarray          # (7) [N m]
    drive_flags: np.ndarray        # (7) saturation flags per drive


class ControllerTwin:
    """Build once, then `set_goal` when a target is executed and `advance_to` the clock."""

    def __init__(self, parts: PipelineParts, command_rate_hz: float = COMMAND_RATE_HZ,
                 meshcat=None):
        self.parts = parts
        commanded = parts.commanded_mca
        lower, upper = follower_box(commanded.workspace)
        box_lower, box_upper = controller_box(commanded.workspace)
        speed, acceleration = envelope_si(commanded.envelope)
        self.twin = MakeSp7Twin(None, parts.geometry, parts.actuators, parts.plant_options,
                                parts.sensors, parts.config.seed, command_rate_hz)
        builder = DiagramBuilder()
        follower = builder.AddNamedSystem("target_follower", TargetFollower(
            follower_limits(speed, acceleration, lower, upper, 1.0 / command_rate_hz),
            ZERO_POSE, self.twin.control_offset_s, (box_lower[5], box_upper[5])))
        twin = builder.AddNamedSystem("sp7_twin", self.twin.diagram)
        builder.Connect(follower.GetOutputPort("platform_target"),
                        twin.GetInputPort("platform_target"))
        # The verdicts' peaks at every plant step (the MCA's tilt is not the controller's).
        step_s = min(parts.plant_options.time_step_s, drive_arrays(parts.actuators).dt)
        self._peaks = builder.AddNamedSystem("run_peaks", RunPeaks(
            commanded, self.twin.plant, step_s, start_pose=ZERO_POSE))
        for name in ("platform_reference", "actuation", "joint_state", "plant_state"):
            builder.Connect(twin.GetOutputPort(name), self._peaks.GetInputPort(name))
        no_tilt = builder.AddSystem(ConstantVectorSource(np.zeros(2)))
        builder.Connect(no_tilt.get_output_port(), self._peaks.GetInputPort("tilt"))
        self.visualizer = None
        if meshcat is not None:
            self.visualizer = AddTwinViewers(builder, twin, self.twin, meshcat,
                                             parts.plant_options.loop_model)
        self.diagram = builder.Build()
        self.diagram.set_name("sp7_controller_twin")
        self.simulator = Simulator(self.diagram)
        self.context = self.simulator.get_mutable_context()
        initial_state(self.twin, parts.actuators, self.context)
        self._follower, self._twin_system = follower, twin
        self._follower_context = follower.GetMyMutableContextFromRoot(self.context)
        self._twin_context = twin.GetMyContextFromRoot(self.context)
        self.set_goal(ZERO_POSE, np.zeros(6), 0.0)
        self.simulator.Initialize()

    def set_goal(self, pose, twist, arrival_s: float, joint_target: bool = False) -> None:
        """The follower moves toward pose (6) carried by twist (6) from arrival_s [s]; a
        joint target passes the seat's angle and rate as they are (sp7_drake.live.follower)."""
        self._follower.GetInputPort("goal").FixValue(
            self._follower_context, goal_vector(pose, twist, arrival_s, joint_target))

    def place(self, pose, seat_rate: float = 0.0) -> None:
        """Before the first advance: the platform at rest at the task pose (6, yaw the
        seat's, unbounded) with the seat turning at seat_rate [rad/s], the follower, the IK
        and the drives holding it there; the goal is that pose."""
        pose = np.asarray(pose, dtype=float)
        initial_state(self.twin, self.parts.actuators, self.context, pose, seat_rate)
        state = np.zeros(18)
        state[0:6], state[12:18] = pose, pose
        state[6 + 5] = seat_rate
        self._follower_context.SetDiscreteState(state)
        twist = np.zeros(6)
        twist[5] = seat_rate
        self.set_goal(pose, twist, self.time(), joint_target=True)
        self.simulator.Initialize()

    def advance_to(self, t: float) -> None:
        self.simulator.AdvanceTo(t)

    def true_pose_range(self) -> tuple[np.ndarray, np.ndarray]:
        """(lowest (6), highest (6)) task pose of the plant at any of its steps so far [m,
        rad]."""
        peaks = self._peaks.get_output_port().Eval(
            self._peaks.GetMyContextFromRoot(self.context))
        plant = peaks[MCA_PEAKS:]
        return plant[14:20].copy(), plant[20:26].copy()

    def time(self) -> float:
        return self.context.get_time()

    def joints(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(measured angles (7) [rad], rates (7) [rad/s], IK references (14)) now."""
        port = self._twin_system.GetOutputPort
        return (port("joint_positions").Eval(self._twin_context).copy(),
                port("joint_velocities").Eval(self._twin_context).copy(),
                port("joint_references").Eval(self._twin_context).copy())

    def status(self) -> TwinStatus:
        def out(name):
            return self._twin_system.GetOutputPort(name).Eval(self._twin_context)

        state = out("plant_state")
        drive = out("drive_state")
        return TwinStatus(
            t=self.context.get_time(),
            platform_pose=task_poses_from_states(self.twin.plant, state[None, :])[0],
            platform_target=self._follower.GetOutputPort("platform_target").Eval(
                self._follower_context).copy(),
            joint_positions=out("joint_positions").copy(),
            joint_velocities=out("joint_velocities").copy(),
            joint_references=out("joint_references").copy(),
            ik_status=int(out("ik_status")[0]), actuation=out("actuation").copy(),
            drive_flags=np.asarray(drive[14:21]).copy())
