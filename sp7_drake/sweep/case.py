"""One case of a sweep: its parameters from its settings, one MCA run (as `sp7 mca`) or one
full twin run (as `sp7 simulate`), and the figures of its summary. A plain function of plain
data, so that a process pool or a Dask worker on another machine can run it."""

from __future__ import annotations

import copy
import dataclasses
import math
import os
import time
import traceback

import numpy as np

from sp7_drake.mca.params import ClassicalMcaParams
from sp7_drake.sweep.spec import _ABSTRACTION, _MCA, set_mca_field

FIGURES = {
    "mca": ("perception_score_percent", "perceived_error_percent", "peak_workspace_use_percent",
            "peak_tilt_deg", "peak_tilt_rate_deg_s", "peak_tilt_acceleration_deg_s2",
            "inside_workspace"),
    "twin": ("perception_score_percent", "perceived_error_percent", "peak_workspace_use_percent",
             "peak_tilt_deg", "peak_tilt_rate_deg_s", "peak_tilt_acceleration_deg_s2",
             "inside_workspace", "peak_true_workspace_use_percent", "tracking_position_rms_mm",
             "tracking_position_max_mm", "tracking_orientation_max_deg", "limits_respected"),
}
"""The figures of a case in results.csv, per kind of run."""


@dataclasses.dataclass(frozen=True)
class Case:
    """Everything a worker needs: no file is read where the case runs."""

    case_id: str
    settings: dict            # {field: level, "motion": name}
    run: str                  # "mca" or "twin"
    motion: np.ndarray        # (K, 6) at the MCA rate, tail included, cut to the duration
    base: ClassicalMcaParams  # before the settings


def case_params(base: ClassicalMcaParams, settings: dict) -> ClassicalMcaParams:
    """The MCA parameters of a case: the abstraction values given (others 50) on base, then
    the raw mca.* fields. ValueError naming the field if the result is invalid."""
    from sp7_drake.mca.validate import problems_of
    from sp7_drake.tuning.abstraction import Abstraction
    from sp7_drake.tuning.maps import abstraction_to_params

    params = copy.deepcopy(base)
    values = {k: v for k, v in settings.items() if _ABSTRACTION.match(k)}
    if values:
        abstraction = Abstraction()
        for key, level in values.items():
            _, axis, factor = key.split(".")
            abstraction = abstraction.with_value(axis, factor, level)
        params = abstraction_to_params(abstraction, params)
    for key, level in settings.items():
        m = _MCA.match(key)
        if m and not _ABSTRACTION.match(key):
            set_mca_field(params, m.group(1), int(m.group(2)) if m.group(2) else None, level)
    problems = problems_of(params)
    if problems:
        raise ValueError("; ".join(f"{p.field}: {p.reason}" for p in problems))
    return params


def run_case(case: Case) -> dict:
    """{"case_id", "settings", "status": "ok"|"failed", "figures" or "error", "wall_s",
    "worker_pid" (the process that ran it)}:
    never raises for a failing case (its error is the result)."""
    start = time.perf_counter()
    try:
        figures = _run(case)
        out = {"status": "ok", "figures": figures}
    except Exception as e:  # a failing case is a result of the sweep, not its end
        out = {"status": "failed", "error": f"{type(e).__name__}: {e}",
               "traceback": traceback.format_exc(limit=4)}
    return {"case_id": case.case_id, "settings": case.settings, "run": case.run, **out,
            "wall_s": time.perf_counter() - start, "worker_pid": os.getpid()}


def _run(case: Case) -> dict:
    from sp7_drake.mca.summary import summarize
    from sp7_drake.mechanism.geometry import Sp7Geometry
    from sp7_drake.perception.judge import judge_cueing
    from sp7_drake.perception.params import PerceptionParams
    from sp7_drake.tuning.evaluate import perceived_error

    params = case_params(case.base, case.settings)
    perception = PerceptionParams()
    geometry = Sp7Geometry()
    if case.run == "mca":
        from sp7_drake.mca.simulate import simulate_mca

        run = simulate_mca(params, case.motion)
        reference, tilt, t, vehicle = run.platform_reference, run.tilt, run.t, case.motion
        pose, extra = reference[:, :6], {}
    else:
        reference, tilt, t, vehicle, pose, extra = _twin(case, params, geometry)
    summary = summarize(params, reference, tilt)
    block = judge_cueing(perception, t, vehicle, pose, geometry.seat_height_m).block
    score = block["overall_score_percent"]
    channels = block["channels"].values()
    figures = {
        "perception_score_percent": score,
        "perceived_error_percent": perceived_error(
            np.array([c["normalised_rms_error"] for c in channels]),
            np.array([c["false_cue_percent"] for c in channels])),
        "peak_workspace_use_percent": max(summary["peak_workspace_use_percent"].values()),
        "peak_tilt_deg": math.degrees(float(np.abs(tilt).max())),
        "peak_tilt_rate_deg_s": max(summary["peak_tilt_rate_deg_s"].values()),
        "peak_tilt_acceleration_deg_s2": max(summary["peak_tilt_acceleration_deg_s2"].values()),
        "inside_workspace": float(summary["inside_workspace"]),
        **extra}
    return {k: figures[k] for k in FIGURES[case.run]}


def _twin(case: Case, params, geometry):
    from sp7_drake.drives.feasibility import drive_demand
    from sp7_drake.drives.params import ActuatorParams
    from sp7_drake.mechanism.plant import PlantOptions
    from sp7_drake.twin.config import TrackingMargin, commanded_params
    from sp7_drake.twin.report import twin_summary
    from sp7_drake.twin.simulate import simulate_twin
    from sp7_drake.vive.params import ViveParams

    options = PlantOptions(time_step_s=float(case.settings.get("plant.time_step_s", 0.002)),
                           loop_model=case.settings.get("plant.loop_model", "massless_rods"))
    actuators = ActuatorParams()
    commanded = commanded_params(params, TrackingMargin())
    problems = drive_demand(commanded, geometry, actuators, options).problems()
    if problems:  # the refusal of `sp7 simulate`
        raise ValueError("; ".join(f"{p.field}: {p.reason}" for p in problems))
    fs = params.sample_rate_hz
    run = simulate_twin(case.motion, commanded, geometry, actuators, options,
                        log_rate_hz=fs, sensors=ViveParams(),
                        seed=int(case.settings.get("seed", 0)))
    summary = twin_summary(params, actuators, run)
    e = summary["tracking_error"]
    extra = {"peak_true_workspace_use_percent": max(summary["peak_true_workspace_use_percent"]
                                                    .values()),
             "tracking_position_rms_mm": e["position_rms_mm"],
             "tracking_position_max_mm": e["position_max_mm"],
             "tracking_orientation_max_deg": e["orientation_max_deg"],
             "limits_respected": float(summary["limits_respected"])}
    return run.platform_reference, run.tilt, run.t, run.vehicle_motion, run.platform_pose, extra
