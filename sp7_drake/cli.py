"""The `sp7` command line. Each subcommand is a thin layer over a library function.

Exit codes: 0 success, 2 bad input (a message on stderr naming the file, line or field, and
no output written), 1 an unexpected internal error.
"""

from __future__ import annotations

import argparse
import pathlib
import sys

import numpy as np

EXIT_BAD_INPUT = 2

_MCA_EPILOG = """\
input: a CSV file or a built-in scenario (see `sp7 scenarios`).
  native format: header t,ax,ay,az,wx,wy,wz; t [s], linear acceleration a [m/s^2] (gravity not
  included) and angular velocity w [rad/s] of the vehicle in its body frame (x forward, y left,
  z up). xplane-sp7: the SP7 lab's X-Plane recordings (t_s,ax,ay,az,vroll,vpitch,vyaw; see
  sp7_drake/motion/xplane.py for the axis mapping). Uneven time stamps are resampled to the
  MCA rate; steps longer than --max-gap are reported.
outputs in DIR:
  reference.csv   t,x,y,z,roll,pitch,yaw,vx,vy,vz,roll_rate,pitch_rate,yaw_rate,tilt_roll,
                  tilt_pitch: one row per MCA sample; m, rad (Drake RollPitchYaw), m/s, rad/s
  summary.json    realtime_factor, duration, samples, peak use of each workspace axis [%],
                  peak tilt rate [deg/s] and acceleration [deg/s^2], input gaps
  *.png           input vs reference per axis, tilt rate vs threshold, workspace use
"""


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="sp7", description="sp7-drake: simulate and verify the SP7 motion simulator.")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    mca = sub.add_parser(
        "mca", help="run the classical motion cueing algorithm on a vehicle motion",
        description="Run the classical washout MCA (a Drake Diagram) on a recorded or "
                    "synthetic vehicle motion and write the platform reference.",
        epilog=_MCA_EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    source = mca.add_mutually_exclusive_group(required=True)
    source.add_argument("input", nargs="?", type=pathlib.Path, metavar="INPUT.csv",
                        help="vehicle motion CSV file")
    source.add_argument("--scenario", metavar="NAME", help="a built-in scenario instead of a file")
    mca.add_argument("--params", type=pathlib.Path, metavar="FILE",
                     help="MCA parameter YAML (fields missing from it keep the defaults of "
                          "diagrams/classical_mca.yaml)")
    mca.add_argument("--format", choices=("native", "xplane-sp7"), default="native",
                     help="format of INPUT.csv (default: native)")
    mca.add_argument("--max-gap", type=float, default=0.1, metavar="S",
                     help="report time steps longer than S seconds as gaps (default 0.1 s)")
    mca.add_argument("--tail", type=float, default=0.0, metavar="S",
                     help="append S seconds of rest (zero input) to watch the washout "
                          "(default 0)")
    mca.add_argument("--out", type=pathlib.Path, required=True, metavar="DIR",
                     help="folder for reference.csv, summary.json and the figures")

    for name, what, columns_in, columns_out in (
            ("ik", "inverse kinematics: platform poses -> joint angles",
             "t,x,y,z,roll,pitch,yaw (s, m, rad; Drake RollPitchYaw of the seat)",
             "t,crank_0,...,crank_5,seat_yaw (s, rad)"),
            ("fk", "forward kinematics: joint angles -> platform poses",
             "t,crank_0,...,crank_5,seat_yaw (s, rad)",
             "t,x,y,z,roll,pitch,yaw (s, m, rad)")):
        p = sub.add_parser(name, help=what, description=f"{what[0].upper()}{what[1:]} of the "
                           "SP7 hexapod and its seat-yaw axis. The hexapod carries x, y, z, roll, "
                           "pitch (its own yaw 0); the seat joint carries yaw.",
                           epilog=f"input columns: {columns_in}\noutput columns: {columns_out}\n"
                                  "A row that cannot be solved is an error naming its line "
                                  "(exit 2, nothing written).",
                           formatter_class=argparse.RawDescriptionHelpFormatter)
        p.add_argument("input", type=pathlib.Path, metavar="INPUT.csv")
        p.add_argument("--out", type=pathlib.Path, required=True, metavar="OUTPUT.csv")
        p.add_argument("--geometry", type=pathlib.Path, metavar="FILE",
                       help="mechanism geometry YAML (default: diagrams/sp7_geometry.yaml values)")

    from sp7_drake.mechanism import workspace_cli
    from sp7_drake.twin import cli as twin_cli
    workspace_cli.add_parser(sub)
    twin_cli.add_parser(sub)
    twin_cli.add_diagram_parser(sub)
    from sp7_drake.tracking import cli as tracking_cli
    tracking_cli.add_parser(sub)

    sub.add_parser("scenarios", help="list the built-in scenarios",
                   description="List the built-in synthetic vehicle motions for `sp7 mca "
                               "--scenario NAME`, with their duration [s].")
    return parser


def _load_params(path: pathlib.Path | None):
    from sp7_drake.mca.loading import load_mca_params
    from sp7_drake.mca.params import ClassicalMcaParams

    return load_mca_params(path) if path is not None else ClassicalMcaParams()


def _motion(args, fs: float):
    from sp7_drake.motion.readers import read_motion
    from sp7_drake.motion.scenarios import make_scenario
    from sp7_drake.motion.signal import resample

    if args.scenario is not None:
        return make_scenario(args.scenario, fs)
    return resample(read_motion(args.input, args.format), fs, max_gap_s=args.max_gap)


MAX_TAIL_S = 3600.0


def _check_mca_args(parser: argparse.ArgumentParser, args) -> None:
    """Refuse unusable arguments before any work (argparse's usage error: exit 2)."""
    from sp7_drake.motion.scenarios import list_scenarios

    if not 0.0 <= args.tail <= MAX_TAIL_S:
        parser.error(f"--tail must be between 0 and {MAX_TAIL_S:g} s, got {args.tail}")
    if not args.max_gap > 0.0:
        parser.error(f"--max-gap must be > 0 s, got {args.max_gap}")
    names = [info.name for info in list_scenarios()]
    if args.scenario is not None and args.scenario not in names:
        parser.error(f"unknown scenario {args.scenario!r}; built-in: {', '.join(names)}")
    for folder in (args.out, *args.out.resolve().parents):
        if folder.exists() and not folder.is_dir():
            parser.error(f"--out {args.out}: {folder} exists and is not a folder")


def _run_mca(args) -> int:
    from sp7_drake.mca.report import write_report
    from sp7_drake.mca.simulate import simulate_mca
    from sp7_drake.outputs import staged_output

    params = _load_params(args.params)
    motion = _motion(args, params.sample_rate_hz)
    rest = np.zeros((int(round(args.tail * params.sample_rate_hz)), 6))
    run = simulate_mca(params, np.vstack([motion.values, rest]), t0=float(motion.t[0]))
    gaps = [{"t_start_s": g.t_start, "t_end_s": g.t_end} for g in motion.gaps]
    with staged_output(args.out) as stage:
        summary = write_report(stage, params, run, motion.source, {"input_gaps": gaps})
    use = summary["peak_workspace_use_percent"]
    print(f"{motion.source}: {summary['samples']} samples, {summary['duration_s']:.1f} s "
          f"simulated at {summary['realtime_factor']:.0f}x real time")
    print("peak workspace use [%]: " + ", ".join(f"{k} {v:.0f}" for k, v in use.items()))
    for gap in gaps:
        print(f"warning: input gap of {gap['t_end_s'] - gap['t_start_s']:.3f} s at "
              f"t = {gap['t_start_s']:.3f} s (interpolated linearly)", file=sys.stderr)
    print(f"wrote {args.out}/reference.csv, summary.json, input_vs_reference.png, tilt.png, "
          "workspace_use.png")
    return 0


def _geometry(path):
    from sp7_drake.mechanism.geometry import Sp7Geometry
    from sp7_drake.mechanism.loading import load_geometry

    return load_geometry(path) if path is not None else Sp7Geometry()


def _run_ik(args) -> int:
    from sp7_drake.mechanism.geometry import leg_vectors
    from sp7_drake.mechanism.joint_io import poses_to_joints

    rows = poses_to_joints(leg_vectors(_geometry(args.geometry)), args.input, args.out)
    print(f"wrote {args.out}: {rows} rows of joint angles")
    return 0


def _run_fk(args) -> int:
    from sp7_drake.mechanism.geometry import leg_vectors
    from sp7_drake.mechanism.joint_io import joints_to_poses

    geometry = _geometry(args.geometry)
    rows = joints_to_poses(leg_vectors(geometry), args.input, args.out, geometry.home_height_m)
    print(f"wrote {args.out}: {rows} rows of poses")
    return 0


def _run_scenarios(_args) -> int:
    from sp7_drake.motion.scenarios import list_scenarios

    for info in list_scenarios():
        print(f"{info.name:14s} {info.duration_s:6.1f} s  {info.description}")
    return 0


def main(argv: list[str] | None = None) -> int:
    """Entry point of `sp7`; returns the exit code."""
    from sp7_drake.config import ParameterError
    from sp7_drake.motion.errors import MotionInputError

    parser = _parser()
    args = parser.parse_args(argv)
    if args.command == "mca":
        _check_mca_args(parser, args)
    from sp7_drake.mechanism import workspace_cli
    from sp7_drake.tracking import cli as tracking_cli
    from sp7_drake.twin import cli as twin_cli

    handlers = {"vive-eval": tracking_cli.run, "mca": _run_mca, "scenarios": _run_scenarios, "ik": _run_ik, "fk": _run_fk,
                "workspace": workspace_cli.run, "simulate": twin_cli.run,
                "diagram": twin_cli.run_diagram}
    try:
        return handlers[args.command](args)
    except (MotionInputError, ParameterError) as e:
        print(f"error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except OSError as e:
        print(f"error: cannot write {args.out}: {e.strerror or e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except ValueError as e:
        if args.command not in ("simulate", "diagram", "vive-eval"):
            raise
        print(f"error: {e}", file=sys.stderr)  # an unusable --duration or scenario name
        return EXIT_BAD_INPUT


if __name__ == "__main__":
    sys.exit(main())
