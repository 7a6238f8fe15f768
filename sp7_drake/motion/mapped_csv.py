"""Any delimited recording, read through a column mapping (``--columns``, ``--units``,
``--frame``, ``--rates``, ``--mount``; see ``sp7_drake.motion.options``) into a Recording."""

from __future__ import annotations

import datetime
import os

import numpy as np

from sp7_drake.input_errors import MotionInputError
from sp7_drake.motion.options import (ACCELERATION_UNITS, ANGLE_UNITS, RATE_UNITS, TIME_UNITS,
                                      ReadOptions, check_mapping)
from sp7_drake.motion.recording import Recording, vehicle_recording
from sp7_drake.tables import read_columns


def iso_seconds(path, cells: list[str], lines: np.ndarray) -> np.ndarray:
    """ISO 8601 timestamps -> seconds after the first (Raises MotionInputError at the line)."""
    stamps = []
    for cell, line in zip(cells, lines):
        try:
            stamps.append(datetime.datetime.fromisoformat(cell.replace("Z", "+00:00")))
        except ValueError:
            raise MotionInputError(path, int(line), f"not an ISO 8601 time: {cell!r}") from None
    try:
        return np.array([(s - stamps[0]).total_seconds() for s in stamps])
    except TypeError:
        raise MotionInputError(path, None, "the time column mixes timestamps with and "
                               "without a time zone") from None


def read_mapped_csv(path: str | os.PathLike, options: ReadOptions) -> Recording:
    """Read the mapped columns of a CSV (or ;, tab, | separated) file; others are ignored."""
    columns, units = options.columns, options.units
    check_mapping(columns, options.rates)
    iso = units.time == "iso"
    numeric = [c for k, c in columns.items() if not (k == "t" and iso)]
    table = read_columns(path, list(dict.fromkeys(numeric)), [columns["t"]] if iso else [])
    n = table.numbers
    t = iso_seconds(path, table.text[columns["t"]], table.lines) if iso else \
        n[columns["t"]] * TIME_UNITS[units.time]
    specific_force = "fx" in columns
    keys = ("fx", "fy", "fz") if specific_force else ("ax", "ay", "az")
    accel = np.column_stack([n[columns[k]] for k in keys]) * ACCELERATION_UNITS[units.acceleration]
    rates = np.column_stack([n[columns[k]] for k in ("wx", "wy", "wz")]) * RATE_UNITS[units.rate]
    attitude = None
    if "roll" in columns and "pitch" in columns:
        yaw = n[columns["yaw"]] if "yaw" in columns else np.zeros_like(t)
        attitude = np.column_stack([n[columns["roll"]], n[columns["pitch"]], yaw]) \
            * ANGLE_UNITS[units.angle]
    return vehicle_recording(path, t, table.lines, accel, specific_force, rates, attitude,
                             options, columns=tuple(f"{k}={c}" for k, c in columns.items()))
