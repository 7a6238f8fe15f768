"""Motion input files -> ``RawMotion`` (vehicle motion in the body frame V).

Formats (``read_motion(path, fmt)``):

``"native"`` (``read_native_csv``)
    The project's own CSV, in one of two forms, header exactly ``t,fx,fy,fz,wx,wy,wz``
    or ``t,ax,ay,az,wx,wy,wz`` in any order (columns are mapped by name; missing,
    unexpected and duplicate columns are errors, so a column in other units or a typo is
    never silently dropped). ``t`` [s] strictly increasing, may be uneven; ``fx, fy, fz``
    specific force [m/s^2] (what an accelerometer at the occupant reads: (0, 0, +9.80665)
    at rest on level ground), or ``ax, ay, az`` kinematic acceleration [m/s^2] (gravity NOT
    included; converted to specific force with the attitude integrated from the rates,
    starting level); ``wx, wy, wz`` body angular velocity [rad/s]; all in V (ISO 8855:
    x forward, y left, z up).

``"xplane-sp7"`` (``read_xplane_sp7_csv``)
    The SP7 lab's X-Plane recordings: header exactly
    ``t_s,ax,ay,az,vroll,vpitch,vyaw``. The accelerations are world-frame
    (X-Plane local OpenGL axes: x east, y up, z south) [m/s^2] without gravity,
    the rates are body P, Q, R [deg/s] (x forward, y right, z down). Mapping
    to V: ``omega_V = (P, -Q, -R) * pi/180``, and the acceleration is rotated
    into V with the attitude integrated from ``omega_V`` (level start, heading
    fitted so the nose follows the velocity). Evidence, from the recording
    itself, in ``sp7_drake.motion.xplane``; the decisive number: with this
    mapping the reconstructed velocity stays within 22 deg of the nose for the
    whole flight, and within 26 deg for at most 54 % of it if the columns are
    read as body axes. The first (all-zero) row is kept.

``"csv"`` (``sp7_drake.motion.mapped_csv``)
    Any delimited file read through a column mapping (``--columns``, ``--units``,
    ``--frame``, ``--rates``, ``--mount``; ``sp7_drake.motion.options``).

``"phyphox"``, ``"sensorlog"`` (``sp7_drake.motion.phone``)
    Phone IMU apps: a phyphox export (CSV, zip or folder), a SensorLog (iOS Core Motion) CSV,
    a Sensor Logger export (``"sensor-logger"``: one CSV per sensor, zip or folder;
    ``sp7_drake.motion.sensor_logger``).

``"flightgear"`` (``sp7_drake.motion.flightgear``)
    A FlightGear generic-protocol log, its fields defined by a protocol XML.

``"xplane-data"`` (``sp7_drake.motion.xplane_data``)
    X-Plane's own "Data Output" file (Data.txt).

Every reader returns a ``Recording`` (``read_recording``); ``read_motion`` converts it to
the MCA's input.

Any problem (missing or empty file, bad header, non-numeric, empty or
non-finite cell, wrong field count, time not strictly increasing, fewer than 2
data rows) raises ``MotionInputError`` with the file, the line (1 = header)
and the reason, e.g. ``runs/x.csv:7: column 'ay' is not a number: 'abc'``.
Reading rules: ``sp7_drake.tables``.
"""

from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Callable

import numpy as np

from sp7_drake.bounded_read import MAX_INPUT_BYTES, checked_size
from sp7_drake.input_errors import MotionInputError
from sp7_drake.motion.signal import KINEMATIC_COLUMNS, MOTION_COLUMNS, RawMotion
from sp7_drake.tables import header_cells, read_table, repeated_rows
from sp7_drake.motion.flightgear import read_flightgear
from sp7_drake.motion.mapped_csv import read_mapped_csv
from sp7_drake.motion.options import ReadOptions
from sp7_drake.motion.phone import read_phyphox, read_sensorlog
from sp7_drake.motion.sensor_logger import read_sensor_logger
from sp7_drake.motion.recording import (
    Recording, check_bounds, from_first_sample, to_raw_motion, with_reading_summary)
from sp7_drake.motion.xplane import XPLANE_SP7_COLUMNS, xplane_sp7_to_vehicle
from sp7_drake.motion.xplane_data import read_xplane_data

NATIVE_COLUMNS = ("t",) + MOTION_COLUMNS
"""Header of the native format, in the order it is written (specific force)."""
NATIVE_KINEMATIC_COLUMNS = ("t",) + KINEMATIC_COLUMNS
"""Header of the native format's kinematic form (acceleration without gravity)."""


def read_native_recording(path: str | os.PathLike) -> Recording:
    """Read a native-format CSV of either form (see the module docstring) as a Recording.
    Raises ``MotionInputError``."""
    header, _ = header_cells(path, ",")
    names = {cell.strip() for cell in header}
    kinematic = bool(names & {"ax", "ay", "az"}) and not names & {"fx", "fy", "fz"}
    columns = NATIVE_KINEMATIC_COLUMNS if kinematic else NATIVE_COLUMNS
    table = read_table(path, columns, ignore_other=True)
    data, lines, repeat_note = _without_repeated_rows(path, table)
    check_bounds(path, lines, data[:, 1:4], data[:, 4:7], None)
    notes = (f"column(s) {', '.join(map(repr, table.ignored))} not read (the native format "
             f"reads {','.join(columns)})",) if table.ignored else ()
    return Recording(t=data[:, 0], acceleration=data[:, 1:4], specific_force=not kinematic,
                     rates=data[:, 4:7], source=os.fspath(path),
                     notes=notes + ((repeat_note,) if repeat_note else ()), columns=columns)


def _without_repeated_rows(path, table):
    """(data, lines, note or None) of a table whose first column is the time, with the rows
    that repeat the previous one dropped (sp7_drake.tables.repeated_rows)."""
    keep, note = repeated_rows(path, table.data[:, 0], table.data[:, 1:], table.lines)
    return table.data[keep], table.lines[keep], note


def read_native_csv(path: str | os.PathLike) -> RawMotion:
    """A native-format CSV as the MCA's input (specific force; a kinematic file converted).
    Raises ``MotionInputError``."""
    return to_raw_motion(read_native_recording(path))


def read_xplane_sp7_csv(path: str | os.PathLike) -> RawMotion:
    """Read an SP7-lab X-Plane recording and map it to V (see the module docstring).

    Returns all rows, the first all-zero row included, on the file's own time
    base (X-Plane simulation time, s). Raises ``MotionInputError``.
    """
    table = read_table(path, XPLANE_SP7_COLUMNS)
    data, lines, repeat_note = _without_repeated_rows(path, table)
    table = dataclasses.replace(table, data=data, lines=lines)
    t = table.data[:, 0]
    # The mapping integrates the rates and the accelerations over the whole file, so one
    # absurd value would spoil every row: refuse it where it is.
    limits = np.array([XPLANE_MAX_ACCEL] * 3 + [XPLANE_MAX_RATE_DEG_S] * 3)
    bad = np.flatnonzero(np.any(np.abs(table.data[:, 1:]) > limits, axis=1))
    if bad.size:
        column = XPLANE_SP7_COLUMNS[1 + int(np.argmax(np.abs(table.data[bad[0], 1:]) > limits))]
        raise MotionInputError(path, int(table.lines[bad[0]]),
                               f"column {column!r} is beyond any vehicle's motion "
                               f"(|accel| <= {XPLANE_MAX_ACCEL:g} m/s^2, "
                               f"|rate| <= {XPLANE_MAX_RATE_DEG_S:g} deg/s)")
    with np.errstate(over="ignore", invalid="ignore"):
        values = xplane_sp7_to_vehicle(t, accel_ogl=table.data[:, 1:4],
                                       pqr_deg_s=table.data[:, 4:7])
    bad = np.flatnonzero(~np.all(np.isfinite(values), axis=1))
    if bad.size:
        raise MotionInputError(path, int(table.lines[bad[0]]),
                               "the values overflow when converted to SI units and the "
                               "vehicle frame")
    return RawMotion(t=t, values=values, source=os.fspath(path),
                     notes=(repeat_note,) if repeat_note else ())


XPLANE_MAX_ACCEL = 1000.0
"""Largest acceleration accepted in an X-Plane recording [m/s^2] (about 100 g)."""
XPLANE_MAX_RATE_DEG_S = 36000.0
"""Largest angular rate accepted in an X-Plane recording [deg/s] (100 turns per second)."""

def _recording_of(raw: RawMotion) -> Recording:
    return Recording(t=raw.t, acceleration=raw.values[:, :3], specific_force=True,
                     rates=raw.values[:, 3:], source=raw.source, notes=(
                         "the X-Plane acceleration rotated into the vehicle with the attitude "
                         "integrated from its rates (the heading fitted to the velocity), "
                         "gravity added", *raw.notes),
                     columns=XPLANE_SP7_COLUMNS)


READERS: dict[str, Callable[[str | os.PathLike, ReadOptions], Recording]] = {
    "native": lambda path, _options: read_native_recording(path),
    "xplane-sp7": lambda path, _options: _recording_of(read_xplane_sp7_csv(path)),
    "csv": read_mapped_csv,
    "phyphox": read_phyphox,
    "sensorlog": read_sensorlog,
    "sensor-logger": read_sensor_logger,
    "flightgear": read_flightgear,
    "xplane-data": read_xplane_data,
}
"""Format name -> reader (path, options) -> Recording."""

MIN_TIME_STEP_S = 1e-6
"""Shortest median time step a recording may have [s]: no motion sensor samples above 1 MHz,
and shorter steps lose their digits in a float time stamp."""

FORMATS = tuple(READERS)
"""The motion formats, in the order the help lists them."""


def read_recording(path: str | os.PathLike, fmt: str = "native",
                   options: ReadOptions | None = None) -> Recording:
    """Read a motion file in format ``fmt`` (one of ``READERS``) as recorded, in SI and V.

    Raises:
        ValueError: unknown ``fmt`` (the message lists the known ones).
        OptionError: reading options that cannot be used with this file.
        MotionInputError: the file cannot be used.
    """
    try:
        reader = READERS[fmt]
    except (KeyError, TypeError):
        raise ValueError(f"unknown motion format {fmt!r}; known formats: {', '.join(READERS)}") from None
    checked_size(path, MAX_INPUT_BYTES, MotionInputError, allow_directory=True)
    recording = from_first_sample(reader(path, options or ReadOptions()))
    step = float(np.median(np.diff(recording.t))) if len(recording.t) > 1 else math.inf
    if not step >= MIN_TIME_STEP_S:
        raise MotionInputError(path, None, f"the median time step is {step:.3g} s, a rate "
                               f"above {1 / MIN_TIME_STEP_S:g} Hz: the time column is probably "
                               "in other units (--units time=ms, us or iso)")
    return with_reading_summary(recording, fmt)


def read_motion(path: str | os.PathLike, fmt: str = "native",
                options: ReadOptions | None = None) -> RawMotion:
    """Read a motion file and convert it to the MCA's input (specific force and body angular
    velocity in V; see sp7_drake.motion.recording)."""
    recording = read_recording(path, fmt, options)
    try:
        return to_raw_motion(recording)
    except ValueError as e:  # the conversion overflowed, or Euler rates without attitude
        raise MotionInputError(path, None, f"cannot be converted to the MCA's input: {e}") from None
