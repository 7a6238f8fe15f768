"""`sp7 simulate`: run the digital twin on a vehicle motion and write its logs and figures."""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import math
import pathlib
import sys

import numpy as np

from sp7_drake.cli.errors import ArgumentError
from sp7_drake.cli.mca import (add_cueing_options, add_force_option, add_perception_option,
                               check_output_folder,
                               check_scenario, load_perception, run_mca_job)
from sp7_drake.cli.motion_input import (FORMAT_HELP, add_motion_options,
                                        check_motion_arguments, load_motion)
from sp7_drake.motion.gaps import gap_summary
from sp7_drake.motion.signal import rest_motion

_EPILOG = """\
outputs in DIR:
  reference.csv  the MCA's platform reference (the columns of `sp7 mca`)
  platform.csv   t,x,y,z,roll,pitch,yaw: the true pose from the plant (m, rad; yaw = the seat's)
  joints.csv     t, joint targets and target rates (IK), measured angles and rates, torques
                 (crank_0..5, seat_yaw; rad, rad/s, N m)
  sensors.csv    t, Vive tracker and HMD measured poses (m, quaternion wxyz) and tracking
                 flags, view error of compensation by the tracker and by FK (m, rad)
  summary.json   realtime_factor, tracking error (RMS and max, mm and deg), peak workspace
                 use, peak tilt rate and acceleration, joint torque and speed peaks and limits,
                 view error of both motion compensations, loss of tracking
  tracking.png   reference against the true pose per axis, and the tracking error
  joints.png     joint torques and speeds against their limits
  sensors.png    view error of both motion compensations, the devices' losses of tracking
"""


def add_parser(subparsers) -> None:
    _add_simulate_parser(subparsers)
    _add_diagram_parser(subparsers)


def _add_simulate_parser(subparsers) -> argparse.ArgumentParser:
    p = subparsers.add_parser(
        "simulate", help="run the whole chain (MCA -> IK -> drives -> plant) on a vehicle motion",
        description="Simulate the SP7 digital twin: the classical MCA, the inverse kinematics, "
                    "the joint drives and the closed-loop multibody plant, as one Drake Diagram.",
        epilog=_EPILOG + FORMAT_HELP, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("files", nargs="*", type=pathlib.Path, metavar="[DIAGRAM.yaml] [INPUT]",
                   help="a pipeline description (.yaml: the full twin, default the values of "
                        "diagrams/sp7_full.yaml, or the MCA alone, diagrams/sp7_mca_only.yaml) "
                        "and/or a motion file (any --format; see `sp7 mca --help`)")
    source = p.add_mutually_exclusive_group()
    source.add_argument("--scenario", metavar="NAME", help="a built-in scenario")
    source.add_argument("--input", type=pathlib.Path, metavar="INPUT",
                        help="a motion file (the same as giving it as an argument)")
    p.add_argument("--params", type=pathlib.Path, metavar="FILE",
                   help="MCA parameter YAML in place of the pipeline's mca_params (fields "
                        "missing from it keep the defaults of params/classical_mca.yaml)")
    add_motion_options(p)
    p.add_argument("--duration", type=float, metavar="S",
                   help="simulated time [s] (default: the whole input and its tail)")
    p.add_argument("--meshcat", action="store_true",
                   help="serve a live 3-D view (the URL is printed): the plant, and the MCA's "
                        "reference as a green ghost beside it; runs at real time, replay after")
    p.add_argument("--html", type=pathlib.Path, metavar="FILE",
                   help="also write a standalone HTML replay of the run (Meshcat, 30 frames/s)")
    p.add_argument("--tune", nargs="?", const=True, metavar="ABSTRACT.yaml",
                   help="with --meshcat: sliders for the 18 abstraction values (start: the "
                        "file, else the values nearest to the pipeline's MCA), acting on the "
                        "running MCA at the next sample, and a button that writes them")
    p.add_argument("--tune-save", type=pathlib.Path, metavar="DIR",
                   help="where the button writes abstract.yaml and params.yaml (default: "
                        "OUT_tuning beside --out)")
    add_perception_option(p)
    add_cueing_options(p, default=None)
    p.add_argument("--out", type=pathlib.Path, required=True, metavar="DIR",
                   help="folder for the run's CSVs, summary.json and figures (listed below)")
    add_force_option(p)
    return p


def progress_bar(stream):
    """A progress(t, duration) callback drawing `[#####.....]  12.0 / 32.0 s` on stream
    (a terminal only)."""
    if not stream.isatty():
        return None

    def show(t: float, duration: float) -> None:
        filled = int(30 * t / duration)
        stream.write(f"\r[{'#' * filled}{'.' * (30 - filled)}] {t:7.1f} / {duration:.1f} s")
        if t >= duration:
            stream.write("\n")
        stream.flush()
    return show


MIN_SAMPLES = 4
"""Fewest MCA samples a run may simulate (the rates in its summary need three)."""
MAX_DIAGRAM_DEPTH = 100
"""Deepest nesting `sp7 diagram --depth` expands (the simulation nests four levels: the
run, the twin, the MCA, its channels)."""


MAX_LOGGED_ROWS = 2_000_000
"""Most rows the twin's logs may hold (duration x log_rate_hz; a logged row takes about
2 kB across the logs and tables, so this bounds them near 4 GB): 4 h at 125 Hz, 33 min at
1 kHz."""


def check_logged_rows(duration_s: float, log_rate_hz: float, pipeline) -> None:
    """ArgumentError, before any work, when duration_s [s] logged at log_rate_hz [Hz] would
    exceed MAX_LOGGED_ROWS."""
    rows = duration_s * log_rate_hz
    if rows > MAX_LOGGED_ROWS:
        where = pipeline if pipeline is not None else "the built-in pipeline"
        raise ArgumentError(f"{where}: field 'log_rate_hz': {log_rate_hz:g} Hz over "
                            f"{duration_s:g} s is {rows:,.0f} logged rows; at most "
                            f"{MAX_LOGGED_ROWS:,} (lower log_rate_hz or cut the run with "
                            "--duration, --start/--end)")


def check_file_destination(path: pathlib.Path, option: str, inputs=(),
                           force: bool | None = None) -> None:
    """Refuse, before any work, a file destination that is a folder or lies below a file,
    that is one of the command's inputs (whatever force says), or (force given and false)
    a file that exists."""
    from sp7_drake.outputs import check_destination

    for folder in path.resolve().parents:
        if folder.exists() and not folder.is_dir():
            raise ArgumentError(f"{option} {path}: {folder} exists and is not a folder")
    check_destination(path, option)
    if path.is_dir():
        raise ArgumentError(f"{option} {path}: is a folder, not a file")
    for source in inputs:
        if source is not None and path.resolve() == pathlib.Path(source).resolve():
            raise ArgumentError(f"{option} {path}: is this command's input; write elsewhere")
    if force is False and path.exists():
        raise ArgumentError(f"{option} {path}: exists; give --force to replace it")


def add_file_force_option(parser) -> None:
    """--force for a command that writes one file: replace it when it exists."""
    parser.add_argument("--force", action="store_true",
                        help="replace --out when the file exists (never an input of the "
                             "command)")


def split_files(files: list[pathlib.Path], input_path: pathlib.Path | None):
    """The positional files -> (pipeline YAML or None, motion file or None)."""
    yamls = [f for f in files if f.suffix in (".yaml", ".yml")]
    others = [f for f in files if f.suffix not in (".yaml", ".yml")]
    if len(yamls) > 1 or len(others) > 1:
        raise ArgumentError("give at most one pipeline .yaml and one motion file, got "
                            + " ".join(map(str, files)))
    if others and input_path is not None:
        raise ArgumentError(f"two motion files: {others[0]} and --input {input_path}")
    return (yamls[0] if yamls else None), (others[0] if others else input_path)


def _motion(parts, args, motion_path):
    from sp7_drake.motion.scenarios import make_scenario

    source, fs = parts.config.source, parts.mca.sample_rate_hz
    if motion_path is not None:
        return load_motion(motion_path, args, fs)
    if args.scenario is not None or not source.file:
        return make_scenario(args.scenario or source.scenario, fs)
    return load_motion(parts.folder / source.file, args, fs, fmt=source.format,
                       max_gap_s=source.max_gap_s or None)


def _with_cueing(parts, args):
    """parts with --cueing / --mpc-params in place of the pipeline's cueing and mpc_params."""
    from sp7_drake.mpc.params import load_mpc_params

    config = parts.config
    if args.cueing is not None:
        config = dataclasses.replace(config, cueing=args.cueing)
    if args.mpc_params is not None:
        if config.cueing == "classical":
            raise ArgumentError("--mpc-params needs --cueing mpc or mpc-preview (or cueing: "
                                "in the pipeline)")
        return dataclasses.replace(parts, config=config, mpc=load_mpc_params(args.mpc_params))
    return dataclasses.replace(parts, config=config)


def run(args) -> int:
    from sp7_drake.outputs import staged_file, staged_output
    from sp7_drake.twin.pipeline import checked_drive_demand, load_pipeline_parts
    from sp7_drake.perception.report import perception_line
    from sp7_drake.twin.report import write_twin_report
    from sp7_drake.twin.simulate import simulate_twin

    pipeline_path, motion_path = split_files(args.files, args.input)
    check_motion_arguments(args, has_file=motion_path is not None)
    check_scenario(args.scenario)
    check_output_folder(args.out, "simulate", args.force)
    if args.html is not None:
        check_file_destination(args.html, "--html")
        html, out = args.html.resolve(), args.out.resolve()
        if html == out or html in out.parents:
            raise ArgumentError(f"--html {args.html} and --out {args.out}: the replay file "
                                "cannot be the output folder or contain it")
    if args.duration is not None and not (math.isfinite(args.duration) and args.duration > 0):
        raise ArgumentError(f"--duration must be a positive number of seconds, got "
                            f"{args.duration}")
    parts = _with_cueing(load_pipeline_parts(pipeline_path), args)
    if args.params is not None:
        from sp7_drake.mca.loading import load_mca_params

        parts = dataclasses.replace(parts, mca=load_mca_params(args.params),
                                    config=dataclasses.replace(
                                        parts.config, mca_params=str(args.params.resolve())))
    perception = load_perception(args)
    cueing = parts.cueing(perception)
    config, mca = parts.config, parts.mca
    fs = mca.sample_rate_hz
    if config.pipeline == "mca" and args.html is not None:
        raise ArgumentError("--html needs the full pipeline (the MCA-only pipeline has no "
                            "plant to replay)")
    if args.tune is not None and not args.meshcat:
        raise ArgumentError("--tune needs --meshcat: its sliders are on the Meshcat page")
    start_values = None
    if args.tune is not None:
        parts, start_values = _tuning_start(parts, args.tune)
        mca = parts.mca
    motion = _motion(parts, args, motion_path)
    tail = args.tail if args.tail is not None else config.tail_s
    available = (len(motion.t) - 1) / fs + tail
    duration = args.duration if args.duration is not None else (config.duration_s or None)
    if duration is not None and duration < MIN_SAMPLES / fs:
        raise ArgumentError(f"--duration must be at least {MIN_SAMPLES} MCA samples "
                            f"({MIN_SAMPLES / fs:g} s at {fs:g} Hz), got {duration}")
    if duration is not None:
        if duration > available + 0.5 / fs:
            raise ArgumentError(f"--duration must lie in (0, {available:.6g}] s (the input "
                                f"and its tail), got {duration}")
        duration = min(duration, available)
    if config.pipeline == "mca":
        meshcat = start_meshcat(announce=True) if args.meshcat else None
        tuner = _tuner(meshcat, mca, start_values, args) if start_values is not None else None
        return run_mca_job(mca, motion, tail, duration, args.out, {"pipeline": "mca"},
                           owner="simulate", perception=perception, meshcat=meshcat,
                           tuner=tuner, cueing=cueing)
    check_logged_rows(duration if duration is not None else available, config.log_rate_hz,
                      pipeline_path)
    demand = checked_drive_demand(parts)
    print(demand.line(), file=sys.stderr)
    values = np.vstack([motion.values, rest_motion(int(round(tail * fs)))])
    meshcat = None
    if args.html is not None or args.meshcat:
        meshcat = start_meshcat(announce=args.meshcat)
    tuner = _tuner(meshcat, parts.commanded_mca, start_values, args) \
        if start_values is not None else None
    from sp7_drake.quick import live_rate

    run_ = simulate_twin(values, parts.commanded_mca, parts.geometry, parts.actuators,
                         parts.plant_options, duration_s=duration,
                         log_rate_hz=config.log_rate_hz, sensors=parts.sensors,
                         seed=config.seed, meshcat=meshcat,
                         progress=progress_bar(sys.stderr),
                         realtime_rate=live_rate() if args.meshcat else 0.0, on_sample=tuner,
                         cueing=cueing)
    # One time convention for every command: the outputs keep the input's own time (a file's
    # stamps, --start included; a scenario's from 0), as `sp7 mca` does.
    run_ = dataclasses.replace(run_, t=run_.t + float(motion.t[0]))
    live = {"live_tuning": tuner.summary()} if tuner is not None else {}
    live["cueing"] = config.cueing
    if run_.mpc is not None:
        live["mpc"] = run_.mpc
    # Every destination is staged before any is moved into place: a replay file inside the
    # output folder is written into its staging; one elsewhere is staged beside it and moved
    # in just before the folder, so a failure before that leaves neither.
    inside = args.html is not None and args.out.resolve() in args.html.resolve().parents
    with staged_output(args.out, "simulate") as stage, contextlib.ExitStack() as html:
        if inside:
            replay = stage / args.html.resolve().relative_to(args.out.resolve())
            replay.parent.mkdir(parents=True, exist_ok=True)
            replay.write_text(meshcat.StaticHtml())
        elif args.html is not None:
            html.enter_context(staged_file(args.html)).write_text(meshcat.StaticHtml())
        summary = write_twin_report(
            stage, mca, parts.actuators, run_, motion.source,
            {"pipeline": "full", "input_gaps": gap_summary(motion),
             "plant": {"time_step_s": config.plant.time_step_s,
                       "loop_model": config.plant.loop_model},
             "tracking_margin": dataclasses.asdict(config.tracking_margin),
             "drive_demand": {"torque_share": demand.torque_share,
                              "speed_share": demand.speed_share}, **live},
            parts.geometry.seat_height_m, perception)
    e = summary["tracking_error"]
    print(f"{motion.source}: {summary['duration_s']:.1f} s simulated at "
          f"{summary['realtime_factor']:.1f}x real time; tracking error RMS "
          f"{e['position_rms_mm']:.2f} mm / {e['orientation_rms_deg']:.3f} deg "
          f"(max {e['position_max_mm']:.2f} mm / {e['orientation_max_deg']:.3f} deg)"
          + ("; limits respected" if summary["limits_respected"] else
             "; limits EXCEEDED: " + ", ".join(k.replace("_", " ") for k, ok in
                                                summary["verdicts"].items() if not ok)))
    if args.html is not None:
        print(f"wrote the replay {args.html} (open it in a browser)")
    if args.meshcat and sys.stdin.isatty():
        input(f"the replay is at {meshcat_url(meshcat)} (use its animation controls); "
              "press Enter to stop serving ")
    v = summary["view_error"]
    if v["tracker"] and v["fk"]:
        print(f"view error RMS: by the tracker {v['tracker']['position_rms_mm']:.1f} mm / "
              f"{v['tracker']['orientation_rms_deg']:.2f} deg, by FK {v['fk']['position_rms_mm']:.1f}"
              f" mm / {v['fk']['orientation_rms_deg']:.2f} deg")
    print(perception_line(summary["perception"]))
    print(f"wrote {args.out}/reference.csv, platform.csv, joints.csv, sensors.csv, vehicle.csv, "
          "perception.csv, summary.json, tracking.png, joints.png, sensors.png, perception.png")
    return 0


def _tuning_start(parts, tune):
    """(parts, start values) of --tune: a file's values become the pipeline's MCA; without
    one the sliders start at the values nearest to the pipeline's MCA."""
    from sp7_drake.tuning.abstraction import load_abstraction
    from sp7_drake.tuning.maps import abstraction_to_params, nearest_abstraction

    if tune is True:
        nearest = nearest_abstraction(parts.mca)
        worst = max(nearest.worst_deviation_percent.values())
        if worst > 0.01:
            print(f"note: the pipeline's MCA is not one of the abstraction layer's sets (its "
                  f"levers differ by up to {worst:.0f} % from the nearest values); the first "
                  "slider move sets all 18 values", file=sys.stderr)
        return parts, nearest.abstraction
    start = load_abstraction(tune)
    return dataclasses.replace(parts, mca=abstraction_to_params(start, parts.mca)), start


def _tuner(meshcat, built, start, args):
    from sp7_drake.tuning.sliders import MeshcatTuner

    folder = args.tune_save or args.out.with_name(args.out.name + "_tuning")
    print(f"live tuning: 18 sliders and the button 'write tuning' (writes {folder}/"
          "abstract.yaml and params.yaml) on the Meshcat page", flush=True)
    return MeshcatTuner(meshcat, built, start, folder)


_FRONTS: dict[int, object] = {}
"""The validating fronts of the Meshcats started for a live view (by id of the Meshcat)."""


def start_meshcat(announce: bool):
    """A Meshcat on loopback. Drake's Meshcat always serves (it is how it records); its own
    log line with its URL is silenced. With announce (a live view) the page is offered
    through the validating front of sp7_drake.meshcat_front, whose URL is printed: a
    malformed browser message cannot end the run. For a replay file alone nothing is
    announced."""
    import logging

    from pydrake.geometry import Meshcat, MeshcatParams

    from sp7_drake.meshcat_front import GuardedMeshcat

    logger = logging.getLogger("drake")
    level = logger.level
    logger.setLevel(logging.WARNING)
    try:
        if not announce:
            params = MeshcatParams()
            params.host, params.port = "127.0.0.1", 0
            return Meshcat(params)
        front = GuardedMeshcat()
    finally:
        logger.setLevel(level)
    _FRONTS[id(front.meshcat)] = front
    print(f"live view: {front.web_url()}", flush=True)
    return front.meshcat


def meshcat_url(meshcat) -> str:
    """The URL to open for a Meshcat of start_meshcat (its front's)."""
    return _FRONTS[id(meshcat)].web_url()


def _add_diagram_parser(subparsers) -> argparse.ArgumentParser:
    p = subparsers.add_parser(
        "diagram", help="draw a pipeline's Diagram (Graphviz)",
        description="Write the Drake Diagram of a pipeline (the digital twin or the MCA alone) as Graphviz source (.dot) or, "
                    "with the Graphviz `dot` program installed, as SVG.")
    p.add_argument("diagram", nargs="?", type=pathlib.Path, metavar="DIAGRAM.yaml",
                   help="pipeline description: the full twin (default: the values of "
                        "diagrams/sp7_full.yaml) or the MCA alone (diagrams/sp7_mca_only.yaml)")
    p.add_argument("--out", type=pathlib.Path, required=True, metavar="FILE.svg|FILE.dot",
                   help="the drawing to write: an SVG (needs Graphviz's dot) or the DOT text")
    add_file_force_option(p)
    p.add_argument("--depth", type=int, default=2,
                   help="nesting levels to expand (default 2: the run and the twin's stages)")
    return p


def run_diagram(args) -> int:
    import shutil
    import subprocess

    from sp7_drake.outputs import staged_file
    from sp7_drake.twin.pipeline import MakePipelineDiagram, load_pipeline_parts

    check_file_destination(args.out, "--out", (args.diagram,), args.force)
    if not 0 <= args.depth <= MAX_DIAGRAM_DEPTH:
        raise ArgumentError(f"--depth must lie in [0, {MAX_DIAGRAM_DEPTH}], got {args.depth}")
    if args.out.suffix not in (".svg", ".dot"):
        raise ArgumentError(f"--out must end in .svg or .dot, got {args.out.name}")
    parts = load_pipeline_parts(args.diagram)
    diagram = MakePipelineDiagram(parts, rest_motion(2))
    dot = diagram.GetGraphvizString(max_depth=args.depth)
    with staged_file(args.out) as stage:
        if args.out.suffix == ".dot":
            stage.write_text(dot)
        else:
            program = shutil.which("dot")
            if program is None:
                raise ArgumentError("writing SVG needs Graphviz's `dot` (Debian package graphviz); "
                                 "write FILE.dot instead")
            stage.write_bytes(subprocess.run([program, "-Tsvg"], input=dot.encode(),
                                             capture_output=True, check=True).stdout)
    print(f"wrote {args.out}")
    return 0
