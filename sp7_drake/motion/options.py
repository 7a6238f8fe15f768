"""How to read a recording that is not in the native format: which column is which quantity,
its units, its axes, and how the device sits in the vehicle.

On the command line (``sp7 mca`` and ``sp7 simulate``)::

    --columns t=Time,fx=Acceleration_X,fy=Acceleration_Y,fz=Acceleration_Z,wx=Gyro_X,...
    --columns mapping.yaml          (the same as a file; see ColumnMapFile)
    --units time=ms,acceleration=g,rate=deg/s,angle=deg
    --frame flu|frd                 x forward, y left, z up | x forward, y right, z down
    --rates body|euler              body angular velocity | rates of roll, pitch, yaw
    --mount flat|upright|R,P,Y|auto the device's axes in the vehicle (phones: x right, y top
                                    of the screen, z out of the screen; auto: fitted from the
                                    still start and the first sustained acceleration)

Quantities (the left-hand names): ``t``; ``fx, fy, fz`` specific force (what an accelerometer
reads, gravity included) or ``ax, ay, az`` kinematic acceleration (gravity removed); ``wx,
wy, wz`` angular rates; optionally ``roll, pitch, yaw`` attitude. Columns not named are
ignored.
"""

from __future__ import annotations

import dataclasses
import math
import pathlib

import numpy as np

from sp7_drake.frames import rpy_matrices
from sp7_drake.motion.mapping_file import Units
from sp7_drake.units import DEG, FOOT, STANDARD_GRAVITY

TIME_UNITS = {"s": 1.0, "ms": 1e-3, "us": 1e-6, "iso": None}
"""Time unit -> seconds per unit (``iso``: ISO 8601 timestamps, taken relative to the first)."""
ACCELERATION_UNITS = {"m/s^2": 1.0, "g": STANDARD_GRAVITY, "ft/s^2": FOOT}
RATE_UNITS = {"rad/s": 1.0, "deg/s": DEG}
ANGLE_UNITS = {"rad": 1.0, "deg": DEG}
UNIT_TABLES = {"time": TIME_UNITS, "acceleration": ACCELERATION_UNITS, "rate": RATE_UNITS,
               "angle": ANGLE_UNITS}
FRAMES = ("flu", "frd")
RATE_KINDS = ("body", "euler")

QUANTITIES = ("t", "fx", "fy", "fz", "ax", "ay", "az", "wx", "wy", "wz", "roll", "pitch", "yaw")

MOUNTS = {
    # columns: the device's x, y, z axes expressed in V
    "none": np.eye(3),
    "flat": np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]),
    "upright": np.array([[0.0, 0.0, -1.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]),
}
"""Named device mounts, R_VD (v_V = R_VD v_D). ``flat``: lying screen up, the top of the
screen towards the front; ``upright``: portrait in a dashboard holder, the screen facing the
occupant, its top up."""


class OptionError(ValueError):
    """A reading option that cannot be used (the message names the option)."""


@dataclasses.dataclass(frozen=True)
class ReadOptions:
    """Everything a reader may need beyond the file (defaults: the file speaks SI in V)."""

    columns: dict[str, str] = dataclasses.field(default_factory=dict)
    units: Units = dataclasses.field(default_factory=Units)
    frame: str = "flu"
    rates: str = "body"
    mount: str | None = None      # None: the format's own default
    protocol: pathlib.Path | None = None   # FlightGear protocol XML (None: the shipped one)
    gyro_bias: str | None = None  # "auto": remove the bias seen at standstill


def parse_columns(text: str) -> dict[str, str]:
    """``"t=Time,fx=Acc X"`` -> {"t": "Time", "fx": "Acc X"} (quantity names checked)."""
    mapping: dict[str, str] = {}
    for item in filter(None, (part.strip() for part in text.split(","))):
        key, sep, column = item.partition("=")
        key, column = key.strip(), column.strip()
        if not sep or not column:
            raise OptionError(f"--columns: {item!r} is not QUANTITY=COLUMN")
        if key not in QUANTITIES:
            raise OptionError(f"--columns: unknown quantity {key!r} (known: "
                              f"{', '.join(QUANTITIES)})")
        if key in mapping:
            raise OptionError(f"--columns: {key!r} is given twice")
        mapping[key] = column
    return mapping


def parse_units(text: str, base: Units | None = None) -> Units:
    """``"time=ms,acceleration=g"`` -> base (default: SI) with those units replaced (short
    keys t, accel, acc, rates, attitude accepted)."""
    aliases = {"t": "time", "accel": "acceleration", "acc": "acceleration", "rates": "rate",
               "attitude": "angle"}
    values = {}
    for item in filter(None, (part.strip() for part in text.split(","))):
        key, sep, unit = item.partition("=")
        key = aliases.get(key.strip(), key.strip())
        unit = unit.strip()
        if not sep or key not in UNIT_TABLES:
            raise OptionError(f"--units: {item!r} is not KIND=UNIT with KIND one of "
                              f"{', '.join(UNIT_TABLES)}")
        if unit not in UNIT_TABLES[key]:
            raise OptionError(f"--units: {key} unit {unit!r} is not one of "
                              f"{', '.join(UNIT_TABLES[key])}")
        values[key] = unit
    return dataclasses.replace(base or Units(), **values)


AUTO_MOUNT = "auto"
"""--mount auto: fitted from the data (sp7_drake.motion.mount_fit)."""


def check_mount(mount: str) -> None:
    """Refuse a --mount that is not auto, a named mount or R,P,Y."""
    if mount != AUTO_MOUNT:
        mount_rotation(mount)


def mount_rotation(mount: str) -> np.ndarray:
    """R_VD of a named mount or of "R,P,Y" [deg] (Drake RollPitchYaw of the device in V)."""
    if mount in MOUNTS:
        return MOUNTS[mount]
    parts = mount.split(",")
    try:
        rpy = [float(p) for p in parts]
    except ValueError:
        rpy = []
    if len(rpy) != 3 or not all(math.isfinite(v) and abs(v) <= 360.0 for v in rpy):
        raise OptionError(f"--mount: {mount!r} is not auto, one of {', '.join(MOUNTS)}, nor "
                          "ROLL,PITCH,YAW in degrees (each within +-360)")
    return rpy_matrices(np.radians([rpy]))[0]


def check_mapping(columns: dict[str, str], rates: str) -> None:
    """Refuse a column mapping the MCA cannot use, naming what is missing or mixed."""
    if "t" not in columns:
        raise OptionError("--columns: the time column t=... is missing")
    used: dict[str, str] = {}
    for quantity, column in columns.items():
        if column in used:
            raise OptionError(f"--columns: file column {column!r} is given for both "
                              f"{used[column]} and {quantity}")
        used[column] = quantity
    force = [k for k in ("fx", "fy", "fz") if k in columns]
    accel = [k for k in ("ax", "ay", "az") if k in columns]
    if force and accel:
        raise OptionError("--columns: give either fx,fy,fz (specific force) or ax,ay,az "
                          "(acceleration without gravity), not both")
    given = force or accel
    if len(given) != 3:
        raise OptionError("--columns: all three of fx,fy,fz (specific force) or ax,ay,az "
                          "(acceleration without gravity) are needed")
    if not all(k in columns for k in ("wx", "wy", "wz")):
        raise OptionError("--columns: the angular rates wx,wy,wz are needed")
    attitude = [k for k in ("roll", "pitch", "yaw") if k in columns]
    if rates == "euler" and not {"roll", "pitch"} <= set(attitude):
        raise OptionError("--rates euler: Euler-angle rates need the attitude columns "
                          "roll=...,pitch=... (and yaw=... if the file has it)")


def frd_to_flu_vectors(v: np.ndarray) -> np.ndarray:
    """(K, 3) vectors in x forward, y right, z down -> x forward, y left, z up."""
    return v * np.array([1.0, -1.0, -1.0])


def frd_to_flu_angles(rpy: np.ndarray) -> np.ndarray:
    """Aerospace roll, pitch, heading (z down, nose up and clockwise positive) -> Drake
    RollPitchYaw of V in a z-up world: (roll, -pitch, -heading). Also for their rates."""
    return rpy * np.array([1.0, -1.0, -1.0])
