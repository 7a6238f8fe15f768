"""The vehicle motion of a run, the same way for `sp7 mca` and `sp7 simulate`: how to read a
file (format, column mapping, units, axes, mount), which part of it (--start, --end), rest
after it (--tail), and what was odd about it (warnings said once, gaps in one line)."""

from __future__ import annotations

import argparse
import dataclasses
import math
import pathlib
import sys

from sp7_drake.cli.errors import ArgumentError
from sp7_drake.motion.readers import FORMATS
from sp7_drake.motion.signal import MAX_TAIL_S


FORMAT_HELP = """\
formats (--format; with --columns the default is csv):
  native       t,fx,fy,fz,wx,wy,wz: s, specific force [m/s^2] (what an accelerometer reads:
               0,0,9.80665 at rest on level ground), body angular velocity [rad/s], x forward,
               y left, z up; or t,ax,ay,az,wx,wy,wz with acceleration without gravity,
               converted with the attitude integrated from the rates (starting level)
  xplane-sp7   the SP7 lab's X-Plane recordings (t_s,ax,ay,az,vroll,vpitch,vyaw)
  csv          any CSV (or ; tab | separated) through --columns, --units, --frame, --rates
  phyphox      a phyphox export (CSV, zip or folder): acceleration with or without g, gyroscope
  sensorlog    a SensorLog (iOS Core Motion) CSV: user acceleration, rotation rate
  sensor-logger  a Sensor Logger export (zip or folder, one CSV per sensor): total or user
               acceleration (+ gravity), gyroscope
  flightgear   a FlightGear generic-protocol log (fields from --protocol FILE.xml; default the
               shipped sp7_drake/data/flightgear_sp7_motion.xml)
  xplane-data  X-Plane's Data Output file (Data.txt: data sets 4, 16 and 17)
column mapping (csv): --columns t=Time,fx=AccX,fy=AccY,fz=AccZ,wx=GyrX,wy=GyrY,wz=GyrZ
  quantities: t; fx,fy,fz specific force (what an accelerometer reads: +9.81 m/s^2 up at rest)
  or ax,ay,az acceleration without gravity; wx,wy,wz rates; roll,pitch,yaw attitude
  (optional; needed with --rates euler). Other columns are ignored. --columns FILE.yaml
  reads the same from a file (columns:, units:, frame:, rates:, mount:).
  --units time=s|ms|us|iso,acceleration=m/s^2|g|ft/s^2,rate=rad/s|deg/s,angle=rad|deg
  --frame flu|frd: x forward with y left, z up | y right, z down (aircraft)
  --rates body|euler: body angular velocity | rates of the roll, pitch, yaw columns
  --mount flat|upright|R,P,Y: how the device sits in the vehicle (phones: flat by default)
"""


def add_motion_options(parser: argparse.ArgumentParser) -> None:
    """The options that say how to read a motion file and what of it to run."""
    parser.add_argument("--format", choices=FORMATS, help="format of the motion file "
                        "(default: native, or csv with --columns)")
    where = "see below" if FORMAT_HELP in (parser.epilog or "") else "see `sp7 mca --help`"
    parser.add_argument("--columns", metavar="MAP", help="column mapping QUANTITY=COLUMN,... "
                        f"or a mapping YAML ({where})")
    parser.add_argument("--units", metavar="UNITS", help="units of the mapped columns, e.g. "
                        "time=ms,acceleration=g,rate=deg/s,angle=deg")
    parser.add_argument("--frame", choices=("flu", "frd"), help="axes of the mapped columns "
                        "(default flu: x forward, y left, z up)")
    parser.add_argument("--rates", choices=("body", "euler"), help="wx,wy,wz are body rates "
                        "(default) or rates of the roll, pitch, yaw columns")
    parser.add_argument("--mount", metavar="MOUNT", help="device axes in the vehicle: flat, "
                        "upright, ROLL,PITCH,YAW [deg], or auto (fitted: the tilt from the "
                        "first 2 s standing still, the heading from the first sustained "
                        "acceleration; needs the specific force)")
    parser.add_argument("--gyro-bias", choices=("auto",), help="auto: remove the gyroscope's "
                        "bias, its mean reading where the vehicle stands still (device "
                        "recordings; without it a bias above 0.2 deg/s is pointed out)")
    parser.add_argument("--protocol", type=pathlib.Path, metavar="FILE.xml",
                        help="FlightGear protocol XML of a flightgear log")
    parser.add_argument("--start", type=float, metavar="S", help="start of the excerpt to run "
                        "[s, the file's time; the outputs keep that time]")
    parser.add_argument("--end", type=float, metavar="S", help="end of the excerpt [s, the "
                        "file's time]")
    parser.add_argument("--max-gap", type=float, metavar="S", help="report time steps longer "
                        "than S seconds as gaps (default: 3 times the file's median step)")
    parser.add_argument("--tail", type=float, default=None, metavar="S",
                        help="append S seconds of rest (zero input) to watch the washout "
                             "(default 0)")


READING_OPTIONS = ("format", "columns", "units", "frame", "rates", "mount", "gyro_bias",
                   "protocol", "start", "end", "max_gap")


def check_motion_arguments(args, has_file: bool = True) -> None:
    """Refuse unusable values of the motion options before any work, and reading options
    given with a built-in scenario (they would be ignored)."""
    if getattr(args, "scenario", None) is not None:
        given = [f"--{name.replace('_', '-')}" for name in READING_OPTIONS
                 if getattr(args, name, None) is not None]
        if has_file:
            raise ArgumentError("give a motion file or --scenario, not both")
        if given:
            raise ArgumentError(f"{', '.join(given)} describe a motion file; --scenario "
                                f"{args.scenario} is built in")
    if args.tail is not None and not 0.0 <= args.tail <= MAX_TAIL_S:
        raise ArgumentError(f"--tail must be between 0 and {MAX_TAIL_S:g} s, got {args.tail}")
    if args.max_gap is not None and not args.max_gap > 0.0:
        raise ArgumentError(f"--max-gap must be > 0 s, got {args.max_gap}")
    for name in ("start", "end"):
        value = getattr(args, name)
        if value is not None and not math.isfinite(value):
            raise ArgumentError(f"--{name} must be a finite time [s], got {value}")
    if args.start is not None and args.end is not None and not args.end > args.start:
        raise ArgumentError(f"--end ({args.end} s) must be after --start ({args.start} s)")


DEVICE_FORMATS = ("csv", "phyphox", "sensorlog", "sensor-logger")
"""The formats of a device's own axes: --mount and --gyro-bias apply to them."""


def read_options(args):
    """The ReadOptions and format that the arguments ask for."""
    from sp7_drake.config import load_typed
    from sp7_drake.motion.mapping_file import ColumnMapFile
    from sp7_drake.motion.options import (OptionError, ReadOptions, Units,
                                          check_mount, parse_columns, parse_units)

    fmt = args.format or ("csv" if args.columns else "native")
    mapped = {"columns": {}, "units": Units(), "frame": "flu", "rates": "body", "mount": None}
    try:
        if args.columns and pathlib.Path(args.columns).suffix in (".yaml", ".yml"):
            spec = load_typed(args.columns, ColumnMapFile, validate=_mapping_problems)
            mapped.update(columns={k: v for k, v in dataclasses.asdict(spec.columns).items()
                                   if v},
                          units=spec.units, frame=spec.frame,
                          rates=spec.rates, mount=None if spec.mount == "none" else spec.mount)
        elif args.columns:
            mapped["columns"] = parse_columns(args.columns)
        if args.units:
            mapped["units"] = parse_units(args.units, mapped["units"])
        for name in ("frame", "rates", "mount"):
            if getattr(args, name) is not None:
                mapped[name] = getattr(args, name)
        if mapped["mount"] is not None:
            check_mount(mapped["mount"])
    except OptionError as e:
        raise ArgumentError(str(e)) from None
    if fmt != "csv" and (mapped["columns"] or args.units or args.frame or args.rates):
        raise ArgumentError(f"--columns, --units, --frame and --rates describe a csv file; "
                            f"--format {fmt} knows its own columns")
    if fmt == "csv" and not mapped["columns"]:
        raise ArgumentError("--format csv needs --columns (which column is which quantity)")
    if args.protocol is not None and fmt != "flightgear":
        raise ArgumentError("--protocol belongs to --format flightgear")
    if args.mount is not None and fmt not in DEVICE_FORMATS:
        raise ArgumentError(f"--mount applies to device recordings ({', '.join(DEVICE_FORMATS)}), "
                            f"not to --format {fmt}")
    gyro_bias = getattr(args, "gyro_bias", None)
    if gyro_bias is not None and fmt not in DEVICE_FORMATS:
        raise ArgumentError(f"--gyro-bias applies to device recordings "
                            f"({', '.join(DEVICE_FORMATS)}), not --format {fmt}")
    return fmt, ReadOptions(protocol=args.protocol, gyro_bias=gyro_bias, **mapped)


def _mapping_problems(spec) -> list:
    from sp7_drake.config import Problem
    from sp7_drake.motion.options import (ACCELERATION_UNITS, ANGLE_UNITS, FRAMES,
                                          RATE_KINDS, RATE_UNITS, TIME_UNITS, OptionError,
                                          check_mapping, check_mount)

    problems = []
    for field, table in (("time", TIME_UNITS), ("acceleration", ACCELERATION_UNITS),
                         ("rate", RATE_UNITS), ("angle", ANGLE_UNITS)):
        if getattr(spec.units, field) not in table:
            problems.append(Problem(f"units.{field}", f"must be one of {', '.join(table)}"))
    if spec.frame not in FRAMES:
        problems.append(Problem("frame", f"must be one of {', '.join(FRAMES)}"))
    if spec.rates not in RATE_KINDS:
        problems.append(Problem("rates", f"must be one of {', '.join(RATE_KINDS)}"))
    try:
        check_mapping({k: v for k, v in dataclasses.asdict(spec.columns).items() if v},
                      spec.rates)
    except OptionError as e:
        problems.append(Problem("columns", str(e).removeprefix("--columns: ")))
    try:
        if spec.mount != "none":
            check_mount(spec.mount)
    except OptionError as e:
        problems.append(Problem("mount", str(e).removeprefix("--mount: ")))
    return problems


def excerpt(raw, start: float | None, end: float | None):
    """raw cut to start <= t <= end (the file's time base); at least two samples."""
    import numpy as np

    from sp7_drake.motion.signal import RawMotion

    if start is None and end is None:
        return raw
    lo = -np.inf if start is None else start
    hi = np.inf if end is None else end
    keep = (raw.t >= lo) & (raw.t <= hi)
    if keep.sum() < 2:
        span = f"{'the start' if start is None else f'{start:g} s'} .. " \
               f"{'the end' if end is None else f'{end:g} s'}"
        raise ArgumentError(f"--start/--end: {span} holds {int(keep.sum())} samples of "
                            f"{raw.source}, which spans {raw.t[0]:.6g} .. {raw.t[-1]:.6g} s; "
                            "an excerpt needs at least 2")
    return RawMotion(t=raw.t[keep], values=raw.values[keep], source=raw.source)


def load_motion(path: pathlib.Path, args, fs: float, *, fmt: str | None = None,
                max_gap_s: float | None = None):
    """The motion file at path as the MCA's input at fs [Hz]: read with the arguments'
    options (fmt overrides the default format), cut to --start/--end, resampled; warnings of
    the reader and of the plausibility checks printed once, then the gaps in one line."""
    from sp7_drake.motion.gaps import gap_line
    from sp7_drake.motion.options import OptionError
    from sp7_drake.motion.plausibility import warnings_of
    from sp7_drake.motion.readers import read_recording
    from sp7_drake.motion.recording import to_raw_motion
    from sp7_drake.motion.signal import check_runnable, resample

    if fmt is not None and args.format is None and not args.columns:
        args = argparse.Namespace(**{**vars(args), "format": fmt})
    fmt, options = read_options(args)
    try:
        recording = read_recording(path, fmt, options)
    except OptionError as e:
        raise ArgumentError(str(e)) from None
    for note in recording.notes:
        text = note.removeprefix("warning: ")
        kind = "warning" if text != note else "note"
        print(f"{kind}: {recording.source}: {text}", file=sys.stderr)
    for warning in warnings_of(recording):
        print(f"warning: {recording.source}: {warning}", file=sys.stderr)
    raw = excerpt(to_raw_motion(recording), args.start, args.end)
    gap = args.max_gap if args.max_gap is not None else max_gap_s
    check_runnable(raw, fs)
    signal = resample(raw, fs, max_gap_s=gap)
    line = gap_line(signal)
    if line:
        print(line, file=sys.stderr)
    return signal
