"""Real-time factor of the whole twin against the plant alone, per loop model and plant step,
on the braking scenario (8 s).

Run: .venv/bin/python benchmarks/bench_twin.py [--repeats 2] [--seconds 8]

The twin: simulate_twin with the pipeline's defaults (load_pipeline_parts(): the commanded
MCA, geometry, drives and the Vive sensors), only the plant step and loop model varied.
Two plants alone, each the same MultibodyPlant (AddSp7Plant, same PlantOptions) in the
twin's initial state (initial_state: the MCA's neutral pose at rest, the drives' reflected
inertia), fed by one C++ source: "at rest", its actuation held at the holding torques; and
"replay", the torques the twin's plant received at each of its steps (a zero-order hold of
the twin's actuation logged at the plant's period), which makes the plant repeat the twin's
motion exactly ("replay off by": the largest difference of the final task pose, 0 when it
is exact). The replay is the fair measure of what the twin's own systems cost (MCA, IK,
drives, sensors, compensation, logging): the same physics, the same motion; SAP takes more
iterations on a moving platform than on one at rest. All figures are simulated seconds per
wall second of AdvanceTo, best of the repeats, taken alternately in one run, so that their
ratios are measured on the same machine under the same load.

Targets: twin >= 0.6x the plant alone for both loop models at 1 ms and 2 ms, and the twin
>= 3x real time at 1 ms. On this 2-core VM (December 2026): >= 3x at 1 ms is met for both
loop models (3.9x rods, 4.5x massless rods); the ratio to the replay is 0.60-0.78 at 1 ms
and 0.57-0.64 at 2 ms, the massless rods at 2 ms short of 0.6 (to the plant at rest 0.56-0.73
and 0.50-0.52). What bounds it at 2 ms: the twin's systems cost a roughly
fixed ~60 ms per simulated second (the drives' compiled update at 500 Hz, the MCA's four
systems at 125 Hz, the sensors' four at 100 Hz, each a Python call, and Drake's visit of
every system at each of the ~1000 event times per second), while the massless-rods plant
alone needs only ~60 ms per simulated second at 2 ms.
"""

import argparse
import os
import platform
import time

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from sp7_drake.drives.joint_drives import set_reflected_inertia
from sp7_drake.mca.params import neutral_pose
from sp7_drake.mechanism.geometry import leg_vectors
from sp7_drake.mechanism.kinematics import inverse_kinematics
from sp7_drake.mechanism.plant import (LOOP_MODELS, AddSp7Plant, PlantOptions,
                                       holding_torques, set_joint_pose)
from sp7_drake.motion.scenarios import make_scenario
from sp7_drake.twin.pipeline import load_pipeline_parts
from sp7_drake.twin.poses import task_poses_from_states
from sp7_drake.twin.simulate import simulate_twin

SCENARIO, DURATION_S = "braking", 8.0
TIME_STEPS_S = (1e-3, 2e-3)


def _plant_alone(parts, options: PlantOptions, torques=None):
    """(simulator, plant, plant context): the twin's plant alone in the twin's initial state,
    its actuation the holding torques (torques None) or a zero-order hold of torques =
    (times (K,), values (7, K)) [s, N m]."""
    builder = DiagramBuilder()
    plant, _, _ = AddSp7Plant(builder, parts.geometry, options)
    if torques is None:
        source = builder.AddSystem(ConstantVectorSource(np.zeros(plant.num_actuators())))
    else:
        source = builder.AddSystem(TrajectorySource(PiecewisePolynomial.ZeroOrderHold(*torques)))
    builder.Connect(source.get_output_port(), plant.get_actuation_input_port())
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant_context = plant.GetMyMutableContextFromRoot(context)
    pose = np.array(neutral_pose(parts.commanded_mca))
    joints, _ = inverse_kinematics(leg_vectors(parts.geometry), pose)
    set_joint_pose(plant, plant_context, pose, joints[0])
    set_reflected_inertia(plant, plant_context, parts.actuators)
    if torques is None:
        source.get_mutable_source_value(source.GetMyMutableContextFromRoot(context)).set_value(
            holding_torques(plant, plant_context)[0])
    simulator = Simulator(diagram, context)
    simulator.Initialize()
    return simulator, plant, plant_context


def plant_alone_rtf(parts, options: PlantOptions, torques=None,
                    duration_s: float = DURATION_S) -> tuple[float, np.ndarray]:
    """(real-time factor over duration_s, final task pose (6) [m, rad]) of the plant alone."""
    simulator, plant, plant_context = _plant_alone(parts, options, torques)
    start = time.perf_counter()
    simulator.AdvanceTo(duration_s)
    rtf = duration_s / (time.perf_counter() - start)
    state = plant.GetPositionsAndVelocities(plant_context)
    return rtf, task_poses_from_states(plant, state[None, :])[0]


def twin_torques(parts, motion: np.ndarray, options: PlantOptions,
                 duration_s: float = DURATION_S):
    """The torques the twin's plant received at each of its steps, as (times, values (7, K)),
    and the run (its last platform pose is at duration_s): replayed to the plant alone, they make the same
    motion (logged at the plant's period, before the updates at that time)."""
    run = simulate_twin(motion, parts.commanded_mca, parts.geometry, parts.actuators, options,
                        duration_s=duration_s, sensors=parts.sensors,
                        log_rate_hz=1.0 / options.time_step_s)
    return (run.t, run.actuation.T), run


def twin_rtf(parts, motion: np.ndarray, options: PlantOptions,
             duration_s: float = DURATION_S) -> float:
    """Real-time factor of simulate_twin with the pipeline's parts over duration_s."""
    return simulate_twin(motion, parts.commanded_mca, parts.geometry, parts.actuators, options,
                         duration_s=duration_s, sensors=parts.sensors).realtime_factor


def measure(repeats: int, duration_s: float = DURATION_S) -> list[dict]:
    """Per loop model and plant step: the best real-time factors of the plant at rest, the
    plant replaying the twin's torques and the twin, and how far the replay's final state is
    from the twin's."""
    parts = load_pipeline_parts()
    motion = make_scenario(SCENARIO, parts.commanded_mca.sample_rate_hz).values
    twin_rtf(parts, motion, PlantOptions(TIME_STEPS_S[-1], LOOP_MODELS[-1]), duration_s)  # warm up
    rows = []
    for loop_model in LOOP_MODELS:
        for step in TIME_STEPS_S:
            options = PlantOptions(time_step_s=step, loop_model=loop_model)
            torques, run = twin_torques(parts, motion, options, duration_s)
            rest, replay, twin = [], [], []
            for _ in range(repeats):
                rest.append(plant_alone_rtf(parts, options, None, duration_s)[0])
                rtf, final = plant_alone_rtf(parts, options, torques, duration_s)
                replay.append(rtf)
                twin.append(twin_rtf(parts, motion, options, duration_s))
            replay_error = float(np.abs(final - run.platform_pose[-1]).max())
            rows.append(dict(loop_model=loop_model, step=step, rest=max(rest),
                             replay=max(replay), twin=max(twin), replay_error=replay_error))
    return rows


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=2)
    parser.add_argument("--seconds", type=float, default=DURATION_S,
                        help=f"simulated time of each run [s] (default {DURATION_S:g}: the whole "
                             "scenario)")
    args = parser.parse_args(argv)
    print(f"machine {platform.node()}, {os.cpu_count()} cores; {SCENARIO} "
          f"({args.seconds:g} s), real-time factors best of {args.repeats}")
    print(f"{'loop model':<15}{'step [ms]':>10}{'plant at rest':>15}{'plant replay':>14}"
          f"{'twin':>8}{'twin/rest':>11}{'twin/replay':>13}{'replay off by':>15}")
    for row in measure(args.repeats, args.seconds):
        print(f"{row['loop_model']:<15}{row['step'] * 1e3:>10g}{row['rest']:>14.2f}x"
              f"{row['replay']:>13.2f}x{row['twin']:>7.2f}x{row['twin'] / row['rest']:>11.2f}"
              f"{row['twin'] / row['replay']:>13.2f}{row['replay_error']:>15.1e}")


if __name__ == "__main__":
    main()
