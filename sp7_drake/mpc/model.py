"""The MPC's prediction model: the platform per channel group, linearised about level, and
the judge's own vestibular models (sp7_drake.perception.models, bilinear at the MCA rate),
so that the predicted perceived signals are the ones the judge computes.

Four decoupled groups (small tilts, the seat's yaw handled by rotating the references):

- "longitudinal": surge x and pitch; perceived channels fx (otolith) and wy (canal);
- "lateral": sway y and roll; fy and wx;
- "vertical": heave z; fz;
- "yaw": the seat's yaw; wz.

A tilting group's angle is split into a tilt part (tilt coordination: its rate and
acceleration held below the perception thresholds) and an onset part (felt rotation); the
platform angle is their sum. Every axis is a double integrator with its acceleration as input,
integrated as the motion envelope does (sp7_drake.mca.envelope: v_k = v_(k-1) + a_k dt,
x_k = x_(k-1) + v_k dt), so its finite-difference rates are the model's rates.

Specific force at the head, linearised from sp7_drake.perception.head (h: head above the
platform's origin, g: gravity), departure from rest:

    f_x = a_x + h pitch'' - g pitch,   f_y = a_y - h roll'' + g roll,   f_z = a_z,

and the angular velocity w = (roll', pitch', yaw'). One sample: x_k = A x_(k-1) + B u_k, the
perceived channels y_k = C x_(k-1) + D u_k (the organ's filter reads the specific force of
sample k, as scipy's lfilter does in the judge).
"""

from __future__ import annotations

import dataclasses

import numpy as np
from scipy import signal

from sp7_drake.perception.models import canal, discrete, otolith
from sp7_drake.perception.params import PerceptionParams
from sp7_drake.units import STANDARD_GRAVITY

GROUPS = ("longitudinal", "lateral", "vertical", "yaw")
CHANNEL_INDEX = {"fx": 0, "fy": 1, "fz": 2, "wx": 3, "wy": 4, "wz": 5}
"""Index of each perceived channel in sp7_drake.perception.models.CHANNELS."""


@dataclasses.dataclass(frozen=True)
class GroupModel:
    """One group's discrete model at period dt [s].

    state names: platform states then the organs' filter states; inputs: accelerations
    [m/s^2, rad/s^2]; channels: the perceived channels (names of CHANNEL_INDEX); axis: the
    pose axis (0..5) of the group's translation or rotation; tilt_axis: the pose axis of its
    tilt (None for vertical and yaw)."""

    name: str
    dt: float
    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    d: np.ndarray
    states: tuple[str, ...]
    inputs: tuple[str, ...]
    channels: tuple[str, ...]
    translation_axis: int | None
    rotation_axis: int | None

    def index(self, state: str) -> int:
        return self.states.index(state)

    def step(self, x: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(x_k, y_k) from x_(k-1) and u_k."""
        return self.a @ x + self.b @ u, self.c @ x + self.d @ u


def organ_state_space(params: PerceptionParams, organ: str, dt: float):
    """(A, B, C, D) of one organ's bilinear discretisation at dt [s]: the judge's filter."""
    tf = otolith(params) if organ == "otolith" else canal(params)
    return signal.tf2ss(*discrete(tf, dt))


def _double_integrator(dt: float) -> tuple[np.ndarray, np.ndarray]:
    """(A, B) of (position, velocity) under the envelope's integration."""
    return np.array([[1.0, dt], [0.0, 1.0]]), np.array([[dt * dt], [dt]])


def _assemble(name, dt, platform_a, platform_b, force_x, force_u, rate_x, rate_u, organs,
              platform_states, inputs, channels, translation_axis, rotation_axis):
    """Stack the platform's (A, B) with the organs' filters fed by the linear signals
    signal_k = S_x x_(k-1) + S_u u_k (one per organ, in channel order)."""
    n_p = platform_a.shape[0]
    n_o = [organ[0].shape[0] for organ in organs]
    n = n_p + sum(n_o)
    m = platform_b.shape[1]
    a = np.zeros((n, n))
    b = np.zeros((n, m))
    c = np.zeros((len(organs), n))
    d = np.zeros((len(organs), m))
    a[:n_p, :n_p], b[:n_p, :] = platform_a, platform_b
    signals = [(force_x, force_u), (rate_x, rate_u)][:len(organs)]
    start = n_p
    states = list(platform_states)
    for j, ((oa, ob, oc, od), (sx, su)) in enumerate(zip(organs, signals)):
        sl = slice(start, start + oa.shape[0])
        a[sl, sl] = oa
        a[sl, :n_p] += ob @ sx[None, :]
        b[sl, :] = ob @ su[None, :]
        c[j, sl] = oc[0]
        c[j, :n_p] += od[0, 0] * sx
        d[j, :] = od[0, 0] * su
        states += [f"{channels[j]}_organ{i}" for i in range(oa.shape[0])]
        start = sl.stop
    return GroupModel(name, dt, a, b, c, d, tuple(states), tuple(inputs), tuple(channels),
                      translation_axis, rotation_axis)


def tilting_group(name: str, params: PerceptionParams, dt: float, head_m: float) -> GroupModel:
    """longitudinal (x, pitch) or lateral (y, roll): states (p, v, tilt, tilt rate, onset,
    onset rate, organ states), inputs (a, tilt acceleration, onset acceleration)."""
    sign = 1.0 if name == "longitudinal" else -1.0
    g = STANDARD_GRAVITY
    ai, bi = _double_integrator(dt)
    pa = np.zeros((6, 6))
    pb = np.zeros((6, 3))
    for j in range(3):
        pa[2 * j:2 * j + 2, 2 * j:2 * j + 2] = ai
        pb[2 * j:2 * j + 2, j] = bi[:, 0]
    # The angle of sample k (tilt + onset) from x_(k-1) and u_k: angle + dt rate + dt^2 accel.
    angle_x = np.array([0, 0, 1.0, dt, 1.0, dt])
    angle_u = np.array([0, dt * dt, dt * dt])
    force_x = -sign * g * angle_x
    force_u = np.array([1.0, 0.0, 0.0]) + sign * head_m * np.array([0, 1.0, 1.0]) \
        - sign * g * angle_u
    rate_x = np.array([0, 0, 0, 1.0, 0, 1.0])
    rate_u = np.array([0, dt, dt])
    organs = [organ_state_space(params, "otolith", dt), organ_state_space(params, "canal", dt)]
    if name == "longitudinal":
        channels, t_axis, r_axis = ("fx", "wy"), 0, 4
    else:
        channels, t_axis, r_axis = ("fy", "wx"), 1, 3
    return _assemble(name, dt, pa, pb, force_x, force_u, rate_x, rate_u, organs,
                     ("position", "velocity", "tilt", "tilt_rate", "onset", "onset_rate"),
                     ("acceleration", "tilt_acceleration", "onset_acceleration"), channels,
                     t_axis, r_axis)


def single_axis_group(name: str, params: PerceptionParams, dt: float) -> GroupModel:
    """vertical (z; fz through the otolith) or yaw (the seat; wz through the canal): states
    (p, v, organ states), input a."""
    ai, bi = _double_integrator(dt)
    if name == "vertical":
        organ, signal_x, signal_u, channel, t_axis, r_axis = (
            "otolith", np.zeros(2), np.array([1.0]), "fz", 2, None)
    else:
        organ, signal_x, signal_u, channel, t_axis, r_axis = (
            "canal", np.array([0.0, 1.0]), np.array([dt]), "wz", None, 5)
    return _assemble(name, dt, ai, bi, signal_x, signal_u, None, None,
                     [organ_state_space(params, organ, dt)], ("position", "velocity"),
                     ("acceleration",), (channel,), t_axis, r_axis)


def group_models(params: PerceptionParams, dt: float, head_m: float) -> list[GroupModel]:
    """The four groups of GROUPS at period dt [s], head head_m [m] above the platform."""
    return [tilting_group("longitudinal", params, dt, head_m),
            tilting_group("lateral", params, dt, head_m),
            single_axis_group("vertical", params, dt),
            single_axis_group("yaw", params, dt)]


@dataclasses.dataclass(frozen=True)
class Prediction:
    """Condensed prediction over N samples with the inputs held over blocks.

    x_k = phi[k] x_0 + gamma[k] U and y_k = phi_y[k] x_0 + gamma_y[k] U for k = 1..N (index
    k - 1), U = the block inputs (blocks x m, block-major)."""

    phi: np.ndarray       # (N, n, n)
    gamma: np.ndarray     # (N, n, blocks m)
    phi_y: np.ndarray     # (N, ny, n)
    gamma_y: np.ndarray   # (N, ny, blocks m)
    block_of: np.ndarray  # (N,) the block of each sample
    block_ends: np.ndarray  # (blocks,) the last sample (1..N) of each block


def predict(model: GroupModel, blocks) -> Prediction:
    """The condensed prediction of model under move blocking (block lengths in samples)."""
    lengths = np.asarray(blocks, dtype=int)
    n_samples = int(lengths.sum())
    block_of = np.repeat(np.arange(len(lengths)), lengths)
    n, m = model.b.shape
    ny = model.c.shape[0]
    width = len(lengths) * m
    phi = np.zeros((n_samples, n, n))
    gamma = np.zeros((n_samples, n, width))
    phi_y = np.zeros((n_samples, ny, n))
    gamma_y = np.zeros((n_samples, ny, width))
    x_phi, x_gamma = np.eye(n), np.zeros((n, width))
    for k in range(n_samples):
        cols = slice(block_of[k] * m, block_of[k] * m + m)
        phi_y[k] = model.c @ x_phi
        gamma_y[k] = model.c @ x_gamma
        gamma_y[k][:, cols] += model.d
        x_phi = model.a @ x_phi
        x_gamma = model.a @ x_gamma
        x_gamma[:, cols] += model.b
        phi[k], gamma[k] = x_phi, x_gamma
    return Prediction(phi, gamma, phi_y, gamma_y, block_of, np.cumsum(lengths))


def organ_prediction(params: PerceptionParams, organ: str, dt: float, n_samples: int):
    """An organ's filter (A, B, C, D) and its free response over the horizon: the perceived
    signal of sample j (0 = the present one) from the filter state z before it is
    free[j] @ z plus the forced response to the inputs from the present one on (which the
    judge's lfilter gives). Returns (A, B, C, D, free (N, n))."""
    a, b, c, d = organ_state_space(params, organ, dt)
    free = np.zeros((n_samples, a.shape[0]))
    power = np.eye(a.shape[0])
    for j in range(n_samples):
        free[j] = (c @ power)[0]
        power = a @ power
    return a, b, c, d, free
