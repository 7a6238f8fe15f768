"""X-Plane's own "Data Output" file (Settings > Data Output > "Disk (data.txt file)").

The file: an optional blank first line, then a header of ``|``-separated tokens padded with
spaces and underscores (``_real,_time | Gload,norml | ____P,deg/s | ...``), then one row per
sample (numbers padded the same way, each line ending in ``|``). Only these data sets are
read, the rest of the columns are ignored:

* time: ``_real,_time`` (real time elapsed [s]; else ``_totl,_time``, ``missn,_time``);
* data set 4 "Mach, VVI, g-load": ``Gload,norml``, ``Gload,axial``, ``Gload,_side`` [g];
* data set 16 "Angular velocities": ``____P``, ``____Q``, ``____R`` body rates, in the unit
  of their token (``rad/s`` before X-Plane 12, ``deg/s`` since), aircraft axes (x forward,
  y right, z down);
* data set 17 "Pitch, roll, & headings" (optional): ``pitch,__deg``, ``_roll,__deg``,
  ``hding,_true`` [deg].

Specific force in V from the g-loads: ``f = g * (-axial, side, normal)``. The normal load is
+1 at rest (X-Plane: "total g-forces on the plane as a multiple, downward" as the pilot feels
them, i.e. the seat pushing up). X-Plane does not document the signs of the axial and side
loads and public sources disagree; this reader follows the plugin authors' notes ("along the
plane, forward - negative", "sideways, right - negative"), so a thrusting aircraft reads a
negative axial load and a right-hand side force a negative side load. A check: on a take-off
roll, fx (reference.csv's input, input_vs_reference.png) must be positive; if it is negative,
your X-Plane version counts the other way (tell us).
"""

from __future__ import annotations

import dataclasses
import os

import numpy as np

from sp7_drake.input_errors import MotionInputError
from sp7_drake.motion.options import RATE_UNITS, ReadOptions
from sp7_drake.motion.recording import Recording, vehicle_recording
from sp7_drake.tables import header_cells, read_columns
from sp7_drake.units import DEG, STANDARD_GRAVITY

TIME_TOKENS = ("real,time", "totl,time", "missn,time")
LOAD_TOKENS = ("Gload,axial", "Gload,side", "Gload,norml")
RATE_AXES = ("P", "Q", "R")
ATTITUDE_TOKENS = ("roll,deg", "pitch,deg", "hding,true")


def normalise(token: str) -> str:
    """``'  ____P,deg/s '`` -> ``'P,deg/s'``: X-Plane's padding removed."""
    return ",".join(part.strip().strip("_").strip() for part in token.split(","))


def read_xplane_data(path: str | os.PathLike, options: ReadOptions) -> Recording:
    """Read an X-Plane Data.txt into a Recording in V (see the module docstring)."""
    tokens, header_line = header_cells(path, delimiter="|")
    if tokens and tokens[-1] == "":
        tokens = tokens[:-1]
    names = [normalise(t) for t in tokens]

    def find(token: str) -> str | None:
        return tokens[names.index(token)] if token in names else None

    time = next((find(t) for t in TIME_TOKENS if find(t)), None)
    loads = [find(t) for t in LOAD_TOKENS]
    rates = {}
    for axis in RATE_AXES:
        for unit in RATE_UNITS:
            if find(f"{axis},{unit}"):
                rates[axis] = (find(f"{axis},{unit}"), RATE_UNITS[unit])
    missing = ([] if time else ["_real,_time"]) + \
        [t for t, found in zip(LOAD_TOKENS, loads) if not found] + \
        [f"____{a},deg/s" for a in RATE_AXES if a not in rates]
    if missing:
        raise MotionInputError(path, header_line, "not an X-Plane Data Output file with the "
                               "data sets 4 (g-loads) and 16 (angular velocities): missing "
                               + ", ".join(missing))
    attitude = [find(t) for t in ATTITUDE_TOKENS]
    use_attitude = all(attitude)
    numeric = [time, *loads, *(rates[a][0] for a in RATE_AXES),
               *(attitude if use_attitude else ())]
    table = read_columns(path, numeric, names=tokens, delimiter="|")
    n = table.numbers
    axial, side, normal = (n[c] for c in loads)
    force_frd = STANDARD_GRAVITY * np.column_stack([-axial, -side, -normal])
    pqr = np.column_stack([n[rates[a][0]] * rates[a][1] for a in RATE_AXES])
    rpy = np.column_stack([n[c] for c in attitude]) * DEG if use_attitude else None
    frd = dataclasses.replace(options, frame="frd", rates="body", mount=None)
    return vehicle_recording(path, n[time], table.lines, force_frd, True, pqr, rpy, frd,
                             columns=[normalise(c) for c in numeric],
                             notes=
                             ("X-Plane Data Output: g-loads as specific force "
                              "(axial forward-negative, side right-negative)",))
