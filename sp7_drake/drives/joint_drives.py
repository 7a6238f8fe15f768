"""JointDrives: joint_command (14) + joint_state (14) -> actuation (7) + drive_state (28).

The seven drives of SP7 (crank_0..5, seat_yaw), each a digital position loop driving a PWM
bridge, a DC motor and a gearbox, discrete at the controller rate. One period k, for a
reference (q_t, v_t) (the reference of d periods ago with a transport delay of d periods):

  law "pid" (a PID position loop straight to the current):
    e     = q_t - q,   tau_d = kp e + ki I + kd (clip(v_t, +-v_lim) - v),   I = sum e dt
                                               (derivative on error; the reference rate is
                                                the IK's analytic rate, so a target step
                                                gives no derivative kick)
  law "servo" (an industrial servo's cascade, the form identified on the real seat):
    v_cmd = clip(kff clip(v_t, +-v_lim) + kpos (q_t - q), +-v_lim)   (position loop with
                                               velocity feed-forward: q follows a ramp by
                                               (kff - 1) v / kpos ahead when kff > 1)
    e     = v_cmd - v,  tau_d = kv e + kvi I,  I = sum e dt          (velocity PI loop)
  both:
    i_d   = clip(tau_d / (eta N Kt), +-i_max)  (i_max = tau_lim / (eta N Kt): current limit)
    u_cmd = R i_d + Ke N v                     (PWM voltage with back-EMF compensation)
    u     = clip(u_cmd, +-u_max),  u_max = min(supply, Ke N v_lim)
    i     = clip((u - Ke N v) / R, +-i_max)    (motor current at the measured speed)
    tau   = clip(eta N Kt i - b v, +-tau_lim)  (gearbox output minus viscous friction)
    I    += e dt   unless the demand saturated (voltage or current) and e pushes further
                   into the saturation (conditional integration); |ki I| <= tau_lim.

tau is held (zero-order hold) until the next period. In the arrays (DriveArrays) kp, ki, kd
are the torque loop's gains of either law (servo: kp = kv, ki = kvi, kd unused), feedforward
the rate feed-forward gain (pid: 1) and position_gain kpos (servo only).

Setpoint interpolation ("pid"): the command arrives at the MCA rate, slower than the drives.
Held as a staircase, a moving target would fall behind by up to one command period (v T:
8 mrad at 1 rad/s and 125 Hz, a torque ripple of kp v T at every command). So each pid drive
extrapolates the last command along its rate, q_t = q_cmd + v_cmd s, s the time since that
command arrived (at most one command period), as servo drives interpolate the setpoints of
a slower master. A "servo" drive holds the command as it arrives and feeds its rate forward:
what the real controller does (its reported reference is the last target, a staircase).
The electrical time constant L/R of
such a motor is ~1 ms (L ~ 0.15 mH, R ~ 0.15 ohm), below the 2 ms controller period and
~50x below the mechanical time constant, and the PWM (tens of kHz) is averaged: the current
is taken as settled within each period, i = (u - Ke N v) / R.

Speed limit: the target rate is clipped to v_lim, and the PWM voltage to Ke N v_lim (the
motor's no-load speed then equals the speed limit: back-EMF removes the driving current as
the joint approaches v_lim, only an external load can push it further).

The gearbox's reflected rotor inertia N^2 J_r is not in this torque: Drake adds it to the
mass matrix through the JointActuator's rotor inertia and gear ratio (set_reflected_inertia).

drive_state (28): PWM voltage u (7) [V], motor current i (7) [A], saturation flags (7; bit 0
voltage, bit 1 current/torque, bit 2 speed), integrator I (7) [rad s for pid, rad for
servo]. The interpolation keeps the last command (14), the time since it arrived (1) and
the delay line (14 per period of the longest delay) in a state of its own.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import Context, LeafSystem

from sp7_drake.mechanism.plant import ACTUATED_JOINTS
from sp7_drake.drives.params import ActuatorParams, DriveParams, problems_of

PID, SERVO = 0.0, 1.0

JOINTS = len(ACTUATED_JOINTS)
DRIVE_STATE = 4 * JOINTS
SATURATED_VOLTAGE, SATURATED_CURRENT, SATURATED_SPEED = 1, 2, 4


class DriveArrays(NamedTuple):
    """The parameters as arrays (7,) in ACTUATED_JOINTS order, and the period dt [s]."""

    law: np.ndarray           # PID or SERVO
    kp: np.ndarray            # torque loop P gain: pid on q [N m/rad], servo on v [N m s/rad]
    ki: np.ndarray            # its integral gain: pid [N m/(rad s)], servo [N m/rad]
    kd: np.ndarray            # pid only [N m s/rad]
    feedforward: np.ndarray   # gain of the target rate (pid: 1, servo: kff)
    position_gain: np.ndarray  # servo only: kpos [1/s]
    extrapolate: np.ndarray   # 1.0 = the setpoint is extrapolated along its rate (pid)
    delay: np.ndarray         # transport delay of the reference [controller periods]
    gear: np.ndarray
    efficiency: np.ndarray
    kt: np.ndarray
    ke: np.ndarray
    resistance: np.ndarray
    voltage_max: np.ndarray   # min(supply, Ke N v_lim)
    friction: np.ndarray
    torque_limit: np.ndarray
    speed_limit: np.ndarray
    dt: float


def drive_arrays(params: ActuatorParams) -> DriveArrays:
    """ActuatorParams -> DriveArrays (six crank drives, then the seat)."""
    problems = problems_of(params)
    if problems:
        raise ValueError("; ".join(f"{p.field}: {p.reason}" for p in problems))
    drives: list[DriveParams] = [params.crank] * (JOINTS - 1) + [params.seat]

    def column(name: str) -> np.ndarray:
        return np.array([float(getattr(d, name)) for d in drives])

    servo = np.array([d.law == "servo" for d in drives])
    gear, ke = column("gear_ratio"), column("back_emf_v_s_rad")
    dt = 1.0 / params.crank.controller_rate_hz
    return DriveArrays(
        law=np.where(servo, SERVO, PID),
        kp=np.where(servo, column("velocity_gain_nm_s_rad"), column("kp")),
        ki=np.where(servo, column("velocity_integral_gain_nm_rad"), column("ki")),
        kd=np.where(servo, 0.0, column("kd")),
        feedforward=np.where(servo, column("velocity_feedforward"), 1.0),
        position_gain=np.where(servo, column("position_gain_1_s"), 0.0),
        extrapolate=np.where(servo, 0.0, 1.0),
        delay=np.round(column("delay_s") / dt),
        gear=gear, efficiency=column("efficiency"), kt=column("torque_constant_nm_a"), ke=ke,
        resistance=column("resistance_ohm"),
        voltage_max=np.minimum(column("supply_v"), ke * gear * column("speed_limit_rad_s")),
        friction=column("viscous_friction_nm_s_rad"), torque_limit=column("torque_limit_nm"),
        speed_limit=column("speed_limit_rad_s"), dt=dt)


def setpoint_size(a: DriveArrays) -> int:
    """Length of the setpoint state: last command (14), time since it arrived (1), delay line
    (14 per period of the longest delay)."""
    return 2 * JOINTS + 1 + 2 * JOINTS * int(a.delay.max())


@njit(cache=True)
def _elapsed(command, last_command, elapsed_s, dt, period_s):
    """The time since the command arrived [s] for one drive period (module docstring):
    0 when command (14) differs from last_command (14, the previous period's), else
    elapsed_s + dt up to period_s (the command period; 0: the command is held)."""
    for j in range(command.shape[0]):
        if command[j] != last_command[j]:
            return 0.0
    return min(elapsed_s + dt, period_s)


@njit(cache=True)
def _clip(x, lo, hi):
    """np.clip for scalars (NaN passes through)."""
    return lo if x < lo else (hi if x > hi else x)


@njit(cache=True)
def _sign(x):
    """np.sign for scalars (NaN for NaN)."""
    if x > 0.0:
        return 1.0
    if x < 0.0:
        return -1.0
    return 0.0 if x == 0.0 else math.nan


@njit(cache=True)
def _drive_joint(a: DriveArrays, j: int, integral: float, q_target: float, v_target: float,
                 q: float, v: float):
    """The module docstring's period for joint j: (torque, integral, voltage, current, flags)."""
    v_ref = a.feedforward[j] * _clip(v_target, -a.speed_limit[j], a.speed_limit[j])
    if a.law[j] == SERVO:
        v_cmd = _clip(v_ref + a.position_gain[j] * (q_target - q), -a.speed_limit[j],
                      a.speed_limit[j])
        error = v_cmd - v
        demand = a.kp[j] * error + a.ki[j] * integral
    else:
        error = q_target - q
        demand = a.kp[j] * error + a.ki[j] * integral + a.kd[j] * (v_ref - v)
    torque_per_amp = a.efficiency[j] * a.gear[j] * a.kt[j]
    current_max = a.torque_limit[j] / torque_per_amp
    current_demand = _clip(demand / torque_per_amp, -current_max, current_max)
    emf = a.ke[j] * a.gear[j] * v
    voltage = _clip(a.resistance[j] * current_demand + emf, -a.voltage_max[j], a.voltage_max[j])
    current = _clip((voltage - emf) / a.resistance[j], -current_max, current_max)
    torque = _clip(torque_per_amp * current - a.friction[j] * v, -a.torque_limit[j],
                   a.torque_limit[j])

    voltage_saturated = abs(a.resistance[j] * current_demand + emf) >= a.voltage_max[j]
    current_saturated = abs(demand) >= a.torque_limit[j]
    speed_saturated = abs(v) >= a.speed_limit[j]
    pushing = _sign(error) == _sign(demand)
    if not ((voltage_saturated or current_saturated) and pushing):
        integral = integral + error * a.dt
    bound = a.torque_limit[j] / a.ki[j] if a.ki[j] > 0.0 else 0.0
    flags = (SATURATED_VOLTAGE * voltage_saturated + SATURATED_CURRENT * current_saturated
             + SATURATED_SPEED * speed_saturated)
    return torque, _clip(integral, -bound, bound), voltage, current, float(flags)


@njit(cache=True)
def drive_step(a: DriveArrays, integral: np.ndarray, q_target: np.ndarray,
               v_target: np.ndarray, q: np.ndarray, v: np.ndarray):
    """One controller period for all joints (arrays (7,)).

    Returns (torque [N m], new integral [rad s], voltage [V], current [A], flags), each (7,).
    """
    out = np.empty((5, JOINTS))
    for j in range(JOINTS):
        (out[0, j], out[1, j], out[2, j], out[3, j],
         out[4, j]) = _drive_joint(a, j, integral[j], q_target[j], v_target[j], q[j], v[j])
    return out[0], out[1], out[2], out[3], out[4]


def _packed(a: DriveArrays) -> np.ndarray:
    """The (17, 7) parameter rows of a (its fields but dt), for drive_period."""
    return np.ascontiguousarray(np.vstack(a[:-1]))


@njit(cache=True)
def drive_period(packed: np.ndarray, dt: float, command_period_s: float, command: np.ndarray,
                 joint_state: np.ndarray, torque: np.ndarray, drive: np.ndarray,
                 setpoint: np.ndarray) -> None:
    """One JointDrives update in place: torque (7), drive (28) and setpoint (setpoint_size)
    hold the state before the update (see JointDrives) and receive the state after it."""
    a = DriveArrays(packed[0], packed[1], packed[2], packed[3], packed[4], packed[5],
                    packed[6], packed[7], packed[8], packed[9], packed[10], packed[11],
                    packed[12], packed[13], packed[14], packed[15], packed[16], dt)
    elapsed = _elapsed(command, setpoint, setpoint[2 * JOINTS], dt, command_period_s)
    line = setpoint[2 * JOINTS + 1:]
    periods = line.shape[0] // (2 * JOINTS)
    for j in range(JOINTS):
        q_target = command[j] + command[JOINTS + j] * elapsed * a.extrapolate[j]
        v_target = command[JOINTS + j]
        delay = int(a.delay[j])
        if delay > 0:   # the line holds the targets of 1..periods periods ago
            q_now, v_now = q_target, v_target
            q_target = line[(delay - 1) * 2 * JOINTS + j]
            v_target = line[(delay - 1) * 2 * JOINTS + JOINTS + j]
            for k in range(periods - 1, 0, -1):
                line[k * 2 * JOINTS + j] = line[(k - 1) * 2 * JOINTS + j]
                line[k * 2 * JOINTS + JOINTS + j] = line[(k - 1) * 2 * JOINTS + JOINTS + j]
            line[j] = q_now
            line[JOINTS + j] = v_now
        (torque[j], drive[3 * JOINTS + j], drive[j], drive[JOINTS + j],
         drive[2 * JOINTS + j]) = _drive_joint(
            a, j, drive[3 * JOINTS + j], q_target, v_target, joint_state[j],
            joint_state[JOINTS + j])
    setpoint[:2 * JOINTS] = command
    setpoint[2 * JOINTS] = elapsed


class JointDrives(LeafSystem):
    """The seven joint drives as one discrete Drake system (period 1 / controller_rate_hz).

    Inputs: joint_command (14): target angles (7) [rad] then rates (7) [rad/s], the IK
    system's output; joint_state (14): measured angles (7) then rates (7), order
    crank_0..5, seat_yaw (joint_state_selector(plant) extracts them from the plant's state).
    Outputs: actuation (7) [N m], the torque held since the last update; drive_state (28),
    see the module docstring. State: the torque (7), [u, i, flags, I] (28) and the setpoint
    [last command (14), time since it arrived (1), delay line (setpoint_size)]; an update is
    one compiled call (drive_period) that writes them in place.
    command_period_s: the period of joint_command, the longest the drives extrapolate a
    command along its rate (0: the command is held as it is). offset_s: time of the first
    update [s].
    """

    def __init__(self, params: ActuatorParams, command_period_s: float = 0.0,
                 offset_s: float = 0.0):
        super().__init__()
        if not command_period_s >= 0.0:
            raise ValueError(f"command_period_s must be >= 0, got {command_period_s!r}")
        self._arrays = drive_arrays(params)
        self._packed = _packed(self._arrays)
        self._command_period = float(command_period_s)
        self._command = self.DeclareVectorInputPort("joint_command", 2 * JOINTS)
        self._state = self.DeclareVectorInputPort("joint_state", 2 * JOINTS)
        self._torque = self.DeclareDiscreteState(JOINTS)
        self._drive = self.DeclareDiscreteState(DRIVE_STATE)
        self._setpoint = self.DeclareDiscreteState(setpoint_size(self._arrays))
        self.DeclareStateOutputPort("actuation", self._torque)
        self.DeclareStateOutputPort("drive_state", self._drive)
        self.DeclarePeriodicDiscreteUpdateEvent(self._arrays.dt, offset_s, self._update)
        # Load the compiled kernel now, not in the first simulated step.
        drive_period(self._packed, self._arrays.dt, self._command_period, np.zeros(2 * JOINTS),
                     np.zeros(2 * JOINTS), np.zeros(JOINTS), np.zeros(DRIVE_STATE),
                     np.zeros(setpoint_size(self._arrays)))

    @property
    def arrays(self) -> DriveArrays:
        return self._arrays

    def set_integral(self, context: Context, integral: np.ndarray) -> None:
        """Presets the integrators (7,) [rad s], e.g. to holding_torques / ki at start."""
        drive = context.get_mutable_discrete_state(self._drive).get_mutable_value()
        drive[3 * JOINTS:] = integral

    def set_torque(self, context: Context, torque: np.ndarray) -> None:
        """Presets the held torque (7,) [N m] until the first update."""
        context.get_mutable_discrete_state(self._torque).set_value(torque)

    def set_command(self, context: Context, command: np.ndarray) -> None:
        """Presets the last command (14) and fills the delay line with it, as if it had been
        the command for as long as the longest delay."""
        setpoint = context.get_mutable_discrete_state(self._setpoint).get_mutable_value()
        command = np.asarray(command, dtype=float)
        setpoint[:2 * JOINTS] = command
        setpoint[2 * JOINTS] = 0.0
        line = setpoint[2 * JOINTS + 1:].reshape(-1, 2 * JOINTS)
        line[:] = command

    def _update(self, context, discrete_state):
        drive_period(self._packed, self._arrays.dt, self._command_period,
                     self._command.Eval(context), self._state.Eval(context),
                     discrete_state.get_mutable_value(self._torque),
                     discrete_state.get_mutable_value(self._drive),
                     discrete_state.get_mutable_value(self._setpoint))


def actuation_order(plant: MultibodyPlant) -> list[str]:
    """The joints of the plant's actuators in actuation-input order; raises ValueError unless
    they are crank_0..5, seat_yaw."""
    names = [plant.get_joint_actuator(i).joint().name() for i in plant.GetJointActuatorIndices()]
    if tuple(names) != ACTUATED_JOINTS:
        raise ValueError(f"actuation order {names} is not {list(ACTUATED_JOINTS)}")
    return names


def joint_state_selector(plant: MultibodyPlant) -> np.ndarray:
    """(14, num_multibody_states) 0/1 matrix: plant state [q; v] -> joint_state (the seven
    actuated joints' angles then rates, crank_0..5, seat_yaw)."""
    nq = plant.num_positions()
    out = np.zeros((2 * JOINTS, plant.num_multibody_states()))
    for row, name in enumerate(ACTUATED_JOINTS):
        joint = plant.GetJointByName(name)
        if joint.num_positions() != 1 or joint.num_velocities() != 1:
            raise ValueError(f"joint {name} is not a one-dof joint")
        out[row, joint.position_start()] = 1.0
        out[JOINTS + row, nq + joint.velocity_start()] = 1.0
    return out


def set_reflected_inertia(plant: MultibodyPlant, plant_context: Context,
                          params: ActuatorParams) -> None:
    """Rotor inertia and gear ratio of each JointActuator in plant_context, so that Drake adds
    N^2 J_r to the joint's diagonal of the mass matrix."""
    actuation_order(plant)
    for name in ACTUATED_JOINTS:
        drive = params.seat if name == ACTUATED_JOINTS[-1] else params.crank
        actuator = plant.GetJointActuatorByName(f"{name}_motor")
        actuator.SetRotorInertia(plant_context, drive.rotor_inertia_kg_m2)
        actuator.SetGearRatio(plant_context, drive.gear_ratio)
