"""MakeSp7Twin: the SP7 as one Drake Diagram with exported, named ports (builds, never
simulates, serves, logs or draws: sources, loggers and viewers are added around it).

Two forms share everything but the front end:

- the cueing twin (mca_params given): `vehicle_motion` (6: specific force [m/s^2] and
  angular velocity [rad/s] of the vehicle in V) -> classical MCA -> IK -> ...;
- the controller twin (mca_params None): `platform_target` (12: task pose x, y, z [m], roll,
  pitch, yaw [rad] and its rates, the EE_TARGETS content) -> IK -> ...

... -> joint drives (PID, PWM, motor, gearbox) -> the closed-loop 6RSS-R plant -> Vive
platform tracker and HMD -> motion compensation (by the tracker and by forward kinematics of
the measured joints).

Output ports (sizes; units as in the systems that make them):
  platform_reference (12)  the pose + twist the IK is asked for (MCA output or the target)
  tilt (2)                 the MCA's tilt-coordination roll, pitch [rad] (cueing twin only)
  joint_references (14)    the IK's crank and seat angles [rad] and rates [rad/s]
  ik_status (1)            failing-leg bit mask of the last reference (0 = reachable)
  joint_positions (7), joint_velocities (7)   measured by the drives' encoders [rad, rad/s]
  actuation (7)            joint torques [N m];  drive_state (28) PWM voltage, current,
                           saturation flags and integrator per drive (JointDrives)
  plant_state              the plant's state (q, v)
  platform_pose (7)        true platform pose in W: x, y, z [m], quaternion w, x, y, z
  tracker_pose, hmd_pose (7), tracker_tracking, hmd_tracking (1), view_error (4)  sensors
  body_poses, query_object for viewers (RodVisuals, MeshcatVisualizer)

Timing: the plant steps at t = k h (h = plant_options.time_step_s) with live output ports;
every other discrete system (MCA, IK, drives, Vive devices, compensation) updates at its own
period from offset h / 2, so each update reads the state the plant's latest step produced,
and the drives' torque acts from the next step on. That is what the same systems updating at
t = k h read from a plant with sampled output ports (an unrestricted update, handled before
the discrete ones): runs are equal bit for bit (tests/test_twin.py), and faster, because after
an unrestricted update the Simulator asks every Python system for witness functions, and
sampled ports copy the plant's outputs into its state at every step.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.geometry import Meshcat, MeshcatVisualizer, MeshcatVisualizerParams
from pydrake.math import RigidTransform
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Demultiplexer, MatrixGain

from sp7_drake.drives.joint_drives import JointDrives, joint_state_selector
from sp7_drake.drives.params import ActuatorParams
from sp7_drake.live.protocol import ZERO_POSE
from sp7_drake.mca.pipeline import make_cueing
from sp7_drake.mca.params import ClassicalMcaParams, neutral_pose
from sp7_drake.mechanism.geometry import Sp7Geometry, leg_vectors
from sp7_drake.mechanism.ik_system import InverseKinematics
from sp7_drake.mechanism.plant import AddSp7Plant, PlantOptions
from sp7_drake.twin.compensation import MotionCompensation
from sp7_drake.twin.ghost import ReferenceGhost
from sp7_drake.twin.rod_visuals import RodVisuals
from sp7_drake.vive.device import ViveDevice, hmd_mount, tracker_mount
from sp7_drake.vive.params import ViveParams
from sp7_drake.vive.plant_frames import PlantFrames

@dataclasses.dataclass
class Sp7Twin:
    """The built Diagram and what callers need to set up and read it."""

    diagram: Diagram
    plant: object
    geometry: Sp7Geometry
    mca_params: ClassicalMcaParams | None
    initial_pose: np.ndarray          # (6) task pose the plant starts at [m, rad]
    command_period_s: float           # the IK's sample period [s]
    control_offset_s: float           # first update of the systems around the plant [s]


def _add_sensors(builder, plant, geometry, sensors: ViveParams, seed: int, joint_angles_port,
                 offset_s: float):
    """Vive devices on the platform and the head, and both motion compensations. Returns
    (the true platform pose port, the devices by name, the compensation)."""
    X_PT, X_SH = tracker_mount(sensors.mounts), hmd_mount(sensors.mounts)
    truth = builder.AddNamedSystem("true_frames", PlantFrames(
        plant, [("platform", RigidTransform()), ("platform", X_PT), ("seat", X_SH)]))
    builder.Connect(plant.get_state_output_port(), truth.GetInputPort("plant_state"))
    split = builder.AddNamedSystem("true_frames_split", Demultiplexer([7, 6] * 3))
    builder.Connect(truth.GetOutputPort("frames"), split.get_input_port())
    platform_pose, hmd_pose = split.get_output_port(0), split.get_output_port(4)
    devices = {}
    for device_id, (name, params, pose, velocity) in enumerate(
            (("tracker", sensors.tracker, 2, 3), ("hmd", sensors.hmd, 4, 5))):
        device = builder.AddNamedSystem(f"vive_{name}", ViveDevice(params, seed, device_id,
                                                                           offset_s))
        builder.Connect(split.get_output_port(pose), device.GetInputPort("true_pose"))
        builder.Connect(split.get_output_port(velocity), device.GetInputPort("true_velocity"))
        devices[name] = device
    compensation = builder.AddNamedSystem("motion_compensation", MotionCompensation(
        leg_vectors(geometry), X_PT, 1.0 / sensors.hmd.rate_hz,
        home_height_m=geometry.home_height_m, offset_s=offset_s))
    builder.Connect(devices["tracker"].GetOutputPort("measured_pose"),
                    compensation.GetInputPort("tracker_pose"))
    builder.Connect(devices["hmd"].GetOutputPort("measured_pose"),
                    compensation.GetInputPort("hmd_pose"))
    builder.Connect(joint_angles_port, compensation.GetInputPort("joint_angles"))
    builder.Connect(platform_pose, compensation.GetInputPort("true_reference_pose"))
    builder.Connect(hmd_pose, compensation.GetInputPort("true_hmd_pose"))
    return platform_pose, devices, compensation


def MakeSp7Twin(mca_params: ClassicalMcaParams | None, geometry: Sp7Geometry,
                actuators: ActuatorParams, plant_options: PlantOptions,
                sensors: ViveParams | None = None, seed: int = 0,
                command_rate_hz: float = 250.0, sample_after_step: bool = True,
                cueing=None, vehicle_motion=None) -> Sp7Twin:
    """The twin: with mca_params, fed `vehicle_motion` at the MCA rate; without, the
    controller twin fed `platform_target`, sampled by its IK at command_rate_hz [Hz].
    sample_after_step False: the plant's sampled output ports and every update at t = k h,
    the equivalent, slower arrangement (module docstring: Timing). cueing
    (sp7_drake.mca.pipeline.Cueing): the MPC instead of the classical MCA (vehicle_motion:
    the input samples, for mpc-preview)."""
    builder = DiagramBuilder()
    offset = 0.5 * plant_options.time_step_s if sample_after_step else 0.0
    if mca_params is not None:
        dt = 1.0 / mca_params.sample_rate_hz
        initial = np.array(neutral_pose(mca_params))
        mca = builder.AddNamedSystem("mca", make_cueing(mca_params, cueing, vehicle_motion,
                                                        offset))
        builder.ExportInput(mca.GetInputPort("vehicle_motion"), "vehicle_motion")
        reference = mca.GetOutputPort("platform_reference")
        builder.ExportOutput(mca.GetOutputPort("tilt"), "tilt")
    else:
        dt = 1.0 / command_rate_hz
        initial = np.array(ZERO_POSE)
        target = builder.AddNamedSystem("platform_target", MatrixGain(np.eye(12)))
        builder.ExportInput(target.get_input_port(), "platform_target")
        reference = target.get_output_port()
    ik = builder.AddNamedSystem("ik", InverseKinematics(leg_vectors(geometry), dt, initial,
                                                        offset))
    plant, scene_graph, _ = AddSp7Plant(builder, geometry, plant_options,
                                        sampled_output_ports=not sample_after_step)
    drives = builder.AddNamedSystem("joint_drives", JointDrives(actuators, dt, offset))
    joint_state = builder.AddNamedSystem("joint_state", MatrixGain(joint_state_selector(plant)))
    split = builder.AddNamedSystem("joint_state_split", Demultiplexer([7, 7]))

    builder.Connect(reference, ik.GetInputPort("platform_reference"))
    builder.Connect(ik.GetOutputPort("joint_command"), drives.GetInputPort("joint_command"))
    builder.Connect(plant.get_state_output_port(), joint_state.get_input_port())
    builder.Connect(joint_state.get_output_port(), drives.GetInputPort("joint_state"))
    builder.Connect(joint_state.get_output_port(), split.get_input_port())
    builder.Connect(drives.GetOutputPort("actuation"), plant.get_actuation_input_port())
    platform_pose, devices, compensation = _add_sensors(
        builder, plant, geometry, sensors or ViveParams(), seed, split.get_output_port(0), offset)

    builder.ExportOutput(reference, "platform_reference")
    builder.ExportOutput(ik.GetOutputPort("joint_command"), "joint_references")
    builder.ExportOutput(ik.GetOutputPort("reachability"), "ik_status")
    builder.ExportOutput(split.get_output_port(0), "joint_positions")
    builder.ExportOutput(split.get_output_port(1), "joint_velocities")
    builder.ExportOutput(joint_state.get_output_port(), "joint_state")
    builder.ExportOutput(drives.GetOutputPort("actuation"), "actuation")
    builder.ExportOutput(drives.GetOutputPort("drive_state"), "drive_state")
    builder.ExportOutput(plant.get_state_output_port(), "plant_state")
    builder.ExportOutput(platform_pose, "platform_pose")
    for name, device in devices.items():
        builder.ExportOutput(device.GetOutputPort("measured_pose"), f"{name}_pose")
        builder.ExportOutput(device.GetOutputPort("tracking"), f"{name}_tracking")
    builder.ExportOutput(compensation.GetOutputPort("view_error"), "view_error")
    builder.ExportOutput(plant.get_body_poses_output_port(), "body_poses")
    builder.ExportOutput(scene_graph.get_query_output_port(), "query_object")
    diagram = builder.Build()
    diagram.set_name("sp7_twin")
    return Sp7Twin(diagram, plant, geometry, mca_params, initial, dt, offset)


def AddTwinViewers(builder: DiagramBuilder, twin_system, twin: Sp7Twin, meshcat: Meshcat,
                   loop_model: str) -> MeshcatVisualizer:
    """Meshcat drawing around a twin added to builder: the plant, its massless rods (drawn
    by RodVisuals), and the platform reference as a ghost beside it."""
    visualizer = MeshcatVisualizer.AddToBuilder(
        builder, twin_system.GetOutputPort("query_object"), meshcat,
        MeshcatVisualizerParams(publish_period=1.0 / 30.0))
    ghost = builder.AddNamedSystem("reference_ghost", ReferenceGhost(meshcat, twin.geometry))
    builder.Connect(twin_system.GetOutputPort("platform_reference"),
                    ghost.GetInputPort("platform_reference"))
    if loop_model == "massless_rods":
        rods = builder.AddNamedSystem("rod_visuals", RodVisuals(
            meshcat, twin.plant, leg_vectors(twin.geometry), twin.geometry.mass.rod_radius_m))
        builder.Connect(twin_system.GetOutputPort("body_poses"), rods.GetInputPort("body_poses"))
    return visualizer
