"""Phone IMU recordings: phyphox exports and SensorLog (iOS Core Motion) CSV files.

Both give the phone's axes D (x to the right of the screen, y to its top, z out of the
screen); ``--mount`` says how the phone sits in the vehicle (default ``flat``: lying screen
up, the top of the screen towards the front; ``upright``: portrait in a dashboard holder,
screen facing the occupant; or ROLL,PITCH,YAW in degrees). See sp7_drake.motion.options.

phyphox (``--format phyphox``): a CSV, or the zip (or its unpacked folder) of one export, with
``"Time (s)"`` and either ``"Linear Acceleration x (m/s^2)"`` ... (the "Acceleration without
g" experiment: kinematic acceleration) or ``"Acceleration x (m/s^2)"`` ... ("Acceleration with
g": specific force, +9.81 m/s^2 on z lying flat), and ``"Gyroscope x (rad/s)"`` ... (or
``(deg/s)``, as its settings choose; another unit is refused, naming the column) in the
same or another file of the export (an experiment that records both writes one CSV per
sensor, each on its own time base: the gyroscope is interpolated onto the accelerometer's
times over the span both cover). phyphox's iOS app converts Core Motion to these Android signs,
so both platforms read alike. Its comma, tab and semicolon CSVs are read, decimal commas too.

SensorLog (``--format sensorlog``): one CSV row per sample with Core Motion's columns. Used:
``motionTimestamp_sinceReboot(s)``, ``motionUserAccelerationX(G)`` ... and
``motionRotationRateX(rad/s)`` ... (sensor fusion: gravity removed, bias-corrected rates);
without them ``accelerometerTimestamp_sinceReboot(s)``, ``accelerometerAccelerationX(G)``
... and ``gyroRotationX(rad/s)`` ... (raw). Core Motion's signs are the opposite of the
physical ones: the raw accelerometer reads (0, 0, -1) g lying flat face up (it is -f/g), and
``userAcceleration`` is -a/g (the total acceleration is gravity + userAcceleration, with
gravity pointing down): so f_D = -g * accelerometerAcceleration and a_D = -g *
motionUserAcceleration. ``motionGravityX(G)`` ..., when present, checks the mount and gives
the specific force, f_D = -g * (motionGravity + motionUserAcceleration): Core Motion's own
attitude estimate, so nothing is integrated from the gyroscope (whose bias would drift it).
"""

from __future__ import annotations

import dataclasses
import math
import os
import pathlib
import tempfile
import zipfile
import zlib

import numpy as np

from sp7_drake.bounded_read import MAX_INPUT_BYTES, checked_size
from sp7_drake.input_errors import MotionInputError
from sp7_drake.motion.options import AUTO_MOUNT, ReadOptions, mount_rotation
from sp7_drake.motion.recording import Recording, vehicle_recording
from sp7_drake.tables import header_cells, read_columns, repeated_rows
from sp7_drake.units import STANDARD_GRAVITY

PHONE_DEFAULT_MOUNT = "flat"
MOUNT_TOLERANCE_DEG = 25.0
"""Largest angle between the mounted gravity and the vehicle's down [deg] before a warning."""

PHYPHOX_TIME = "Time (s)"
PHYPHOX_LINEAR = tuple(f"Linear Acceleration {a} (m/s^2)" for a in "xyz")
PHYPHOX_WITH_G = tuple(f"Acceleration {a} (m/s^2)" for a in "xyz")
PHYPHOX_GYRO_UNITS = {"rad/s": 1.0, "deg/s": math.pi / 180.0}
"""phyphox writes the gyroscope in the unit its settings chose: the header says which."""
PHYPHOX_GYRO = {unit: tuple(f"Gyroscope {a} ({unit})" for a in "xyz")
                for unit in PHYPHOX_GYRO_UNITS}

SENSORLOG_MOTION_TIME = "motionTimestamp_sinceReboot(s)"
SENSORLOG_USER_ACCEL = tuple(f"motionUserAcceleration{a}(G)" for a in "XYZ")
SENSORLOG_MOTION_RATE = tuple(f"motionRotationRate{a}(rad/s)" for a in "XYZ")
SENSORLOG_GRAVITY = tuple(f"motionGravity{a}(G)" for a in "XYZ")
SENSORLOG_RAW_TIME = "accelerometerTimestamp_sinceReboot(s)"
SENSORLOG_RAW_ACCEL = tuple(f"accelerometerAcceleration{a}(G)" for a in "XYZ")
SENSORLOG_RAW_GYRO = tuple(f"gyroRotation{a}(rad/s)" for a in "XYZ")


def _header(path: pathlib.Path) -> list[str]:
    return header_cells(path)[0]


def _unpack(path: pathlib.Path, archive: zipfile.ZipFile, member: zipfile.ZipInfo,
            target: pathlib.Path) -> None:
    """Copy one member to target, refused once it unpacks to more bytes than it declares
    (a forged header) or than MAX_INPUT_BYTES."""
    limit = min(member.file_size, MAX_INPUT_BYTES)
    written = 0
    with archive.open(member) as source, open(target, "wb") as sink:
        while chunk := source.read(1 << 20):
            written += len(chunk)
            if written > limit:
                raise MotionInputError(f"{path}:{member.filename}", None, "unpacks to more "
                                       f"than the {limit:,} bytes it declares")
            sink.write(chunk)


def export_files(path: pathlib.Path, folder: pathlib.Path) -> list[pathlib.Path]:
    """The CSV files of a phyphox export: the file itself, a folder's, or a zip's (extracted
    into folder)."""
    checked_size(path, MAX_INPUT_BYTES, MotionInputError, allow_directory=True)
    if path.is_dir():
        return sorted(p for p in path.rglob("*.csv") if "meta" not in p.parts)
    if zipfile.is_zipfile(path):
        try:
            with zipfile.ZipFile(path) as z:
                members = [m for m in z.infolist() if m.filename.endswith(".csv") and
                           not m.filename.startswith("meta/")]
                names = [m.filename for m in members]
                declared = sum(m.file_size for m in members)
                if declared > MAX_INPUT_BYTES:
                    raise MotionInputError(path, None, f"its CSV members unpack to {declared:,} "
                                           f"bytes: more than the {MAX_INPUT_BYTES:,} bytes an "
                                           "input is read up to")
                for member in members:
                    _unpack(path, z, member, folder / pathlib.Path(member.filename).name)
        except (zipfile.BadZipFile, zlib.error, RuntimeError, NotImplementedError, EOFError,
                OSError, ValueError) as e:  # ValueError: e.g. a member name not UTF-8
            raise MotionInputError(path, None, f"cannot unpack the zip: {e}") from None
        return sorted(folder / pathlib.Path(n).name for n in names)
    if not path.exists():
        raise MotionInputError(path, None, "file not found")
    return [path]


def _phyphox_columns(path: pathlib.Path, files: list[pathlib.Path]):
    """(accelerometer (file, columns, specific force?), gyroscope (file, columns, scale) or
    None). The raw accelerometer (with g) is preferred to the linear acceleration when the
    export has both: it is the specific force itself, nothing to integrate."""
    with_g = linear = gyro = None
    for file in files:
        header = set(_header(file))
        if PHYPHOX_TIME in header:
            if with_g is None and set(PHYPHOX_WITH_G) <= header:
                with_g = (file, PHYPHOX_WITH_G, True)
            if linear is None and set(PHYPHOX_LINEAR) <= header:
                linear = (file, PHYPHOX_LINEAR, False)
        for unit, gyro_names in PHYPHOX_GYRO.items():
            if gyro is None and set(gyro_names) <= header and PHYPHOX_TIME in header:
                gyro = (file, gyro_names, PHYPHOX_GYRO_UNITS[unit])
        other = sorted(c for c in header if c.startswith("Gyroscope ") and
                       not any(c in names for names in PHYPHOX_GYRO.values()))
        if gyro is None and other:
            raise MotionInputError(file, 1, f"gyroscope columns in a unit this reader does not "
                                   f"know: {', '.join(map(repr, other))} (it reads "
                                   f"{' or '.join(PHYPHOX_GYRO_UNITS)})")
    accel = with_g or linear
    if accel is None:
        raise MotionInputError(path, None, "no phyphox accelerometer data: expected the "
                               f"columns {PHYPHOX_TIME!r} and {PHYPHOX_LINEAR[0]!r} ... "
                               f"(without g) or {PHYPHOX_WITH_G[0]!r} ... (with g)")
    return accel, gyro


def read_export(path: str | os.PathLike, read_files, options: ReadOptions) -> Recording:
    """read_files(path, the export's CSV files, options) on a phone app's export (a CSV, a
    folder, or a zip unpacked into a temporary folder); an error in a zip's member names the
    zip and the member, not the temporary copy."""
    path = pathlib.Path(path)
    with tempfile.TemporaryDirectory() as folder:
        files = export_files(path, pathlib.Path(folder))
        try:
            return read_files(path, files, options)
        except MotionInputError as e:
            if pathlib.Path(e.path).parent != pathlib.Path(folder):
                raise
            raise MotionInputError(f"{path}:{pathlib.Path(e.path).name}", e.line,
                                   e.reason) from None


def read_phyphox(path: str | os.PathLike, options: ReadOptions) -> Recording:
    """Read a phyphox export (CSV, zip or folder) into a Recording in V."""
    return read_export(path, _read_phyphox_files, options)


def _read_phyphox_files(path: pathlib.Path, files: list[pathlib.Path],
                        options: ReadOptions) -> Recording:
    (accel_file, names, specific), gyro = _phyphox_columns(path, files)
    gyro_file, gyro_names, gyro_scale = gyro if gyro is not None else (None, (), 1.0)
    acc = read_columns(accel_file, [PHYPHOX_TIME, *names])
    t, lines = acc.numbers[PHYPHOX_TIME], acc.lines
    accel = np.column_stack([acc.numbers[c] for c in names])
    notes = []
    keep, note = repeated_rows(accel_file, t, accel, lines)
    if note is not None:
        t, lines, accel = t[keep], lines[keep], accel[keep]
        notes.append(f"{accel_file.name}: {note}")
    if gyro_file is None:
        rates = np.zeros_like(accel)
        notes.append("no gyroscope in the export: angular velocity taken as zero")
    elif gyro_file == accel_file:
        gyr = read_columns(gyro_file, list(gyro_names))
        rates = gyro_scale * np.column_stack([gyr.numbers[c] for c in gyro_names])
    else:
        gyr = read_columns(gyro_file, [PHYPHOX_TIME, *gyro_names])
        tg = gyr.numbers[PHYPHOX_TIME]
        gyro_values = np.column_stack([gyr.numbers[c] for c in gyro_names])
        keep, note = repeated_rows(gyro_file, tg, gyro_values, gyr.lines)
        if note is not None:
            notes.append(f"{gyro_file.name}: {note}")
        tg, gyro_values = tg[keep], gyro_values[keep]
        inside = (t >= tg[0]) & (t <= tg[-1])
        if inside.sum() < 2:
            raise MotionInputError(gyro_file, None, "the gyroscope and accelerometer files "
                                   "do not cover a common time span")
        t, accel, lines = t[inside], accel[inside], lines[inside]
        rates = gyro_scale * np.column_stack([np.interp(t, tg, gyro_values[:, j])
                                              for j in range(3)])
        notes.append(f"gyroscope ({gyro_file.name}) interpolated onto the accelerometer's "
                     f"times ({accel_file.name})")
    mounted = _phone_mount(options)
    if specific:
        notes += mount_check(np.mean(accel, axis=0), mounted.mount, "specific force")
    took = [f"{PHYPHOX_TIME}, {names[0]} .. z ({accel_file.name})"]
    if gyro_file is not None:
        took.append(f"{gyro_names[0]} .. z ({gyro_file.name})")
    return vehicle_recording(path, t, lines, accel, specific, rates, None, mounted,
                             tuple(notes), columns=took)


def _phone_mount(options: ReadOptions) -> ReadOptions:
    """options with the phones' default mount unless one was given."""
    return options if options.mount is not None else \
        dataclasses.replace(options, mount=PHONE_DEFAULT_MOUNT)


def mount_check(up_d: np.ndarray, mount: str, what: str) -> list[str]:
    """A warning when the mean specific force (pointing up) of a device, seen through the
    mount, is more than MOUNT_TOLERANCE_DEG from the vehicle's up."""
    if mount == AUTO_MOUNT:
        return []   # fitted to this very gravity
    up_v = mount_rotation(mount) @ up_d
    norm = float(np.linalg.norm(up_v))
    if norm < 1e-9:
        return []
    angle = float(np.degrees(np.arccos(np.clip(up_v[2] / norm, -1.0, 1.0))))
    if angle <= MOUNT_TOLERANCE_DEG:
        return []
    axis = "xyz"[int(np.argmax(np.abs(up_d)))]
    sign = "+" if up_d[int(np.argmax(np.abs(up_d)))] > 0 else "-"
    from sp7_drake.motion.mount_fit import rpy_deg, tilt_to_up

    fits = ",".join(f"{v:.0f}" for v in rpy_deg(tilt_to_up(up_d)))
    return [f"warning: with --mount {mount} the {what} points {angle:.0f} deg away from the "
            f"vehicle's up (it is along the device's {sign}{axis} axis): is the mount right? "
            f"--mount {fits} puts it up (the heading about the vertical kept as it is), "
            "--mount auto also finds the heading from the first sustained acceleration"]


def read_sensorlog(path: str | os.PathLike, options: ReadOptions) -> Recording:
    """Read a SensorLog CSV (Core Motion user acceleration, or raw sensors) into V."""
    header = set(_header(pathlib.Path(path)))
    fused = {SENSORLOG_MOTION_TIME, *SENSORLOG_USER_ACCEL, *SENSORLOG_MOTION_RATE} <= header
    raw = {SENSORLOG_RAW_TIME, *SENSORLOG_RAW_ACCEL, *SENSORLOG_RAW_GYRO} <= header
    if not (fused or raw):
        raise MotionInputError(path, 1, "not a SensorLog file with motion data: expected "
                               f"{SENSORLOG_MOTION_TIME!r}, {SENSORLOG_USER_ACCEL[0]!r} ... and "
                               f"{SENSORLOG_MOTION_RATE[0]!r} ... (or the raw "
                               f"{SENSORLOG_RAW_ACCEL[0]!r} and {SENSORLOG_RAW_GYRO[0]!r} ...)")
    time, accel_names, rate_names = (SENSORLOG_MOTION_TIME, SENSORLOG_USER_ACCEL,
                                     SENSORLOG_MOTION_RATE) if fused else \
        (SENSORLOG_RAW_TIME, SENSORLOG_RAW_ACCEL, SENSORLOG_RAW_GYRO)
    gravity = list(SENSORLOG_GRAVITY) if fused and set(SENSORLOG_GRAVITY) <= header else []
    table = read_columns(path, [time, *accel_names, *rate_names, *gravity])
    n = table.numbers
    t = n[time]
    notes = []  # Core Motion repeats a sample: vehicle_recording drops it (repeated_rows)
    # Core Motion: raw = -f/g, userAcceleration = -a/g (see the module docstring).
    accel = -STANDARD_GRAVITY * np.column_stack([n[c] for c in accel_names])
    rates = np.column_stack([n[c] for c in rate_names])
    mounted = _phone_mount(options)
    specific = not fused
    if gravity:
        down = np.column_stack([n[c] for c in gravity])
        notes += mount_check(-np.mean(down, axis=0), mounted.mount,
                             "gravity reported by Core Motion")
        # Core Motion's own attitude: gravity + userAcceleration is the raw reading, -f/g,
        # so the specific force needs no attitude integrated from the gyroscope (which
        # drifts: 10 deg over a 342 s drive, the car at a standstill cued as pitched).
        accel = accel - STANDARD_GRAVITY * down
        specific = True
        notes.append("specific force from Core Motion's gravity + user acceleration (its own "
                     "attitude estimate): nothing integrated")
    elif not fused:
        notes += mount_check(np.mean(accel, axis=0), mounted.mount, "specific force")
    else:
        notes.append("no motionGravity columns: the attitude is integrated from the rates "
                     "(a gyroscope bias drifts it)")
    return vehicle_recording(path, t, table.lines, accel, specific, rates, None, mounted,
                             tuple(notes), columns=[time, f"{accel_names[0]} .. Z",
                                                    f"{rate_names[0]} .. Z"] +
                             ([f"{gravity[0]} .. Z"] if gravity else []))

