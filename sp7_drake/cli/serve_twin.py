"""`sp7 serve-twin`: the twin as a stand-in for the SP7 controller on UDP."""

from __future__ import annotations

import argparse
import os
import dataclasses
import pathlib
import sys

from sp7_drake.cli.errors import ArgumentError
from sp7_drake.cli.service import check_in_range, stop_on_signals

_EPILOG = """\
protocol (docs/sp7_protocol.md): 190-byte little-endian frames, magic 0x41545353.
  CONNECT, DISCONNECT, RESET, HALT, START, STOP, ZERO  answered by CMD_REPLY (packet_id and
                 command echoed, code 0, or -1 to a second client), sent from the listening
                 port to the request's source
  EE_TARGETS     x, y, z [m], roll, pitch, yaw [rad] and their rates, Q16.16: clamped into
                 the box and the speed limits, then followed along the motion envelope
  JOINT_TARGETS  six crank angles and the seat yaw [rad] and their rates: the cranks through
                 forward kinematics and the box; the seat turns without end stops (multi-turn)
                 and its rate is fed forward, as on the real controller
  MOTION_DATA    streamed to the connected client at 80 Hz (packet_id: a millisecond clock);
                 joint rates in rad/s except the seat's, which is in the real controller's
                 unit: 625.3 x rad/s
  RESET, HALT, ZERO, DISCONNECT and the watchdog (no datagram for --watchdog s) send the
  platform home to the controller's zero pose (0, 0, 0.401 m, every crank at 0; the seat to
  its nearest whole turn) along a rate- and acceleration-limited path.

outputs in DIR (written when the server stops: Ctrl-C, SIGTERM or --duration):
  platform.csv   t,x,y,z,roll,pitch,yaw: the true pose from the plant (m, rad)
  joints.csv     t, measured angles and rates, IK references, torques, IK status
  targets.csv    every target received: arrival time, packet_id, command, source, outcome
                 (executed, clamped, rejected), its values (m, rad, m/s, rad/s)
  events.csv     every session event and every rejected datagram with the reason
  summary.json   datagram and session counts, step deadline misses (deadline.kept_time: at
                 most 1 % of the plant steps late), MOTION_DATA sent, the true pose against
                 the box
While it runs, a warning on stderr (at most every 10 s) when more than 1 % of a second's plant
steps were late: the machine cannot run the twin in real time at this --time-step.
"""

MIN_STEP_S, MAX_STEP_S = 2.5e-4, 5e-3
REALTIME_PRIORITY = 10


def _real_time_priority() -> None:
    """SCHED_FIFO at REALTIME_PRIORITY for this process, or ArgumentError saying why not."""
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(REALTIME_PRIORITY))
    except (AttributeError, OSError) as e:
        raise ArgumentError(f"--realtime: real-time scheduling is not allowed here ({e}); it "
                            "needs root or CAP_SYS_NICE") from None


def add_parser(subparsers) -> argparse.ArgumentParser:
    p = subparsers.add_parser(
        "serve-twin", help="serve the SP7 controller's UDP protocol with the twin behind it",
        description="Run the controller twin (IK -> drives -> closed-loop plant -> sensors) "
                    "paced to the wall clock, speaking the SP7 controller's side of the UDP "
                    "protocol, so that a cueing client can be tested without the robot.",
        epilog=_EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("diagram", nargs="?", type=pathlib.Path, metavar="DIAGRAM.yaml",
                   help="pipeline description of the twin (default: the values of "
                        "diagrams/sp7_full.yaml)")
    p.add_argument("--bind", default="127.0.0.1:18004", metavar="HOST:PORT",
                   help="where to listen (default 127.0.0.1:18004, loopback only)")
    p.add_argument("--duration", type=float, metavar="S",
                   help="stop after S seconds (default: run until Ctrl-C or SIGTERM)")
    p.add_argument("--watchdog", type=float, default=2.0, metavar="S",
                   help="silence of the connected client after which the session ends and "
                        "the platform goes home (default 2 s: the lab's clients send ALIVE "
                        "every 0.5 s)")
    p.add_argument("--time-step", type=float, metavar="S",
                   help=f"plant step [s] instead of the pipeline's ({MIN_STEP_S:g}-{MAX_STEP_S:g})")
    p.add_argument("--meshcat", action="store_true", help="serve a live 3-D view (URL printed)")
    p.add_argument("--realtime", action="store_true",
                   help=f"run at real-time priority (SCHED_FIFO {REALTIME_PRIORITY}; needs root "
                        "or CAP_SYS_NICE), as a controller does: the plant's steps then do "
                        "not wait behind other processes")
    p.add_argument("--out", type=pathlib.Path, required=True, metavar="DIR",
                   help="folder for platform.csv, joints.csv, targets.csv, events.csv and summary.json (written when the server stops)")
    p.add_argument("--force", action="store_true",
                   help="replace the contents of a non-empty --out that another command wrote")
    return p


def run(args) -> int:
    from sp7_drake.live.serve import ServeOptions, TwinServer, write_summary
    from sp7_drake.live.udp import is_loopback, parse_endpoint
    from sp7_drake.outputs import check_output_folder, staged_output
    from sp7_drake.twin.pipeline import load_pipeline_parts

    bind = parse_endpoint(args.bind, "--bind")
    check_in_range(args.duration, "--duration", high=7 * 24 * 3600.0)
    check_in_range(args.watchdog, "--watchdog", high=3600.0)
    check_in_range(args.time_step, "--time-step", MIN_STEP_S - 1e-12, MAX_STEP_S)
    check_output_folder(args.out, "serve-twin", args.force)
    if args.realtime:
        _real_time_priority()
    parts = load_pipeline_parts(args.diagram)
    if parts.config.pipeline != "full":
        raise ArgumentError(f"{args.diagram}: serve-twin needs the full twin's description "
                            "(pipeline: full), not the MCA alone")
    if args.time_step is not None:
        parts = dataclasses.replace(parts, config=dataclasses.replace(
            parts.config, plant=dataclasses.replace(parts.plant_options,
                                                    time_step_s=args.time_step)))
    if not is_loopback(bind[0]):
        print(f"warning: listening on {bind[0]}, reachable from other machines",
              file=sys.stderr)
    meshcat = None
    if args.meshcat:
        from sp7_drake.cli.simulate import start_meshcat
        meshcat = start_meshcat(announce=True)
    options = ServeOptions(bind=bind, duration_s=args.duration, watchdog_s=args.watchdog,
                           scheduling=f"SCHED_FIFO {REALTIME_PRIORITY}" if args.realtime
                           else "normal")
    with staged_output(args.out, "serve-twin") as stage:
        server = TwinServer(parts, options, stage, meshcat)
        print(f"serving the SP7 controller protocol on {bind[0]}:{bind[1]} "
              f"({'for %g s' % args.duration if args.duration else 'Ctrl-C to stop'})",
              file=sys.stderr, flush=True)
        with stop_on_signals() as stop:
            summary = server.run(stop)
        write_summary(stage, summary)
    deadline = summary["deadline"]
    print(f"served {summary['simulated_s']:.1f} s: {summary['datagrams']} datagrams "
          f"({summary['session']['accepted']} accepted, {summary['session']['rejected']} "
          f"rejected), {summary['targets_executed']} targets, {summary['motion_data_sent']} "
          f"MOTION_DATA; late steps {deadline['late_steps']} of {deadline['steps']} "
          f"({'kept time' if deadline['kept_time'] else 'did NOT keep real time'}); true pose "
          f"{'inside' if summary['true_pose_inside_box'] else 'OUTSIDE'} the box; "
          f"wrote {args.out}")
    return 0
