"""Real-time factor of the whole twin against the plant alone, per loop model and plant step,
on the braking scenario (8 s).

Run: .venv/bin/python benchmarks/bench_twin.py [--repeats 2]

The twin: simulate_twin with the pipeline's defaults (load_pipeline_parts(): the commanded
MCA, geometry, drives and the Vive sensors), only the plant step and loop model varied.
The plant alone: the same MultibodyPlant (AddSp7Plant, same PlantOptions) in the twin's
initial state (initial_state: the MCA's neutral pose at rest, the drives' reflected
inertia), its actuation held at the holding torques by a C++ ConstantVectorSource, over the
same 8 s. Both figures are simulated seconds per wall second of AdvanceTo, best of the
repeats, taken alternately in one run, so that their ratio (twin / plant) is measured on
the same machine under the same load.

Targets: twin >= 0.6x the plant alone for both loop models at 1 ms and 2 ms, and the twin
>= 3x real time at 1 ms. The second is met; the ratio is about 0.5 at 1 ms and 0.4 at 2 ms
(December 2026, 2-core VM). What bounds it: the plant's own step takes ~1.4x longer inside
the twin than alone (perf: the twin's motion makes SAP ~15 % dearer, the Python systems run
between steps evict its caches), then the Python systems' calls (the MCA's, the drives' at
500 Hz, the sensors' at 100 Hz) and Drake's per-step work for the ~30 systems and loggers.
"""

import argparse
import os
import platform
import time

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from sp7_drake.drives.joint_drives import set_reflected_inertia
from sp7_drake.mca.params import neutral_pose
from sp7_drake.mechanism.geometry import leg_vectors
from sp7_drake.mechanism.kinematics import inverse_kinematics
from sp7_drake.mechanism.plant import (LOOP_MODELS, AddSp7Plant, PlantOptions,
                                       holding_torques, set_joint_pose)
from sp7_drake.motion.scenarios import make_scenario
from sp7_drake.twin.pipeline import load_pipeline_parts
from sp7_drake.twin.simulate import simulate_twin

SCENARIO, DURATION_S = "braking", 8.0
TIME_STEPS_S = (1e-3, 2e-3)


def plant_alone_rtf(parts, options: PlantOptions) -> float:
    """Real-time factor of the plant alone (module docstring) over DURATION_S."""
    builder = DiagramBuilder()
    plant, _, _ = AddSp7Plant(builder, parts.geometry, options)
    hold = builder.AddSystem(ConstantVectorSource(np.zeros(plant.num_actuators())))
    builder.Connect(hold.get_output_port(), plant.get_actuation_input_port())
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant_context = plant.GetMyMutableContextFromRoot(context)
    pose = np.array(neutral_pose(parts.commanded_mca))
    joints, _ = inverse_kinematics(leg_vectors(parts.geometry), pose)
    set_joint_pose(plant, plant_context, pose, joints[0])
    set_reflected_inertia(plant, plant_context, parts.actuators)
    hold.get_mutable_source_value(hold.GetMyMutableContextFromRoot(context)).set_value(
        holding_torques(plant, plant_context)[0])
    simulator = Simulator(diagram, context)
    simulator.Initialize()
    start = time.perf_counter()
    simulator.AdvanceTo(DURATION_S)
    return DURATION_S / (time.perf_counter() - start)


def twin_rtf(parts, motion: np.ndarray, options: PlantOptions) -> float:
    """Real-time factor of simulate_twin with the pipeline's parts over DURATION_S."""
    return simulate_twin(motion, parts.commanded_mca, parts.geometry, parts.actuators, options,
                         duration_s=DURATION_S, sensors=parts.sensors).realtime_factor


def measure(repeats: int) -> list[tuple[str, float, float, float]]:
    """[(loop model, step [s], plant-alone rtf, twin rtf)], best of repeats each."""
    parts = load_pipeline_parts()
    motion = make_scenario(SCENARIO, parts.commanded_mca.sample_rate_hz).values
    twin_rtf(parts, motion, PlantOptions(TIME_STEPS_S[-1], LOOP_MODELS[-1]))  # warm up
    rows = []
    for loop_model in LOOP_MODELS:
        for step in TIME_STEPS_S:
            options = PlantOptions(time_step_s=step, loop_model=loop_model)
            plant, twin = [], []
            for _ in range(repeats):
                plant.append(plant_alone_rtf(parts, options))
                twin.append(twin_rtf(parts, motion, options))
            rows.append((loop_model, step, max(plant), max(twin)))
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=2)
    args = parser.parse_args()
    print(f"machine {platform.node()}, {os.cpu_count()} cores; {SCENARIO} "
          f"({DURATION_S:g} s), real-time factors best of {args.repeats}")
    print(f"{'loop model':<15}{'step [ms]':>10}{'plant alone':>13}{'twin':>8}{'ratio':>8}")
    for loop_model, step, plant, twin in measure(args.repeats):
        print(f"{loop_model:<15}{step * 1e3:>10g}{plant:>12.2f}x{twin:>7.2f}x"
              f"{twin / plant:>8.2f}")


if __name__ == "__main__":
    main()
