"""A recording as its sensors gave it, in SI units and the vehicle frame V, and its conversion
to the MCA's input (specific force and body angular velocity in V).

Every reader ends in a ``Recording``: times [s], one of specific force ``f`` (what an
accelerometer reads: (0, 0, +9.80665) m/s^2 at rest on level ground) or kinematic acceleration
``a`` (gravity removed), angular rates that are either body rates (wx, wy, wz) or the rates of
the attitude's Euler angles, and, when the file has them, the attitude angles. Frames, units
and signs of the source are converted by the reader; from here on everything is V (x forward,
y left, z up) and Drake's RollPitchYaw R_WV = Rz(yaw) Ry(pitch) Rx(roll) of V in a z-up world.

``to_raw_motion`` turns it into the MCA's input:
* Euler-angle rates -> body rates with the attitude (``body_rates_from_rpy_rates``).
* Specific force is passed on as it is (the MCA works on it, as the thesis's does).
* Kinematic acceleration -> specific force: ``f_V = a_V - R_WV^T (0, 0, -g)``. The attitude
  is the file's when it has one; otherwise it is integrated from the body rates with its tilt
  pulled to level (``level_referenced_attitude``, time constant 20 s: a gyroscope bias b
  tilts it by at most b * 20 s, said in a warning; a kinematic acceleration tells no tilt,
  so a recording on long slopes should carry its attitude or be given as specific force).
  The heading does not matter.
"""

from __future__ import annotations

import dataclasses
import math
import os

import numpy as np

from sp7_drake.frames import rpy_matrices
from sp7_drake.input_errors import MotionInputError
from sp7_drake.motion.attitude import integrate_body_rates, level_referenced_attitude
from sp7_drake.motion.options import (AUTO_MOUNT, OptionError, ReadOptions, frd_to_flu_angles,
                                      frd_to_flu_vectors, mount_rotation)
from sp7_drake.motion.signal import RawMotion
from sp7_drake.tables import repeated_rows
from sp7_drake.units import STANDARD_GRAVITY

MAX_ACCELERATION = 1000.0
"""Largest acceleration or specific force a recording may hold [m/s^2] (about 100 g)."""
MAX_RATE = 628.0
"""Largest angular rate a recording may hold [rad/s] (100 turns per second)."""
MAX_ANGLE = 1e3
"""Largest attitude angle a recording may hold [rad] (unwrapped headings of many turns)."""
EPOCH_START_S = 1e8
"""A first time stamp above this [s] (3 years) is epoch time: times are taken from the first."""

INITIAL_TILT_WINDOW_S = 0.5
"""Length of the start of a recording whose mean specific force gives its initial tilt [s]."""


@dataclasses.dataclass(frozen=True, eq=False)
class Recording:
    """A vehicle-motion recording in SI units and the vehicle frame V.

    Attributes:
        t: (K,) time [s], strictly increasing.
        acceleration: (K, 3) [m/s^2] in V: specific force if ``specific_force``, else
            kinematic acceleration (gravity not included).
        specific_force: which of the two ``acceleration`` is.
        rates: (K, 3) [rad/s]: body angular velocity in V (``euler_rates`` False), or the
            rates of (roll, pitch, yaw) (``euler_rates`` True).
        euler_rates: which of the two ``rates`` is.
        attitude: (K, 3) roll, pitch, yaw [rad] (Drake RollPitchYaw of V), or None.
        source: the file, for messages.
        notes: what the reader assumed or converted, in words (shown to the user once).
        columns: the file's columns (or fields) the reader took, in words.
    """

    t: np.ndarray
    acceleration: np.ndarray
    specific_force: bool
    rates: np.ndarray
    euler_rates: bool = False
    attitude: np.ndarray | None = None
    source: str = ""
    notes: tuple[str, ...] = ()
    columns: tuple[str, ...] = ()


def from_first_sample(rec: Recording) -> Recording:
    """rec with its times counted from its first sample when they look like epoch time
    (t[0] > EPOCH_START_S), said in its notes; else rec itself. Epoch seconds keep only
    microseconds in a float and are unreadable in an output table."""
    if not rec.t[0] > EPOCH_START_S:
        return rec
    return dataclasses.replace(rec, t=rec.t - rec.t[0], notes=(*rec.notes, (
        f"the time column starts at {rec.t[0]:.6f} s, epoch time: times are counted from "
        "the first sample")))


def body_rates_from_rpy_rates(rpy: np.ndarray, rpy_dot: np.ndarray) -> np.ndarray:
    """Angular velocity in the rotated frame [rad/s] from the rates of Drake's RollPitchYaw
    angles, (K, 3) each (Drake's RollPitchYaw.CalcAngularVelocityInChildFromRpyDt)."""
    cr, sr = np.cos(rpy[:, 0]), np.sin(rpy[:, 0])
    cp, sp = np.cos(rpy[:, 1]), np.sin(rpy[:, 1])
    r_dot, p_dot, y_dot = rpy_dot[:, 0], rpy_dot[:, 1], rpy_dot[:, 2]
    return np.stack([r_dot - sp * y_dot,
                     cr * p_dot + sr * cp * y_dot,
                     -sr * p_dot + cr * cp * y_dot], axis=-1)


def tilt_from_specific_force(f: np.ndarray) -> tuple[float, float]:
    """Roll and pitch [rad] of a vehicle at rest whose accelerometer reads f (3,) in V."""
    roll = float(np.arctan2(f[1], f[2]))
    pitch = float(np.arctan2(-f[0], np.hypot(f[1], f[2])))
    return roll, pitch


def gravity_in_body(rotations: np.ndarray) -> np.ndarray:
    """R_WV^T (0, 0, -g) for (K, 3, 3) rotations: gravity in V [m/s^2], (K, 3)."""
    return -STANDARD_GRAVITY * rotations[:, 2, :]


def attitude_rotations(rec: Recording, body_rates: np.ndarray) -> np.ndarray:
    """(K, 3, 3) R_WV: from the file's attitude; for a specific force (plots and checks
    only: the MCA takes it as it is) integrated from the body rates starting at the tilt of
    its first INITIAL_TILT_WINDOW_S; for a kinematic acceleration, which tells no tilt,
    from the rates with the tilt pulled to level (level_referenced_attitude: a gyroscope
    bias cannot drift it by more than bias * 20 s)."""
    if rec.attitude is not None:
        return rpy_matrices(rec.attitude)
    if not rec.specific_force:
        return level_referenced_attitude(rec.t, body_rates)
    start = rec.t <= rec.t[0] + INITIAL_TILT_WINDOW_S
    roll, pitch = tilt_from_specific_force(np.mean(rec.acceleration[start], axis=0))
    initial = rpy_matrices(np.array([[roll, pitch, 0.0]]))[0]
    return initial @ integrate_body_rates(rec.t, body_rates)


def specific_force_of(t: np.ndarray, acceleration: np.ndarray, rates: np.ndarray) -> np.ndarray:
    """(K, 3) specific force in V [m/s^2] of a kinematic acceleration (K, 3) in V, with the
    attitude integrated exactly from the body rates (K, 3) [rad/s] from a level start: for
    synthetic motion, whose rates have no bias (a recording goes through to_raw_motion)."""
    rotations = integrate_body_rates(np.asarray(t, dtype=float), np.asarray(rates, dtype=float))
    return np.asarray(acceleration, dtype=float) - gravity_in_body(rotations)


def check_bounds(path, lines: np.ndarray, accel: np.ndarray, rates: np.ndarray,
                 attitude: np.ndarray | None) -> None:
    """Refuse, at its line, an acceleration beyond MAX_ACCELERATION, a rate beyond MAX_RATE
    or an attitude angle beyond MAX_ANGLE (all in SI, after the units' conversion)."""
    checks = [(accel, MAX_ACCELERATION, "an acceleration", "m/s^2"),
              (rates, MAX_RATE, "an angular rate", "rad/s")]
    if attitude is not None:
        checks.append((attitude, MAX_ANGLE, "an attitude angle", "rad"))
    for values, limit, what, unit in checks:
        with np.errstate(invalid="ignore"):
            bad = ~np.all(np.abs(values) <= limit, axis=1)
        if bad.any():
            k = int(np.argmax(bad))
            raise MotionInputError(path, int(lines[k]), f"{what} of {np.max(np.abs(values[k])):.6g}"
                                   f" {unit} is beyond any vehicle's motion (at most {limit:g} "
                                   f"{unit}; check the units)")


def vehicle_recording(path, t: np.ndarray, lines: np.ndarray, accel: np.ndarray,
                      specific_force: bool, rates: np.ndarray, attitude: np.ndarray | None,
                      options: ReadOptions, notes: tuple[str, ...] = (),
                      columns: tuple[str, ...] = ()) -> Recording:
    """The Recording of a reader's columns: frame, mount and Euler-rate handling common to
    every reader that is not native: inputs in the
    file's units already converted to SI, in the file's frame. Refuses (at its line) a time
    that does not increase and a value beyond any vehicle's motion."""
    values = [accel, rates] + ([attitude] if attitude is not None else [])
    keep, note = repeated_rows(path, t, np.hstack(values), lines)
    if note is not None:
        t, lines, accel, rates = t[keep], lines[keep], accel[keep], rates[keep]
        attitude = attitude[keep] if attitude is not None else None
        notes = (*notes, note)
    if len(t) < 2:
        raise MotionInputError(path, None, f"needs at least 2 samples, found {len(t)}")
    check_bounds(path, lines, accel, rates, attitude)
    rates, bias_note = _gyro_bias(t, accel, rates, specific_force, options.gyro_bias == "auto")
    if bias_note:
        notes = (*notes, bias_note)
    euler = options.rates == "euler"
    if options.frame == "frd":
        accel = frd_to_flu_vectors(accel)
        rates = frd_to_flu_angles(rates) if euler else frd_to_flu_vectors(rates)
        attitude = frd_to_flu_angles(attitude) if attitude is not None else None
    if options.mount not in (None, "none"):
        if euler or attitude is not None:
            raise OptionError("--mount rotates a device's body vectors; the attitude columns "
                              "(and --rates euler) describe the vehicle: drop one or the other")
        if options.mount == AUTO_MOUNT:
            r_vd, note = _auto_mount(path, t, accel, specific_force)
            notes = (*notes, note)
        else:
            r_vd = mount_rotation(options.mount)
        accel, rates = accel @ r_vd.T, rates @ r_vd.T
    return Recording(t=t, acceleration=accel, specific_force=specific_force, rates=rates,
                     euler_rates=euler, attitude=attitude, source=os.fspath(path), notes=notes,
                     columns=tuple(columns))


def _gyro_bias(t, accel, rates, specific_force: bool, remove: bool):
    """(rates, note or None): the gyroscope's bias at standstill pointed out, or removed."""
    from sp7_drake.motion.gyro_bias import WARN_BIAS, gyro_bias

    bias, seconds = gyro_bias(t, accel, rates, specific_force)
    if bias is None:
        return rates, ("--gyro-bias auto: less than 2 s standing still, no bias removed"
                       if remove else None)
    text = ", ".join(f"{math.degrees(b):+.2f}" for b in bias)
    if remove:
        return rates - bias, (f"gyroscope bias ({text}) deg/s, seen over {seconds:.0f} s "
                              "standing still, removed")
    if np.any(np.abs(bias) > WARN_BIAS):
        return rates, (f"warning: the gyroscope reads ({text}) deg/s (the file's axes) over "
                       f"{seconds:.0f} s "
                       "standing still: a bias, cued as rotation (--gyro-bias auto removes it)")
    return rates, None


def _auto_mount(path, t, accel, specific_force) -> tuple[np.ndarray, str]:
    """--mount auto: R_VD fitted to the device's specific force (sp7_drake.motion.mount_fit)
    and the note that says what was found."""
    from sp7_drake.motion.mount_fit import STILL_S, fit_mount

    if not specific_force:
        raise OptionError("--mount auto fits the tilt to gravity, and this file's acceleration "
                          "has none (acceleration without g): give --mount")
    try:
        fit = fit_mount(t, accel)
    except ValueError as e:
        raise MotionInputError(path, None, str(e)) from None
    heading = (f"the heading from the acceleration at {fit.heading_from_s:.1f} s"
               if fit.heading_from_s is not None else
               "no sustained acceleration for the heading: the device's own kept")
    return fit.r_vd, (f"--mount auto found --mount {fit.option()} (the tilt from the first "
                      f"{STILL_S:g} s, {heading})")


def body_rates_of(rec: Recording) -> np.ndarray:
    """(K, 3) body angular velocity in V [rad/s] (Euler-angle rates converted with the
    attitude)."""
    if not rec.euler_rates:
        return rec.rates
    if rec.attitude is None:
        raise ValueError("Euler-angle rates need the attitude columns roll, pitch, yaw")
    return body_rates_from_rpy_rates(rec.attitude, rec.rates)


def to_raw_motion(rec: Recording) -> RawMotion:
    """The MCA's input: specific force and body angular velocity in V."""
    rates = body_rates_of(rec)
    force = rec.acceleration
    if not rec.specific_force:
        force = force - gravity_in_body(attitude_rotations(rec, rates))
    return RawMotion(t=rec.t, values=np.hstack([force, rates]), source=rec.source)


def to_kinematic_motion(rec: Recording) -> RawMotion:
    """The vehicle's kinematic acceleration (gravity not included) and body angular velocity
    in V (columns KINEMATIC_COLUMNS), with the attitude of ``attitude_rotations``: what the
    vehicle did, for checks and plots; the MCA takes ``to_raw_motion``."""
    rates = body_rates_of(rec)
    accel = rec.acceleration
    if rec.specific_force:
        accel = accel + gravity_in_body(attitude_rotations(rec, rates))
    return RawMotion(t=rec.t, values=np.hstack([accel, rates]), source=rec.source)


def with_reading_summary(rec: Recording, fmt: str) -> Recording:
    """rec with one first note that says what was read (the columns, specific force or
    kinematic acceleration, the attitude's source, body or Euler rates), and, when the
    attitude has to be integrated from the rates alone, a warning with its drift bound."""
    from sp7_drake.motion.attitude import LEVEL_TIME_CONSTANT_S, tilt_drift_bound
    from sp7_drake.motion.gyro_bias import gyro_bias

    if rec.specific_force:
        force = "specific force as recorded (no attitude needed)"
    elif rec.attitude is not None:
        force = "acceleration without gravity, gravity added with the file's attitude"
    else:
        force = ("acceleration without gravity, gravity added with an attitude integrated "
                 f"from the rates (its tilt pulled to level, {LEVEL_TIME_CONSTANT_S:g} s)")
    rates = ("Euler-angle rates, converted with the file's attitude" if rec.euler_rates
             else "body rates")
    taken = ", ".join(rec.columns) if rec.columns else "its columns"
    notes = [f"read ({fmt}, {rec.t.size} rows): {taken}; {force}; {rates}"]
    if not rec.specific_force and rec.attitude is None:
        bias, _ = gyro_bias(rec.t, rec.acceleration, body_rates_of(rec), False)
        seen = "" if bias is None else (
            f"; the rate read standing still, {math.degrees(float(np.max(np.abs(bias)))):.2f} "
            f"deg/s, bounds it to {math.degrees(tilt_drift_bound(float(np.max(np.abs(bias))))):.1f}"
            " deg")
        notes.append(
            "warning: the file has no gravity and no attitude, so the tilt is integrated from "
            f"the gyroscope and pulled to level with a {LEVEL_TIME_CONSTANT_S:g} s time "
            f"constant: a gyroscope bias of b deg/s tilts the cue by up to "
            f"{LEVEL_TIME_CONSTANT_S:g} b deg (0.1 deg/s: "
            f"{math.degrees(tilt_drift_bound(math.radians(0.1))):.0f} deg) and slopes held "
            f"longer than {LEVEL_TIME_CONSTANT_S:g} s read as level{seen}; map the specific "
            "force (with g) or the attitude if the file has them")
    return dataclasses.replace(rec, notes=(*notes, *rec.notes))
