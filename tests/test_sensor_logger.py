"""The Sensor Logger reader: one CSV per sensor (a folder here; zips are read like phyphox's),
which acceleration is taken, the iOS sign, and what is refused."""

import numpy as np
import pytest

from sp7_drake.input_errors import MotionInputError
from sp7_drake.motion.options import ReadOptions
from sp7_drake.motion.readers import read_recording
from sp7_drake.motion.recording import to_raw_motion
from sp7_drake.units import STANDARD_GRAVITY as G

T = np.arange(0.0, 6.0, 0.01)


def sensor(folder, name, values, t=T):
    rows = ["time,seconds_elapsed,z,y,x"] + [
        f"{int(1e18 + s * 1e9)},{s:.4f},{v[2]:.6f},{v[1]:.6f},{v[0]:.6f}"
        for s, v in zip(t, values)]
    (folder / name).write_text("\n".join(rows) + "\n")


def export(tmp_path, files, platform="android"):
    """A flat phone braking at 2 m/s^2 (its top forward: vehicle x is the phone's y)."""
    folder = tmp_path / "export"
    folder.mkdir()
    user = np.tile([0.0, -2.0, 0.0], (T.size, 1))
    gravity = np.tile([0.0, 0.0, G], (T.size, 1))
    sign = -1.0 if platform == "ios" else 1.0
    data = {"TotalAcceleration.csv": user + gravity, "Accelerometer.csv": user,
            "Gravity.csv": gravity, "Gyroscope.csv": np.tile([0.0, 0.0, 0.1], (T.size, 1))}
    for name in files:
        sensor(folder, name, data[name] * (1.0 if name == "Gyroscope.csv" else sign),
               T + (0.004 if name == "Gyroscope.csv" else 0.0))
    (folder / "metadata.csv").write_text(f"version,device name,platform\n3,phone,{platform}\n")
    return folder


@pytest.mark.parametrize("files,platform", [
    (["TotalAcceleration.csv", "Accelerometer.csv", "Gyroscope.csv"], "android"),
    (["Accelerometer.csv", "Gravity.csv", "Gyroscope.csv"], "android"),
    (["Accelerometer.csv", "Gravity.csv", "Gyroscope.csv"], "ios")])
def test_the_specific_force_of_every_kind_of_export_is_the_braking(tmp_path, files, platform):
    rec = read_recording(export(tmp_path, files, platform), "sensor-logger", ReadOptions())
    assert rec.specific_force
    motion = to_raw_motion(rec).values
    np.testing.assert_allclose(motion[:, :3].mean(axis=0), [-2.0, 0.0, G], atol=1e-6)
    np.testing.assert_allclose(motion[:, 5], 0.1, atol=1e-9)
    assert ("iOS export" in " ".join(rec.notes)) == (platform == "ios")


def test_an_accelerometer_without_gravity_is_integrated_and_said(tmp_path):
    rec = read_recording(export(tmp_path, ["Accelerometer.csv", "Gyroscope.csv"]),
                         "sensor-logger", ReadOptions())
    assert not rec.specific_force
    assert any(n.startswith("warning: the file has no gravity") for n in rec.notes)


def test_an_export_without_a_gyroscope_is_refused_naming_what_it_has(tmp_path):
    with pytest.raises(MotionInputError, match="Gyroscope.csv.*found: Accelerometer.csv"):
        read_recording(export(tmp_path, ["Accelerometer.csv"]), "sensor-logger", ReadOptions())
