"""`sp7 replay`: a real controller log replayed through the controller twin, beside it."""

from __future__ import annotations

import argparse
import pathlib
import sys

from sp7_drake.cli.errors import ArgumentError

_EPILOG = """\
the log: the SP7 lab's GUI's SP7MotionData-*.log (the real controller's MOTION_DATA frames:
  #Timestamp,q1,qdot1,qref1,qdotref1,...,q7,...,p1,pdot1,...,p6,pdot6[, #EpochTimeStampMS]),
  with the epoch separate, glued to the last field or absent, LF or CRLF; a last line cut off
  mid-row is dropped (said). Shipped: data/sp7_controller_logs/.
what is replayed: the log's references, each at its frame's time, through the same session,
  target checks, follower, IK, drives and plant as `sp7 serve-twin`, on a virtual clock,
  from the real machine's state at the first frame; JOINT_TARGETS when the log's echo holds
  joint targets, else EE_TARGETS from the echo (--targets chooses).

outputs in DIR:
  joints.csv     t [s from the first frame], the twin's q1..q7 [rad], the log's real_q1..7
                 and real_qref1..7 [rad]
  comparison.png per joint real vs twin (and the reference), twin - real, zoomed on where
                 the motion starts and stops
  summary.json   per joint RMS and max of twin - real [deg], the lag (cross-correlation of
                 the rates), overshoot past the final target at each stop, the lead on each
                 ramp and its start-up rate, the drive laws and parameters in use
"""


def add_parser(subparsers) -> argparse.ArgumentParser:
    p = subparsers.add_parser(
        "replay", help="replay a real SP7 controller log through the controller twin",
        description="Feed the references of a real SP7 controller log (the lab's "
                    "SP7MotionData-*.log) to the controller twin on a virtual clock and "
                    "compare the twin's joints with the real ones.",
        epilog=_EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("log", type=pathlib.Path, metavar="LOG",
                   help="the controller log (SP7MotionData-*.log)")
    p.add_argument("--diagram", type=pathlib.Path, metavar="DIAGRAM.yaml",
                   help="pipeline description of the twin (default: the values of "
                        "diagrams/sp7_full.yaml)")
    p.add_argument("--targets", choices=("auto", "joint", "ee"), default="auto",
                   help="what the references are sent as (default auto: JOINT_TARGETS when "
                        "the log's echo holds joint targets, else EE_TARGETS)")
    p.add_argument("--out", type=pathlib.Path, required=True, metavar="DIR",
                   help="output folder (joints.csv, comparison.png, summary.json)")
    p.add_argument("--force", action="store_true",
                   help="replace the contents of a non-empty --out that another command wrote")
    return p


def run(args) -> int:
    from sp7_drake.outputs import check_output_folder, staged_output
    from sp7_drake.replay.log import read_controller_log
    from sp7_drake.replay.report import replay_summary, summary_lines, write_replay
    from sp7_drake.replay.run import replay
    from sp7_drake.twin.pipeline import load_pipeline_parts

    check_output_folder(args.out, "replay", args.force)
    log = read_controller_log(args.log)
    parts = load_pipeline_parts(args.diagram)
    if parts.config.pipeline != "full":
        raise ArgumentError(f"--diagram {args.diagram}: the replay needs the full twin's "
                            "description (pipeline: full), not the MCA alone")
    for note in log.notes:
        print(f"note: {args.log}: {note}", file=sys.stderr)
    print(f"replaying {log.frames} frames ({log.t[-1]:.1f} s) of {args.log}", file=sys.stderr,
          flush=True)
    try:
        result = replay(log, parts, args.targets)
    except ValueError as e:      # the first frame's joints have no forward kinematics
        raise ArgumentError(str(e)) from None
    drives = (str(parts.folder / parts.config.actuators)
              if parts.folder is not None and parts.config.actuators
              else "<built-in drive parameters>")
    summary = replay_summary(result, parts.actuators, drives)
    with staged_output(args.out, "replay") as stage:
        write_replay(stage, result, summary)
    print(f"replayed {log.frames} frames as {result.kind} targets in {result.wall_s:.1f} s "
          f"({summary['realtime_factor']:.1f}x real time):")
    print("\n".join(summary_lines(summary)))
    print(f"wrote {args.out}/joints.csv, comparison.png, summary.json")
    return 0
