"""`sp7 simulate`: run the digital twin on a vehicle motion and write its logs and figures."""

from __future__ import annotations

import argparse
import pathlib
import sys

import numpy as np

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
  tracking.png, joints.png
"""


def add_parser(subparsers) -> argparse.ArgumentParser:
    p = subparsers.add_parser(
        "simulate", help="run the whole chain (MCA -> IK -> drives -> plant) on a vehicle motion",
        description="Simulate the SP7 digital twin: the classical MCA, the inverse kinematics, "
                    "the joint drives and the closed-loop multibody plant, as one Drake Diagram.",
        epilog=_EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("diagram", nargs="?", type=pathlib.Path, metavar="DIAGRAM.yaml",
                   help="pipeline description (default: the values of diagrams/sp7_full.yaml)")
    source = p.add_mutually_exclusive_group()
    source.add_argument("--scenario", metavar="NAME", help="a built-in scenario")
    source.add_argument("--input", type=pathlib.Path, metavar="INPUT.csv",
                        help="a vehicle-motion CSV (see `sp7 mca --help`)")
    p.add_argument("--format", choices=("native", "xplane-sp7"), help="format of --input")
    p.add_argument("--duration", type=float, metavar="S", help="simulated time [s]")
    p.add_argument("--meshcat", action="store_true",
                   help="serve a live 3-D view (the URL is printed): the plant, and the MCA's "
                        "reference as a green ghost beside it; runs at real time, replay after")
    p.add_argument("--html", type=pathlib.Path, metavar="FILE",
                   help="also write a standalone HTML replay of the run (Meshcat, 30 frames/s)")
    p.add_argument("--out", type=pathlib.Path, required=True, metavar="DIR")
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


def _part(base: pathlib.Path | None, name: str, loader, default):
    if not name or base is None:
        return default()
    return loader(base / name)


def run(args) -> int:
    from sp7_drake.mca.loading import load_mca_params
    from sp7_drake.mca.params import ClassicalMcaParams
    from sp7_drake.mechanism.geometry import Sp7Geometry
    from sp7_drake.mechanism.loading import load_geometry
    from sp7_drake.mechanism.plant import PlantOptions
    from sp7_drake.motion.readers import read_motion
    from sp7_drake.motion.scenarios import make_scenario
    from sp7_drake.motion.signal import resample
    from sp7_drake.outputs import staged_file, staged_output
    from sp7_drake.systems.actuator_params import ActuatorParams, load_actuator_params
    from sp7_drake.systems.vive_params import ViveParams, load_vive_params
    from sp7_drake.twin.config import FullPipelineConfig, load_pipeline
    from sp7_drake.twin.report import write_twin_report
    from sp7_drake.twin.simulate import simulate_twin

    config = load_pipeline(args.diagram) if args.diagram else FullPipelineConfig()
    base = args.diagram.resolve().parent if args.diagram else None
    mca = _part(base, config.mca_params, load_mca_params, ClassicalMcaParams)
    geometry = _part(base, config.geometry, load_geometry, Sp7Geometry)
    actuators = _part(base, config.actuators, load_actuator_params, ActuatorParams)
    sensors = _part(base, config.sensors, load_vive_params, ViveParams)
    fs = mca.sample_rate_hz
    if args.input is not None:
        motion = resample(read_motion(args.input, args.format or "native"), fs,
                          max_gap_s=config.source.max_gap_s)
    elif args.scenario is not None or not config.source.file:
        motion = make_scenario(args.scenario or config.source.scenario, fs)
    else:
        path = base / config.source.file
        motion = resample(read_motion(path, config.source.format), fs,
                          max_gap_s=config.source.max_gap_s)
    values = np.vstack([motion.values, np.zeros((int(round(config.tail_s * fs)), 6))])
    duration = args.duration if args.duration is not None else (config.duration_s or None)
    if duration is not None and not 0.0 < duration <= len(values) / fs:
        raise ValueError(f"--duration must lie in (0, {len(values) / fs:g}] s, got {duration}")
    meshcat = None
    if args.html is not None or args.meshcat:
        from pydrake.geometry import Meshcat
        meshcat = Meshcat()
        if args.meshcat:
            print(f"live view: {meshcat.web_url()}", flush=True)
    run_ = simulate_twin(values, mca, geometry, actuators,
                         PlantOptions(time_step_s=config.plant.time_step_s,
                                      loop_model=config.plant.loop_model),
                         duration_s=duration, log_rate_hz=config.log_rate_hz,
                         sensors=sensors, seed=config.seed, meshcat=meshcat,
                         progress=progress_bar(sys.stderr),
                         realtime_rate=1.0 if args.meshcat else 0.0)
    with staged_output(args.out) as stage:
        summary = write_twin_report(stage, mca, actuators, run_, motion.source,
                                    {"plant": {"time_step_s": config.plant.time_step_s,
                                               "loop_model": config.plant.loop_model}})
    e = summary["tracking_error"]
    print(f"{motion.source}: {summary['duration_s']:.1f} s simulated at "
          f"{summary['realtime_factor']:.1f}x real time; tracking error RMS "
          f"{e['position_rms_mm']:.2f} mm / {e['orientation_rms_deg']:.3f} deg "
          f"(max {e['position_max_mm']:.2f} mm / {e['orientation_max_deg']:.3f} deg); "
          f"limits {'respected' if summary['limits_respected'] else 'EXCEEDED'}")
    if meshcat is not None:
        with staged_file(args.html) as stage:
            stage.write_text(meshcat.StaticHtml())
        print(f"wrote the replay {args.html} (open it in a browser)")
    if args.meshcat and sys.stdin.isatty():
        input(f"the replay is at {meshcat.web_url()} (use its animation controls); "
              "press Enter to stop serving ")
    v = summary["view_error"]
    if v["tracker"] and v["fk"]:
        print(f"view error RMS: by the tracker {v['tracker']['position_rms_mm']:.1f} mm / "
              f"{v['tracker']['orientation_rms_deg']:.2f} deg, by FK {v['fk']['position_rms_mm']:.1f}"
              f" mm / {v['fk']['orientation_rms_deg']:.2f} deg")
    print(f"wrote {args.out}/reference.csv, platform.csv, joints.csv, sensors.csv, summary.json, "
          "tracking.png, joints.png")
    return 0


def add_diagram_parser(subparsers) -> argparse.ArgumentParser:
    p = subparsers.add_parser(
        "diagram", help="draw the twin's Diagram (Graphviz)",
        description="Write the Drake Diagram of the digital twin as Graphviz source (.dot) or, "
                    "with the Graphviz `dot` program installed, as SVG.")
    p.add_argument("diagram", nargs="?", type=pathlib.Path, metavar="DIAGRAM.yaml",
                   help="pipeline description (default: the values of diagrams/sp7_full.yaml)")
    p.add_argument("--out", type=pathlib.Path, required=True, metavar="FILE.svg|FILE.dot")
    p.add_argument("--depth", type=int, default=1, help="nesting levels to expand (default 1)")
    return p


def run_diagram(args) -> int:
    import shutil
    import subprocess

    from sp7_drake.mca.params import ClassicalMcaParams
    from sp7_drake.mechanism.geometry import Sp7Geometry
    from sp7_drake.mechanism.plant import PlantOptions
    from sp7_drake.outputs import staged_file
    from sp7_drake.systems.actuator_params import ActuatorParams
    from sp7_drake.twin.builder import MakeSp7Twin
    from sp7_drake.twin.config import FullPipelineConfig, load_pipeline

    if args.out.suffix not in (".svg", ".dot"):
        raise ValueError(f"--out must end in .svg or .dot, got {args.out.name}")
    config = load_pipeline(args.diagram) if args.diagram else FullPipelineConfig()
    parts = MakeSp7Twin(np.zeros((2, 6)), ClassicalMcaParams(), Sp7Geometry(), ActuatorParams(),
                        PlantOptions(time_step_s=config.plant.time_step_s,
                                     loop_model=config.plant.loop_model), 1.0 / config.log_rate_hz)
    dot = parts.diagram.GetGraphvizString(max_depth=args.depth)
    with staged_file(args.out) as stage:
        if args.out.suffix == ".dot":
            stage.write_text(dot)
        else:
            program = shutil.which("dot")
            if program is None:
                raise ValueError("writing SVG needs Graphviz's `dot` (Debian package graphviz); "
                                 "write FILE.dot instead")
            stage.write_bytes(subprocess.run([program, "-Tsvg"], input=dot.encode(),
                                             capture_output=True, check=True).stdout)
    print(f"wrote {args.out}")
    return 0
