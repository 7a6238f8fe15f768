"""Run the digital twin: the library entry behind `sp7 simulate`."""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput, Multiplexer

from sp7_drake.mca.params import ClassicalMcaParams
from sp7_drake.mca.pipeline import motion_source
from sp7_drake.mechanism.geometry import Sp7Geometry, leg_vectors
from sp7_drake.mechanism.kinematics import inverse_kinematics
from sp7_drake.mechanism.plant import PlantOptions, holding_torques, set_joint_pose
from sp7_drake.drives.params import ActuatorParams
from sp7_drake.drives.joint_drives import drive_arrays, set_reflected_inertia
from sp7_drake.twin.builder import AddTwinViewers, MakeSp7Twin, Sp7Twin
from sp7_drake.twin.peaks import RunPeaks
from sp7_drake.twin.poses import task_poses_from_states


@dataclasses.dataclass(frozen=True)
class TwinRun:
    """Logs of one run, sampled every log period from t = 0, and the peaks it is judged on
    (sp7_drake.twin.peaks: at every step of their own time base, whatever the log period)."""

    t: np.ndarray                   # (K,) s
    vehicle_motion: np.ndarray      # (K, 6)
    platform_reference: np.ndarray  # (K, 12)
    tilt: np.ndarray                # (K, 2)
    joint_command: np.ndarray       # (K, 14)
    reachability: np.ndarray        # (K,) failing-leg bit mask
    joint_state: np.ndarray         # (K, 14) measured angles and rates
    actuation: np.ndarray           # (K, 7) N m
    platform_pose: np.ndarray       # (K, 6) true task pose from the plant
    tracker_pose: np.ndarray        # (K, 7) Vive platform tracker: position [m], quaternion wxyz
    tracker_tracking: np.ndarray    # (K,) 1 = fresh sample, 0 = held (loss)
    hmd_pose: np.ndarray            # (K, 7) Vive HMD
    hmd_tracking: np.ndarray        # (K,)
    view_error: np.ndarray          # (K, 4) compensation by tracker [m, rad], by FK [m, rad]
    simulated_s: float
    wall_time_s: float
    build_time_s: float
    peaks: np.ndarray               # RunPeaks' output at the end: from every step, not the logs
    mpc: dict | None = None         # the MPC cueing's statistics (MpcStatistics.summary)

    @property
    def realtime_factor(self) -> float:
        return self.simulated_s / self.wall_time_s


def initial_state(twin: Sp7Twin, actuators: ActuatorParams, root_context,
                  pose: np.ndarray | None = None, seat_rate: float = 0.0) -> None:
    """The plant at the task pose (6; default the twin's initial pose, yaw the seat's,
    unbounded), at rest but for the seat turning at seat_rate [rad/s], the IK commanding it
    and the drives already holding it (the twin may sit inside a larger Diagram: root_context
    is that Diagram's)."""
    plant = twin.plant
    pose = np.array(twin.initial_pose if pose is None else pose, dtype=float)
    joints, _ = inverse_kinematics(leg_vectors(twin.geometry), pose)
    plant_context = plant.GetMyMutableContextFromRoot(root_context)
    set_joint_pose(plant, plant_context, pose, joints[0])
    set_reflected_inertia(plant, plant_context, actuators)
    hold, _ = holding_torques(plant, plant_context)
    seat = plant.GetJointByName("seat_yaw")
    seat.set_angular_rate(plant_context, seat_rate)
    command = np.concatenate([joints[0], np.zeros(7)])
    command[13] = seat_rate
    ik = twin.diagram.GetSubsystemByName("ik")
    ik.set_command(ik.GetMyMutableContextFromRoot(root_context), command)
    drives = twin.diagram.GetSubsystemByName("joint_drives")
    drives_context = drives.GetMyMutableContextFromRoot(root_context)
    ki = drive_arrays(actuators).ki
    drives.set_integral(drives_context, np.divide(hold, ki, out=np.zeros(7), where=ki > 0))
    drives.set_torque(drives_context, hold)
    drives.set_command(drives_context, command)


LOGGED_PORTS = {
    "platform_reference": "platform_reference", "tilt": "tilt",
    "joint_command": "joint_references", "reachability": "ik_status",
    "joint_state": "joint_state", "actuation": "actuation", "plant_state": "plant_state",
    "tracker_pose": "tracker_pose", "tracker_tracking": "tracker_tracking",
    "hmd_pose": "hmd_pose", "hmd_tracking": "hmd_tracking", "view_error": "view_error",
}
"""TwinRun field -> the twin's output port it logs."""


@dataclasses.dataclass
class TwinHarness:
    """A cueing twin fed by a vehicle-motion source, with one logger (and viewers) around it.

    The logger records LOGGED_PORTS and the vehicle motion side by side through one
    Multiplexer (one Drake system instead of fourteen: the Simulator visits every system at
    every step); columns[name] is each one's slice of the logged vector."""

    diagram: Diagram
    twin: Sp7Twin
    logger: object
    columns: dict
    visualizer: object | None
    peaks: RunPeaks

    def run_peaks(self, context) -> np.ndarray:
        """RunPeaks' output in context (the peaks the verdicts are judged on)."""
        return self.peaks.get_output_port().Eval(self.peaks.GetMyContextFromRoot(context))

    def logs(self, context) -> tuple[np.ndarray, dict]:
        """(sample times (K,) [s], {name: (K, size) samples}) logged in context."""
        log = self.logger.FindLog(context)
        data = log.data().T
        return log.sample_times(), {name: data[:, part] for name, part in self.columns.items()}


def MakeTwinHarness(vehicle_motion: np.ndarray, mca_params: ClassicalMcaParams,
                    geometry: Sp7Geometry, actuators: ActuatorParams,
                    plant_options: PlantOptions, log_period_s: float, meshcat=None,
                    sensors=None, seed: int = 0, cueing=None) -> TwinHarness:
    """Source of vehicle_motion (K, 6) at the MCA rate -> the twin -> a logger of
    LOGGED_PORTS and the vehicle motion every log_period_s; with meshcat (the caller's), the
    viewers; cueing (sp7_drake.mca.pipeline.Cueing): the MPC instead of the classical MCA."""
    twin = MakeSp7Twin(mca_params, geometry, actuators, plant_options, sensors, seed,
                       cueing=cueing, vehicle_motion=vehicle_motion)
    builder = DiagramBuilder()
    source = builder.AddNamedSystem(
        "vehicle_motion", motion_source(vehicle_motion, 1.0 / mca_params.sample_rate_hz))
    twin_system = builder.AddNamedSystem("sp7_twin", twin.diagram)
    builder.Connect(source.get_output_port(), twin_system.GetInputPort("vehicle_motion"))

    ports = {name: twin_system.GetOutputPort(port) for name, port in LOGGED_PORTS.items()}
    ports["vehicle_motion"] = source.get_output_port()
    sizes = [port.size() for port in ports.values()]
    logged = builder.AddNamedSystem("logged_ports", Multiplexer(sizes))
    for i, port in enumerate(ports.values()):
        builder.Connect(port, logged.get_input_port(i))
    logger = LogVectorOutput(logged.get_output_port(), builder, log_period_s)
    logger.set_name("log")
    step_s = min(plant_options.time_step_s, drive_arrays(actuators).dt)
    peaks = builder.AddNamedSystem("run_peaks", RunPeaks(mca_params, twin.plant, step_s))
    for name in ("platform_reference", "tilt", "actuation", "joint_state", "plant_state"):
        builder.Connect(twin_system.GetOutputPort(name), peaks.GetInputPort(name))
    ends = np.cumsum(sizes)
    columns = {name: slice(end - size, end) for name, size, end in zip(ports, sizes, ends)}
    visualizer = None
    if meshcat is not None:
        visualizer = AddTwinViewers(builder, twin_system, twin, meshcat,
                                    plant_options.loop_model)
    diagram = builder.Build()
    diagram.set_name("sp7_simulation")
    return TwinHarness(diagram, twin, logger, columns, visualizer, peaks)


def _stops(duration: float, dt: float | None) -> np.ndarray:
    """Where AdvanceTo stops: every second, or (dt given) half a sample before every MCA
    update, then at the end."""
    if dt is None:
        return np.append(np.arange(1.0, duration, 1.0), duration)
    return np.append(np.arange(0.5 * dt, duration, dt), duration)


def _mpc_summary(twin) -> dict | None:
    from sp7_drake.mca.pipeline import mpc_of

    if not twin.diagram.HasSubsystemNamed("mca"):
        return None
    controller = mpc_of(twin.diagram.GetSubsystemByName("mca"))
    return None if controller is None else controller.statistics.summary()


def simulate_twin(vehicle_motion: np.ndarray, mca_params: ClassicalMcaParams,
                  geometry: Sp7Geometry, actuators: ActuatorParams, plant_options: PlantOptions,
                  duration_s: float | None = None, log_rate_hz: float = 125.0,
                  meshcat=None, sensors=None, seed: int = 0,
                  progress: Callable[[float, float], None] | None = None,
                  realtime_rate: float = 0.0,
                  on_sample: Callable | None = None, cueing=None) -> TwinRun:
    """Simulate the twin on vehicle_motion (K, 6) at the MCA rate for duration_s (default:
    the whole input). progress(t, duration), if given, is called about once per simulated
    second. realtime_rate > 0 paces the simulation (1.0 = wall-clock time, for watching it
    live in Meshcat); 0 runs as fast as possible. on_sample(twin_diagram, root_context), if
    given, is called half an MCA sample before every MCA update (live tuning changes the MCA
    there); cueing: the MPC instead of the classical MCA (its statistics in TwinRun.mpc)."""
    start = time.perf_counter()
    log_period = 1.0 / log_rate_hz
    parts = MakeTwinHarness(vehicle_motion, mca_params, geometry, actuators, plant_options,
                            log_period, meshcat, sensors, seed, cueing)
    context = parts.diagram.CreateDefaultContext()
    initial_state(parts.twin, actuators, context)
    simulator = Simulator(parts.diagram, context)
    simulator.set_target_realtime_rate(realtime_rate)
    if parts.visualizer is not None:
        parts.visualizer.StartRecording()
    simulator.Initialize()
    built = time.perf_counter()
    duration = duration_s if duration_s is not None else \
        vehicle_motion.shape[0] / mca_params.sample_rate_hz
    dt = 1.0 / mca_params.sample_rate_hz
    next_second = 1.0
    for t in _stops(duration, dt if on_sample is not None else None):
        simulator.AdvanceTo(float(t))
        if on_sample is not None:
            on_sample(parts.twin.diagram, context)
        if progress is not None and (t >= next_second or t >= duration):
            progress(float(t), duration)
            next_second += 1.0
    done = time.perf_counter()
    if parts.visualizer is not None:
        parts.visualizer.StopRecording()
        parts.visualizer.PublishRecording()

    t, logs = parts.logs(context)
    states = logs["plant_state"]
    return TwinRun(
        t=t, vehicle_motion=logs["vehicle_motion"], platform_reference=logs["platform_reference"],
        tilt=logs["tilt"], joint_command=logs["joint_command"],
        reachability=logs["reachability"][:, 0], joint_state=logs["joint_state"],
        actuation=logs["actuation"], platform_pose=task_poses_from_states(parts.twin.plant, states),
        tracker_pose=logs["tracker_pose"], tracker_tracking=logs["tracker_tracking"][:, 0],
        hmd_pose=logs["hmd_pose"], hmd_tracking=logs["hmd_tracking"][:, 0],
        view_error=logs["view_error"],
        simulated_s=duration, wall_time_s=done - built, build_time_s=built - start,
        mpc=_mpc_summary(parts.twin), peaks=parts.run_peaks(context))
