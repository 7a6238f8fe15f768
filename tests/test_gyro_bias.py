"""The gyroscope's bias at standstill (sp7_drake.motion.gyro_bias): pointed out, removed with
--gyro-bias auto, and a steady turn not taken for one."""

import math

import numpy as np
import pytest

from sp7_drake.motion.gyro_bias import gyro_bias
from sp7_drake.motion.options import ReadOptions, parse_columns
from sp7_drake.motion.readers import read_recording
from sp7_drake.units import STANDARD_GRAVITY as G

BIAS = np.radians([0.1, -0.3, 0.5])
COLUMNS = parse_columns("t=t,fx=ax,fy=ay,fz=az,wx=gx,wy=gy,wz=gz")


def imu_file(tmp_path, rng=np.random.default_rng(3)):
    """10 s still, 5 s accelerating and turning, 10 s still; noisy, with BIAS."""
    t = np.arange(0, 25, 0.01)
    force = np.tile([0.0, 0.0, G], (len(t), 1)) + rng.normal(0, 0.01, (len(t), 3))
    rates = np.tile(BIAS, (len(t), 1)) + rng.normal(0, 0.002, (len(t), 3))
    moving = (t > 10) & (t < 15)
    force[moving, 0] += 2.0 * np.sin(np.pi * (t[moving] - 10) / 5)
    rates[moving, 2] += 0.3 * np.sin(np.pi * (t[moving] - 10) / 5)
    path = tmp_path / "imu.csv"
    rows = ["t,ax,ay,az,gx,gy,gz"] + [",".join(f"{v:.6f}" for v in (a, *f, *w))
                                      for a, f, w in zip(t, force, rates)]
    path.write_text("\n".join(rows) + "\n")
    return path, t, moving


def test_a_bias_is_pointed_out_and_removed_on_request(tmp_path):
    path, t, moving = imu_file(tmp_path)
    rec = read_recording(path, "csv", ReadOptions(columns=COLUMNS))
    assert any("warning: the gyroscope reads (+0.10, -0.30, +0.50) deg/s" in n
               for n in rec.notes), rec.notes
    fixed = read_recording(path, "csv", ReadOptions(columns=COLUMNS, gyro_bias="auto"))
    assert any("removed" in n for n in fixed.notes)
    still = ~moving
    assert np.abs(fixed.rates[still].mean(axis=0)).max() < math.radians(0.01)
    # the turn itself is kept
    assert fixed.rates[moving, 2].max() == pytest.approx(0.3, abs=0.01)


def test_a_steady_turn_is_not_taken_for_a_bias():
    """15 s standing still with a small bias, then 8 s of a steady turn (2 m/s^2 lateral,
    0.2 rad/s): only the standstill counts."""
    t = np.arange(0, 23, 0.01)
    turning = t >= 15.0
    force = np.tile([0.0, 0.0, G], (len(t), 1))
    force[turning, 1] = 2.0
    rates = np.tile(BIAS, (len(t), 1))
    rates[turning, 2] += 0.2
    bias, seconds = gyro_bias(t, force, rates, True)
    np.testing.assert_allclose(bias, BIAS, atol=1e-12)
    assert seconds == pytest.approx(15.0, abs=1.0)


def test_no_still_seconds_tell_no_bias():
    t = np.arange(0, 5, 0.01)
    force = np.column_stack([np.sin(t), np.zeros_like(t), np.full_like(t, G)])
    bias, _ = gyro_bias(t, force, np.zeros((len(t), 3)), True)
    assert bias is None


def test_the_option_belongs_to_device_recordings(tmp_path):
    from conftest import sp7

    result = sp7("mca", "--scenario", "braking", "--gyro-bias", "auto", "--out", tmp_path / "a")
    assert result.returncode == 2 and "--gyro-bias" in result.stderr
    assert not (tmp_path / "a").exists()


def test_still_windows_that_disagree_tell_no_bias():
    """Standing still, then turning on the spot at 2 deg/s: no bias, a rotation."""
    t = np.arange(0, 10, 0.01)
    force = np.tile([0.0, 0.0, G], (len(t), 1))
    rates = np.zeros((len(t), 3))
    rates[t > 5, 2] = np.radians(2.0)
    bias, seconds = gyro_bias(t, force, rates, True)
    assert bias is None and seconds > 5
