"""Joint drives: parameters, the difference equations of both laws, limits, the delay line,
the seat's identified servo law and a closed loop on the Drake plant."""

import dataclasses
import math
import pathlib

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, MatrixGain, VectorLogSink

from sp7_drake.config import ParameterError
from sp7_drake.mca.params import neutral_pose
from sp7_drake.mechanism.geometry import Sp7Geometry, leg_vectors
from sp7_drake.mechanism.kinematics import inverse_kinematics
from sp7_drake.mechanism.plant import (AddSp7Plant, PlantOptions, holding_torques,
                                       set_joint_pose)
from sp7_drake.drives.params import ActuatorParams, load_actuator_params, problems_of
from sp7_drake.drives.joint_drives import (JOINTS, JointDrives, actuation_order, drive_arrays,
                                         drive_step, joint_state_selector, set_reflected_inertia)

ROOT = pathlib.Path(__file__).resolve().parents[1]
PARAMS = ActuatorParams()
# Simple-inertia stand-ins [kg m^2]: a crank's reflected rotor (0.375) + crank + platform
# share (~1.1); the seat 0.34 + reflected 0.125.
INERTIA = np.array([1.5] * 6 + [0.46])
SEAT = JOINTS - 1


def simulate_inertia(params: ActuatorParams, command, seconds: float, substeps: int = 4):
    """Each joint a free inertia (INERTIA) under the drives; command(t) -> (q_t, v_t) (7,).
    Returns (t, q, torque, voltage) per controller period."""
    a = drive_arrays(params)
    q, v, integral = np.zeros(JOINTS), np.zeros(JOINTS), np.zeros(JOINTS)
    rows = []
    for k in range(int(round(seconds / a.dt))):
        q_t, v_t = command(k * a.dt)
        torque, integral, voltage, _, _ = drive_step(a, integral, q_t, v_t, q, v)
        for _ in range(substeps):
            v = v + a.dt / substeps * torque / INERTIA
            q = q + a.dt / substeps * v
        rows.append((k * a.dt + a.dt, q.copy(), torque, voltage))
    t, qs, torques, voltages = (np.array(x) for x in zip(*rows))
    return t, qs, torques, voltages


def step_metrics(t: np.ndarray, y: np.ndarray, final: float):
    """(10-90 % rise time [s], overshoot [%], 2 % settling time [s])."""
    y = y / final
    rise = t[np.argmax(y >= 0.9)] - t[np.argmax(y >= 0.1)]
    outside = np.nonzero(np.abs(y - 1.0) > 0.02)[0]
    settle = t[outside[-1] + 1] if outside.size else 0.0
    return rise, max(0.0, y.max() - 1.0) * 100.0, settle


def minimum_jerk(amplitude: float, duration: float):
    def command(t):
        s = min(t / duration, 1.0)
        q = amplitude * (10 * s**3 - 15 * s**4 + 6 * s**5)
        v = amplitude / duration * (30 * s**2 - 60 * s**3 + 30 * s**4) if t < duration else 0.0
        return np.full(JOINTS, q), np.full(JOINTS, v)
    return command


def test_shipped_yaml_equals_the_dataclass_defaults():
    assert load_actuator_params(ROOT / "params" / "sp7_actuators.yaml") == ActuatorParams()
    assert problems_of(ActuatorParams()) == []


def test_bad_parameters_are_named(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("crank:\n  resistance_ohm: -1.0\nseat:\n  controller_rate_hz: 100.0\n")
    with pytest.raises(ParameterError) as e:
        load_actuator_params(path)
    text = str(e.value)
    assert "crank.resistance_ohm" in text and "seat.controller_rate_hz" in text
    assert ":2:" in text


def test_one_leafsystem_step_matches_the_difference_equations():
    drives = JointDrives(PARAMS)
    context = drives.CreateDefaultContext()
    rng = np.random.default_rng(3)
    command, state = rng.normal(0, 0.1, 14), rng.normal(0, 0.2, 14)
    integral = rng.normal(0, 1e-3, JOINTS)
    drives.set_integral(context, integral)
    drives.GetInputPort("joint_command").FixValue(context, command)
    drives.GetInputPort("joint_state").FixValue(context, state)
    updated = drives.EvalUniquePeriodicDiscreteUpdate(context)
    torque, drive = updated.get_vector(0).get_value(), updated.get_vector(1).get_value()
    # the equations of the module docstring, written out for joint arrays
    a = drive_arrays(PARAMS)
    assert list(a.law) == [0.0] * 6 + [1.0]      # cranks pid, the seat servo
    q_t, v_t, q, v = command[:7], command[7:], state[:7], state[7:]
    v_ff = a.feedforward * np.clip(v_t, -6, 6)
    pid_error = q_t - q
    v_cmd = np.clip(v_ff + a.position_gain * (q_t - q), -6, 6)
    servo_error = v_cmd - v
    e = np.where(a.law == 1.0, servo_error, pid_error)
    demand = np.where(a.law == 1.0, a.kp * servo_error + a.ki * integral,
                      a.kp * pid_error + a.ki * integral + a.kd * (v_ff - v))
    k = a.efficiency * a.gear * a.kt
    i_max = a.torque_limit / k
    emf = a.ke * a.gear * v
    u = np.clip(a.resistance * np.clip(demand / k, -i_max, i_max) + emf, -a.voltage_max,
                a.voltage_max)
    i = np.clip((u - emf) / a.resistance, -i_max, i_max)
    expected = np.clip(k * i - a.friction * v, -a.torque_limit, a.torque_limit)
    np.testing.assert_allclose(torque, expected, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(drive[:7], u, rtol=1e-12)
    np.testing.assert_allclose(drive[7:14], i, rtol=1e-12)
    saturated = (drive[14:21] % 4 > 0) | (a.ki == 0.0)
    np.testing.assert_allclose(drive[21:][~saturated], (integral + e * a.dt)[~saturated])
    # before the first update the output holds the initial torque (zero)
    assert np.all(drives.GetOutputPort("actuation").Eval(context) == 0.0)
    assert drives.GetOutputPort("drive_state").size() == 28


def test_the_crank_step_response_settles_with_no_steady_state_error():
    joint, step = 0, math.radians(5.0)
    load = np.array([68.0] * 6 + [0.0])       # the neutral pose's gravity load on a crank
    a = drive_arrays(PARAMS)
    q, v, integral = np.zeros(JOINTS), np.zeros(JOINTS), load / np.where(a.ki > 0, a.ki, 1.0)
    qs = []
    for _ in range(2000):                      # 4 s
        torque, integral, *_ = drive_step(a, integral, np.full(JOINTS, step), np.zeros(JOINTS),
                                          q, v)
        for _ in range(4):
            v = v + a.dt / 4 * (torque - load) / INERTIA
            q = q + a.dt / 4 * v
        qs.append(q.copy())
    y = np.array(qs)[:, joint]
    t = a.dt * np.arange(1, len(y) + 1)
    rise, overshoot, settle = step_metrics(t, y, step)
    assert y[5] > 0.0                           # moves toward the target
    assert abs(y[-1] - step) < 3e-3 * step      # no steady-state error (0.015 deg)
    print(f"joint {joint}: rise {rise:.3f} s, overshoot {overshoot:.1f} %, settling {settle:.3f} s")
    assert rise < 0.1 and overshoot < 15.0 and settle < 1.0, (rise, overshoot, settle)


def test_the_seat_servo_is_a_first_order_loop_with_its_time_constant():
    """A 5 deg step on the seat: the identified servo law's velocity loop is fast, so the
    response is first order with time constant 1 / kpos (10-90 % rise 2.2 / kpos)."""
    step = math.radians(5.0)
    _, q, _, _ = simulate_inertia(PARAMS, lambda t: (np.full(JOINTS, step), np.zeros(JOINTS)),
                                  2.0)
    a = drive_arrays(PARAMS)
    t = a.dt * np.arange(1, q.shape[0] + 1)
    rise, overshoot, _ = step_metrics(t, q[:, SEAT], step)
    assert rise == pytest.approx(2.2 / PARAMS.seat.position_gain_1_s, rel=0.15)
    assert overshoot < 1.0 and abs(q[-1, SEAT] - step) < 1e-3 * step


@pytest.mark.parametrize("hold", [False, True])
def test_the_seat_leads_a_ramp_and_overshoots_a_held_rate_by_its_feed_forward(hold):
    """On a ramp at v the seat runs (kff - 1) v / kpos ahead of its target; when the target
    stops but its rate stays, kff v / kpos past it: the real seat's lead and overshoot."""
    speed, stop = 0.1, 1.5
    seat = PARAMS.seat

    def command(t):
        q = min(t, stop) * speed
        rate = speed if (t < stop or hold) else 0.0
        return np.full(JOINTS, q), np.full(JOINTS, rate)

    t_end = 4.0 if hold else 1.45
    t, q, _, _ = simulate_inertia(PARAMS, command, t_end)
    if hold:
        past = q[-1, SEAT] - stop * speed
        assert past == pytest.approx(seat.velocity_feedforward * speed / seat.position_gain_1_s,
                                     rel=0.03)
    else:
        lead = q[-1, SEAT] - t[-1] * speed
        assert lead == pytest.approx((seat.velocity_feedforward - 1.0) * speed
                                     / seat.position_gain_1_s, rel=0.05)


def test_the_delay_line_delays_the_reference_by_whole_periods():
    """delay_s = 3 periods: the torques are those of the undelayed drive, 3 periods later
    (the line starts filled with the first command: set_command)."""
    a = drive_arrays(PARAMS)
    delayed = dataclasses.replace(PARAMS, seat=dataclasses.replace(PARAMS.seat,
                                                                   delay_s=3 * a.dt))
    rng = np.random.default_rng(5)
    commands = rng.normal(0, 0.1, (12, 14))
    state = rng.normal(0, 0.1, 14)
    torques = {}
    for name, params in (("now", PARAMS), ("late", delayed)):
        drives = JointDrives(params)
        context = drives.CreateDefaultContext()
        drives.set_command(context, commands[0])
        drives.GetInputPort("joint_state").FixValue(context, state)
        out = []
        for command in commands:
            drives.GetInputPort("joint_command").FixValue(context, command)
            updated = drives.EvalUniquePeriodicDiscreteUpdate(context)
            out.append(updated.get_vector(0).get_value().copy())
            context.SetDiscreteState(updated)
        torques[name] = np.array(out)
    np.testing.assert_array_equal(torques["late"][3:, SEAT], torques["now"][:-3, SEAT])
    np.testing.assert_array_equal(torques["late"][:, :SEAT], torques["now"][:, :SEAT])


commands = st.lists(st.floats(-3.0, 3.0), min_size=14, max_size=14)
states = st.lists(st.floats(-8.0, 8.0), min_size=14, max_size=14)


@given(commands, states, st.lists(st.floats(-1.0, 1.0), min_size=7, max_size=7))
def test_torque_voltage_and_current_limits_hold(command, state, integral):
    a = drive_arrays(PARAMS)
    command, state, integral = np.array(command), np.array(state), np.array(integral)
    torque, new_integral, voltage, current, _ = drive_step(
        a, integral, command[:7], command[7:], state[:7], state[7:])
    assert np.all(np.abs(torque) <= a.torque_limit)
    assert np.all(np.abs(voltage) <= a.voltage_max) and np.all(a.voltage_max <= 48.0)
    assert np.all(np.abs(current) <= a.torque_limit / (a.efficiency * a.gear * a.kt) + 1e-9)
    assert np.all(np.abs(a.ki * new_integral) <= a.torque_limit + 1e-9)
    assert np.all(new_integral[a.ki == 0.0] == 0.0)


def test_drive_stays_below_the_speed_limit_on_a_far_target():
    _, q, torque, voltage = simulate_inertia(PARAMS, lambda t: (np.full(JOINTS, 20.0),
                                                                np.zeros(JOINTS)), 1.5)
    rate = np.diff(q, axis=0) / drive_arrays(PARAMS).dt
    assert np.all(np.abs(rate) <= 6.0 * 1.001)
    assert np.all(np.abs(torque) <= drive_arrays(PARAMS).torque_limit)


def test_selector_and_actuation_order():
    builder = DiagramBuilder()
    plant, _, _ = AddSp7Plant(builder, Sp7Geometry(),
                              PlantOptions(time_step_s=1e-3, loop_model="massless_rods"))
    assert actuation_order(plant)[-1] == "seat_yaw"
    selector = joint_state_selector(plant)
    assert selector.shape == (14, plant.num_multibody_states())
    context = plant.CreateDefaultContext()
    x = np.arange(plant.num_multibody_states(), dtype=float)
    plant.SetPositionsAndVelocities(context, x)
    got = selector @ plant.GetOutputPort("state").Eval(context)
    names = actuation_order(plant)
    expected = [plant.GetJointByName(n).GetOnePosition(context) for n in names] + \
        [plant.GetJointByName(n).GetOneVelocity(context) for n in names]
    np.testing.assert_array_equal(got, expected)


def test_closed_loop_on_the_drake_plant_reaches_the_ik_target():
    geometry = Sp7Geometry()
    legs = leg_vectors(geometry)
    neutral = np.array(neutral_pose())
    target_pose = np.array([0.03, -0.03, 0.44, math.radians(3), math.radians(-4),
                            math.radians(30)])
    q0, s0 = inverse_kinematics(legs, neutral)
    q1, s1 = inverse_kinematics(legs, target_pose)
    assert not s0.any() and not s1.any()
    builder = DiagramBuilder()
    plant, _, _ = AddSp7Plant(builder, geometry, PlantOptions(time_step_s=2e-3,
                                                              loop_model="massless_rods"))
    drives = builder.AddSystem(JointDrives(PARAMS, offset_s=1e-3))  # as in MakeSp7Twin
    selector = builder.AddSystem(MatrixGain(joint_state_selector(plant)))
    command = builder.AddSystem(ConstantVectorSource(np.concatenate([q1[0], np.zeros(7)])))
    builder.Connect(plant.get_state_output_port(), selector.get_input_port())
    builder.Connect(selector.get_output_port(), drives.GetInputPort("joint_state"))
    builder.Connect(command.get_output_port(), drives.GetInputPort("joint_command"))
    builder.Connect(drives.GetOutputPort("actuation"), plant.get_actuation_input_port())
    log = builder.AddSystem(VectorLogSink(7, publish_period=2e-3))
    builder.Connect(drives.GetOutputPort("actuation"), log.get_input_port())
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant_context = plant.GetMyMutableContextFromRoot(context)
    drives_context = drives.GetMyMutableContextFromRoot(context)
    set_joint_pose(plant, plant_context, neutral, q0[0])
    set_reflected_inertia(plant, plant_context, PARAMS)
    hold, _ = holding_torques(plant, plant_context)
    ki = drive_arrays(PARAMS).ki
    drives.set_integral(drives_context, np.divide(hold, ki, out=np.zeros(7), where=ki > 0))
    drives.set_torque(drives_context, hold)
    simulator = Simulator(diagram, context)
    simulator.AdvanceTo(1.0)
    peak = np.abs(log.GetLog(log.GetMyContextFromRoot(context)).data()).max(axis=1)
    q = selector.get_output_port().Eval(selector.GetMyContextFromRoot(context))[:7]
    assert np.all(np.abs(q - q1[0]) < math.radians(0.5)), np.degrees(q - q1[0])
    assert np.all(peak <= drive_arrays(PARAMS).torque_limit)


def test_setpoint_is_extrapolated_along_the_commanded_rate_until_the_next_command():
    """With a command period, each period's target of a pid drive is q_cmd + v_cmd s (s the
    time since the command arrived, at most the period); a new command starts again from
    s = 0. A servo drive (the seat) holds the command as it came."""
    a = drive_arrays(PARAMS)
    period = 3.5 * a.dt
    drives = JointDrives(PARAMS, command_period_s=period)
    context = drives.CreateDefaultContext()
    rng = np.random.default_rng(8)
    state = rng.normal(0, 0.1, 14)
    drives.GetInputPort("joint_state").FixValue(context, state)
    first, second = rng.normal(0, 0.1, 14), rng.normal(0, 0.1, 14)
    integral = np.zeros(JOINTS)
    for command, elapsed in [(first, 0.0), (first, a.dt), (first, 2 * a.dt), (first, 3 * a.dt),
                             (first, period), (first, period), (second, 0.0), (second, a.dt)]:
        drives.GetInputPort("joint_command").FixValue(context, command)
        updated = drives.EvalUniquePeriodicDiscreteUpdate(context)
        torque, integral, *_ = drive_step(a, integral,
                                          command[:7] + command[7:] * elapsed * a.extrapolate,
                                          command[7:], state[:7], state[7:])
        np.testing.assert_array_equal(updated.get_vector(0).get_value(), torque)
        np.testing.assert_array_equal(updated.get_vector(1).get_value()[21:], integral)
        context.SetDiscreteState(updated)
