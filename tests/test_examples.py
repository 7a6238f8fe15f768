"""examples/: the shipped files are what examples/make_examples.py writes (they cannot go stale
unseen), and each generated motion reads back through its reader as the motion that went in."""

import importlib.util
import pathlib

import numpy as np
import pytest

from sp7_drake.cli.main import build_parser
from sp7_drake.cli.motion_input import read_options
from sp7_drake.motion.readers import read_recording
from sp7_drake.motion.recording import to_raw_motion
from sp7_drake.units import STANDARD_GRAVITY

REPO = pathlib.Path(__file__).resolve().parents[1]
EXAMPLES = REPO / "examples"


def make_examples():
    spec = importlib.util.spec_from_file_location("make_examples",
                                                  EXAMPLES / "make_examples.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


MAKE = make_examples()


def test_the_shipped_examples_are_what_the_generator_writes():
    written = MAKE.example_files()
    for name, data in written.items():
        shipped = EXAMPLES / name
        assert shipped.exists(), f"examples/{name} missing: run examples/make_examples.py"
        assert shipped.read_bytes() == data, f"examples/{name} is stale: run make_examples.py"


CAR = [("drive.csv", ""),
       ("imu.csv", "--columns examples/imu_mapping.yaml"),
       ("phyphox_drive.zip", "--format phyphox"),
       ("sensorlog_drive.csv", "--format sensorlog --mount upright"),
       ("sensor_logger_drive.zip", "--format sensor-logger --mount upright")]
AIRCRAFT = [("flight_log.csv", "--columns t=time,fx=fx,fy=fy,fz=fz,wx=droll,wy=dpitch,wz=dyaw,"
                               "roll=roll,pitch=pitch,yaw=hdg --units acceleration=ft/s^2,"
                               "rate=deg/s,angle=deg --frame frd --rates euler"),
            ("flightgear_generic.csv", "--format flightgear"),
            ("flightgear_logger.csv", "--format flightgear"),
            ("flightgear_logger_titles.csv",
             "--format flightgear --protocol examples/flightgear_logging.xml"),
            ("Data.txt", "--format xplane-data")]


def mca_input(name, options: str, monkeypatch):
    """The MCA's input of an example read with the command line's options."""
    monkeypatch.chdir(REPO)
    args = build_parser().parse_args(["mca", f"examples/{name}", *options.split(),
                                      "--out", "unused"])
    fmt, read = read_options(args)
    return to_raw_motion(read_recording(EXAMPLES / name, fmt, read))


@pytest.mark.parametrize("name,options", CAR, ids=[n for n, _ in CAR])
def test_every_car_file_reads_as_the_drive_that_went_in(name, options, monkeypatch):
    car = MAKE.car_drive()
    motion = mca_input(name, options, monkeypatch)
    truth = np.hstack([car["a"] + np.array([0.0, 0.0, STANDARD_GRAVITY]), car["w"]])
    at = [np.interp(motion.t - motion.t[0], car["t"], truth[:, j]) for j in range(6)]
    error = np.abs(motion.values - np.column_stack(at))
    assert np.max(np.median(error, axis=0)[:3]) < 0.05, np.median(error, axis=0)
    assert np.max(np.median(error, axis=0)[3:]) < 0.005, np.median(error, axis=0)
    standing = (motion.t - motion.t[0]) > 18.0
    assert abs(np.mean(motion.values[standing, 0])) < 0.05   # no false tilt at the stop


@pytest.mark.parametrize("name,options", AIRCRAFT, ids=[n for n, _ in AIRCRAFT])
def test_every_aircraft_file_reads_as_the_coordinated_turn(name, options, monkeypatch):
    plane = MAKE.aircraft_turn()
    motion = mca_input(name, options, monkeypatch)
    force = np.column_stack([np.interp(motion.t - motion.t[0], plane["t"], plane["f"][:, j])
                             for j in range(3)])
    assert np.median(np.abs(motion.values[:, :3] - force)) < 0.1
    turning = ((motion.t - motion.t[0]) > 8.0) & ((motion.t - motion.t[0]) < 20.0)
    assert np.all(np.abs(motion.values[turning, 1]) < 0.2)        # coordinated: no side force
    assert np.mean(motion.values[turning, 5]) < -0.05               # a right turn: yaw rate < 0
