"""Every example recording through its reader as it comes, then the shipped MCA: what was read,
and the platform's tilt where the vehicle stands still and in its steady turn.

Run: .venv/bin/python analyses/recordings_table.py
Prints a Markdown table (README.md, "Recordings as they come"): source, the options, what the
reader took (its note), and the peak platform tilt |roll|, |pitch| [deg] while the car stands
still before it starts (its first 2 s), in the 2 s after it has stopped (the tilt
coordination's return from the braking, at its rate limit: the same for every reader) and in
its steady bend (8.5-10.5 s), or in the aircraft's
steady turn (9-19 s), each from the file's first sample; the real X-Plane flight stands
on the runway for its first 10 s. The generated files hold a known motion (examples/make_examples.py), so a
standstill tilt above ~0.1 deg is a reader's error, not the motion.
"""

from __future__ import annotations

import contextlib
import io
import math
import pathlib

import numpy as np

from sp7_drake.cli.main import build_parser
from sp7_drake.cli.motion_input import load_motion
from sp7_drake.mca.batch import run_batch
from sp7_drake.mca.params import ClassicalMcaParams

REPO = pathlib.Path(__file__).resolve().parents[1]
CAR = {"still": [(0.2, 2.0)], "stopped": [(18.2, 20.0)], "turn": [(8.5, 10.5)]}
AIRCRAFT = {"still": [], "stopped": [], "turn": [(9.0, 19.0)]}
RECORDINGS = [
    ("native CSV (kinematic)", "examples/drive.csv", "", CAR),
    ("own logger: ms, g, deg/s", "examples/imu.csv", "--columns examples/imu_mapping.yaml", CAR),
    ("phyphox (with g, linear, gyroscope)", "examples/phyphox_drive.zip", "--format phyphox",
     CAR),
    ("SensorLog (iOS), upright", "examples/sensorlog_drive.csv",
     "--format sensorlog --mount upright", CAR),
    ("Sensor Logger (Android), upright", "examples/sensor_logger_drive.zip",
     "--format sensor-logger --mount upright", CAR),
    ("flight logger: frd, Euler rates", "examples/flight_log.csv",
     "--columns t=time,fx=fx,fy=fy,fz=fz,wx=droll,wy=dpitch,wz=dyaw,roll=roll,pitch=pitch,"
     "yaw=hdg --units acceleration=ft/s^2,rate=deg/s,angle=deg --frame frd --rates euler",
     AIRCRAFT),
    ("FlightGear generic protocol", "examples/flightgear_generic.csv", "--format flightgear",
     AIRCRAFT),
    ("FlightGear logger, property paths", "examples/flightgear_logger.csv",
     "--format flightgear", AIRCRAFT),
    ("FlightGear logger + logging XML", "examples/flightgear_logger_titles.csv",
     "--format flightgear --protocol examples/flightgear_logging.xml", AIRCRAFT),
    ("X-Plane Data Output (Data.txt)", "examples/Data.txt", "--format xplane-data", AIRCRAFT),
    ("X-Plane, the SP7 lab's (real)", "examples/xplane_flight.csv", "--format xplane-sp7",
     {"still": [(0.1, 10.0)], "stopped": [], "turn": []}),
]


def peak_tilt_deg(t: np.ndarray, reference: np.ndarray, windows) -> str:
    """The largest |roll| and |pitch| of the platform reference in the windows [deg], the
    windows in seconds from the recording's first sample."""
    if not windows:
        return "-"
    inside = np.zeros(t.size, dtype=bool)
    for start, stop in windows:
        inside |= (t >= t[0] + start) & (t <= t[0] + stop)
    return "{:.2f} / {:.2f}".format(*np.degrees(np.max(np.abs(reference[inside, 3:5]), axis=0)))


def row(source: str, path: str, options: str, windows: dict) -> dict:
    params = ClassicalMcaParams()
    args = build_parser().parse_args(["mca", path, *options.split(), "--out", "unused"])
    said = io.StringIO()
    with contextlib.redirect_stderr(said):
        signal = load_motion(REPO / path, args, params.sample_rate_hz)
    read = next((line.split(": read ", 1)[1] for line in said.getvalue().splitlines()
                 if ": read (" in line), "?")
    reference = run_batch(params, signal.values).platform_reference[0]
    return {"source": source, "command": f"`sp7 mca {path} {options}`".replace(" `", "`"),
            "read": read.split("; ", 1)[1] if "; " in read else read,
            "still": peak_tilt_deg(signal.t, reference, windows["still"]),
            "stopped": peak_tilt_deg(signal.t, reference, windows["stopped"]),
            "turn": peak_tilt_deg(signal.t, reference, windows["turn"])}


def main() -> list[dict]:
    rows = [row(*recording) for recording in RECORDINGS]
    print("| source | command | what was read | peak tilt standing still, roll / pitch [deg] "
          "| the 2 s after the stop [deg] | in the steady turn [deg] |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['source']} | {r['command']} | {r['read']} | {r['still']} | {r['stopped']} "
              f"| {r['turn']} |")
    return rows


if __name__ == "__main__":
    main()
