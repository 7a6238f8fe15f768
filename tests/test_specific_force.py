"""Specific force as the MCA's input: constructed motions with known answers, and the
conversion of kinematic acceleration."""

import dataclasses
import math

import numpy as np
import pytest

from sp7_drake.mca.batch import run_batch
from sp7_drake.mca.params import ClassicalMcaParams
from sp7_drake.motion.attitude import LEVEL_TIME_CONSTANT_S
from sp7_drake.motion.readers import read_native_csv
from sp7_drake.motion.signal import rest_motion
from sp7_drake.units import STANDARD_GRAVITY as G

FS = 125.0
PARAMS = ClassicalMcaParams()


def smoothstep(t, t0, duration):
    x = np.clip((t - t0) / duration, 0.0, 1.0)
    return x * x * (3 - 2 * x)


def coordinated_turn(bank_deg=30.0, speed_m_s=60.0, seconds=40.0):
    """An aircraft rolling into a steady coordinated turn (2..5 s) and holding it: no
    sideways specific force at any time, f_z = g / cos(bank), body rates of the bank and
    the turn (yaw rate g tan(bank) / V about the vertical)."""
    t = np.arange(0, seconds, 1 / FS)
    bank = math.radians(bank_deg) * smoothstep(t, 2.0, 3.0)
    bank_rate = np.gradient(bank, t)
    yaw_rate = G * np.tan(bank) / speed_m_s
    motion = np.zeros((len(t), 6))
    motion[:, 2] = G / np.cos(bank)
    motion[:, 3] = bank_rate
    motion[:, 4] = yaw_rate * np.sin(bank)
    motion[:, 5] = yaw_rate * np.cos(bank)
    return t, motion


def test_a_coordinated_turn_gives_no_sustained_sideways_tilt():
    t, motion = coordinated_turn()
    tilt = run_batch(PARAMS, motion).tilt[0]
    after = t > 5.0
    assert np.abs(np.degrees(tilt[after, 0])).max() <= 0.3
    assert np.abs(np.degrees(tilt[after, 1])).max() <= 0.3


def test_the_same_turn_as_kinematic_acceleration_would_tilt_sideways():
    """Read as acceleration without gravity, the turn's centripetal acceleration in the
    body (g sin(bank) sideways) asks for a sustained sideways tilt: why the MCA takes
    specific force."""
    t, motion = coordinated_turn()
    bank = math.radians(30.0) * smoothstep(t, 2.0, 3.0)
    kinematic_as_force = motion.copy()
    kinematic_as_force[:, 1] = G * np.sin(bank)
    tilt = run_batch(PARAMS, kinematic_as_force).tilt[0]
    assert np.degrees(np.abs(tilt[t > 20.0, 0])).min() > 1.0


def test_braking_tilts_the_platform_nose_down():
    """Braking at 2 m/s^2: the occupant feels pushed forward (f_x < 0); the tilt pitches
    the platform nose down (positive RollPitchYaw pitch), as far as the scaled force asks."""
    motion = rest_motion(int(30 * FS))
    motion[int(2 * FS):, 0] = -2.0
    tilt = run_batch(PARAMS, motion).tilt[0]
    target = math.asin(PARAMS.scaling.surge.gain * 2.0 / G)
    assert tilt[-1, 1] == pytest.approx(target, rel=1e-3)
    assert np.all(tilt[:, 1] >= -1e-12)


@pytest.mark.parametrize("gain, slope_deg", [(0.2, 5.0), (1.0, 3.0), (1.0, 10.0)])
def test_a_car_at_rest_on_a_slope_gets_the_slope_as_sustained_tilt(gain, slope_deg):
    """Parked nose down on a slope theta the accelerometer reads (-g sin theta, 0,
    g cos theta); the platform's sustained pitch is the slope's (asin of the scaled
    force), within the tilt budget."""
    params = dataclasses.replace(PARAMS, scaling=dataclasses.replace(
        PARAMS.scaling, surge=dataclasses.replace(PARAMS.scaling.surge, gain=gain,
                                                  knee_min=-20.0, knee_max=20.0)))
    theta = math.radians(slope_deg)
    motion = rest_motion(int(60 * FS))
    motion[int(1 * FS):, 0] = -G * math.sin(theta)
    motion[int(1 * FS):, 2] = G * math.cos(theta)
    reference = run_batch(params, motion)
    budget = math.radians(params.tilt.pitch.max_angle_deg)
    expected = min(math.asin(gain * math.sin(theta)), budget)
    assert reference.tilt[0, -1, 1] == pytest.approx(expected, rel=1e-3)
    assert reference.platform_reference[0, -1, 4] == pytest.approx(expected, rel=1e-3)


def test_at_rest_the_platform_stays_at_neutral():
    reference = run_batch(PARAMS, rest_motion(2000)).platform_reference[0]
    np.testing.assert_array_equal(reference, np.tile(reference[0], (2000, 1)))
    assert reference[0, 2] == pytest.approx(PARAMS.neutral.heave_mm * 1e-3)


def test_kinematic_native_csv_is_converted_with_the_integrated_attitude(tmp_path):
    """t,ax,ay,az,wx,wy,wz: at rest it reads (0, 0, g); after pitching nose down (pitch rate
    0.1 rad/s for 1 s) and stopping, gravity's share shows along x, with the tilt the
    level-referenced attitude keeps: d(theta)/dt = w - theta / tau (small angles)."""
    t = np.arange(0, 3.0, 0.01)
    wy = np.where((t >= 1.0) & (t < 2.0), 0.1, 0.0)
    rows = ["t,ax,ay,az,wx,wy,wz"] + [f"{float(ti)!r},0,0,0,0,{float(w)!r},0"
                                     for ti, w in zip(t, wy)]
    path = tmp_path / "kinematic.csv"
    path.write_text("\n".join(rows) + "\n")
    raw = read_native_csv(path)
    np.testing.assert_allclose(raw.values[0, :3], [0.0, 0.0, G], atol=1e-12)
    tau = LEVEL_TIME_CONSTANT_S
    theta = 0.1 * tau * (1.0 - math.exp(-1.0 / tau)) * math.exp(-0.99 / tau)  # 1 s, then 0.99 s
    np.testing.assert_allclose(raw.values[-1, :3],
                               [-G * math.sin(theta), 0.0, G * math.cos(theta)], atol=2e-3)
    specific = tmp_path / "specific.csv"
    specific.write_text("t,fx,fy,fz,wx,wy,wz\n0,0,0,9.80665,0,0,0\n1,-1,0,9.80665,0,0,0\n")
    np.testing.assert_array_equal(read_native_csv(specific).values[:, 0], [0.0, -1.0])


def test_braking_is_felt_forward_on_the_platform():
    """Sustained braking: the occupant's perceived (low-passed, otolith) specific force along
    x on the platform has the vehicle's sign, from the tilt."""
    from sp7_drake.mechanism.geometry import Sp7Geometry
    from sp7_drake.perception.judge import judge_cueing
    from sp7_drake.perception.params import PerceptionParams

    motion = rest_motion(int(30 * FS))
    motion[int(2 * FS):, 0] = -2.0
    reference = run_batch(PARAMS, motion).platform_reference[0]
    t = np.arange(len(motion)) / FS
    perception = judge_cueing(PerceptionParams(), t, motion, reference[:, :6],
                              Sp7Geometry().seat_height_m)
    late = t > 20.0
    assert np.all(perception.vehicle[late, 0] < 0.0)
    assert np.all(perception.platform[late, 0] < -0.1)
