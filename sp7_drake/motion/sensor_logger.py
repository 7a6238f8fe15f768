"""Sensor Logger exports (the cross-platform phone app): one CSV per sensor, in a zip or its
unpacked folder (``--format sensor-logger``).

Each sensor's file has ``time`` (epoch [ns]), ``seconds_elapsed`` [s] and its values on its own
time base; the phone's axes are phyphox's (x right of the screen, y its top, z out of it), so
``--mount`` works alike (default ``flat``). Read:

* the specific force: ``TotalAcceleration.csv`` (Android: the accelerometer with gravity,
  m/s^2), else ``Accelerometer.csv`` (without gravity) + ``Gravity.csv`` (both m/s^2), else
  ``Accelerometer.csv`` alone (kinematic acceleration: the attitude is then integrated,
  drift-bounded, and said);
* ``Gyroscope.csv``: body rates [rad/s] (the same convention on iOS and Android);
* ``metadata.csv``'s ``platform``: on iOS the app writes acceleration and gravity with the
  opposite sign (the inertial force; its "Standardise Units & Frames" setting, off by default,
  converts them to Android's convention), so an iOS export is negated, said in a note (a
  standardised iOS export then shows its gravity upside down in the mount warning).

Every sensor is interpolated onto the accelerometer's times over the span all cover.
"""

from __future__ import annotations

import csv
import dataclasses
import itertools
import os
import pathlib

import numpy as np

from sp7_drake.bounded_read import MAX_INPUT_BYTES, checked_size
from sp7_drake.input_errors import MotionInputError
from sp7_drake.motion.options import ReadOptions
from sp7_drake.motion.phone import PHONE_DEFAULT_MOUNT, mount_check, read_export
from sp7_drake.motion.recording import Recording, vehicle_recording
from sp7_drake.tables import header_cells, read_columns, repeated_rows

TIME = "seconds_elapsed"
AXES = ("x", "y", "z")
SENSORS = ("TotalAcceleration.csv", "Accelerometer.csv", "Gravity.csv", "Gyroscope.csv")


def read_sensor_logger(path: str | os.PathLike, options: ReadOptions) -> Recording:
    """Read a Sensor Logger export (zip or folder) into a Recording in V."""
    return read_export(path, lambda p, files, o: _read(p, {f.name: f for f in files}, o),
                       options)


def _sensor(file: pathlib.Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(t, values (K, 3), lines) of one sensor's CSV, rows written twice dropped."""
    table = read_columns(file, [TIME, *AXES])
    t = table.numbers[TIME]
    values = np.column_stack([table.numbers[a] for a in AXES])
    keep, _ = repeated_rows(file, t, values, table.lines)
    return t[keep], values[keep], table.lines[keep]


def _platform(files: dict) -> str:
    """metadata.csv's platform ("android", "ios"), lower case; "unknown" without one."""
    meta = files.get("metadata.csv")
    if meta is None:
        return "unknown"
    checked_size(meta, MAX_INPUT_BYTES, MotionInputError)
    try:
        with open(meta, newline="", encoding="utf-8-sig") as handle:
            rows = list(itertools.islice(csv.reader(handle), 2))
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        raise MotionInputError(meta, None, f"cannot be read: {e}") from None
    if len(rows) < 2 or "platform" not in [c.strip() for c in rows[0]]:
        return "unknown"
    column = [c.strip() for c in rows[0]].index("platform")
    return rows[1][column].strip().lower() if column < len(rows[1]) else "unknown"


def _read(path: pathlib.Path, files: dict, options: ReadOptions) -> Recording:
    missing = [name for name in ("Gyroscope.csv",) if name not in files]
    if not ({"TotalAcceleration.csv", "Accelerometer.csv"} & set(files)) or missing:
        raise MotionInputError(path, None, "not a Sensor Logger export with motion data: "
                               "expected Gyroscope.csv and TotalAcceleration.csv or "
                               "Accelerometer.csv (found: "
                               + (", ".join(sorted(files)) or "no CSV") + ")")
    for name in SENSORS:
        if name in files:
            header = set(header_cells(files[name])[0])
            absent = [c for c in (TIME, *AXES) if c not in header]
            if absent:
                raise MotionInputError(files[name], 1, "a Sensor Logger sensor file needs the "
                                       f"columns {TIME}, x, y, z: missing {', '.join(absent)}")
    platform = _platform(files)
    sign = -1.0 if platform == "ios" else 1.0
    notes = []
    if "TotalAcceleration.csv" in files:
        accel_name, specific = "TotalAcceleration.csv", True
    else:
        accel_name, specific = "Accelerometer.csv", "Gravity.csv" in files
    t, accel, lines = _sensor(files[accel_name])
    others = {"Gyroscope.csv": _sensor(files["Gyroscope.csv"])}
    if specific and accel_name == "Accelerometer.csv":
        others["Gravity.csv"] = _sensor(files["Gravity.csv"])
    start = max(o[0][0] for o in others.values())
    stop = min(o[0][-1] for o in others.values())
    inside = (t >= start) & (t <= stop)
    if inside.sum() < 2:
        raise MotionInputError(path, None, f"{accel_name} and "
                               + " and ".join(others) + " do not cover a common time span")
    t, accel, lines = t[inside], accel[inside], lines[inside]

    def on_accelerometer_times(name):
        ts, values, _ = others[name]
        return np.column_stack([np.interp(t, ts, values[:, j]) for j in range(3)])

    rates = on_accelerometer_times("Gyroscope.csv")
    took = [f"{TIME}, x, y, z of {accel_name}"]
    if "Gravity.csv" in others:
        accel = accel + on_accelerometer_times("Gravity.csv")
        took.append("Gravity.csv (added: the specific force)")
    took.append("Gyroscope.csv")
    accel = sign * accel
    if platform == "ios":
        notes.append("iOS export: acceleration and gravity negated (the app's default units "
                     "and frames write the inertial force)")
    notes.append("every sensor interpolated onto the times of " + accel_name)
    mounted = options if options.mount is not None else \
        dataclasses.replace(options, mount=PHONE_DEFAULT_MOUNT)
    if specific:
        notes += mount_check(np.mean(accel, axis=0), mounted.mount, "specific force")
    return vehicle_recording(path, t, lines, accel, specific, rates, None, mounted,
                             tuple(notes), columns=took)
