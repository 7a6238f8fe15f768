"""Write the small example inputs of README.md into examples/ (or --out DIR).

One vehicle motion per kind, written as each source writes it (units, axes, signs, headers),
from known motion, so what a reader makes of a file can be checked against what went in:

* a car (20 s): standing 2 s, pulling away at 2.5 m/s^2, a left bend at 12.5 m/s, braking to
  a stop, standing 3.5 s; the road level, a little sensor noise (seeded);
* an aircraft (30 s at 60 m/s): a coordinated right turn banked 30 deg, rolled into and out of
  in 3 s, the nose 2 deg up.

The files are deterministic (same bytes on every machine): tests/test_examples.py writes them
again and compares, so they cannot go stale unseen. The X-Plane recording
(xplane_flight.csv) is real and is not written here (README.md of this folder).
"""

from __future__ import annotations

import argparse
import contextlib
import io
import pathlib
import tempfile
import zipfile

import numpy as np

from sp7_drake.frames import rpy_matrices
from sp7_drake.motion.options import MOUNTS, frd_to_flu_angles, frd_to_flu_vectors
from sp7_drake.motion.recording import body_rates_from_rpy_rates
from sp7_drake.units import FOOT, STANDARD_GRAVITY

HERE = pathlib.Path(__file__).resolve().parent
G = STANDARD_GRAVITY
SEED = 7
ZIP_TIME = (2024, 6, 1, 12, 0, 0)
"""Fixed member time of the phyphox zip (a zip stores one; the bytes must not change)."""


def zip_bytes(files: dict[str, str]) -> bytes:
    """A deflated zip of name -> text, every member stamped ZIP_TIME (the same bytes on
    every machine)."""
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED) as z:
        for name, text in files.items():
            z.writestr(zipfile.ZipInfo(name, ZIP_TIME), text)
    return buffer.getvalue()


def smooth_step(t: np.ndarray, start: float, duration: float) -> np.ndarray:
    """0 before start, 1 after start + duration, a raised cosine between."""
    x = np.clip((t - start) / duration, 0.0, 1.0)
    return 0.5 - 0.5 * np.cos(np.pi * x)


def pulse(t, start, rise, hold) -> np.ndarray:
    """A plateau of 1 from start + rise to start + rise + hold, raised-cosine edges."""
    return smooth_step(t, start, rise) - smooth_step(t, start + rise + hold, rise)


def car_drive(fs: float = 100.0) -> dict[str, np.ndarray]:
    """The car: t [s], kinematic acceleration a (K, 3) [m/s^2] and body rates w (K, 3)
    [rad/s] in V (x forward, y left, z up), the road level (no tilt)."""
    t = np.round(np.arange(0.0, 20.0 + 0.5 / fs, 1.0 / fs), 6)
    accel = 2.5 * pulse(t, 2.0, 0.8, 4.2) - 2.5 * pulse(t, 12.0, 0.8, 4.2)
    speed = np.concatenate([[0.0], np.cumsum(0.5 * (accel[1:] + accel[:-1]) * np.diff(t))])
    speed = np.maximum(speed, 0.0)
    yaw_rate = 0.15 * pulse(t, 7.5, 1.0, 2.0)          # a left bend [rad/s]
    a = np.column_stack([accel, speed * yaw_rate, np.zeros_like(t)])
    w = np.column_stack([np.zeros_like(t), np.zeros_like(t), yaw_rate])
    return {"t": t, "a": a, "w": w, "speed": speed}


def noisy(values: np.ndarray, sigma: float, rng: np.random.Generator) -> np.ndarray:
    return values + sigma * rng.standard_normal(values.shape)


def aircraft_turn(fs: float = 50.0) -> dict[str, np.ndarray]:
    """The aircraft: t, specific force f (K, 3) [m/s^2] and attitude rpy (K, 3) [rad]
    (Drake RollPitchYaw of V in a z-up world) with its rates rpy_dot, in V."""
    t = np.round(np.arange(0.0, 30.0 + 0.5 / fs, 1.0 / fs), 6)
    speed = 60.0
    bank = np.radians(30.0) * pulse(t, 4.0, 3.0, 14.0)   # roll > 0: right wing down
    pitch = np.full_like(t, -np.radians(2.0))            # Drake pitch < 0: nose up
    yaw_rate = -G * np.tan(bank) / speed                 # coordinated: turning right
    yaw = np.radians(90.0) + np.concatenate(
        [[0.0], np.cumsum(0.5 * (yaw_rate[1:] + yaw_rate[:-1]) * np.diff(t))])
    rpy = np.column_stack([bank, pitch, yaw])
    accel_world = speed * yaw_rate[:, None] * np.column_stack(
        [-np.sin(yaw), np.cos(yaw), np.zeros_like(t)])
    rotations = rpy_matrices(rpy)
    f = np.einsum("kji,kj->ki", rotations, accel_world + np.array([0.0, 0.0, G]))
    rpy_dot = np.column_stack([np.gradient(bank, t), np.zeros_like(t), yaw_rate])
    return {"t": t, "f": f, "rpy": rpy, "rpy_dot": rpy_dot}


def csv_text(header: list[str], columns: list[np.ndarray], formats: list[str],
             delimiter: str = ",") -> str:
    rows = [delimiter.join(header)]
    for values in zip(*columns):
        rows.append(delimiter.join(fmt % v for fmt, v in zip(formats, values)))
    return "\n".join(rows) + "\n"


def native_drive(car, rng) -> str:
    """sp7's own format: t,ax,ay,az,wx,wy,wz (SI, V), and one column of other data."""
    a, w = noisy(car["a"], 0.02, rng), noisy(car["w"], 0.002, rng)
    return csv_text(["t", "ax", "ay", "az", "wx", "wy", "wz", "speed_m_s"],
                    [car["t"], *a.T, *w.T, car["speed"]], ["%.2f"] + ["%.5f"] * 7)


def mapped_imu(car, rng) -> str:
    """A logger of its own: ms, specific force in g, rates in deg/s, mounted as V."""
    f = noisy(car["a"] + np.array([0.0, 0.0, G]), 0.02, rng) / G
    w = np.degrees(noisy(car["w"], 0.002, rng))
    return csv_text(["Time_ms", "Acc_X", "Acc_Y", "Acc_Z", "Gyro_X", "Gyro_Y", "Gyro_Z"],
                    [np.round(car["t"] * 1000.0), *f.T, *w.T], ["%.0f"] + ["%.5f"] * 6)


def imu_mapping() -> str:
    return ("# The column mapping of imu.csv (sp7 mca examples/imu.csv --columns "
            "examples/imu_mapping.yaml)\n"
            "columns: {t: Time_ms, fx: Acc_X, fy: Acc_Y, fz: Acc_Z, wx: Gyro_X, wy: Gyro_Y, "
            "wz: Gyro_Z}\n"
            "units: {time: ms, acceleration: g, rate: deg/s}\n"
            "frame: flu        # flu | frd\n"
            "rates: body       # body | euler\n"
            "mount: none       # none | flat | upright | \"ROLL,PITCH,YAW\"\n")


def aircraft_axes(plane) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Specific force, attitude and Euler rates in aircraft axes (x forward, y right, z down;
    heading clockwise): the inverse of the readers' frd conversion (its own inverse)."""
    return (frd_to_flu_vectors(plane["f"]), frd_to_flu_angles(plane["rpy"]),
            frd_to_flu_angles(plane["rpy_dot"]))


def mapped_flight(plane, rng) -> str:
    """A flight logger's CSV: ft/s^2, deg/s of the Euler angles, deg, aircraft axes."""
    f, rpy, rpy_dot = aircraft_axes(plane)
    f = noisy(f, 0.01, rng) / FOOT
    heading = np.mod(np.degrees(rpy[:, 2]), 360.0)
    return csv_text(["time", "fx", "fy", "fz", "droll", "dpitch", "dyaw", "roll", "pitch",
                     "hdg"],
                    [plane["t"], *f.T, *np.degrees(rpy_dot).T, *np.degrees(rpy[:, :2]).T,
                     heading], ["%.3f"] + ["%.5f"] * 9)


def phyphox_zip(car, rng) -> bytes:
    """A phyphox export of "Acceleration with g", "Linear Acceleration" and "Gyroscope", a
    phone lying flat (screen up, its top forward): one CSV per sensor on its own times."""
    r_dv = MOUNTS["flat"].T
    f_d = noisy((car["a"] + np.array([0.0, 0.0, G])) @ r_dv.T, 0.03, rng)
    a_d = noisy(car["a"] @ r_dv.T, 0.03, rng)
    w_d = noisy(car["w"] @ r_dv.T, 0.003, rng)
    t_gyro = car["t"][:-1] + 0.004          # the gyroscope on a clock of its own
    w_d = np.column_stack([np.interp(t_gyro, car["t"], w_d[:, j]) for j in range(3)])

    def sensor(name, t, values, unit):
        header = ['"Time (s)"'] + [f'"{name} {a} ({unit})"' for a in "xyz"]
        return csv_text(header, [t, *values.T], ["%.9E"] * 4)

    files = {
        "Accelerometer.csv": sensor("Acceleration", car["t"], f_d, "m/s^2"),
        "Linear Accelerometer.csv": sensor("Linear Acceleration", car["t"], a_d, "m/s^2"),
        "Gyroscope.csv": sensor("Gyroscope", t_gyro, w_d, "rad/s"),
        "meta/device.csv": '"property","value"\n"deviceModel","example"\n',
    }
    return zip_bytes(files)


def sensor_logger_zip(car, rng) -> bytes:
    """A Sensor Logger export (Android), the phone upright in a holder: TotalAcceleration
    (with gravity), Accelerometer (without), Gravity and Gyroscope, each on its own times,
    columns time (epoch ns), seconds_elapsed, z, y, x; and its metadata.csv."""
    r_dv = MOUNTS["upright"].T
    gravity_d = np.tile(r_dv @ np.array([0.0, 0.0, G]), (len(car["t"]), 1))
    user_d = noisy(car["a"] @ r_dv.T, 0.03, rng)
    w_d = noisy(car["w"] @ r_dv.T, 0.003, rng)
    start_ns = 1717243200_000_000_000

    def sensor(t, values):
        ns = start_ns + np.round(t * 1e9).astype(np.int64)
        rows = ["time,seconds_elapsed,z,y,x"] + [
            f"{n},{s:.6f},{v[2]:.6f},{v[1]:.6f},{v[0]:.6f}" for n, s, v in zip(ns, t, values)]
        return "\n".join(rows) + "\n"

    t_gyro = car["t"][:-1] + 0.003
    files = {
        "TotalAcceleration.csv": sensor(car["t"], user_d + gravity_d),
        "Accelerometer.csv": sensor(car["t"], user_d),
        "Gravity.csv": sensor(car["t"], gravity_d),
        "Gyroscope.csv": sensor(t_gyro, np.column_stack(
            [np.interp(t_gyro, car["t"], w_d[:, j]) for j in range(3)])),
        "metadata.csv": "version,device name,recording time,platform\n"
                        "3,example,2024-06-01_12-00-00,android\n",
    }
    return zip_bytes(files)


def sensorlog_csv(car, rng) -> str:
    """A SensorLog (iOS) export, the phone upright in a dashboard holder: Core Motion's user
    acceleration and gravity (-a/g and gravity pointing down, in g), rotation rate [rad/s]."""
    r_dv = MOUNTS["upright"].T
    down_d = np.tile(r_dv @ np.array([0.0, 0.0, -1.0]), (len(car["t"]), 1))
    user = -noisy(car["a"] @ r_dv.T, 0.02, rng) / G
    w_d = noisy(car["w"] @ r_dv.T, 0.002, rng)
    since_reboot = 51234.5 + car["t"]
    header = (["loggingTime(txt)", "motionTimestamp_sinceReboot(s)"] +
              [f"motionUserAcceleration{a}(G)" for a in "XYZ"] +
              [f"motionRotationRate{a}(rad/s)" for a in "XYZ"] +
              [f"motionGravity{a}(G)" for a in "XYZ"])
    stamps = [f"2024-06-01T12:00:{s:06.3f}+02:00" for s in car["t"]]
    rows = [",".join(header)]
    for k, stamp in enumerate(stamps):
        values = [since_reboot[k], *user[k], *w_d[k], *down_d[k]]
        rows.append(",".join([stamp] + [f"{v:.6f}" for v in values]))
    return "\n".join(rows) + "\n"


def flightgear_fields(plane, rng) -> list[np.ndarray]:
    """The shipped protocol's fields: time, pilot specific force [ft/s^2, body frd],
    roll, pitch, heading [deg] and their rates [deg/s]."""
    f, rpy, rpy_dot = aircraft_axes(plane)
    f = noisy(f, 0.01, rng) / FOOT
    heading = np.mod(np.degrees(rpy[:, 2]), 360.0)
    return [plane["t"] + 12.0, *f.T, *np.degrees(rpy[:, :2]).T, heading,
            *np.degrees(rpy_dot).T]


FLIGHTGEAR_PATHS = (["/accelerations/pilot/x-accel-fps_sec", "/accelerations/pilot/y-accel-fps_sec",
                     "/accelerations/pilot/z-accel-fps_sec", "/orientation/roll-deg",
                     "/orientation/pitch-deg", "/orientation/heading-deg",
                     "/orientation/roll-rate-degps", "/orientation/pitch-rate-degps",
                     "/orientation/yaw-rate-degps"])
FLIGHTGEAR_TITLES = ["Accel_X", "Accel_Y", "Accel_Z", "Roll", "Pitch", "Heading",
                     "Roll_Rate", "Pitch_Rate", "Yaw_Rate"]


def flightgear_generic(fields) -> str:
    """A log of the shipped generic protocol (no header, its chunks' order)."""
    return csv_text([], fields, ["%.4f"] + ["%.5f"] * 9).lstrip("\n")


def flightgear_logger(fields, titles: list[str], missing: str) -> str:
    """FlightGear's own logger at 25 Hz: a header Time,<titles>, an empty column for a
    property that does not exist, and a tick written twice as the logger catches up."""
    keep = np.arange(0, len(fields[0]), 2)
    keep = np.sort(np.concatenate([keep, keep[[30, 31, 120]]]))   # catch-up repeats
    header = ["Time", *titles[:3], missing, *titles[3:]]
    rows = [",".join(header)]
    for k in keep:
        values = [f"{fields[0][k]:.3f}", *(f"{c[k]:.5f}" for c in fields[1:4]), "",
                  *(f"{c[k]:.5f}" for c in fields[4:])]
        rows.append(",".join(values))
    return "\n".join(rows) + "\n"


def flightgear_logging_xml() -> str:
    entries = "\n".join(
        f"      <entry>\n        <enabled>true</enabled>\n        <title>{title}</title>\n"
        f"        <property>{path}</property>\n      </entry>"
        for title, path in zip(FLIGHTGEAR_TITLES[:3] + ["Airspeed"] + FLIGHTGEAR_TITLES[3:],
                               FLIGHTGEAR_PATHS[:3] + ["/velocities/airspeed-kt"] +
                               FLIGHTGEAR_PATHS[3:]))
    return ("<?xml version=\"1.0\"?>\n<!-- The logging XML of flightgear_logger_titles.csv "
            "(FlightGear: /logging/log) -->\n<PropertyList>\n  <logging>\n    <log>\n"
            "      <enabled>true</enabled>\n      <filename>flight-log.csv</filename>\n"
            "      <interval-ms>40</interval-ms>\n      <delimiter>,</delimiter>\n"
            f"{entries}\n    </log>\n  </logging>\n</PropertyList>\n")


def xplane_data(plane) -> str:
    """X-Plane's Data.txt (data sets 4, 16 and 17; X-Plane 12: rates in deg/s), at the
    25 rows per second a Data Output setting typically writes."""
    f, rpy, _ = aircraft_axes(plane)
    pqr = np.degrees(frd_to_flu_vectors(body_rates_from_rpy_rates(plane["rpy"],
                                                                 plane["rpy_dot"])))
    loads = np.column_stack([-f[:, 0], -f[:, 1], -f[:, 2]]) / G   # axial, side, normal
    tokens = ["_real,_time", "_Mach,ratio", "__VVI,__fpm", "Gload,norml", "Gload,axial",
              "Gload,_side", "____Q,deg/s", "____P,deg/s", "____R,deg/s", "pitch,__deg",
              "_roll,__deg", "hding,_true"]
    header = " | ".join(f"{tok:>11}" for tok in tokens) + " |"
    rows = ["", header]
    for k, t in enumerate(plane["t"]):
        values = [t + 3.0, 0.18, 0.0, loads[k, 2], loads[k, 0], loads[k, 1], pqr[k, 1],
                  pqr[k, 0], pqr[k, 2], np.degrees(rpy[k, 1]), np.degrees(rpy[k, 0]),
                  np.mod(np.degrees(rpy[k, 2]), 360.0)]
        rows.append(" | ".join(f"{v:11.5f}" for v in values) + " |")
    return "\n".join(rows) + "\n"


def vive_trajectories(rng) -> tuple[str, str]:
    """A tracker on the platform (ground truth: a slow 40 mm circle and a 5 deg yaw sway,
    100 Hz, 10 s) and what the device measured (noise of a few tenths of a millimetre)."""
    t = np.round(np.arange(0.0, 10.0, 0.01), 6)
    phase = 2.0 * np.pi * t / 10.0
    position = np.column_stack([0.02 * np.cos(phase), 0.02 * np.sin(phase),
                                1.2 + 0.005 * np.sin(2 * phase)])
    half_yaw = 0.5 * np.radians(5.0) * np.sin(phase)
    quat = np.column_stack([np.cos(half_yaw), 0 * t, 0 * t, np.sin(half_yaw)])
    header = ["t", "x", "y", "z", "qw", "qx", "qy", "qz"]
    truth = csv_text(header, [t, *position.T, *quat.T], ["%.3f"] + ["%.7f"] * 7)
    t_measured = t[:-1] + 0.004
    measured_position = np.column_stack(
        [np.interp(t_measured, t, position[:, j]) for j in range(3)])
    measured_position = noisy(measured_position, 0.0003, rng)
    yaw = 2.0 * np.interp(t_measured, t, half_yaw) + np.radians(0.05) * rng.standard_normal(
        len(t_measured))
    measured_quat = np.column_stack([np.cos(yaw / 2), 0 * yaw, 0 * yaw, np.sin(yaw / 2)])
    measured = csv_text(header, [t_measured, *measured_position.T, *measured_quat.T],
                        ["%.3f"] + ["%.7f"] * 7)
    return truth, measured


def seat_poses() -> str:
    """Seat poses for `sp7 ik`: 5 s at 50 Hz around home (0.401 m), well inside the box."""
    t = np.round(np.arange(0.0, 5.0 + 1e-9, 0.02), 6)
    phase = 2.0 * np.pi * t / 5.0
    columns = [t, 0.03 * np.sin(phase), 0.02 * np.sin(2 * phase),
               0.401 + 0.01 * np.sin(phase), np.radians(2.0) * np.sin(2 * phase),
               np.radians(3.0) * np.sin(phase), np.radians(10.0) * np.sin(phase)]
    return csv_text(["t", "x", "y", "z", "roll", "pitch", "yaw"], columns,
                    ["%.2f"] + ["%.6f"] * 6)


SWEEP = """\
# A small sweep (sp7 sweep examples/sweep.yaml --out outputs/sweep): the surge channel's
# intensity on two built-in motions, 2 x 2 = 4 cases of `sp7 mca`, each motion cut to 8 s.
design: grid
run: mca
motions: [braking, lane_change]
duration_s: 8
factors:
  - {field: abstraction.surge.intensity, values: [25, 75]}
"""


def tuned_mca_params() -> bytes:
    """An MCA parameter file as `sp7 tune --preset car --responsiveness 70` writes it."""
    from sp7_drake.cli.main import main as sp7

    with tempfile.TemporaryDirectory() as folder:
        out = pathlib.Path(folder) / "my_mca.yaml"
        with contextlib.redirect_stdout(io.StringIO()):
            code = sp7(["tune", "--preset", "car", "--responsiveness", "70", "--out", str(out)])
        if code != 0:
            raise RuntimeError(f"sp7 tune exited {code}")
        return out.read_bytes()


def example_files() -> dict[str, bytes]:
    """Every generated example: name -> bytes."""
    rng = np.random.default_rng(SEED)
    car, plane = car_drive(), aircraft_turn()
    fields = flightgear_fields(plane, rng)
    truth, measured = vive_trajectories(rng)
    texts = {
        "drive.csv": native_drive(car, rng),
        "imu.csv": mapped_imu(car, rng),
        "imu_mapping.yaml": imu_mapping(),
        "flight_log.csv": mapped_flight(plane, rng),
        "sensorlog_drive.csv": sensorlog_csv(car, rng),
        "flightgear_generic.csv": flightgear_generic(fields),
        "flightgear_logger.csv": flightgear_logger(fields, FLIGHTGEAR_PATHS,
                                                   "/velocities/airspeed-kt"),
        "flightgear_logger_titles.csv": flightgear_logger(fields, FLIGHTGEAR_TITLES,
                                                          "Airspeed"),
        "flightgear_logging.xml": flightgear_logging_xml(),
        "Data.txt": xplane_data(aircraft_turn(fs=25.0)),
        "vive_truth.csv": truth,
        "vive_measured.csv": measured,
        "poses.csv": seat_poses(),
        "sweep.yaml": SWEEP,
    }
    files = {name: text.encode() for name, text in texts.items()}
    files["phyphox_drive.zip"] = phyphox_zip(car, rng)
    files["sensor_logger_drive.zip"] = sensor_logger_zip(car, rng)
    files["my_mca.yaml"] = tuned_mca_params()
    return files


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", type=pathlib.Path, default=HERE,
                        help="folder to write the examples into (default: this folder)")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    for name, data in example_files().items():
        (args.out / name).write_bytes(data)
        print(f"{args.out / name} ({len(data) / 1024:.0f} KB)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
