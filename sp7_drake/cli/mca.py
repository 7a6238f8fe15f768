"""`sp7 mca` (the motion cueing, classical or MPC, on a vehicle motion) and `sp7 scenarios` (the built-in motions).

`run_mca_job` is the one path of an MCA-only run: `sp7 mca` and `sp7 simulate` on the
MCA-only pipeline both call it.
"""

from __future__ import annotations

import argparse
import pathlib
import numpy as np

from sp7_drake.cli.errors import ArgumentError
from sp7_drake.cli.motion_input import (FORMAT_HELP, add_motion_options,
                                       check_motion_arguments, load_motion)

EPILOG = """\
input: a motion file or a built-in scenario (see `sp7 scenarios`). Uneven time stamps are
resampled to the MCA rate; steps longer than --max-gap are reported as gaps.
""" + FORMAT_HELP + """\
outputs in DIR:
  reference.csv   t,x,y,z,roll,pitch,yaw,vx,vy,vz,roll_rate,pitch_rate,yaw_rate,tilt_roll,
                  tilt_pitch: one row per MCA sample; m, rad (Drake RollPitchYaw), m/s, rad/s
  summary.json    realtime_factor, duration, samples, peak use of each workspace axis [%],
                  peak tilt rate [deg/s] and acceleration [deg/s^2], tilt limiter activity,
                  input gaps, verdicts (reference_inside_workspace, tilt_within_thresholds)
                  and limits_respected as in the twin's; with --cueing mpc/mpc-preview an `mpc` block (per-sample step
                  time percentiles [ms], solver iterations and statuses, fallbacks to the
                  previous plan, active constraints)
  *.png           input vs reference per axis, tilt against its limits, workspace use
"""


def add_parser(subparsers) -> None:
    mca = subparsers.add_parser(
        "mca", help="run the motion cueing (classical washout or MPC) on a vehicle motion",
        description="Run the motion cueing (a Drake Diagram: the classical washout MCA, or "
                    "the model-predictive cueing with --cueing) on a recorded or synthetic "
                    "vehicle motion and write the platform reference.",
        epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    source = mca.add_mutually_exclusive_group(required=True)
    source.add_argument("input", nargs="?", type=pathlib.Path, metavar="INPUT",
                        help="vehicle motion file (a CSV, or any --format below)")
    source.add_argument("--input", dest="input_file", type=pathlib.Path, metavar="INPUT",
                        help="a motion file (the same as giving it as an argument)")
    source.add_argument("--scenario", metavar="NAME", help="a built-in scenario instead of a file")
    mca.add_argument("--params", type=pathlib.Path, metavar="FILE",
                     help="MCA parameter YAML (fields missing from it keep the defaults of "
                          "params/classical_mca.yaml)")
    add_motion_options(mca)
    add_perception_option(mca)
    add_cueing_options(mca)
    mca.add_argument("--out", type=pathlib.Path, required=True, metavar="DIR",
                     help="folder for reference.csv, summary.json and the figures")
    add_force_option(mca)

    subparsers.add_parser("scenarios", help="list the built-in scenarios",
                          description="List the built-in synthetic vehicle motions for `sp7 mca "
                                      "--scenario NAME`, with their duration [s].")


def check_output_folder(out: pathlib.Path, owner: str, force: bool = False) -> None:
    """Refuse, before any work, an --out that cannot become this command's folder."""
    from sp7_drake.outputs import OutputError
    from sp7_drake.outputs import check_output_folder as check

    try:
        check(out, owner, force)
    except OutputError as e:
        raise ArgumentError(str(e)) from None


def add_perception_option(parser) -> None:
    """--perception FILE: the cueing judge's vestibular models (params/perception.yaml)."""
    parser.add_argument("--perception", type=pathlib.Path, metavar="FILE",
                        help="vestibular models and thresholds of the cueing judge "
                             "(default: the built-in ones, params/perception.yaml)")


def add_cueing_options(parser, default: str | None = "classical") -> None:
    """--cueing classical|mpc|mpc-preview and --mpc-params FILE (default None: the
    pipeline YAML's choice)."""
    parser.add_argument("--cueing", choices=("classical", "mpc", "mpc-preview"),
                        default=default,
                        help=("the cueing algorithm (default: the pipeline's `cueing:`): "
                              if default is None else "the cueing algorithm: ") +
                             "the classical washout, the "
                             "model-predictive cueing with the vehicle's motion predicted "
                             "(mpc), or knowing its future from the file (mpc-preview, "
                             "offline only)")
    parser.add_argument("--mpc-params", type=pathlib.Path, metavar="FILE",
                        help="MPC parameter YAML for --cueing mpc or mpc-preview (fields "
                             "missing from it keep the defaults of params/mpc.yaml)")


def load_cueing(args, perception, geometry=None):
    """The sp7_drake.mca.pipeline.Cueing of --cueing / --mpc-params (None: classical)."""
    from sp7_drake.mca.pipeline import Cueing

    if args.cueing == "classical":
        if args.mpc_params is not None:
            raise ArgumentError("--mpc-params needs --cueing mpc or mpc-preview")
        return None
    from sp7_drake.mechanism.geometry import Sp7Geometry
    from sp7_drake.mpc.params import MpcParams, load_mpc_params

    mpc = load_mpc_params(args.mpc_params) if args.mpc_params is not None else MpcParams()
    seat = (geometry or Sp7Geometry()).seat_height_m
    return Cueing(args.cueing, mpc, perception, seat + perception.head.height_above_seat_m)


def load_perception(args):
    """The PerceptionParams of --perception (or the defaults)."""
    from sp7_drake.perception.params import PerceptionParams, load_perception_params

    return (load_perception_params(args.perception) if args.perception is not None
            else PerceptionParams())


def add_force_option(parser) -> None:
    """--force: replace a non-empty --out that another command (or none) wrote."""
    parser.add_argument("--force", action="store_true",
                        help="replace the contents of a non-empty --out folder that another "
                             "command wrote (without it such a folder is refused; a folder "
                             "this command wrote before is always replaced whole)")


def check_scenario(name: str | None) -> None:
    """Refuse an unknown --scenario, naming the built-in ones."""
    from sp7_drake.motion.scenarios import list_scenarios

    names = [info.name for info in list_scenarios()]
    if name is not None and name not in names:
        raise ArgumentError(f"--scenario: unknown scenario {name!r}; built-in: {', '.join(names)}")


def run_mca_job(params, motion, tail_s: float, duration_s: float | None,
                out: pathlib.Path, extra: dict | None = None, owner: str = "mca",
                perception=None, meshcat=None, tuner=None, cueing=None) -> int:
    """The MCA alone on motion (plus tail_s of rest, cut to duration_s if given), writing
    reference.csv, summary.json, the figures and the cueing judge's files into out, all or
    nothing (perception: PerceptionParams, default the built-in ones). meshcat: draw the
    reference there at real time; tuner: a live tuner (sp7_drake.tuning.sliders) called
    between samples, its record added to the summary."""
    from sp7_drake.perception.report import perception_line
    from sp7_drake.mca.report import write_report
    from sp7_drake.mca.simulate import simulate_mca
    from sp7_drake.motion.gaps import gap_summary
    from sp7_drake.motion.signal import rest_motion
    from sp7_drake.outputs import staged_output

    fs = params.sample_rate_hz
    values = np.vstack([motion.values, rest_motion(int(round(tail_s * fs)))])
    if duration_s is not None:
        values = values[:int(round(duration_s * fs))]
    from sp7_drake.quick import live_rate

    run = simulate_mca(params, values, t0=float(motion.t[0]), meshcat=meshcat,
                       realtime_rate=live_rate() if meshcat is not None else 0.0, on_sample=tuner,
                       cueing=cueing)
    extra = {"input_gaps": gap_summary(motion), "cueing": run.cueing, **(extra or {})}
    if run.mpc is not None:
        extra["mpc"] = run.mpc
    if tuner is not None:
        extra["live_tuning"] = tuner.summary()
    with staged_output(out, owner) as stage:
        summary = write_report(stage, params, run, motion.source, extra, perception)
    use = summary["peak_workspace_use_percent"]
    print(f"{motion.source}: {summary['samples']} samples, {summary['duration_s']:.1f} s "
          f"simulated at {summary['realtime_factor']:.0f}x real time")
    print("peak workspace use [%]: " + ", ".join(f"{k} {v:.0f}" for k, v in use.items())
          + ("; limits respected" if summary["limits_respected"] else "; LIMITS BROKEN: "
             + ", ".join(k for k, ok in summary["verdicts"].items() if not ok)))
    print(perception_line(summary["perception"]))
    if run.mpc is not None:
        steps = run.mpc["step_ms"]
        print(f"{run.cueing}: step median {steps['p50']:.2f} ms, p99 {steps['p99']:.2f} ms, "
              f"{run.mpc['fallbacks']} fallbacks to the previous plan in {run.mpc['solves']} "
              "samples")
    print(f"wrote {out}/reference.csv, vehicle.csv, perception.csv, summary.json, "
          "input_vs_reference.png, tilt.png, workspace_use.png, perception.png")
    return 0


def run(args) -> int:
    from sp7_drake.mca.loading import load_mca_params
    from sp7_drake.mca.params import ClassicalMcaParams
    from sp7_drake.motion.scenarios import make_scenario

    if args.input_file is not None:
        args.input = args.input_file
    check_motion_arguments(args, has_file=args.input is not None)
    check_scenario(args.scenario)
    check_output_folder(args.out, "mca", args.force)
    params = load_mca_params(args.params) if args.params is not None else ClassicalMcaParams()
    fs = params.sample_rate_hz
    motion = make_scenario(args.scenario, fs) if args.scenario is not None else \
        load_motion(args.input, args, fs)
    perception = load_perception(args)
    cueing = load_cueing(args, perception)
    return run_mca_job(params, motion, args.tail or 0.0, None, args.out,
                       perception=perception, cueing=cueing)


def run_scenarios(_args) -> int:
    from sp7_drake.motion.scenarios import list_scenarios

    for info in list_scenarios():
        print(f"{info.name:14s} {info.duration_s:6.1f} s  {info.description}")
    return 0
