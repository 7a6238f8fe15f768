"""The MPC's quadratic programme, condensed over the horizon: the block inputs U of the four
groups are the variables, the states and perceived signals are linear in (x_0, U).

    minimise  1/2 U' P U + q' U,  q = 2 (q_x x_0 + q_r r),  subject to  l - a_x x_0 <= A U <= u - a_x x_0

P and A are fixed (built once, factored once by OSQP); each sample changes q (the present
state x_0 and the vehicle's predicted perceived signals r) and the bounds. The cost is the
mean over the horizon of the perceived errors (each divided by its threshold) squared plus
the washout terms; the constraints are the hard limits, tightened by the margin, at the end
of every block (rates change monotonically inside a block, so the rate limits hold at every
sample): the box, the envelope's speeds and accelerations, the tilt's rate and acceleration
below the perception thresholds, and at the horizon's end the platform
at rest (so every plan brakes inside the box: stoppability).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import scipy.sparse as sparse

from sp7_drake.mpc.model import CHANNEL_INDEX, GroupModel, Prediction


@dataclasses.dataclass(frozen=True)
class AxisLimits:
    """One pose axis relative to neutral [m or rad]: the box, the envelope's speed and
    acceleration."""

    lower: float
    upper: float
    speed: float
    acceleration: float

    @property
    def half_range(self) -> float:
        return 0.5 * (self.upper - self.lower)


@dataclasses.dataclass(frozen=True)
class TiltLimits:
    """Tilt coordination: angle budget [rad], rate [rad/s] and acceleration [rad/s^2]."""

    budget: float
    rate: float
    acceleration: float


@dataclasses.dataclass(frozen=True)
class GroupQp:
    """One group's part: cost matrix p (width, width) and the linear term
    q_x x_0 + q_r r + q_s (q_x (width, n), q_r (width, N * channels; r sample-major), q_s
    (width,) constant); constraint rows a_u U + a_x x_0 within [lower, upper], named."""

    p: np.ndarray
    q_x: np.ndarray
    q_r: np.ndarray
    q_s: np.ndarray
    a_u: np.ndarray
    a_x: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    row_names: tuple[str, ...]


def _selector(model: GroupModel, *names: str) -> np.ndarray:
    e = np.zeros(len(model.states))
    for name in names:
        e[model.index(name)] = 1.0
    return e


@dataclasses.dataclass(frozen=True)
class GroupFactors:
    """The AxisFactors (mpc.params) of a group's axes: its main axis (the translation of a
    tilting group, else its one axis) and a tilting group's rotation; 1.0 leaves the
    weights as they are."""

    washout: float = 1.0
    effort: float = 1.0
    rotation_washout: float = 1.0
    rotation_effort: float = 1.0


def state_weights(model: GroupModel, axis: AxisLimits, rotation: AxisLimits | None,
                  tilt: TiltLimits | None, washout,
                  factors: GroupFactors = GroupFactors()) -> np.ndarray:
    """Diagonal washout weight of every state (normalised by its limit)."""
    q = np.zeros(len(model.states))
    position = washout.yaw if model.name == "yaw" else washout.position
    q[model.index("position")] = factors.washout * position / axis.half_range ** 2
    q[model.index("velocity")] = factors.washout * washout.velocity / axis.speed ** 2
    if tilt is not None:
        # the tilt sustains the translation's specific force: it washes out with it
        q[model.index("tilt")] = factors.washout * washout.tilt / tilt.budget ** 2
        q[model.index("onset")] = (factors.rotation_washout * washout.onset
                                   / rotation.half_range ** 2)
        q[model.index("onset_rate")] = (factors.rotation_washout * washout.velocity
                                        / rotation.speed ** 2)
    return q


SLACK_QUADRATIC, SLACK_LINEAR = 1e4, 1e3
"""Penalty on the box's slack (in fractions of the half-range): large enough that the box
holds whenever it can (an exact penalty), while the QP stays feasible when move blocking
cannot reach a plan inside it; the motion envelope after the MPC holds the exact box."""
INFINITY = 1e20


def group_qp(model: GroupModel, prediction: Prediction, blocks, axis: AxisLimits,
             rotation: AxisLimits | None, tilt: TiltLimits | None, perceived_weights,
             washout, thresholds: np.ndarray, margin: float,
             factors: GroupFactors = GroupFactors()) -> GroupQp:
    """The group's cost and constraint rows (thresholds (6): the judge's, SI). axis: the
    translation (tilting groups) or the single axis; rotation and tilt: a tilting group's
    rotation axis and its tilt part. The variables are the block inputs (block-major) and
    one slack of the box rows, last."""
    n_samples = prediction.phi.shape[0]
    lengths = np.asarray(blocks, dtype=int)
    m = model.b.shape[1]
    inputs = len(lengths) * m
    width = inputs + 1
    slack = inputs
    w_y = np.array([getattr(perceived_weights, c) / thresholds[CHANNEL_INDEX[c]] ** 2
                    for c in model.channels]) / n_samples
    weights = state_weights(model, axis, rotation, tilt, washout, factors)
    # per sample: the mean over the horizon, plus at its end a terminal cost standing for
    # what lies beyond it (without it a short horizon sees too little gain in washing out)
    w_x = np.tile(weights / n_samples, (n_samples, 1))
    w_x[-1] += washout.terminal * weights
    pad = ((0, 0), (0, 0), (0, 1))
    gy, gx = np.pad(prediction.gamma_y, pad), np.pad(prediction.gamma, pad)
    py, px = prediction.phi_y, prediction.phi
    p = np.einsum("kci,c,kcj->ij", gy, w_y, gy) + np.einsum("ksi,ks,ksj->ij", gx, w_x, gx)
    q_x = np.einsum("kci,c,kcj->ij", gy, w_y, py) + np.einsum("ksi,ks,ksj->ij", gx, w_x, px)
    q_r = -np.einsum("kci,c->ikc", gy, w_y).reshape(width, -1)
    effort = np.full(m, factors.effort * washout.acceleration / axis.acceleration ** 2)
    if tilt is not None:
        effort[1] = factors.effort * washout.acceleration / tilt.acceleration ** 2
        effort[2] = factors.rotation_effort * washout.acceleration / rotation.acceleration ** 2
    diagonal = np.r_[np.tile(effort, len(lengths)) * np.repeat(lengths, m) / n_samples,
                     SLACK_QUADRATIC]
    p = p + np.diag(diagonal)
    q_s = np.zeros(width)
    q_s[slack] = 0.5 * SLACK_LINEAR   # q = 2 (q_x x_0 + q_r r + q_s)

    keep = 1.0 - margin
    rows_u, rows_x, lower, upper, names = [], [], [], [], []

    def add(a_u, a_x, low, high, name):
        rows_u.append(a_u)
        rows_x.append(a_x)
        lower.append(low)
        upper.append(high)
        names.append(name)

    def state(k, e, low, high, name):
        add(e @ gx[k], e @ px[k], low, high, name)

    def soft_box(k, e, low, high, half):
        above = e @ gx[k]
        above[slack] = -half
        add(above, e @ px[k], -INFINITY, high, "box")
        below = e @ gx[k]
        below[slack] = half
        add(below, e @ px[k], low, INFINITY, "box")

    box = [(("position",), axis)]
    if tilt is not None:
        box.append((("tilt", "onset"), rotation))
    for end in prediction.block_ends:
        k = end - 1
        for states, limits in box:
            centre = 0.5 * (limits.upper + limits.lower)
            half = limits.half_range * keep
            soft_box(k, _selector(model, *states), centre - half, centre + half,
                     limits.half_range)
            rates = tuple("velocity" if s == "position" else f"{s}_rate" for s in states)
            state(k, _selector(model, *rates), -limits.speed * keep, limits.speed * keep,
                  "speed")
        if tilt is not None:
            # No hard bound on the tilt angle itself: at 0.3 deg/s^2 a tilt at its rate limit
            # needs 15 deg to stop, so a bound would make the QP infeasible whenever the tilt
            # heads for it; the box bounds tilt + onset, and the washout weighs the tilt.
            state(k, _selector(model, "tilt_rate"), -tilt.rate * keep, tilt.rate * keep,
                  "tilt_rate")
    last = n_samples - 1
    state(last, _selector(model, "velocity"), 0.0, 0.0, "terminal_rest")
    if tilt is not None:
        state(last, _selector(model, "tilt_rate", "onset_rate"), 0.0, 0.0, "terminal_rest")
    zero_x = np.zeros(len(model.states))
    for b in range(len(lengths)):
        def on_block(*columns):
            row = np.zeros(width)
            row[[b * m + j for j in columns]] = 1.0
            return row
        bound = axis.acceleration * keep
        add(on_block(0), zero_x, -bound, bound, "acceleration")
        if tilt is not None:
            bound = tilt.acceleration * keep
            add(on_block(1), zero_x, -bound, bound, "tilt_acceleration")
            bound = rotation.acceleration * keep
            add(on_block(1, 2), zero_x, -bound, bound, "acceleration")
    row = np.zeros(width)
    row[slack] = 1.0
    add(row, zero_x, 0.0, INFINITY, "slack")
    return GroupQp(p, q_x, q_r, q_s, np.array(rows_u), np.array(rows_x), np.array(lower),
                   np.array(upper), tuple(names))


def input_scales(part: GroupQp) -> np.ndarray:
    """(width,) each variable's unit: the bound of its own acceleration row."""
    width = part.p.shape[0]
    scale = np.ones(width)
    for row, low, high in zip(part.a_u, part.lower, part.upper):
        nonzero = np.flatnonzero(row)
        if nonzero.size == 1 and row[nonzero[0]] == 1.0 and high < INFINITY:
            scale[nonzero[0]] = max(abs(low), abs(high))
    return scale


def row_scales(part: GroupQp) -> np.ndarray:
    """(rows,) each constraint row's unit: its bound, or for an equality on zero the size of
    its coefficients."""
    finite = np.where(np.abs(part.lower) < INFINITY, np.abs(part.lower), 0.0)
    bound = np.maximum(finite, np.where(np.abs(part.upper) < INFINITY, np.abs(part.upper), 0.0))
    size = np.linalg.norm(part.a_u, axis=1)
    return np.where(bound > 0.0, bound, np.maximum(size, 1e-12))


def stacked(parts: list[GroupQp], scale: np.ndarray, row_scale: np.ndarray):
    """(P, A) of the groups side by side in the scaled variables U = scale * V and rows
    divided by row_scale, scipy CSC (P: its upper triangle, for OSQP's 1/2 V' P V)."""
    p = sparse.block_diag([sparse.csc_matrix(g.p + g.p.T) for g in parts], format="csc")
    s = sparse.diags(scale)
    p = sparse.triu(s @ p @ s, format="csc")
    a = sparse.block_diag([sparse.csc_matrix(g.a_u) for g in parts], format="csc")
    a = sparse.csc_matrix(sparse.diags(1.0 / row_scale) @ a @ s)
    return p, a
