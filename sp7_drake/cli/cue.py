"""`sp7 cue`: the cueing manager, live: game plugin in, MCA, SP7 controller out."""

from __future__ import annotations

import argparse
import dataclasses
import pathlib
import sys

from sp7_drake.cli.errors import ArgumentError
from sp7_drake.cli.mca import (add_cueing_options, add_perception_option, load_cueing,
                               load_perception)
from sp7_drake.cli.service import check_in_range, stop_on_signals

_EPILOG = """\
input (UDP --listen): the lab's game-plugin datagram, 12 to 19 little-endian float32 (the
  X-Plane and MSFS plugins send 19): t [s, increasing], local_ax, local_ay, local_az [m/s^2,
  X-Plane's OpenGL local frame: x east, y up, z south], roll, pitch, heading [deg], P, Q, R
  [deg/s], groundspeed, mass; the first 12 must be finite. Samples whose t does not increase
  are dropped (stale, duplicated, reordered) and counted.
control (UDP --control): CONN, STRT, STOP, DISC, STAT, QUIT (first 4 bytes), answered as
  the lab's manager does ("OK", "NO", the counts, "ENDSESSION" after input loss).
output (UDP --controller): CONNECT (retried), ALIVE every 0.5 s, EE_TARGETS at the MCA rate
  after the grace ticks (or JOINT_TARGETS with --joint-targets), RESET at the end of every
  session, DISCONNECT when it stops. No target outside the prescribed box is ever sent.

outputs in DIR (written when it stops: QUIT, Ctrl-C, SIGTERM or --duration):
  sent.csv       every datagram sent to the controller: time, packet_id, command, values
  reference.csv  per tick of a session: the MCA input (specific force, angular velocity)
                 and its platform reference and tilt
  events.csv     session events, rejected and dropped datagrams with the reason
  summary.json   counts of everything received, dropped and sent, late ticks
"""


def add_parser(subparsers) -> argparse.ArgumentParser:
    p = subparsers.add_parser(
        "cue", help="run the MCA live: game plugin datagrams in, SP7 controller targets out",
        description="The cueing manager: receive the game plugin's vehicle motion, run the "
                    "cueing (the classical MCA, or the MPC with --cueing mpc) live and stream its targets to an SP7 controller (the "
                    "real one or `sp7 serve-twin`).",
        epilog=_EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--params", type=pathlib.Path, metavar="FILE",
                   help="MCA parameters (default: params/classical_mca.yaml's values); the "
                        "box it commands is shrunk by the twin's tracking margin")
    p.add_argument("--listen", default="127.0.0.1:22608", metavar="HOST:PORT",
                   help="plugin datagrams (default 127.0.0.1:22608)")
    p.add_argument("--control", default="127.0.0.1:22609", metavar="HOST:PORT",
                   help="control words (default 127.0.0.1:22609)")
    p.add_argument("--controller", default="127.0.0.1:18004", metavar="HOST:PORT",
                   help="the SP7 controller (default 127.0.0.1:18004)")
    p.add_argument("--rate", type=int, choices=(60, 125), metavar="60|125",
                   help="MCA rate [Hz] (default: the parameter file's)")
    p.add_argument("--joint-targets", action="store_true",
                   help="send JOINT_TARGETS from the IK (with the seat's yaw axis) instead "
                        "of EE_TARGETS")
    p.add_argument("--grace", type=int, default=103, metavar="TICKS",
                   help="ticks of a new session that only filter (default 103, the lab's)")
    p.add_argument("--input-timeout", type=float, default=0.5, metavar="S",
                   help="no valid plugin datagram for S seconds: wash out, then end the "
                        "session (default 0.5)")
    p.add_argument("--plugin", choices=("xplane", "msfs"), default="xplane",
                   help="the game plugin whose datagrams arrive: the lab's X-Plane plugin "
                        "(default) or its MSFS plugin (same 19 floats, other quantities)")
    p.add_argument("--attitude", choices=("plugin", "rates"), default="plugin",
                   help="vehicle attitude for turning the acceleration into specific force: "
                        "the plugin's roll/pitch/heading (default) or the rates integrated "
                        "from the first datagram's attitude")
    p.add_argument("--wait-for-control", action="store_true",
                   help="connect on CONN and start on STRT only (the lab's manager); "
                        "default: connect and start on its own")
    p.add_argument("--duration", type=float, metavar="S",
                   help="stop after S seconds (default: until QUIT, Ctrl-C or SIGTERM)")
    add_cueing_options(p)
    add_perception_option(p)
    p.add_argument("--out", type=pathlib.Path, required=True, metavar="DIR",
                   help="folder for the cueing manager's logs and summary.json (written when it stops)")
    p.add_argument("--force", action="store_true",
                   help="replace the contents of a non-empty --out that another command wrote")
    return p


def run(args) -> int:
    from sp7_drake.live.cue import CueManager, CueOptions
    from sp7_drake.live.serve import write_summary
    from sp7_drake.live.udp import parse_endpoint
    from sp7_drake.mca.loading import load_mca_params
    from sp7_drake.mca.validate import problems_of
    from sp7_drake.config import ParameterError
    from sp7_drake.outputs import check_output_folder, staged_output
    from sp7_drake.twin.config import commanded_params
    from sp7_drake.twin.pipeline import load_pipeline_parts

    endpoints = {name: parse_endpoint(getattr(args, name), f"--{name}")
                 for name in ("listen", "control", "controller")}
    if endpoints["listen"] == endpoints["control"]:
        raise ArgumentError("--listen and --control must differ")
    check_in_range(args.duration, "--duration", high=7 * 24 * 3600.0)
    check_in_range(args.input_timeout, "--input-timeout", high=60.0)
    if not 0 <= args.grace <= 100_000:
        raise ArgumentError(f"--grace must lie in [0, 100000], got {args.grace}")
    check_output_folder(args.out, "cue", args.force)
    parts = load_pipeline_parts()
    prescribed = load_mca_params(args.params) if args.params is not None else parts.mca
    if args.rate is not None:
        prescribed = dataclasses.replace(prescribed, sample_rate_hz=float(args.rate))
        problems = problems_of(prescribed)
        if problems:
            raise ParameterError(f"{args.params or 'the MCA parameters'} at --rate {args.rate}",
                                 problems)
    commanded = commanded_params(prescribed, parts.config.tracking_margin)
    if args.cueing == "mpc-preview":
        raise ArgumentError("--cueing mpc-preview needs the motion's future, which a live "
                            "stream does not have: use mpc (or mpc-preview offline, with "
                            "sp7 mca or sp7 simulate)")
    cueing = load_cueing(args, load_perception(args), parts.geometry)
    options = CueOptions(listen=endpoints["listen"], control=endpoints["control"],
                         controller=endpoints["controller"], joint_targets=args.joint_targets,
                         grace_ticks=args.grace, input_timeout_s=args.input_timeout,
                         wait_for_control=args.wait_for_control, attitude=args.attitude,
                         plugin=args.plugin, duration_s=args.duration)
    with staged_output(args.out, "cue") as stage:
        manager = CueManager(commanded, prescribed, options, stage, parts.geometry,
                             cueing=cueing)
        print(f"cueing: plugin {args.listen}, control {args.control}, controller "
              f"{args.controller}, {args.cueing} cueing at {commanded.sample_rate_hz:g} Hz",
              file=sys.stderr,
              flush=True)
        with stop_on_signals() as stop:
            summary = manager.run(stop)
        write_summary(stage, summary)
    c = summary["counts"]
    print(f"cued: {c['plugin_datagrams']} plugin datagrams ({c['plugin_invalid']} invalid, "
          f"{c['plugin_stale']} stale), {c['sessions']} sessions, {c['targets_sent']} targets "
          f"sent, {c['washouts']} washouts, late ticks {c['late_ticks']} of {c['ticks']}; "
          f"wrote {args.out}")
    return 0
