"""A certificate that the WHOLE prescribed box is usable, not only sampled poses of it.

What is proved (modulo floating point, see below). For every hexapod pose c = (x, y, z,
roll, pitch) in the box, and any seat yaw:
  (a) every leg closes on the home IK branch (status 0), and the closed-form crank angles
      q_i(c) are continuously differentiable over the box (no branch switch on any path);
  (b) every crank keeps >= Margins.crank_limit_deg from its limits;
  (c) every transmission tau_i = |u_i . t_i| >= Margins.transmission (no Type I singularity);
  (d) sigma_min of the scaled platform Jacobian >= Margins.sigma_min and its condition number
      <= Margins.condition (no Type II singularity).
Since the box is convex and free of both singularity types, any pose of it is reachable from
any other along the straight segment, the cranks moving continuously: Table 2.1's "any pose
reachable from any other, singularity-free".

How. The box is covered by cells (a uniform grid, refined by bisection where needed). At
each cell centre c0 the measures are evaluated exactly (kinematics.hexapod_ik,
singularity_measures); analytic bounds say how far each can move within the cell:

1. Anchor motion. P_i = p + R p_i with R = Ry(pitch) Rx(roll). Along the straight segment
   c0 -> c inside a cell of half-widths h, d(R p_i)/ds = Ry' Rx p_i dpitch + Ry Rx' p_i droll,
   and |Rx' p_i| = dist(p_i, x axis), |Ry' v| = dist(v, y axis) <= sqrt(p_x^2 + (|p_y|
   sin|roll|max + |p_z|)^2) for v = Rx(roll) p_i. So the anchor's path from P_i(c0) to P_i(c)
   is no longer than delta_i = |h_xyz|_2 + dist(p_i, x) h_roll + (that bound) h_pitch, and
   stays in the ball of radius delta_i about P_i(c0); rot_i, the rotational part, bounds
   the path of w_i = R p_i.
2. Transmission, explicitly. With d = P_i - B_i, L = |d|^2 + a^2 - s^2, M = 2 a d_z,
   N = 2 a h_i . d (kinematics' notation) the loop F(q) = L - N cos q - M sin q = 0 has
   dF/dq = N sin q - M cos q, and (N sin q - M cos q)^2 = M^2 + N^2 - L^2 on the solution, so
   tau_i^2 = f(d) / (4 a^2 s^2) with the quartic f = M^2 + N^2 - L^2, defined for every d
   (f >= 0 <=> the leg closes). grad f = 8 a^2 (d_z e_z + (h.d) h) - 4 L d and
   |Hess f|_2 <= 8 a^2 + 8 |d|^2 + 4 |L|; Taylor on the ball |d - d0| <= delta gives
   f >= f(d0) - |grad f(d0)| delta_i - Hmax delta_i^2 / 2 =: f_lo (Hmax over the ball).
   f_lo > 0 proves the leg closes everywhere in the ball with tau_i >= tau_lo,i =
   sqrt(f_lo) / (2 a s) (claims a, c).
3. Crank angle. Where tau_i > 0, q_i(P) is the implicit solution of |P - C(q)| = s, and
   grad_P q = u / (a u.t), of norm exactly 1 / (a tau_i). Hence |q_i(c) - q_i(c0)| <=
   delta_i / (a tau_lo,i) (claim b). q_i stays inside (-pi, pi), so the atan2 wrap never
   jumps.
4. sigma_min (Weyl). |sigma_k(A) - sigma_k(B)| <= |A - B|_2 <= |A - B|_F. Row i of the scaled
   Jacobian is [u_i, (w_i x u_i) / r_p], w_i = R p_i. Along the constraint du = (I - t u^T /
   (u.t)) dP / s, an oblique projector of norm 1 / tau, so the path of u_i is no longer than
   b_i = delta_i / (s tau_lo,i), and that of (w_i x u_i) / r_p than rot_i / r_p + b_i |p_i|
   / r_p. Hence |A(c) - A(c0)|_F <= eps = sqrt(sum_i b_i^2 + (rot_i / r_p + b_i |p_i| /
   r_p)^2), sigma_min(c) >= sigma_min(c0) - eps and condition(c) <= (sigma_max(c0) + eps) /
   (sigma_min(c0) - eps) (claim d).
A cell is proved when its bounds clear the margins by FLOAT_SLACK; otherwise it is bisected
along its longest axis (translations in m, rotations times r_p) until proved, until a cell
centre breaks a margin (a counterexample: the certificate fails), or until the budget of
cells runs out (not proved: the certificate fails).

What is assumed. The kinematic model of geometry.py/kinematics.py: rigid links, exact
dimensions, ideal joints; no collisions, no ball-joint cone limits, no compliance. Floating
point: the centre values (IK, LAPACK SVD) are taken as exact up to FLOAT_SLACK = 1e-9 per
measure, far above their rounding error (~1e-15 relative) but not a verified-arithmetic
proof. Nothing else is estimated: every constant above is analytic, none is sampled.
"""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np
from numba import njit, prange

from sp7_drake.mechanism.geometry import LegVectors
from sp7_drake.mechanism.kinematics import (OUT_OF_REACH, anchors_in_world, hexapod_ik,
                                            leg_equation, singularity_measures)
from sp7_drake.mechanism.workspace import Box, Margins

FLOAT_SLACK = 1e-9
"""Allowance for rounding in the centre evaluations [measure units, rad]."""

# columns of the per-cell result array
C_TAU0, C_TAU_LO, C_Q0, C_Q_LO, C_SIG0, C_SIG_LO, C_COND0, C_COND_HI, C_REACH0 = range(9)
N_COLUMNS = 9
CHUNK = 1_000_000
"""Cells evaluated per kernel call (bounds the memory of a refinement level's results)."""


@njit(cache=True)
def transmission_squared(legs: LegVectors, pose: np.ndarray, out: np.ndarray) -> None:
    """tau_i^2 = (M^2 + N^2 - L^2) / (4 a^2 s^2) per leg at a hexapod pose, in place: explicit
    in the pose, no IK; negative where a leg cannot close."""
    p = anchors_in_world(legs, pose)
    a, s = legs.crank, legs.rod
    for i in range(6):
        big_l, big_m, big_n = leg_equation(legs, p, i)
        out[i] = (big_m * big_m + big_n * big_n - big_l * big_l) / (4.0 * a * a * s * s)


@njit(cache=True)
def anchor_travel(anchor: np.ndarray, centre: np.ndarray, half_widths: np.ndarray):
    """(delta, rot) [m] for one anchor p_i (3,) in P and a cell (centre, half-widths (5,)):
    delta bounds the anchor's displacement and path length within the cell, rot its
    rotational part. d(R p_i)/ds = Ry' Rx p_i dpitch + Ry Rx' p_i droll, with |Rx' p_i| =
    dist(p_i, x axis) and |Ry' v| = dist(v, y axis), v = Rx(roll) p_i."""
    t = math.sqrt(half_widths[0] ** 2 + half_widths[1] ** 2 + half_widths[2] ** 2)
    roll_max = min(abs(centre[3]) + half_widths[3], 0.5 * math.pi)
    px, py, pz = abs(anchor[0]), abs(anchor[1]), abs(anchor[2])
    about_x = math.sqrt(py * py + pz * pz)
    vz = py * math.sin(roll_max) + pz
    about_y = math.sqrt(px * px + vz * vz)
    rot = about_x * half_widths[3] + about_y * half_widths[4]
    return t + rot, rot


@njit(cache=True)
def _leg_floor(a: float, s: float, h: np.ndarray, d: np.ndarray, delta: float) -> float:
    """f_lo = min of f = M^2 + N^2 - L^2 over the ball |d' - d| <= delta, bounded below by
    f(d) - |grad f(d)| delta - Hmax delta^2 / 2 (h: the leg's horizontal arm direction)."""
    dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2]
    norm_d = math.sqrt(dd)
    big_l = dd + a * a - s * s
    hdot = h[0] * d[0] + h[1] * d[1]
    f = 4.0 * a * a * (d[2] * d[2] + hdot * hdot) - big_l * big_l
    g = np.empty(3)
    for j in range(3):
        g[j] = 8.0 * a * a * hdot * h[j] - 4.0 * big_l * d[j]
    g[2] += 8.0 * a * a * d[2]
    grad = math.sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2])
    far = norm_d + delta
    near = max(norm_d - delta, 0.0)
    l_max = max(abs(far * far + a * a - s * s), abs(near * near + a * a - s * s))
    hess = 8.0 * a * a + 8.0 * far * far + 4.0 * l_max
    return f - grad * delta - 0.5 * hess * delta * delta


@njit(cache=True, parallel=True)
def cell_bounds_kernel(legs: LegVectors, centres: np.ndarray, half_widths: np.ndarray,
                       out: np.ndarray, leg_out: np.ndarray) -> None:
    """Per cell k: out[k] = centre values and bounds (columns C_*), leg_out[k] = (6, 3):
    per leg tau_lo, crank bound |dq| [rad], b_i. A cell whose centre does not close gets
    C_REACH0 = 0 and NaN bounds."""
    a, s, rp = legs.crank, legs.rod, legs.platform_radius
    for k in prange(centres.shape[0]):
        pose = np.zeros(6)
        for j in range(5):
            pose[j] = centres[k, j]
        angles = np.empty(6)
        status = np.empty(6, dtype=np.int8)
        hexapod_ik(legs, pose, angles, status)
        closed = True
        for i in range(6):
            if status[i] == OUT_OF_REACH:
                closed = False
        for c in range(N_COLUMNS):
            out[k, c] = math.nan
        if not closed:
            out[k, C_REACH0] = 0.0
            continue
        out[k, C_REACH0] = 1.0
        tr, smin, cond = singularity_measures(legs, pose, angles)
        p = anchors_in_world(legs, pose)
        d = np.empty(3)
        h = np.empty(3)
        tau0, tau_lo, q0, q_lo, eps2 = 1e300, 1e300, 1e300, 1e300, 0.0
        feasible = True
        for i in range(6):
            for j in range(3):
                d[j] = p[i, j] - legs.base_points[i, j]
                h[j] = legs.arm_directions[i, j]
            delta, rot = anchor_travel(legs.anchors[i], centres[k], half_widths[k])
            lever = math.sqrt(legs.anchors[i, 0] ** 2 + legs.anchors[i, 1] ** 2
                              + legs.anchors[i, 2] ** 2) / rp
            f_lo = _leg_floor(a, s, h, d, delta)
            margin = min(angles[i] - legs.lower, legs.upper - angles[i])
            tau0 = min(tau0, tr[i])
            q0 = min(q0, margin)
            if f_lo <= 0.0:
                feasible = False
                leg_out[k, i, 0] = 0.0
                leg_out[k, i, 1] = math.inf
                leg_out[k, i, 2] = math.inf
                continue
            t_lo = math.sqrt(f_lo) / (2.0 * a * s)
            dq = delta / (a * t_lo)
            b = delta / (s * t_lo)
            leg_out[k, i, 0] = t_lo
            leg_out[k, i, 1] = dq
            leg_out[k, i, 2] = b
            tau_lo = min(tau_lo, t_lo)
            q_lo = min(q_lo, margin - dq)
            eps2 += b * b + (rot / rp + lever * b) ** 2
        out[k, C_TAU0] = tau0
        out[k, C_Q0] = q0
        out[k, C_SIG0] = smin
        out[k, C_COND0] = cond
        if feasible:
            eps = math.sqrt(eps2)
            out[k, C_TAU_LO] = tau_lo
            out[k, C_Q_LO] = q_lo
            out[k, C_SIG_LO] = smin - eps
            if smin - eps > 0.0:
                out[k, C_COND_HI] = (smin * cond + eps) / (smin - eps)
            else:
                out[k, C_COND_HI] = math.inf
        else:
            out[k, C_TAU_LO] = 0.0
            out[k, C_Q_LO] = -math.inf
            out[k, C_SIG_LO] = -math.inf
            out[k, C_COND_HI] = math.inf


@dataclasses.dataclass(frozen=True)
class CellBounds:
    """Centre values and bounds of K cells. Per cell (K,): reachable0 (bool), tau0, tau_lo,
    crank_margin0, crank_margin_lo [rad], sigma0, sigma_lo, condition0, condition_hi. Per leg
    (K, 6): leg_tau_lo, leg_crank_bound [rad] (|q_i(c) - q_i(c0)| <= it), leg_b."""

    reachable0: np.ndarray
    tau0: np.ndarray
    tau_lo: np.ndarray
    crank_margin0: np.ndarray
    crank_margin_lo: np.ndarray
    sigma0: np.ndarray
    sigma_lo: np.ndarray
    condition0: np.ndarray
    condition_hi: np.ndarray
    leg_tau_lo: np.ndarray
    leg_crank_bound: np.ndarray
    leg_b: np.ndarray

    @property
    def sigma_eps(self) -> np.ndarray:
        """(K,) eps: |sigma_k(c) - sigma_k(c0)| <= eps for every c of the cell."""
        return self.sigma0 - self.sigma_lo


def cell_bounds(legs: LegVectors, centres: np.ndarray, half_widths: np.ndarray) -> CellBounds:
    """The bounds of section How (module docstring) for cells centres (K, 5) with half-widths
    (K, 5) [m, rad]."""
    centres = np.ascontiguousarray(centres, dtype=float)
    half_widths = np.ascontiguousarray(np.broadcast_to(half_widths, centres.shape), dtype=float)
    out = np.empty((len(centres), N_COLUMNS))
    legs_out = np.empty((len(centres), 6, 3))
    cell_bounds_kernel(legs, centres, half_widths, out, legs_out)
    return CellBounds(out[:, C_REACH0] == 1.0, out[:, C_TAU0], out[:, C_TAU_LO], out[:, C_Q0],
                      out[:, C_Q_LO], out[:, C_SIG0], out[:, C_SIG_LO], out[:, C_COND0],
                      out[:, C_COND_HI], legs_out[:, :, 0], legs_out[:, :, 1], legs_out[:, :, 2])


@dataclasses.dataclass(frozen=True)
class Certificate:
    """Result of certify_box. proved: claims (a)-(d) hold on the whole box. Certified bounds
    (valid for every pose of the box when proved; over the proved cells otherwise):
    crank_margin_deg, transmission, sigma_min (lower bounds), condition (upper bound).
    counterexample: the cell centre (task pose, SI) that breaks a margin the most, if one was
    found; reason: why not proved; initial_counts: the uniform grid's cells per axis;
    smallest_half_widths: of the smallest proved cells, per axis [m, rad]."""

    proved: bool
    reason: str
    initial_counts: tuple[int, ...]
    cells_evaluated: int
    cells_proved: int
    levels: int
    smallest_half_widths: list[float]
    crank_margin_deg: float
    transmission: float
    sigma_min: float
    condition: float
    counterexample: list[float] | None
    seconds: float


def initial_cells(box: Box, counts: tuple[int, ...]) -> tuple[np.ndarray, np.ndarray]:
    """(centres (K, 5), half_widths (5,)) of the uniform grid of counts[j] cells per hexapod
    axis (spacing (upper - lower) / counts[j])."""
    lo, hi = box.hexapod_lower, box.hexapod_upper
    spacing = (hi - lo) / np.asarray(counts, dtype=float)
    axes = [lo[j] + spacing[j] * (np.arange(counts[j]) + 0.5) for j in range(5)]
    centres = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 5)
    return centres, 0.5 * spacing


def default_counts(box: Box, platform_radius: float, cell_m: float = 0.02) -> tuple[int, ...]:
    """Cells per axis so that each initial cell is about cell_m long (rotations times r_p)."""
    span = box.hexapod_upper - box.hexapod_lower
    scale = np.array([1.0, 1.0, 1.0, platform_radius, platform_radius])
    return tuple(int(max(1, math.ceil(v))) for v in span * scale / cell_m)


def _violation(b: CellBounds, margins: Margins) -> np.ndarray:
    """(K,) bool: the cell centre itself breaks a margin (a counterexample)."""
    m_q = math.radians(margins.crank_limit_deg)
    bad = ~b.reachable0
    ok = b.reachable0
    bad[ok] = ((b.crank_margin0[ok] < m_q) | (b.tau0[ok] < margins.transmission)
               | (b.sigma0[ok] < margins.sigma_min) | (b.condition0[ok] > margins.condition))
    return bad


def _proved(b: CellBounds, margins: Margins) -> np.ndarray:
    """(K,) bool: the bounds clear every margin by FLOAT_SLACK on the whole cell."""
    m_q = math.radians(margins.crank_limit_deg)
    ok = b.reachable0.copy()
    r = b.reachable0
    ok[r] = ((b.crank_margin_lo[r] >= m_q + FLOAT_SLACK)
             & (b.tau_lo[r] >= margins.transmission + FLOAT_SLACK)
             & (b.sigma_lo[r] >= margins.sigma_min + FLOAT_SLACK)
             & (b.condition_hi[r] <= margins.condition - FLOAT_SLACK))
    return ok


def split_cells(centres: np.ndarray, half_widths: np.ndarray,
                platform_radius: float) -> tuple[np.ndarray, np.ndarray]:
    """Bisect each cell along its longest axis (rotations measured times r_p): (2K, 5) each."""
    scale = np.array([1.0, 1.0, 1.0, platform_radius, platform_radius])
    axis = np.argmax(half_widths * scale, axis=1)
    rows = np.arange(len(centres))
    h = half_widths.copy()
    h[rows, axis] *= 0.5
    shift = np.zeros_like(centres)
    shift[rows, axis] = h[rows, axis]
    return np.vstack([centres - shift, centres + shift]), np.vstack([h, h])


def certify_box(legs: LegVectors, box: Box, margins: Margins = Margins(),
                counts: tuple[int, ...] | None = None, max_cells: int = 12_000_000,
                max_levels: int = 40) -> Certificate:
    """Prove claims (a)-(d) of the module docstring over the hexapod part of box, starting
    from a uniform grid of counts cells per axis (default_counts if None), bisecting the cells
    not yet proved. Gives up (proved False) on a counterexample, after max_cells cell
    evaluations or max_levels bisections."""
    start = time.perf_counter()
    counts = counts or default_counts(box, legs.platform_radius)
    centres, h0 = initial_cells(box, counts)
    half = np.tile(h0, (len(centres), 1))
    worst = {"q": math.inf, "tau": math.inf, "sigma": math.inf, "cond": 0.0}
    smallest = h0.copy()
    evaluated = proved_count = levels = 0
    reason, counterexample = "", None
    while len(centres):
        levels += 1
        still_open = []
        for lo in range(0, len(centres), CHUNK):
            c, h = centres[lo:lo + CHUNK], half[lo:lo + CHUNK]
            b = cell_bounds(legs, c, h)
            evaluated += len(c)
            bad = _violation(b, margins)
            if bad.any():
                k = _worst(b, bad, margins)
                counterexample = [*c[k].tolist(), 0.0]
                reason = _violation_text(b, k, margins)
                break
            ok = _proved(b, margins)
            proved_count += int(ok.sum())
            if ok.any():
                worst["q"] = min(worst["q"], float(b.crank_margin_lo[ok].min()))
                worst["tau"] = min(worst["tau"], float(b.tau_lo[ok].min()))
                worst["sigma"] = min(worst["sigma"], float(b.sigma_lo[ok].min()))
                worst["cond"] = max(worst["cond"], float(b.condition_hi[ok].max()))
                smallest = np.minimum(smallest, h[ok].min(axis=0))
            still_open.append(np.flatnonzero(~ok) + lo)
        if reason:
            break
        keep = np.concatenate(still_open)
        centres, half = centres[keep], half[keep]
        if not len(centres):
            break
        if evaluated + 2 * len(centres) > max_cells or levels >= max_levels:
            reason = (f"not proved: {len(centres)} cells still open after {evaluated} cell "
                      f"evaluations and {levels} levels (margins too tight to prove)")
            break
        centres, half = split_cells(centres, half, legs.platform_radius)
    if not proved_count:
        worst = dict.fromkeys(worst, math.nan)
    return Certificate(not reason, reason or "proved", tuple(counts), evaluated, proved_count,
                       levels, smallest.tolist(), math.degrees(worst["q"]), worst["tau"],
                       worst["sigma"], worst["cond"], counterexample,
                       time.perf_counter() - start)


def _worst(b: CellBounds, bad: np.ndarray, margins: Margins) -> int:
    """Index of the cell centre that breaks a margin the most (relative to the margin); a
    centre where a leg cannot close comes first."""
    if (~b.reachable0 & bad).any():
        return int(np.flatnonzero(~b.reachable0 & bad)[0])
    with np.errstate(invalid="ignore", divide="ignore"):
        slack = np.minimum.reduce([b.crank_margin0 / math.radians(margins.crank_limit_deg),
                                   b.tau0 / margins.transmission, b.sigma0 / margins.sigma_min,
                                   margins.condition / b.condition0])
    slack = np.where(bad, slack, np.inf)
    return int(np.argmin(slack))


def _violation_text(b: CellBounds, k: int, margins: Margins) -> str:
    """Which margin the centre of cell k breaks."""
    if not b.reachable0[k]:
        return "counterexample: a leg cannot close (out of reach of its rod)"
    parts = []
    if b.crank_margin0[k] < math.radians(margins.crank_limit_deg):
        parts.append(f"crank-limit margin {math.degrees(b.crank_margin0[k]):.2f} deg < "
                     f"{margins.crank_limit_deg} deg")
    if b.tau0[k] < margins.transmission:
        parts.append(f"transmission {b.tau0[k]:.3f} < {margins.transmission} (Type I)")
    if b.sigma0[k] < margins.sigma_min:
        parts.append(f"sigma_min {b.sigma0[k]:.3f} < {margins.sigma_min} (Type II)")
    if b.condition0[k] > margins.condition:
        parts.append(f"condition {b.condition0[k]:.2f} > {margins.condition} (Type II)")
    return "counterexample: " + ", ".join(parts)
