"""Recordings as they come: column mapping, units, frames, Euler rates, specific force, the
phone, FlightGear and X-Plane readers, plausibility warnings and gap reports. Each format is
tested on a small file written here in that format, from a motion known in closed form."""

import math
import zipfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from pydrake.math import RollPitchYaw

from sp7_drake.input_errors import MotionInputError
from sp7_drake.motion.flightgear import ProtocolError
from sp7_drake.motion.gaps import gap_line, gap_summary
from sp7_drake.motion.options import OptionError, ReadOptions, Units, parse_columns, parse_units
from sp7_drake.motion.plausibility import warnings_of
from sp7_drake.motion.readers import read_motion, read_recording
from sp7_drake.frames import rpy_matrices
from sp7_drake.motion.recording import (
    Recording, body_rates_from_rpy_rates, to_kinematic_motion, to_raw_motion)
from sp7_drake.motion.signal import RawMotion, resample
from sp7_drake.units import FOOT
from sp7_drake.units import STANDARD_GRAVITY as G

FT = FOOT


def read_kinematic(path, fmt="native", options=None) -> RawMotion:
    """What the vehicle did (kinematic acceleration, body rates) as a reader recorded it: the
    readers' mappings are checked on this; the MCA's input (specific force) in the tests of
    test_specific_force.py."""
    return to_kinematic_motion(read_recording(path, fmt, options))


def write(path: Path, text: str) -> Path:
    path.write_text(text, encoding="utf-8")
    return path


def gravity_in(rpy) -> np.ndarray:
    """Specific force [m/s^2] in V of a vehicle at rest with Drake RollPitchYaw rpy."""
    return rpy_matrices(np.array([rpy]))[0].T @ np.array([0.0, 0.0, G])


# --- conversions ----------------------------------------------------------------------------

@given(st.lists(st.floats(-1.2, 1.2), min_size=3, max_size=3),
       st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=3))
def test_body_rates_from_euler_rates_equal_drakes(rpy, rpy_dot):
    ours = body_rates_from_rpy_rates(np.array([rpy]), np.array([rpy_dot]))[0]
    drake = RollPitchYaw(rpy).CalcAngularVelocityInChildFromRpyDt(rpy_dot)
    np.testing.assert_allclose(ours, drake, atol=1e-12)


@given(st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=3))
def test_specific_force_at_rest_is_no_acceleration_with_the_attitude(rpy):
    t = np.arange(5) * 0.01
    f = np.tile(gravity_in(rpy), (5, 1))
    rec = Recording(t=t, acceleration=f, specific_force=True, rates=np.zeros((5, 3)),
                    attitude=np.tile(rpy, (5, 1)))
    np.testing.assert_allclose(to_kinematic_motion(rec).values, 0.0, atol=1e-12)
    np.testing.assert_array_equal(to_raw_motion(rec).values[:, :3], f)  # the MCA takes f


def test_specific_force_on_a_slope_without_attitude_gives_no_acceleration():
    """The initial tilt comes from the first half second of specific force."""
    t = np.arange(200) * 0.01
    f = np.tile(gravity_in([0.05, -0.08, 0.0]), (200, 1))
    rec = Recording(t=t, acceleration=f, specific_force=True, rates=np.zeros((200, 3)))
    np.testing.assert_allclose(to_kinematic_motion(rec).values, 0.0, atol=1e-12)


def test_specific_force_braking_on_the_level_is_the_deceleration():
    t = np.arange(100) * 0.01
    f = np.tile([-3.0, 0.0, G], (100, 1))
    f[:60, 0] = 0.0   # at rest for the first 0.5 s: the initial tilt is level
    rec = Recording(t=t, acceleration=f, specific_force=True, rates=np.zeros((100, 3)))
    np.testing.assert_allclose(to_kinematic_motion(rec).values[:, 0], f[:, 0], atol=1e-12)


# --- the column mapping ---------------------------------------------------------------------

def test_parse_columns_and_units_refuse_what_they_do_not_know():
    assert parse_columns("t=Time, fx=Acc X") == {"t": "Time", "fx": "Acc X"}
    assert parse_units("time=ms,acc=g,rate=deg/s") == Units("ms", "g", "deg/s", "rad")
    for text, match in (("q=Time", "unknown quantity 'q'"), ("t", "QUANTITY=COLUMN"),
                        ("t=a,t=b", "twice")):
        with pytest.raises(OptionError, match=match):
            parse_columns(text)
    with pytest.raises(OptionError, match="acceleration unit 'furlong'"):
        parse_units("acceleration=furlong")


def test_mapped_csv_with_units_frd_and_extra_columns_equals_native(tmp_path):
    """ms, g, deg/s, aircraft axes and an ignored column -> the native values in SI, V."""
    rows = ["Time,AccX,AccY,AccZ,GyrX,GyrY,GyrZ,Speed"]
    native = ["t,ax,ay,az,wx,wy,wz"]
    for k in range(20):
        a = (0.1 * k, 0.02 * k, -0.05)
        w = (1.0, 2.0 * k, -3.0)  # deg/s in FRD
        rows.append(f"{10 * k},{a[0]},{a[1]},{a[2]},{w[0]},{w[1]},{w[2]},99")
        native.append(f"{0.01 * k},{a[0] * G},{-a[1] * G},{-a[2] * G},{math.radians(w[0])},"
                      f"{-math.radians(w[1])},{-math.radians(w[2])}")
    mapped = write(tmp_path / "m.csv", "\n".join(rows) + "\n")
    options = ReadOptions(columns=parse_columns(
        "t=Time,ax=AccX,ay=AccY,az=AccZ,wx=GyrX,wy=GyrY,wz=GyrZ"),
        units=parse_units("time=ms,acceleration=g,rate=deg/s"), frame="frd")
    ours = read_kinematic(mapped, "csv", options)
    reference = read_kinematic(write(tmp_path / "n.csv", "\n".join(native) + "\n"))
    np.testing.assert_allclose(ours.t, reference.t, atol=1e-12)
    np.testing.assert_allclose(ours.values, reference.values, atol=1e-9)


def test_mapped_csv_euler_rates_and_iso_time(tmp_path):
    rows = ["when;roll;pitch;yaw;droll;dpitch;dyaw;fx;fy;fz"]
    rpy = np.array([0.1, -0.2, 0.3])
    rpy_dot = np.array([0.05, 0.1, -0.2])
    for k in range(10):
        angles = rpy + rpy_dot * 0.1 * k
        f = gravity_in(angles)
        rows.append(f"2026-01-01T10:00:{0.1 * k:04.1f}Z;" + ";".join(
            f"{v:.12f}".replace(".", ",") for v in (*angles, *rpy_dot, *f)))
    path = write(tmp_path / "e.csv", "\n".join(rows) + "\n")
    options = ReadOptions(columns=parse_columns(
        "t=when,roll=roll,pitch=pitch,yaw=yaw,wx=droll,wy=dpitch,wz=dyaw,fx=fx,fy=fy,fz=fz"),
        units=Units(time="iso"), rates="euler")
    raw = read_kinematic(path, "csv", options)
    np.testing.assert_allclose(raw.t, np.arange(10) * 0.1, atol=1e-9)
    np.testing.assert_allclose(raw.values[:, :3], 0.0, atol=1e-9)  # at rest: f is gravity
    expected = body_rates_from_rpy_rates(rpy[None] + rpy_dot[None] * 0.1 * np.arange(10)[:, None],
                                         np.tile(rpy_dot, (10, 1)))
    np.testing.assert_allclose(raw.values[:, 3:], expected, atol=1e-9)


@pytest.mark.parametrize("columns, match", [
    ("t=T,fx=A,fy=B,fz=C,ax=D,wx=E,wy=F,wz=H", "not both"),
    ("t=T,fx=A,fy=B,wx=E,wy=F,wz=H", "all three"),
    ("fx=A,fy=B,fz=C,wx=E,wy=F,wz=H", "time column"),
    ("t=T,fx=A,fy=B,fz=C", "angular rates"),
])
def test_mapping_that_cannot_be_used_is_refused(tmp_path, columns, match):
    path = write(tmp_path / "m.csv", "T,A,B,C,D,E,F,H\n0,0,0,0,0,0,0,0\n1,0,0,0,0,0,0,0\n")
    with pytest.raises(OptionError, match=match):
        read_recording(path, "csv", ReadOptions(columns=parse_columns(columns)))


def test_mapped_column_missing_from_the_file_names_what_it_has(tmp_path):
    path = write(tmp_path / "m.csv", "T,A,B,C,E,F,H\n0,0,0,0,0,0,0\n1,0,0,0,0,0,0\n")
    with pytest.raises(MotionInputError, match=r"m.csv:1: missing column\(s\) 'Z'.*'T'"):
        read_recording(path, "csv", ReadOptions(columns=parse_columns(
            "t=T,ax=A,ay=B,az=Z,wx=E,wy=F,wz=H")))


def test_bad_cell_in_a_mapped_column_names_line_and_column_but_others_are_ignored(tmp_path):
    path = write(tmp_path / "m.csv", "T,A,B,C,E,F,H,note\n0,0,0,0,0,0,0,hello\n"
                 "\n1,0,x,0,0,0,0,\n")
    with pytest.raises(MotionInputError, match=r"m.csv:4: column 'B' is not a number: 'x'"):
        read_recording(path, "csv", ReadOptions(columns=parse_columns(
            "t=T,ax=A,ay=B,az=C,wx=E,wy=F,wz=H")))


# --- phones ---------------------------------------------------------------------------------

def phyphox_csv(names, rows, sep=",", decimal="."):
    header = sep.join(f'"{n}"' for n in names)
    body = [sep.join(f"{v:.9E}".replace(".", decimal) for v in row) for row in rows]
    return "\n".join([header, *body]) + "\n"


def test_phyphox_zip_with_g_and_gyroscope_on_their_own_time_bases(tmp_path):
    """Lying flat, top forward, braking at 2 m/s^2 while turning left at 0.1 rad/s."""
    t_acc = np.arange(0, 2.0, 0.01)
    t_gyr = np.arange(0.005, 2.0, 0.0125)
    # device: x right (= -y_V), y top (= x_V), z up; braking -> a_V = (-2, 0, 0)
    acc_rows = [(t, 0.0, -2.0 if t >= 1.0 else 0.0, G) for t in t_acc]
    gyr_rows = [(t, 0.0, 0.0, 0.1) for t in t_gyr]
    export = tmp_path / "drive.zip"
    with zipfile.ZipFile(export, "w") as z:
        z.writestr("Accelerometer.csv", phyphox_csv(
            ["Time (s)", "Acceleration x (m/s^2)", "Acceleration y (m/s^2)",
             "Acceleration z (m/s^2)", "Absolute acceleration (m/s^2)"],
            [(*r, 0.0) for r in acc_rows], sep=";", decimal=","))
        z.writestr("Gyroscope.csv", phyphox_csv(
            ["Time (s)", "Gyroscope x (rad/s)", "Gyroscope y (rad/s)", "Gyroscope z (rad/s)"],
            gyr_rows, sep="\t"))
        z.writestr("meta/time.csv", '"event","experiment time"\n"START",0\n')
    rec = read_recording(export, "phyphox")
    assert rec.specific_force and rec.t[0] >= t_gyr[0] and rec.t[-1] <= t_gyr[-1]
    np.testing.assert_allclose(rec.rates, np.tile([0.0, 0.0, 0.1], (len(rec.t), 1)), atol=1e-9)
    raw = to_kinematic_motion(rec)
    braking = raw.t >= 1.0
    # yaw only (no tilt), so gravity stays on z and the deceleration reads -2 on x.
    np.testing.assert_allclose(raw.values[braking, 0], -2.0, atol=1e-6)
    np.testing.assert_allclose(raw.values[:, 1:3], 0.0, atol=1e-6)
    assert any("interpolated" in note for note in rec.notes)


def test_phyphox_with_g_and_a_wrong_mount_is_pointed_out(tmp_path):
    names = ["Time (s)", "Acceleration x (m/s^2)", "Acceleration y (m/s^2)",
             "Acceleration z (m/s^2)"]
    path = write(tmp_path / "Raw Data.csv", phyphox_csv(
        names, [(0.01 * k, 0.0, G, 0.0) for k in range(50)]))  # upright: gravity on y
    flat = read_recording(path, "phyphox")
    assert any("is the mount right" in n for n in flat.notes)
    upright = read_recording(path, "phyphox", ReadOptions(mount="upright"))
    assert not any("is the mount right" in n for n in upright.notes)
    np.testing.assert_allclose(to_kinematic_motion(upright).values[:, :3], 0.0, atol=1e-9)
    assert any("no gyroscope" in n for n in upright.notes)


def test_phyphox_linear_acceleration_upright_maps_every_axis(tmp_path):
    """Upright in a holder (screen facing the occupant): the screen's normal z points back
    (-x of V), its top y up (z of V), its right x to the occupant's right (-y of V)."""
    names = ["Time (s)", "Linear Acceleration x (m/s^2)", "Linear Acceleration y (m/s^2)",
             "Linear Acceleration z (m/s^2)", "Gyroscope x (rad/s)", "Gyroscope y (rad/s)",
             "Gyroscope z (rad/s)"]
    path = write(tmp_path / "Raw Data.csv", phyphox_csv(
        names, [(0.01 * k, 0.5, 0.25, -2.0, 0.1, 0.2, 0.3) for k in range(20)]))
    rec = read_recording(path, "phyphox", ReadOptions(mount="upright"))
    raw = to_kinematic_motion(rec)
    assert not rec.specific_force
    np.testing.assert_allclose(raw.values[0], [2.0, -0.5, 0.25, -0.3, -0.1, 0.2], atol=1e-9)


@pytest.mark.parametrize("unit, scale", [("rad/s", 1.0), ("deg/s", math.pi / 180.0)])
def test_phyphox_reads_the_gyroscope_in_the_unit_its_header_names(tmp_path, unit, scale):
    names = ["Time (s)", "Linear Acceleration x (m/s^2)", "Linear Acceleration y (m/s^2)",
             "Linear Acceleration z (m/s^2)", *[f"Gyroscope {a} ({unit})" for a in "xyz"]]
    path = write(tmp_path / "Raw Data.csv", phyphox_csv(
        names, [(0.01 * k, 0.0, 0.0, 0.0, 10.0, -20.0, 30.0) for k in range(20)]))
    rec = read_recording(path, "phyphox")
    # lying flat (the default mount): V's x, y, z are the phone's y, -x, z
    np.testing.assert_allclose(rec.rates[0], np.array([-20.0, -10.0, 30.0]) * scale)
    assert not any("no gyroscope" in n for n in rec.notes)


def test_phyphox_refuses_a_gyroscope_unit_it_does_not_know(tmp_path):
    names = ["Time (s)", "Linear Acceleration x (m/s^2)", "Linear Acceleration y (m/s^2)",
             "Linear Acceleration z (m/s^2)", *[f"Gyroscope {a} (rpm)" for a in "xyz"]]
    path = write(tmp_path / "Raw Data.csv", phyphox_csv(
        names, [(0.01 * k, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0) for k in range(20)]))
    with pytest.raises(MotionInputError, match=r"Raw Data.csv:1.*'Gyroscope x \(rpm\)'"):
        read_recording(path, "phyphox")


SENSORLOG_HEADER = ("loggingTime(txt),loggingSample(N),motionTimestamp_sinceReboot(s),"
                    "motionUserAccelerationX(G),motionUserAccelerationY(G),"
                    "motionUserAccelerationZ(G),motionRotationRateX(rad/s),"
                    "motionRotationRateY(rad/s),motionRotationRateZ(rad/s),motionGravityX(G),"
                    "motionGravityY(G),motionGravityZ(G),motionYaw(rad)")


def test_sensorlog_user_acceleration_has_the_ios_sign(tmp_path):
    """Flat, top forward, accelerating forward at 0.2 g: Core Motion reports
    userAcceleration.y = -0.2 (opposite to the motion) and gravity (0, 0, -1)."""
    rows = [SENSORLOG_HEADER]
    for k in range(40):
        rows.append(f"2026-01-01 10:00:00.{k:03d},{k},{1000 + 0.01 * k:.2f},0,-0.2,0,"
                    f"0,0,0.05,0,0,-1,0.1")
    rows.append(rows[-1])  # Core Motion repeats a sample now and then
    rec = read_recording(write(tmp_path / "s.csv", "\n".join(rows) + "\n"), "sensorlog")
    assert len(rec.t) == 40 and rec.specific_force   # from Core Motion's gravity
    # the specific force in V: 0.2 g forward, gravity's reaction up
    np.testing.assert_allclose(rec.acceleration, np.tile([0.2 * G, 0.0, G], (40, 1)), atol=1e-9)
    np.testing.assert_allclose(rec.rates[:, 2], 0.05)                   # yaw left
    assert any("repeating" in n for n in rec.notes)
    assert not any("mount" in n for n in rec.notes)


def test_a_recorded_stop_is_cued_at_neutral_despite_a_gyroscope_bias(tmp_path):
    """A car standing still for 60 s, the phone flat, Core Motion's rates with a 0.5 deg/s
    bias: integrated from a level start, the attitude would drift 30 deg and the platform
    be held tilted; with Core Motion's gravity the specific force stays (0, 0, g) and the
    bias only passes the rotational high-pass, which washes it out."""
    from sp7_drake.mca.batch import run_batch
    from sp7_drake.mca.params import ClassicalMcaParams, neutral_pose

    bias = math.radians(0.5)
    rows = [SENSORLOG_HEADER] + [
        f"2026-01-01 10:00:00,{k},{1000 + 0.01 * k:.2f},0,0,0,{bias},{bias},0,0,0,-1,0"
        for k in range(6000)]
    path = write(tmp_path / "stop.csv", "\n".join(rows) + "\n")
    rec = read_recording(path, "sensorlog")
    assert any("nothing integrated" in n for n in rec.notes)
    params = ClassicalMcaParams()
    motion = resample(read_motion(path, "sensorlog"), params.sample_rate_hz)
    reference = run_batch(params, motion.values).platform_reference[0]
    last = reference[-int(5 * params.sample_rate_hz):, :6] - np.array(neutral_pose(params))
    assert np.abs(last[:, 3:5]).max() < math.radians(0.2)   # roll, pitch at neutral
    assert np.abs(last[:, :2]).max() < 1e-3


def test_sensorlog_raw_accelerometer_is_minus_specific_force(tmp_path):
    """Raw sensors only: the accelerometer reads -f/g ((0, 0, -1) lying face up)."""
    header = ("accelerometerTimestamp_sinceReboot(s),accelerometerAccelerationX(G),"
              "accelerometerAccelerationY(G),accelerometerAccelerationZ(G),gyroRotationX(rad/s),"
              "gyroRotationY(rad/s),gyroRotationZ(rad/s)")
    rows = [header] + [f"{500 + 0.01 * k:.2f},0,{-0.2 if k >= 60 else 0},-1,0,0,0"
                       for k in range(100)]
    rec = read_recording(write(tmp_path / "raw.csv", "\n".join(rows) + "\n"), "sensorlog")
    raw = to_kinematic_motion(rec)
    assert rec.specific_force
    np.testing.assert_allclose(raw.values[:, 0], np.where(np.arange(100) >= 60, 0.2 * G, 0.0),
                               atol=1e-9)
    np.testing.assert_allclose(raw.values[:, 1:], 0.0, atol=1e-9)


def test_sensorlog_without_motion_columns_is_refused_naming_them(tmp_path):
    path = write(tmp_path / "s.csv", "loggingTime(txt),locationSpeed(m/s)\nx,1\ny,2\n")
    with pytest.raises(MotionInputError, match="motionUserAccelerationX"):
        read_recording(path, "sensorlog")


# --- FlightGear -----------------------------------------------------------------------------

def test_flightgear_log_of_the_shipped_protocol(tmp_path):
    """Level flight in a steady bank: roll 20 deg, heading rate 5 deg/s, pilot specific force
    of a coordinated turn (along body -z only, 1/cos(20 deg) g)."""
    roll, psi_dot = math.radians(20.0), 5.0
    rows = []
    for k in range(30):
        heading = 90.0 + psi_dot * 0.02 * k
        fz_fps = -G / math.cos(roll) / FT
        rows.append(f"{0.02 * k:.4f},0.00000,0.00000,{fz_fps:.5f},20.00000,0.00000,"
                    f"{heading:.5f},0.00000,0.00000,{psi_dot:.5f}")
    rec = read_recording(write(tmp_path / "fg.csv", "\n".join(rows) + "\n"), "flightgear")
    raw = to_kinematic_motion(rec)
    # body rates of a level turn, FRD (p, q, r) = psi_dot (0, sin(roll), cos(roll)); in V
    # (x forward, y left, z up) the last two change sign
    expected = np.radians(psi_dot) * np.array([0.0, -math.sin(roll), -math.cos(roll)])
    np.testing.assert_allclose(raw.values[:, 3:], np.tile(expected, (30, 1)), atol=1e-6)
    # kinematic acceleration: the centripetal g tan(roll), horizontal
    world = (rpy_matrices(rec.attitude) @ raw.values[:, :3, None])[:, :, 0]
    np.testing.assert_allclose(np.linalg.norm(world[:, :2], axis=1), G * math.tan(roll),
                               rtol=1e-4)
    np.testing.assert_allclose(world[:, 2], 0.0, atol=1e-3)
    # flying east (heading 90 deg) in a right bank, the turn pulls to the south: in the z-up
    # world of V's attitude (x north, y west) that is -x
    np.testing.assert_allclose(world[0, :2], [-G * math.tan(roll), 0.0], atol=1e-3)


def test_flightgear_own_protocol_with_body_rates_factors_and_a_preamble(tmp_path):
    protocol = write(tmp_path / "mine.xml", """<?xml version="1.0"?>
<PropertyList><generic><output><var_separator>tab</var_separator>
 <chunk><node>/fdm/jsbsim/velocities/r-rad_sec</node></chunk>
 <chunk><node>/sim/time/elapsed-sec</node></chunk>
 <chunk><node>/accelerations/pilot/x-accel-fps_sec</node><factor>0.3048</factor></chunk>
 <chunk><node>/accelerations/pilot/y-accel-fps_sec</node><factor>0.3048</factor></chunk>
 <chunk><node>/accelerations/pilot/z-accel-fps_sec</node><factor>0.3048</factor></chunk>
 <chunk><node>/fdm/jsbsim/velocities/p-rad_sec</node></chunk>
 <chunk><node>/fdm/jsbsim/velocities/q-rad_sec</node></chunk>
 <chunk><node>/position/altitude-ft</node></chunk>
</output></generic></PropertyList>""")
    rows = ["r\tt\tax\tay\taz\tp\tq\talt"]  # a preamble header line
    for k in range(20):  # at rest for 0.5 s, then thrusting at 2 m/s^2, yawing right
        rows.append(f"0.1\t{0.05 * k}\t{2.0 if k > 10 else 0.0}\t0.0\t{-G}\t0.0\t0.0\t1000")
    rec = read_recording(write(tmp_path / "fg.tsv", "\n".join(rows) + "\n"), "flightgear",
                         ReadOptions(protocol=protocol))
    raw = to_kinematic_motion(rec)
    np.testing.assert_allclose(raw.values[:, 0], np.where(np.arange(20) > 10, 2.0, 0.0),
                               atol=1e-9)
    np.testing.assert_allclose(raw.values[:, 1:3], 0.0, atol=1e-9)  # yaw does not tilt
    np.testing.assert_allclose(raw.values[:, 3:], np.tile([0, 0, -0.1], (20, 1)), atol=1e-12)


def test_flightgear_protocol_without_the_needed_nodes_is_refused(tmp_path):
    protocol = write(tmp_path / "p.xml", "<PropertyList><generic><output><chunk><node>"
                     "/sim/time/elapsed-sec</node></chunk></output></generic></PropertyList>")
    log = write(tmp_path / "fg.csv", "0\n1\n")
    with pytest.raises(ProtocolError, match="p.xml: specific force missing"):
        read_recording(log, "flightgear", ReadOptions(protocol=protocol))


# --- X-Plane Data Output --------------------------------------------------------------------

def xplane_data_txt(rows) -> str:
    tokens = ["_real,_time", "_totl,_time", "_Mach,ratio", "Gload,norml", "Gload,axial",
              "Gload,_side", "____Q,deg/s", "____P,deg/s", "____R,deg/s", "pitch,__deg",
              "_roll,__deg", "hding,_true"]
    head = "".join(f"{t:>13s} | " for t in tokens)
    body = ["".join(f"{v:13.5f} | " for v in row) for row in rows]
    return "\r\n" + "\r\n".join([head, *body]) + "\r\n"


def test_xplane_data_output_take_off_roll(tmp_path):
    """Thrust (axial load forward-negative) on the level, a slight right yaw rate."""
    rows = [(0.05 * k, 100 + 0.05 * k, 0.1, 1.0, -0.25, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 90.0)
            for k in range(30)]
    rec = read_recording(write(tmp_path / "Data.txt", xplane_data_txt(rows)), "xplane-data")
    raw = to_kinematic_motion(rec)
    np.testing.assert_allclose(raw.values[:, :3], np.tile([0.25 * G, 0, 0], (30, 1)),
                               atol=1e-9)
    np.testing.assert_allclose(raw.values[:, 5], -math.radians(2.0), atol=1e-12)


def test_xplane_data_output_loads_agree_with_its_attitude_at_rest(tmp_path):
    """Parked nose up 5 deg, right wing down 10 deg: the felt loads are the tilted gravity
    (normal cos(roll) cos(pitch), axial forward-negative -sin(pitch), side right-negative
    sin(roll) cos(pitch)), so the acceleration is zero; P, Q, R keep their aircraft signs."""
    pitch, roll = math.radians(5.0), math.radians(10.0)
    normal, axial = math.cos(roll) * math.cos(pitch), -math.sin(pitch)
    side = math.sin(roll) * math.cos(pitch)
    rows = [(0.05 * k, 0.05 * k, 0.0, normal, axial, side, 2.0, 3.0, 0.0, 5.0, 10.0, 30.0)
            for k in range(30)]  # Q = 2 (nose up), P = 3 (right wing down) deg/s
    rec = read_recording(write(tmp_path / "Data.txt", xplane_data_txt(rows)), "xplane-data")
    np.testing.assert_allclose(rec.attitude[0], np.radians([10.0, -5.0, -30.0]), atol=1e-9)
    raw = to_kinematic_motion(rec)
    np.testing.assert_allclose(raw.values[:, :3], 0.0, atol=1e-4)
    np.testing.assert_allclose(raw.values[0, 3:], np.radians([3.0, -2.0, 0.0]), atol=1e-9)


def test_xplane_data_output_repeated_header_lines_are_skipped(tmp_path):
    text = xplane_data_txt([(0.05 * k, 0.0, 0.0, 1.0, 0.0, 0.0, 0, 0, 0, 0, 0, 0)
                            for k in range(10)])
    lines = text.strip("\r\n").split("\r\n")
    again = "\r\n".join([lines[0], *lines[1:6], lines[0], *lines[6:]]) + "\r\n"
    assert len(read_recording(write(tmp_path / "Data.txt", again), "xplane-data").t) == 10


def test_xplane_data_output_without_g_loads_is_refused(tmp_path):
    path = write(tmp_path / "Data.txt", "_real,_time | _Vind,_kias |\n0.1 | 50 |\n0.2 | 51 |\n")
    with pytest.raises(MotionInputError, match="Data.txt:1: .*missing Gload,axial"):
        read_recording(path, "xplane-data")


# --- plausibility and gaps ------------------------------------------------------------------

def recording(t, accel, rates=None, specific_force=False) -> Recording:
    rates = np.zeros_like(accel) if rates is None else rates
    return Recording(t=t, acceleration=accel, specific_force=specific_force, rates=rates,
                     source="r.csv")


def test_a_clean_recording_has_no_warning():
    t = np.arange(0, 20, 0.01)
    accel = np.column_stack([np.sin(0.5 * t), 0.3 * np.cos(0.2 * t), 0 * t])
    assert warnings_of(recording(t, accel)) == []


@pytest.mark.parametrize("case, match", [
    ("gravity", "gravity is probably included"),
    ("milliseconds", "looks like milliseconds"),
    ("slow", "below the 20 Hz"),
    ("noise", "aliasing-level noise"),
])
def test_plausibility_warnings(case, match):
    t = np.arange(0, 20, 0.01)
    accel = np.column_stack([np.sin(0.5 * t), 0 * t, 0 * t])
    if case == "gravity":
        accel[:, 2] = G
    elif case == "milliseconds":
        t = t * 1000.0
    elif case == "slow":
        t = t * 10.0
    elif case == "noise":
        accel[:, 1] = np.random.default_rng(0).normal(0.0, 1.0, t.size)
    warnings = warnings_of(recording(t, accel))
    assert len([w for w in warnings if match in w]) == 1, warnings


def test_a_quiet_sensor_is_not_flagged_as_noisy():
    """White sensor noise fills half the band of a still channel; below the floor it is
    harmless."""
    t = np.arange(0, 20, 0.01)
    rng = np.random.default_rng(2)
    accel = np.column_stack([np.sin(0.5 * t), rng.normal(0, 0.02, t.size), 0 * t])
    rates = rng.normal(0, 0.002, (t.size, 3))
    assert warnings_of(recording(t, accel, rates)) == []


def test_epoch_time_is_counted_from_the_first_sample(tmp_path):
    rows = ["t,ax,ay,az,wx,wy,wz"] + [f"{1.7e9 + 0.01 * k:.2f},0,0,0,0,0,0" for k in range(10)]
    rec = read_recording(write(tmp_path / "e.csv", "\n".join(rows) + "\n"))
    np.testing.assert_allclose(rec.t, np.arange(10) * 0.01, atol=1e-6)
    assert any("epoch time" in n for n in rec.notes)


def test_gaps_of_a_jittery_10_hz_log_are_judged_against_its_own_step():
    rng = np.random.default_rng(1)
    t = np.cumsum(0.1 + rng.uniform(-0.002, 0.002, 600))
    t = np.concatenate([t[:300], t[300:] + 1.0])  # one real gap of ~1.1 s
    raw = RawMotion(t=t, values=np.zeros((600, 6)), source="fg.csv")
    signal = resample(raw, 125.0)
    summary = gap_summary(signal)
    assert summary["count"] == 1 and summary["listed"] == 1
    assert summary["longest_s"] == pytest.approx(t[300] - t[299], abs=1e-6)
    assert summary["median_step_s"] == pytest.approx(0.1, abs=0.003)
    assert gap_line(signal).count("\n") == 0 and "1 input gap " in gap_line(signal)


def test_gap_values_keep_enough_digits():
    t = np.array([0.0, 0.1, 0.2, 0.300004, 0.4, 0.5, 1.5])
    signal = resample(RawMotion(t=t, values=np.zeros((7, 6)), source="x"), 100.0,
                      max_gap_s=0.1)
    s = gap_summary(signal)
    assert s["gaps"] == [[0.2, 0.100004], [0.5, 1.0]]
    assert s["count"] == 2 and s["longest_s"] == 1.0 and "at t = 0.5 s" in gap_line(signal)


# --- bad input through the command: exit 2, the file named, no traceback, nothing written ---

def _hostile(tmp_path: Path, case: str) -> tuple[list[str], str]:
    header = "T,A,B,C,E,F,H"
    mapping = ["--columns", "t=T,fx=A,fy=B,fz=C,wx=E,wy=F,wz=H"]
    good = "\n".join([header] + [f"{0.01 * k},0,0,9.8,0,0,0" for k in range(50)]) + "\n"
    if case == "corrupt-zip-member":
        path = tmp_path / "x.zip"
        with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED) as z:
            z.writestr("Raw Data.csv", phyphox_csv(
                ["Time (s)", "Acceleration x (m/s^2)", "Acceleration y (m/s^2)",
                 "Acceleration z (m/s^2)"], [(0.01 * k, 0, 0, G) for k in range(500)]))
        data = bytearray(path.read_bytes())
        data[60:90] = b"\x00" * 30  # inside the compressed member
        path.write_bytes(bytes(data))
        return [str(path), "--format", "phyphox"], "x.zip"
    if case in ("two-char-separator", "nan-factor"):
        chunk = "<chunk><node>{}</node>{}</chunk>"
        nodes = ["/sim/time/elapsed-sec"] + [f"/accelerations/pilot/{a}-accel-fps_sec"
                                             for a in "xyz"] + \
            [f"/fdm/jsbsim/velocities/{a}-rad_sec" for a in "pqr"]
        extra = ["<factor>nan</factor>" if case == "nan-factor" and k == 1 else ""
                 for k in range(len(nodes))]
        sep = "::" if case == "two-char-separator" else ","
        protocol = write(tmp_path / "p.xml", "<PropertyList><generic><output><var_separator>"
                         f"{sep}</var_separator>" + "".join(chunk.format(n, e) for n, e in
                                                            zip(nodes, extra))
                         + "</output></generic></PropertyList>")
        log = write(tmp_path / "fg.csv", "0,0,0,-32,0,0,0\n1,0,0,-32,0,0,0\n")
        return [str(log), "--format", "flightgear", "--protocol", str(protocol)], "p.xml"
    if case == "one-sample-left":
        rows = [SENSORLOG_HEADER] + ["x,1,1000.0,0,0,0,0,0,0,0,0,-1,0"] * 3
        return [str(write(tmp_path / "s.csv", "\n".join(rows) + "\n")), "--format",
                "sensorlog"], "s.csv"
    if case == "huge-value":
        text = good.replace("0.2,0,0,9.8", "0.2,1e308,0,9.8")
        return [str(write(tmp_path / "h.csv", text)), *mapping], "h.csv:22"
    if case == "huge-rate-in-deg":
        text = good.replace("0.3,0,0,9.8,0", "0.3,0,0,9.8,1e300")
        return [str(write(tmp_path / "h.csv", text)), *mapping, "--units", "rate=deg/s"], \
            "h.csv:32"
    if case == "mapping-not-utf8":
        (tmp_path / "m.yaml").write_bytes(b"\xff\xfecolumns: {}\n")
        return [str(write(tmp_path / "g.csv", good)), "--columns", str(tmp_path / "m.yaml")], \
            "m.yaml:1"
    if case == "mount-with-attitude":
        text = "\n".join(["T,A,B,C,E,F,H,R,P"] + [f"{0.01 * k},0,0,9.8,0,0,0,0,0"
                                                 for k in range(50)]) + "\n"
        return [str(write(tmp_path / "a.csv", text)), "--columns",
                "t=T,fx=A,fy=B,fz=C,wx=E,wy=F,wz=H,roll=R,pitch=P", "--mount", "flat"], \
            "--mount"
    if case == "one-column-twice":
        return [str(write(tmp_path / "g.csv", good)), "--columns",
                "t=T,fx=A,fy=A,fz=C,wx=E,wy=F,wz=H"], "'A' is given for both fx and fy"
    if case == "file-and-scenario":
        return ["--scenario", "braking", "--columns", "t=T"], "--columns"
    raise AssertionError(case)


@pytest.mark.parametrize("case", ["corrupt-zip-member", "two-char-separator", "nan-factor",
                                  "one-sample-left", "huge-value", "huge-rate-in-deg",
                                  "mapping-not-utf8", "mount-with-attitude",
                                  "one-column-twice", "file-and-scenario"])
def test_bad_recordings_exit_2_naming_the_file(tmp_path, capsys, case):
    from sp7_drake.cli import main

    argv, expect = _hostile(tmp_path, case)
    out = tmp_path / "out"
    assert main(["mca", *argv, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert expect in err and "Traceback" not in err, err
    assert not out.exists()
