"""Identification of a joint drive from the real controller's logs: the twin's own drive law
on one joint, fitted to the measured positions.

The model (`joint_response`) is one actuated joint of the controller twin on its own: the
reference events (t_k, q_k, v_k) reach the drive through the controller twin's command chain
(the target follower and the IK sample the reference every command period T_c, the IK reads
the follower's previous sample, the drives read the IK's previous command every drive period
T_d; every one of them updates half a plant step after the plant, as in MakeSp7Twin), the
drive is the same compiled period as JointDrives (`_drive_joint`, delay line included), and
the joint is a rigid inertia J stepped by the plant's step h with symplectic Euler
(v += h tau / J, q += h v: what the discrete plant does to an unconstrained joint). So the
fitted parameters are the twin's, not those of some other model, and a replay through the
whole twin (`sp7 replay`) reproduces the fit (tests/test_replay_log.py).

`fit_drive` varies some of the law's parameters (scipy.optimize.least_squares, trust region)
for each transport delay of a grid (the delay is a whole number of drive periods) and keeps
the best. Confidence: the Gauss-Newton covariance s^2 (J^T J)^-1 of the residuals, inflated
by (1 + rho) / (1 - rho) for their lag-1 autocorrelation rho (an AR(1) effective sample
size: the residuals of a 80 Hz log are far from independent), 95 % intervals +-1.96 sigma.
What a fit cannot tell is measured, not assumed: `profile` refits with one parameter held at
each value of a grid; a flat profile means the data do not identify that parameter.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence

import numpy as np
from numba import njit
from scipy.optimize import least_squares

from sp7_drake.drives.joint_drives import (JOINTS, DriveArrays, _drive_joint, _packed,
                                           drive_arrays)
from sp7_drake.drives.params import ActuatorParams
from sp7_drake.mechanism.geometry import Sp7Geometry

SEAT = JOINTS - 1


@dataclasses.dataclass(frozen=True)
class CommandChain:
    """The controller twin's timing [s]: command period (follower and IK), drive period,
    plant step; every system but the plant updates at offset plant_step / 2."""

    command_period_s: float = 1.0 / 250.0
    drive_period_s: float = 1.0 / 500.0
    plant_step_s: float = 0.002


@njit(cache=True)
def _response(packed: np.ndarray, dt: float, joint: int, inertia: float, ref_t: np.ndarray,
              ref_q: np.ndarray, ref_v: np.ndarray, command_period: float, plant_step: float,
              q0: float, v0: float, t_out: np.ndarray) -> np.ndarray:
    a = DriveArrays(packed[0], packed[1], packed[2], packed[3], packed[4], packed[5],
                    packed[6], packed[7], packed[8], packed[9], packed[10], packed[11],
                    packed[12], packed[13], packed[14], packed[15], packed[16], dt)
    offset = 0.5 * plant_step
    delay = int(a.delay[joint])
    line_q = np.full(max(delay, 1), ref_q[0])
    line_v = np.full(max(delay, 1), ref_v[0])
    q, v, torque, integral, elapsed = q0, v0, 0.0, 0.0, 0.0
    last_seen = (ref_q[0], ref_v[0])
    follower = (ref_q[0], ref_v[0])    # the follower's sample
    ik = (ref_q[0], ref_v[0])          # the IK's command (the follower's previous sample)
    k_ref, n_plant, m_drive, n_command, i_out = 0, 0, 0, 0, 0
    out = np.empty(t_out.shape[0])
    while i_out < t_out.shape[0]:
        t_plant = n_plant * plant_step
        t_drive = offset + m_drive * dt
        t_command = offset + n_command * command_period
        t = min(t_plant, t_drive, t_command)
        while i_out < t_out.shape[0] and t_out[i_out] <= t:
            out[i_out] = q     # what AdvanceTo(t_out) leaves: events at t_out still pending
            i_out += 1
        if t_plant == t:       # never at the offset times of the other systems
            v += plant_step * torque / inertia
            q += plant_step * v
            n_plant += 1
            continue
        # the discrete updates at t all read the values before any of them
        command_now, drive_now = t_command == t, t_drive == t
        seen = ik
        if command_now:
            while k_ref + 1 < ref_t.shape[0] and ref_t[k_ref + 1] <= t:
                k_ref += 1
            ik = follower
            if ref_t[k_ref] <= t:
                follower = (ref_q[k_ref], ref_v[k_ref])
            n_command += 1
        if drive_now:      # JointDrives.drive_period for one joint
            # pid: extrapolated along the rate for up to a command period since it changed
            elapsed = 0.0 if seen != last_seen else min(elapsed + dt, command_period)
            last_seen = seen
            q_now = seen[0] + seen[1] * elapsed * a.extrapolate[joint]
            q_target, v_target = q_now, seen[1]
            if delay > 0:
                q_target, v_target = line_q[delay - 1], line_v[delay - 1]
                for i in range(delay - 1, 0, -1):
                    line_q[i], line_v[i] = line_q[i - 1], line_v[i - 1]
                line_q[0], line_v[0] = q_now, seen[1]
            torque, integral, _, _, _ = _drive_joint(a, joint, integral, q_target, v_target,
                                                     q, v)
            m_drive += 1
    return out


def joint_response(arrays: DriveArrays, joint: int, inertia_kg_m2: float, ref_t, ref_q, ref_v,
                   t_out, q0: float, v0: float = 0.0,
                   chain: CommandChain = CommandChain()) -> np.ndarray:
    """q [rad] of one joint at t_out (ascending, s) under the twin's drive law (module
    docstring): reference events ref_t (ascending, s; the first at or before t_out[0]),
    ref_q [rad], ref_v [rad/s]; inertia including the reflected rotor [kg m^2]; starting at
    q0 [rad], v0 [rad/s] at t = 0 (the plant's first step at plant_step_s)."""
    if abs(arrays.dt - chain.drive_period_s) > 1e-12:
        raise ValueError(f"the drives' period {arrays.dt} s is not the chain's "
                         f"{chain.drive_period_s} s")
    as_array = lambda x: np.ascontiguousarray(x, dtype=float)  # noqa: E731
    return _response(_packed(arrays), arrays.dt, joint, float(inertia_kg_m2), as_array(ref_t),
                     as_array(ref_q), as_array(ref_v), chain.command_period_s,
                     chain.plant_step_s, float(q0), float(v0), as_array(t_out))


def seat_inertia_kg_m2(geometry: Sp7Geometry, actuators: ActuatorParams) -> float:
    """The seat joint's diagonal of the plant's mass matrix (the seat's inertia about its
    axis and the reflected rotor) at the zero pose."""
    from pydrake.systems.framework import DiagramBuilder

    from sp7_drake.drives.joint_drives import set_reflected_inertia
    from sp7_drake.live.protocol import ZERO_POSE
    from sp7_drake.mechanism.geometry import leg_vectors
    from sp7_drake.mechanism.kinematics import inverse_kinematics
    from sp7_drake.mechanism.plant import AddSp7Plant, PlantOptions, set_joint_pose

    builder = DiagramBuilder()
    plant, _, _ = AddSp7Plant(builder, geometry, PlantOptions(loop_model="massless_rods"))
    diagram = builder.Build()
    context = plant.GetMyMutableContextFromRoot(diagram.CreateDefaultContext())
    joints, _ = inverse_kinematics(leg_vectors(geometry), np.array(ZERO_POSE))
    set_joint_pose(plant, context, np.array(ZERO_POSE), joints[0])
    set_reflected_inertia(plant, context, actuators)
    seat = plant.GetJointByName("seat_yaw").velocity_start()
    return float(plant.CalcMassMatrix(context)[seat, seat])


def reference_events(t: np.ndarray, q_ref: np.ndarray, v_ref: np.ndarray):
    """(times, q, v) of the frames whose reference (q_ref, v_ref) differs from the frame
    before, and the first frame: when a reference takes effect (at its frame's time)."""
    change = np.ones(t.shape[0], dtype=bool)
    change[1:] = (np.diff(q_ref) != 0.0) | (np.diff(v_ref) != 0.0)
    return t[change], q_ref[change], v_ref[change]


def with_drive(params: ActuatorParams, kind: str, **fields) -> ActuatorParams:
    """params with fields of one drive kind ("crank" or "seat") replaced."""
    return dataclasses.replace(params, **{kind: dataclasses.replace(getattr(params, kind),
                                                                    **fields)})


@dataclasses.dataclass(frozen=True)
class DriveFit:
    """The best fit over the delay grid."""

    names: tuple[str, ...]            # the fitted fields of the drive
    values: np.ndarray                # their best values
    ci95: np.ndarray                  # (len(names), 2) 95 % interval
    delay_s: float                    # the best delay
    rms_rad: float                    # residual RMS at the best fit
    max_rad: float
    residual: np.ndarray              # model - measured [rad] at the measured times
    lag1_autocorrelation: float
    delay_profile: tuple[tuple[float, float], ...]   # (delay [s], best RMS [rad]) per delay
    evaluations: int

    def as_dict(self, degrees: bool = True) -> dict:
        scale = math.degrees(1.0) if degrees else 1.0
        unit = "deg" if degrees else "rad"
        return {
            "parameters": {n: float(v) for n, v in zip(self.names, self.values)},
            "ci95": {n: [float(lo), float(hi)] for n, (lo, hi) in zip(self.names, self.ci95)},
            "delay_s": self.delay_s,
            f"rms_{unit}": scale * self.rms_rad, f"max_{unit}": scale * self.max_rad,
            "residual_lag1_autocorrelation": self.lag1_autocorrelation,
            "delay_profile": [{"delay_s": d, f"rms_{unit}": scale * r}
                              for d, r in self.delay_profile],
            "model_evaluations": self.evaluations,
        }


def _lag1(x: np.ndarray) -> float:
    x = x - x.mean()
    denominator = float(x @ x)
    return float(x[1:] @ x[:-1] / denominator) if denominator > 0.0 else 0.0


def fit_drive(params: ActuatorParams, kind: str, names: Sequence[str], start: Sequence[float],
              joint: int, inertia_kg_m2: float, ref_t, ref_q, ref_v, t_meas, q_meas,
              delays_s: Sequence[float], chain: CommandChain = CommandChain(),
              bounds: tuple | None = None) -> DriveFit:
    """Least-squares fit of the fields `names` (from `start`) of the `kind` drive so that
    joint_response matches q_meas at t_meas, for each delay of delays_s; the best delay wins.
    The joint starts at the first measurement, at rest."""
    names = tuple(names)
    q0 = float(q_meas[0])
    evaluations = 0

    def residual(x, delay):
        nonlocal evaluations
        evaluations += 1
        arrays = drive_arrays(with_drive(params, kind, delay_s=delay, **dict(zip(names, x))))
        return joint_response(arrays, joint, inertia_kg_m2, ref_t, ref_q, ref_v, t_meas, q0,
                              chain=chain) - q_meas

    lower, upper = bounds if bounds is not None else (-np.inf, np.inf)
    best, profile = None, []
    for delay in delays_s:
        result = least_squares(residual, np.asarray(start, float), args=(delay,),
                               bounds=(lower, upper), x_scale="jac")
        rms = float(np.sqrt(np.mean(result.fun ** 2)))
        profile.append((float(delay), rms))
        if best is None or rms < best[1]:
            best = (result, rms, float(delay))
    result, rms, delay = best
    rho = _lag1(result.fun)
    inflation = (1.0 + rho) / (1.0 - rho) if rho < 1.0 else math.inf
    dof = max(result.fun.size - len(names), 1)
    s2 = float(result.fun @ result.fun) / dof
    try:
        covariance = np.linalg.inv(result.jac.T @ result.jac) * s2 * inflation
        sigma = np.sqrt(np.diag(covariance))
    except np.linalg.LinAlgError:
        sigma = np.full(len(names), math.inf)
    ci = np.column_stack([result.x - 1.96 * sigma, result.x + 1.96 * sigma])
    return DriveFit(names, result.x.copy(), ci, delay, rms, float(np.abs(result.fun).max()),
                    result.fun.copy(), rho, tuple(profile), evaluations)


def profile(params: ActuatorParams, kind: str, held: str, values: Sequence[float],
            names: Sequence[str], start: Sequence[float], joint: int, inertia_kg_m2: float,
            ref_t, ref_q, ref_v, t_meas, q_meas, delay_s: float,
            chain: CommandChain = CommandChain()) -> list[tuple[float, float]]:
    """(value, best RMS [rad]) with the field `held` fixed at each value and `names` refitted
    at delay_s: how much the data care about `held`."""
    out = []
    for value in values:
        fitted = fit_drive(with_drive(params, kind, **{held: value}), kind, names, start,
                           joint, inertia_kg_m2, ref_t, ref_q, ref_v, t_meas, q_meas,
                           [delay_s], chain)
        out.append((float(value), fitted.rms_rad))
    return out


def rate_unit_scale(t: np.ndarray, q: np.ndarray, rate_logged: np.ndarray,
                    window: np.ndarray) -> tuple[float, float, int]:
    """(scale, its standard error, frames used): the unit of a logged rate, e.g. the seat's
    qdot7, as mean(rate_logged) / (the slope of q) over the frames of window (bool), a
    stretch of steady motion. The error is that of the mean rate, inflated for the lag-1
    autocorrelation of the rate's scatter."""
    if window.sum() < 10:
        raise ValueError("too few frames of steady motion to measure the rate's unit")
    slope = float(np.polyfit(t[window], q[window], 1)[0])
    if abs(slope) < 1e-6:
        raise ValueError("the joint does not move: its rate's unit cannot be measured")
    rate = rate_logged[window]
    rho = _lag1(rate)
    inflation = (1.0 + rho) / (1.0 - rho) if rho < 1.0 else math.inf
    error = float(rate.std(ddof=1)) * math.sqrt(inflation / rate.size) / abs(slope)
    return float(rate.mean()) / slope, error, int(rate.size)
