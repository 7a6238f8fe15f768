"""Drive identification: the seat-axis model is the twin's seat, the fit recovers known
parameters, and the shipped seat parameters are the fit to the real log."""

import math
import pathlib

import numpy as np
import pytest

from sp7_drake.drives.identification import (SEAT, CommandChain, fit_drive, joint_response,
                                             rate_unit_scale, reference_events, with_drive)
from sp7_drake.drives.joint_drives import drive_arrays
from sp7_drake.drives.params import ActuatorParams
from sp7_drake.live.protocol import Q16, SEAT_RATE_SCALE
from sp7_drake.replay.log import read_controller_log
from sp7_drake.replay.run import replay
from sp7_drake.twin.pipeline import load_pipeline_parts

REPO = pathlib.Path(__file__).resolve().parents[1]
STOP = REPO / "tests" / "data" / "SP7MotionData-20220601183017-stop.log"
INERTIA = 0.4625   # the seat joint's mass-matrix diagonal at the zero pose [kg m^2]


def ramp(speed=0.2, seconds=6.0, hold=0.5):
    """A feeder session as the controller logs it: targets at 60 Hz, frames at 80 Hz."""
    t = np.arange(0.0, seconds, 0.0125)
    sent = np.floor(t * 60.0) / 60.0
    end = 2.0
    q = np.where(t < 0.5, 0.0, np.minimum(sent - 0.5, end - 0.5) * speed)
    v = np.where((t >= 0.5) & (t < end + hold), speed, 0.0)
    return t, np.trunc(q * Q16) / Q16, np.trunc(v * Q16) / Q16


def test_the_seat_axis_model_is_the_whole_twins_seat():
    """joint_response against the controller twin replaying the real log's stop."""
    log = read_controller_log(STOP)
    run = replay(log, load_pipeline_parts(REPO / "diagrams" / "sp7_full.yaml"))
    events = reference_events(log.t, log.qref[:, SEAT], log.qdotref[:, SEAT])
    model = joint_response(drive_arrays(ActuatorParams()), SEAT, INERTIA, *events, log.t,
                           log.q[0, SEAT], log.qdot[0, SEAT] / SEAT_RATE_SCALE)
    difference = np.degrees(model - run.q[:, SEAT])
    assert np.sqrt(np.mean(difference ** 2)) < 0.003, np.sqrt(np.mean(difference ** 2))
    assert np.abs(difference[40:]).max() < 0.01   # after the placement's first 0.5 s


@pytest.mark.parametrize("kff,kpos,delay", [(1.5, 6.0, 0.004), (1.0, 12.0, 0.0),
                                            (2.2, 9.0, 0.008)])
def test_the_fit_recovers_known_parameters_from_noisy_data(kff, kpos, delay):
    truth = with_drive(ActuatorParams(), "seat", velocity_feedforward=kff,
                       position_gain_1_s=kpos, delay_s=delay)
    t, q_ref, v_ref = ramp()
    events = reference_events(t, q_ref, v_ref)
    clean = joint_response(drive_arrays(truth), SEAT, INERTIA, *events, t, 0.0)
    rng = np.random.default_rng(7)
    measured = np.trunc((clean + rng.normal(0.0, 2e-4, t.size)) * Q16) / Q16
    fit = fit_drive(ActuatorParams(), "seat", ("velocity_feedforward", "position_gain_1_s"),
                    (1.3, 8.0), SEAT, INERTIA, *events, t, measured,
                    [0.0, 0.002, 0.004, 0.006, 0.008, 0.010])
    assert fit.delay_s == pytest.approx(delay, abs=0.0021)
    assert fit.values[0] == pytest.approx(kff, rel=0.03)
    assert fit.values[1] == pytest.approx(kpos, rel=0.05)
    assert fit.ci95[0, 0] < fit.values[0] < fit.ci95[0, 1]
    assert fit.rms_rad < 4e-4     # the noise's level: nothing systematic left


def test_a_pid_without_feed_forward_cannot_lead_its_reference():
    """The real seat leads its ramp; a PID (feed-forward 1) lags or at best matches. The
    servo's lead is (kff - 1) v / kpos less what the command chain's delay (~8 ms) takes."""
    t, q_ref, v_ref = ramp(hold=0.0)
    events = reference_events(t, q_ref, v_ref)
    pid = with_drive(ActuatorParams(), "seat", law="pid")
    servo = ActuatorParams()
    on_ramp = (t > 1.5) & (t < 2.0)
    lead_pid = joint_response(drive_arrays(pid), SEAT, INERTIA, *events, t, 0.0) - q_ref
    lead_servo = joint_response(drive_arrays(servo), SEAT, INERTIA, *events, t, 0.0) - q_ref
    expected = (servo.seat.velocity_feedforward - 1.0) * 0.2 / servo.seat.position_gain_1_s
    assert lead_pid[on_ramp].mean() < 0.1 * expected
    assert 0.7 * expected < lead_servo[on_ramp].mean() < expected


def test_the_rate_unit_is_measured_on_steady_motion():
    t = np.arange(0.0, 20.0, 0.0125)
    q = 0.0873 * t
    logged = 625.0 * 0.0873 + np.random.default_rng(3).normal(0.0, 3.0, t.size)
    scale, error, frames = rate_unit_scale(t, q, logged, t > 1.0)
    assert scale == pytest.approx(625.0, abs=3 * error) and error < 1.0
    with pytest.raises(ValueError, match="does not move"):
        rate_unit_scale(t, np.zeros_like(t), logged, t > 1.0)


def test_the_chain_must_match_the_drives_period():
    with pytest.raises(ValueError, match="period"):
        joint_response(drive_arrays(ActuatorParams()), SEAT, INERTIA, [0.0], [0.0], [0.0],
                       [0.0, 1.0], 0.0, chain=CommandChain(drive_period_s=0.001))


def test_the_shipped_seat_parameters_are_the_fit_to_the_real_log():
    import importlib.util
    import sys

    spec = importlib.util.spec_from_file_location(
        "identify_drives", REPO / "analyses" / "identify_drives.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules["identify_drives"] = module
    spec.loader.exec_module(module)
    result = module.identify(quick=True)
    fit = result["servo_fit"]
    seat = ActuatorParams().seat
    for name in ("velocity_feedforward", "position_gain_1_s"):
        lo, hi = fit["ci95"][name]
        assert lo <= getattr(seat, name) <= hi, (name, getattr(seat, name), lo, hi)
    assert fit["rms_deg"] < 0.01 and result["shipped_seat"]["rms_deg"] < 0.01
    assert result["seat_rate_unit"]["scale"] == pytest.approx(SEAT_RATE_SCALE, abs=1.0)
    assert not result["cranks"]["identifiable"]
    assert math.isclose(result["seat_inertia_kg_m2"], INERTIA, rel_tol=1e-3)
