"""The judge's files in a run's output folder: vehicle.csv (the MCA's input, native format),
perception.csv (perceived signals) and perception.png; and reading a folder back."""

from __future__ import annotations

import pathlib

import numpy as np

from sp7_drake.motion.readers import NATIVE_COLUMNS
from sp7_drake.outputs import write_csv
from sp7_drake.perception.judge import PERCEPTION_COLUMNS, judge_cueing
from sp7_drake.perception.params import PerceptionParams
from sp7_drake.perception.plots import perception_figure, plt


def write_perception(folder: pathlib.Path, params: PerceptionParams, t: np.ndarray,
                     vehicle_motion: np.ndarray, platform_pose: np.ndarray,
                     seat_height_m: float, title: str, vehicle_file: bool = True) -> dict:
    """Judge the run and write its files into folder; return the summary block."""
    perception = judge_cueing(params, t, vehicle_motion, platform_pose, seat_height_m)
    if vehicle_file:
        write_csv(folder / "vehicle.csv", np.column_stack([t, vehicle_motion]), NATIVE_COLUMNS)
    write_csv(folder / "perception.csv", perception.table(), PERCEPTION_COLUMNS)
    fig = perception_figure(perception, params.thresholds, title)
    fig.savefig(folder / "perception.png", dpi=110)
    plt.close(fig)
    return perception.block


def perception_line(block: dict) -> str:
    """One line for a run's log: the score and the worst channels."""
    worst = sorted(block["channels"].items(), key=lambda kv: -kv[1]["normalised_rms_error"])[:2]
    return (f"perceived cueing ({block['model']}): score {block['overall_score_percent']:.0f} %; "
            "largest normalised errors " + ", ".join(
                f"{k} {v['normalised_rms_error']:.2f}" for k, v in worst))


def folder_motion(run: pathlib.Path) -> tuple[np.ndarray, np.ndarray, np.ndarray, str]:
    """(t, vehicle motion (K, 6), platform poses (K, 6), which poses) of an output folder of
    sp7 mca or sp7 simulate: the plant's true pose (platform.csv) when the folder has one,
    else the MCA's reference (reference.csv). Raises MotionInputError naming the file."""
    from sp7_drake.input_errors import MotionInputError
    from sp7_drake.mca.report import REFERENCE_COLUMNS
    from sp7_drake.mechanism.joint_io import POSE_COLUMNS
    from sp7_drake.motion.readers import read_native_csv
    from sp7_drake.tables import read_table

    vehicle_path = run / "vehicle.csv"
    if not vehicle_path.is_file():
        raise MotionInputError(vehicle_path, None, "missing: the folder is not the output of "
                               "sp7 mca or sp7 simulate (they write vehicle.csv)")
    vehicle = read_native_csv(vehicle_path)
    if (run / "platform.csv").is_file():
        table, which = read_table(run / "platform.csv", POSE_COLUMNS, time_column="t"), \
            "the plant's true pose (platform.csv)"
    else:
        table, which = read_table(run / "reference.csv", REFERENCE_COLUMNS, time_column="t"), \
            "the MCA reference (reference.csv)"
    poses = table.data[:, 1:7]
    if len(table.data) != len(vehicle.t) or not np.allclose(table.data[:, 0], vehicle.t,
                                                            rtol=0, atol=1e-9):
        raise MotionInputError(vehicle_path, None, f"its {len(vehicle.t)} time stamps do not "
                               f"match the {len(table.data)} of {which}")
    _check_judged_time_base(vehicle_path, vehicle.t)
    return vehicle.t, vehicle.values, poses, which


MIN_JUDGED_STEP_S = 1e-4
"""Shortest time step of a run the judge reads back [s] (10 kHz; runs log at 125 Hz)."""


def _check_judged_time_base(path: pathlib.Path, t: np.ndarray) -> None:
    """Refuse (MotionInputError) time stamps the judge cannot use: fewer than 3, steps
    shorter than MIN_JUDGED_STEP_S or uneven by more than 1 %."""
    from sp7_drake.input_errors import MotionInputError

    if len(t) < 3:
        raise MotionInputError(path, None, f"{len(t)} samples: the judge needs at least 3")
    steps = np.diff(t)
    step = float(np.median(steps))
    if not step >= MIN_JUDGED_STEP_S:
        raise MotionInputError(path, None, f"its median time step is {step:.3g} s: shorter "
                               f"than the {MIN_JUDGED_STEP_S:g} s the judge reads")
    uneven = np.flatnonzero(np.abs(steps - step) > 0.01 * step)
    if uneven.size:
        k = int(uneven[0])
        raise MotionInputError(path, None, f"time step {float(steps[k]):.6g} s after t = "
                               f"{float(t[k]):.6g} s; the judge needs the even grid of a run "
                               f"(median step {step:.6g} s)")
