"""SP7 as a Drake MultibodyPlant (discrete, SAP), with state setters and loop measures.

Two loop models (PlantOptions.loop_model):
- "rods": the model of urdf/sp7.urdf (rendered from the geometry given, equal to the committed
  file for params/sp7_geometry.yaml): massive rods on ball joints at the crank tips, closed by
  six ball constraints at the platform anchors.
- "massless_rods": cranks, platform and seat only; each rod is a distance constraint of the rod
  length between crank tip i and anchor i (the rods' mass and inertia are left out).

Both constraint kinds are handled by Drake's SAP solver only, so the plant is discrete with
DiscreteContactApproximation kSap. AddSp7Plant never simulates.

Output ports are live by default (Drake's use_sampled_output_ports = False): the step is a
discrete update, and the ports are computed from the state the last step produced. With
sampled ports the step is an unrestricted update, after which the Simulator asks every system
of the Diagram for its witness functions (a call into each Python LeafSystem per step).

Inputs: the actuation input port (torques [N m], crank_0..5 then seat_yaw). With
servo_gains the seven actuators are also Drake's implicit PD servos, u = u_ff -
kp (q - q_d) - kd (v - v_d): then the model instance's desired-state input port ([q_d (7) rad,
v_d (7) rad/s], same order) must be connected, or Drake disarms the actuators and ignores u_ff
as well. With constant torques alone (holding_torques) a pose is an equilibrium, but an
unstable one: it departs within seconds.
"""

import dataclasses

import numpy as np
from pydrake.geometry import SceneGraph
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlant, MultibodyPlantConfig
from pydrake.multibody.tree import (JacobianWrtVariable, ModelInstanceIndex,
                                    PdControllerGains)
from pydrake.systems.framework import Context, DiagramBuilder

from sp7_drake.mechanism.geometry import LEG_COUNT, Sp7Geometry, leg_vectors
from sp7_drake.mechanism.urdf import render_massless_rods, render_sp7

LOOP_MODELS = ("rods", "massless_rods")
CRANK_JOINTS = tuple(f"crank_{i}" for i in range(LEG_COUNT))
SEAT_JOINT = "seat_yaw"
ACTUATED_JOINTS = CRANK_JOINTS + (SEAT_JOINT,)


@dataclasses.dataclass
class ServoGains:
    """PD gains of the drives: kp [N m/rad], kd [N m s/rad]. Assumptions (SP7's servo tuning
    is not published): about 5 Hz, damping ratio ~0.7 for the platform's reflected inertia."""

    crank_kp: float = 2000.0
    crank_kd: float = 80.0
    seat_kp: float = 200.0
    seat_kd: float = 15.0


# Drake's yaml_load_typed reads this dataclass's field types as objects, so this module
# does without `from __future__ import annotations`.
@dataclasses.dataclass
class PlantOptions:
    """The multibody plant: its period and how the rods are modelled (the `plant` section of a
    pipeline YAML). The defaults are the pipeline's (diagrams/sp7_full.yaml)."""

    time_step_s: float = 0.002           # period of the discrete (SAP) plant [s], > 0
    loop_model: str = "massless_rods"    # one of LOOP_MODELS (see the module docstring)


def _check(options: PlantOptions, servo_gains: ServoGains | None) -> None:
    if options.loop_model not in LOOP_MODELS:
        raise ValueError(f"loop_model must be one of {LOOP_MODELS}, got {options.loop_model!r}")
    if not options.time_step_s > 0.0:
        raise ValueError(f"time_step_s must be > 0 (a discrete plant), got {options.time_step_s!r}")
    if servo_gains is not None and not min(dataclasses.astuple(servo_gains)) >= 0.0:
        raise ValueError(f"servo gains must be >= 0, got {servo_gains}")


def _arm_servos(plant: MultibodyPlant, gains: ServoGains) -> None:
    """PD gains on the seven actuators (before Finalize)."""
    pairs = [(gains.crank_kp, gains.crank_kd)] * LEG_COUNT + [(gains.seat_kp, gains.seat_kd)]
    for name, (kp, kd) in zip(ACTUATED_JOINTS, pairs):
        actuator = plant.GetJointActuatorByName(f"{name}_motor")
        actuator.set_controller_gains(PdControllerGains(p=kp, d=kd))


def _add_distance_constraints(plant: MultibodyPlant, geometry: Sp7Geometry) -> None:
    """Rod i as a rigid distance constraint: crank i's tip to platform anchor i."""
    legs = leg_vectors(geometry)
    platform = plant.GetBodyByName("platform")
    for i in range(LEG_COUNT):
        plant.AddDistanceConstraint(plant.GetBodyByName(f"crank_{i}"),
                                    np.array([legs.crank, 0.0, 0.0]), platform,
                                    legs.anchors[i], legs.rod)


def AddSp7Plant(builder: DiagramBuilder, geometry: Sp7Geometry,
                options: PlantOptions = PlantOptions(), servo_gains: ServoGains | None = None,
                sampled_output_ports: bool = False
                ) -> tuple[MultibodyPlant, SceneGraph, ModelInstanceIndex]:
    """Adds the finalised SP7 plant and its SceneGraph to builder.

    servo_gains: None (torque input only) or the gains of the PD servos (module docstring).
    sampled_output_ports: Drake's option of that name (module docstring).
    Returns (plant, scene_graph, model_instance). Actuation input: crank_0..5 torques [N m]
    then seat_yaw [N m], in that order.
    """
    _check(options, servo_gains)
    config = MultibodyPlantConfig(time_step=options.time_step_s,
                                  discrete_contact_approximation="sap",
                                  use_sampled_output_ports=sampled_output_ports)
    plant, scene_graph = AddMultibodyPlant(config, builder)
    rods = options.loop_model == "rods"
    text = render_sp7(geometry) if rods else render_massless_rods(geometry)
    (model,) = Parser(plant).AddModelsFromString(text, "urdf")
    if not rods:
        _add_distance_constraints(plant, geometry)
    if servo_gains is not None:
        _arm_servos(plant, servo_gains)
    plant.Finalize()
    return plant, scene_graph, model


def has_rods(plant: MultibodyPlant) -> bool:
    """True for the "rods" loop model (rod bodies on ball joints)."""
    return plant.HasBodyNamed("rod_0")


def _rotation_between(a: np.ndarray, b: np.ndarray) -> RotationMatrix:
    """The smallest rotation taking unit vector a onto unit vector b (not antiparallel)."""
    c = np.cross(a, b)
    skew = np.array([[0.0, -c[2], c[1]], [c[2], 0.0, -c[0]], [-c[1], c[0], 0.0]])
    return RotationMatrix(np.eye(3) + skew + skew @ skew / (1.0 + a @ b))


def _point_in_world(plant: MultibodyPlant, context: Context, frame: str) -> np.ndarray:
    return plant.GetFrameByName(frame).CalcPoseInWorld(context).translation()


def _aim_rod(plant: MultibodyPlant, context: Context, i: int) -> None:
    """Turns ball joint i so that rod i points from its crank tip to platform anchor i."""
    ball = plant.GetJointByName(f"ball_{i}")
    x_wf = ball.frame_on_parent().CalcPoseInWorld(context)
    to_anchor = x_wf.inverse().multiply(_point_in_world(plant, context, f"anchor_{i}"))
    along_rod = plant.GetFrameByName(f"rod_{i}_end").CalcPose(context, ball.frame_on_child())
    r_fm = _rotation_between(along_rod.translation() / np.linalg.norm(along_rod.translation()),
                             to_anchor / np.linalg.norm(to_anchor))
    ball.set_angles(context, RollPitchYaw(r_fm).vector())


def set_joint_pose(plant: MultibodyPlant, context: Context, task_pose: np.ndarray,
                   joints: np.ndarray) -> None:
    """Sets the positions of context from a task pose and its IK joints (at rest).

    task_pose (6,): x, y, z [m], roll, pitch, yaw [rad] (yaw is the seat's); joints (7,):
    crank_0..5, seat_yaw [rad] from sp7_drake.mechanism.kinematics.inverse_kinematics. The
    platform gets R_WP = RollPitchYaw(roll, pitch, 0) at (x, y, z), each rod (if any) points
    from its crank tip to its anchor, so the loops close when the joints are the IK of the pose.
    """
    task_pose, joints = np.asarray(task_pose, dtype=float), np.asarray(joints, dtype=float)
    if task_pose.shape != (6,) or joints.shape != (7,):
        raise ValueError(f"need a task pose (6,) and joints (7,), got {task_pose.shape} and "
                         f"{joints.shape}")
    if not (np.all(np.isfinite(task_pose)) and np.all(np.isfinite(joints))):
        raise ValueError(f"pose {task_pose} or joints {joints} not finite (check the IK status)")
    for name, angle in zip(ACTUATED_JOINTS, joints):
        plant.GetJointByName(name).set_angle(context, angle)
    roll, pitch = task_pose[3:5]
    plant.SetFreeBodyPose(context, plant.GetBodyByName("platform"),
                          RigidTransform(RollPitchYaw(roll, pitch, 0.0), task_pose[:3]))
    plant.SetVelocities(context, np.zeros(plant.num_velocities()))
    if has_rods(plant):
        for i in range(LEG_COUNT):
            _aim_rod(plant, context, i)


def loop_residuals(plant: MultibodyPlant, context: Context) -> np.ndarray:
    """Loop-closure error per leg (6,) [m].

    rods: |rod i's far end - anchor i|; massless_rods: | |crank tip i - anchor i| - rod length |.
    """
    out = np.empty(LEG_COUNT)
    if has_rods(plant):
        for i in range(LEG_COUNT):
            out[i] = np.linalg.norm(_point_in_world(plant, context, f"rod_{i}_end")
                                    - _point_in_world(plant, context, f"anchor_{i}"))
        return out
    for params in plant.GetDistanceConstraintParams(context).values():
        body_a, body_b = plant.get_body(params.bodyA()), plant.get_body(params.bodyB())
        p_wp = plant.EvalBodyPoseInWorld(context, body_a).multiply(params.p_AP())
        p_wq = plant.EvalBodyPoseInWorld(context, body_b).multiply(params.p_BQ())
        leg = int(body_a.name().removeprefix("crank_"))
        out[leg] = abs(np.linalg.norm(p_wp - p_wq) - params.distance())
    return out


def _point_jacobian(plant: MultibodyPlant, context: Context, frame: str) -> np.ndarray:
    """d(point velocity in W)/dv (3, nv) of the origin of a named frame."""
    return plant.CalcJacobianTranslationalVelocity(
        context, JacobianWrtVariable.kV, plant.GetFrameByName(frame), np.zeros(3),
        plant.world_frame(), plant.world_frame())


def _loop_jacobian(plant: MultibodyPlant, context: Context) -> np.ndarray:
    """Jacobian of the loop constraints w.r.t. v: 3 rows a leg (rods) or 1 (distance)."""
    rows = []
    for i in range(LEG_COUNT):
        anchor = _point_jacobian(plant, context, f"anchor_{i}")
        if has_rods(plant):
            rows.append(_point_jacobian(plant, context, f"rod_{i}_end") - anchor)
            continue
        d = (_point_in_world(plant, context, f"crank_{i}_tip")
             - _point_in_world(plant, context, f"anchor_{i}"))
        rows.append((d / np.linalg.norm(d))[None, :]
                    @ (_point_jacobian(plant, context, f"crank_{i}_tip") - anchor))
    return np.vstack(rows)


def holding_torques(plant: MultibodyPlant, context: Context) -> tuple[np.ndarray, float]:
    """Actuation (7,) [N m] that holds the mechanism still against gravity at context's pose.

    Solves 0 = tau_g + B u + J_c^T lambda for (u, lambda), J_c the loop constraints' Jacobian,
    by least squares. Returns (u in actuation-input order, the equation's residual norm [N m]):
    a residual near 0 means the pose is a statically consistent closed-loop configuration.
    """
    jac = _loop_jacobian(plant, context)
    matrix = np.hstack([plant.MakeActuationMatrix(), jac.T])
    rhs = -plant.CalcGravityGeneralizedForces(context)
    solution = np.linalg.lstsq(matrix, rhs, rcond=None)[0]
    return solution[:plant.num_actuators()], float(np.linalg.norm(matrix @ solution - rhs))
