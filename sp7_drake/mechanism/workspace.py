"""SP7's workspace: the prescribed box checked by dense sampling and along straight paths, and
the reachable envelope per axis and in 2-D projections. Pure, vectorised functions; SI units
(m, rad) inside, mm and deg only in names ending in _mm / _deg.

Task poses are (x, y, z, roll, pitch, yaw). The hexapod carries the first five with its own
yaw 0; the seat joint carries yaw without bound, so yaw never changes a leg: every check here
runs over the five hexapod coordinates (yaw is sampled too, to show it changes nothing).

A pose is *usable* when every leg closes (IK status 0, crank inside its limits) and it keeps
the Margins: crank-limit margin, transmission (Type I), sigma_min and condition number of the
scaled platform Jacobian (Type II). Sampling proves nothing between samples; see
certificate.py for the statement that covers the whole box.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
import pathlib

import numpy as np
import yaml
from numba import njit, prange

from sp7_drake.mechanism.geometry import LegVectors
from sp7_drake.mechanism.kinematics import (OUT_OF_REACH, REACHABLE, hexapod_ik,
                                            singularity_measures)

HEXAPOD_AXES = ("surge", "sway", "heave", "roll", "pitch")
TASK_AXES = HEXAPOD_AXES + ("yaw",)
ROTATION = np.array([False, False, False, True, True, True])
WORKSPACE_YAML = pathlib.Path(__file__).resolve().parents[1] / "data" / "sp7_workspace.yaml"


@dataclasses.dataclass(frozen=True, eq=False)
class Box:
    """An axis-aligned box of task poses: lower, upper (6,) in (x, y, z [m], roll, pitch,
    yaw [rad]); name says where it comes from."""

    lower: np.ndarray
    upper: np.ndarray
    name: str = ""

    @property
    def centre(self) -> np.ndarray:
        """The centre (6,), with yaw 0."""
        c = 0.5 * (self.lower + self.upper)
        c[5] = 0.0
        return c

    @property
    def hexapod_lower(self) -> np.ndarray:
        """Lower bounds of the five hexapod coordinates (5,)."""
        return self.lower[:5]

    @property
    def hexapod_upper(self) -> np.ndarray:
        """Upper bounds of the five hexapod coordinates (5,)."""
        return self.upper[:5]


def box_from_table(table: dict, name: str = "") -> Box:
    """A Box from a sp7_workspace.yaml entry ({surge_mm: [lo, hi], ..., yaw_deg: [lo, hi]})."""
    lower, upper = np.empty(6), np.empty(6)
    for j, axis in enumerate(TASK_AXES):
        unit, scale = ("deg", math.radians(1.0)) if ROTATION[j] else ("mm", 1e-3)
        lo, hi = table[f"{axis}_{unit}"]
        if not lo <= hi:
            raise ValueError(f"{name}: {axis}_{unit} needs min <= max, got {[lo, hi]}")
        lower[j], upper[j] = lo * scale, hi * scale
    return Box(lower, upper, name)


def load_boxes(path: str | pathlib.Path = WORKSPACE_YAML) -> dict[str, Box]:
    """Every box of the workspace data file (Table 2.1 and section 1.1.2 of the thesis), by name:
    'prescribed', 'entire_envelope', 'prescribed_section_1_1_2'."""
    data = yaml.safe_load(pathlib.Path(path).read_text())
    return {name: box_from_table(entry, name) for name, entry in data.items()
            if isinstance(entry, dict) and "surge_mm" in entry}


def box_corners(box: Box) -> np.ndarray:
    """The 32 corners (32, 6) of the hexapod box, yaw 0."""
    corners = np.array(list(itertools.product(*zip(box.hexapod_lower, box.hexapod_upper))))
    return np.column_stack([corners, np.zeros(len(corners))])


def box_grid(box: Box, points_per_axis: int) -> np.ndarray:
    """The full grid (points_per_axis**5, 6) over the hexapod box, end points included (so
    every corner), yaw 0."""
    axes = [np.linspace(lo, hi, points_per_axis) for lo, hi in
            zip(box.hexapod_lower, box.hexapod_upper)]
    mesh = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 5)
    return np.column_stack([mesh, np.zeros(len(mesh))])


def box_random(box: Box, count: int, rng: np.random.Generator) -> np.ndarray:
    """count poses (count, 6) uniform in the box, yaw included."""
    return box.lower + (box.upper - box.lower) * rng.random((count, 6))


@dataclasses.dataclass(frozen=True)
class Margins:
    """What a usable pose keeps away from, and why these defaults.

    crank_limit_deg [deg]: distance of every crank from its joint limits. 5 deg covers the
      3-5 deg overshoot measured on SP7's yaw axis (thesis section 3.3), taken as typical of
      its position loops.
    transmission [-]: |u_i . t_i| >= 0.2, i.e. every rod at least 11.5 deg away from the
      dead-centre (Type I) line; the crank rate per unit platform speed along the rod,
      1 / (crank_length * transmission), stays within 5x its best value.
    sigma_min [-]: smallest singular value of the platform Jacobian with angular columns
      scaled by the platform radius, >= 0.2: the rod forces stay below 5x the scaled wrench
      |(F, M / r_p)| (about half the default geometry's home value, 0.39).
    condition [-]: its condition number <= 20 (about 4x the home value, 5.2): no direction
      of platform motion is more than 20x harder to produce than another.
    """

    crank_limit_deg: float = 5.0
    transmission: float = 0.2
    sigma_min: float = 0.2
    condition: float = 20.0


@dataclasses.dataclass(frozen=True)
class PoseMeasures:
    """The measures of N task poses. status (N, 6) int8 (kinematics.STATUS_TEXT); crank
    (N, 6) [rad] (NaN where out of reach); transmission (N, 6) [-]; sigma_min, condition
    (N,) [-]; crank_margin (N,) [rad] = min over legs of the distance to the crank limits
    (negative beyond them). Measures are NaN where a leg is out of reach."""

    status: np.ndarray
    crank: np.ndarray
    transmission: np.ndarray
    sigma_min: np.ndarray
    condition: np.ndarray
    crank_margin: np.ndarray

    @property
    def reachable(self) -> np.ndarray:
        """(N,) bool: every leg status 0."""
        return np.all(self.status == REACHABLE, axis=1)

    @property
    def transmission_min(self) -> np.ndarray:
        """(N,) the worst leg's transmission (NaN where out of reach)."""
        return self.transmission.min(axis=1)

    def usable(self, margins: Margins) -> np.ndarray:
        """(N,) bool: reachable and within every margin."""
        ok = self.reachable.copy()
        m = self.reachable
        ok[m] = ((self.crank_margin[m] >= math.radians(margins.crank_limit_deg))
                 & (self.transmission_min[m] >= margins.transmission)
                 & (self.sigma_min[m] >= margins.sigma_min)
                 & (self.condition[m] <= margins.condition))
        return ok


@njit(cache=True, parallel=True)
def _measure_kernel(legs, poses, status, crank, transmission, sigma, condition):
    """Fill the per-pose measures in place (the hexapod part of each pose, its yaw set to 0)."""
    for n in prange(poses.shape[0]):
        hexapod = np.zeros(6)
        for j in range(5):
            hexapod[j] = poses[n, j]
        hexapod_ik(legs, hexapod, crank[n], status[n])
        closed = True
        for i in range(6):
            if status[n, i] == OUT_OF_REACH:
                closed = False
        if not closed:
            transmission[n, :] = math.nan
            sigma[n] = math.nan
            condition[n] = math.nan
            continue
        tr, smin, cond = singularity_measures(legs, hexapod, crank[n])
        transmission[n, :] = tr
        sigma[n] = smin
        condition[n] = cond


def measure_poses(legs: LegVectors, poses: np.ndarray) -> PoseMeasures:
    """IK status, crank angles and singularity measures of task poses (N, 6) in one pass."""
    poses = np.ascontiguousarray(np.atleast_2d(np.asarray(poses, dtype=float)))
    if poses.ndim != 2 or poses.shape[1] != 6:
        raise ValueError(f"poses must be (N, 6), got {poses.shape}")
    n = poses.shape[0]
    status = np.empty((n, 6), dtype=np.int8)
    crank, transmission = np.empty((n, 6)), np.empty((n, 6))
    sigma, condition = np.empty(n), np.empty(n)
    _measure_kernel(legs, poses, status, crank, transmission, sigma, condition)
    margin = np.minimum(crank - legs.lower, legs.upper - crank).min(axis=1)
    return PoseMeasures(status, crank, transmission, sigma, condition, margin)


@dataclasses.dataclass(frozen=True)
class Extremes:
    """The worst values over a set of poses and where they occur (task poses, SI).

    crank_margin_deg, transmission, sigma_min: minima; condition: maximum; over the reachable
    poses (NaN when none is)."""

    crank_margin_deg: float
    transmission: float
    sigma_min: float
    condition: float
    worst_poses: dict[str, list[float]]


def extremes(poses: np.ndarray, m: PoseMeasures) -> Extremes:
    """The worst measures over the reachable poses among poses (N, 6)."""
    ok = m.reachable
    if not ok.any():
        nan = math.nan
        return Extremes(nan, nan, nan, nan, {})
    p = poses[ok]
    values = {"crank_margin_deg": np.degrees(m.crank_margin[ok]),
              "transmission": m.transmission_min[ok], "sigma_min": m.sigma_min[ok],
              "condition": -m.condition[ok]}
    worst = {k: int(np.argmin(v)) for k, v in values.items()}
    return Extremes(float(values["crank_margin_deg"].min()), float(values["transmission"].min()),
                    float(values["sigma_min"].min()), float(-values["condition"].min()),
                    {k: p[i].tolist() for k, i in worst.items()})


def margin_failures(ex: Extremes, margins: Margins) -> list[str]:
    """One line per margin that the extremes break (empty if all hold)."""
    out = []
    if not ex.crank_margin_deg >= margins.crank_limit_deg:
        out.append(f"crank-limit margin {ex.crank_margin_deg:.2f} deg < "
                   f"{margins.crank_limit_deg} deg at {ex.worst_poses.get('crank_margin_deg')}")
    if not ex.transmission >= margins.transmission:
        out.append(f"transmission {ex.transmission:.3f} < {margins.transmission} (Type I) at "
                   f"{ex.worst_poses.get('transmission')}")
    if not ex.sigma_min >= margins.sigma_min:
        out.append(f"sigma_min {ex.sigma_min:.3f} < {margins.sigma_min} (Type II) at "
                   f"{ex.worst_poses.get('sigma_min')}")
    if not ex.condition <= margins.condition:
        out.append(f"condition {ex.condition:.2f} > {margins.condition} (Type II) at "
                   f"{ex.worst_poses.get('condition')}")
    return out


@dataclasses.dataclass(frozen=True)
class BoxReport:
    """Result of check_box: how many poses, how many out of reach (status 1) or beyond a
    crank limit (status 2), the worst measures over the reachable ones, what failed; the
    sampled poses (N, 6) and their measures."""

    poses: int
    grid_points_per_axis: int
    random_points: int
    out_of_reach: int
    beyond_limit: int
    first_unreachable: list[float] | None
    extremes: Extremes
    failures: list[str]
    samples: np.ndarray = dataclasses.field(repr=False, default=None)
    measures: PoseMeasures = dataclasses.field(repr=False, default=None)

    @property
    def ok(self) -> bool:
        """Every pose reachable and within every margin."""
        return not self.failures


def _status_failures(poses: np.ndarray, m: PoseMeasures) -> tuple[int, int, list | None, list]:
    """(out-of-reach count, beyond-limit count, first such pose, failure lines)."""
    out_of_reach = int(np.any(m.status == OUT_OF_REACH, axis=1).sum())
    beyond = int((~m.reachable).sum()) - out_of_reach
    bad = np.flatnonzero(~m.reachable)
    first = poses[bad[0]].tolist() if bad.size else None
    lines = []
    if bad.size:
        lines.append(f"{bad.size} of {len(poses)} poses not reachable ({out_of_reach} out of "
                     f"reach of a rod, {beyond} beyond a crank limit), e.g. {first}")
    return out_of_reach, beyond, first, lines


def check_box(legs: LegVectors, box: Box, margins: Margins = Margins(),
              grid_points: int = 9, random_points: int = 20_000, seed: int = 0) -> BoxReport:
    """Sample the hexapod box densely and check every pose: a full grid of grid_points per
    axis (grid_points**5 poses, every corner included, spacing (upper - lower) /
    (grid_points - 1) per axis) plus the 32 corners again and random_points uniform poses
    (yaw included); every pose reachable and within the margins."""
    poses = box_samples(box, grid_points, random_points, seed)
    m = measure_poses(legs, poses)
    out_of_reach, beyond, first, lines = _status_failures(poses, m)
    ex = extremes(poses, m)
    return BoxReport(len(poses), grid_points, random_points, out_of_reach, beyond, first, ex,
                     lines + margin_failures(ex, margins), poses, m)


def box_samples(box: Box, grid_points: int, random_points: int, seed: int) -> np.ndarray:
    """The poses check_box visits (N, 6): grid, corners, random (yaw random in its range)."""
    return np.vstack([box_grid(box, grid_points), box_corners(box),
                      box_random(box, random_points, np.random.default_rng(seed))])


def step_bound(legs: LegVectors, start: np.ndarray, stop: np.ndarray) -> np.ndarray:
    """Largest displacement [m] of any ball-joint anchor between two hexapod poses (K, 6):
    |dp| + r_p (|d roll| + |d pitch|), since |R(roll, pitch) - R(roll', pitch')|_2 <=
    |d roll| + |d pitch| for R = Ry(pitch) Rx(roll)."""
    d = stop - start
    return np.linalg.norm(d[..., :3], axis=-1) + legs.platform_radius * (
        np.abs(d[..., 3]) + np.abs(d[..., 4]))


def branch_gap_bound(legs: LegVectors, transmission: float, reach: float) -> float:
    """Smallest distance [rad] between a crank's two IK branches when its transmission is
    >= transmission and the base point to anchor distance |d| <= reach [m]:
    2 acos(L / rho) >= 2 sqrt(1 - (L / rho)^2) = 4 a s tau / rho >= 2 s tau / |d|."""
    return 2.0 * legs.rod * transmission / reach


@dataclasses.dataclass(frozen=True)
class PathReport:
    """Result of check_straight_paths. max_jump_deg: the largest crank change between two
    consecutive samples; jump_bound_deg: what a continuous crank can change at most in one
    step (anchor step / (crank * min transmission)); branch_gap_deg: the least jump of a
    switch to the other IK branch. A jump above jump_bound is a branch switch."""

    paths: int
    steps: int
    extremes: Extremes
    max_jump_deg: float
    jump_bound_deg: float
    branch_gap_deg: float
    failures: list[str]

    @property
    def ok(self) -> bool:
        """Every sample reachable and within the margins, no crank jump."""
        return not self.failures


def path_endpoints(box: Box, pairs: int, rng: np.random.Generator) -> tuple[np.ndarray,
                                                                              np.ndarray]:
    """(start, stop) (K, 6): the 16 corner-to-opposite-corner diagonals of the hexapod box,
    then `pairs` random pose pairs; yaw 0 (the seat axis does not move a leg)."""
    corners = box_corners(box)
    diagonal = corners[: len(corners) // 2]
    opposite = box.lower + box.upper - diagonal
    opposite[:, 5] = 0.0
    a, b = box_random(box, pairs, rng), box_random(box, pairs, rng)
    a[:, 5] = b[:, 5] = 0.0
    return np.vstack([diagonal, a]), np.vstack([opposite, b])


def check_straight_paths(legs: LegVectors, box: Box, margins: Margins = Margins(),
                         pairs: int = 300, steps: int = 200, seed: int = 1) -> PathReport:
    """Sample the straight segments between pose pairs of the box (steps + 1 samples each):
    every sample reachable and within the margins, and the cranks continuous along each
    segment. The box is convex, so the segments stay in it and the margins add nothing to
    check_box beyond more samples; the continuity check is new: it catches a switch of IK
    branch (the crank folding through the rod), which would make the path impossible to
    track although every pose on it is reachable."""
    start, stop = path_endpoints(box, pairs, np.random.default_rng(seed))
    s = np.linspace(0.0, 1.0, steps + 1)
    poses = (start[:, None, :] + s[None, :, None] * (stop - start)[:, None, :]).reshape(-1, 6)
    m = measure_poses(legs, poses)
    _, _, _, lines = _status_failures(poses, m)
    ex = extremes(poses, m)
    lines += margin_failures(ex, margins)
    crank = m.crank.reshape(len(start), steps + 1, 6)
    jumps = np.abs(np.diff(crank, axis=1))
    max_jump = float(np.nanmax(jumps)) if np.isfinite(jumps).any() else math.nan
    step = float(step_bound(legs, start, stop).max()) / steps
    jump_bound = step / (legs.crank * margins.transmission)
    reach = float(np.linalg.norm(legs.base_points, axis=1).max()
                  + np.linalg.norm(np.maximum(np.abs(box.lower[:3]), np.abs(box.upper[:3])))
                  + legs.platform_radius)
    gap = branch_gap_bound(legs, margins.transmission, reach)
    if math.isfinite(max_jump) and max_jump > jump_bound:
        lines.append(f"crank jumps by {math.degrees(max_jump):.2f} deg between consecutive "
                     f"samples (a continuous crank moves <= {math.degrees(jump_bound):.2f} "
                     f"deg): IK branch switch")
    if not jump_bound < gap:
        lines.append(f"steps too coarse to tell a branch switch: {math.degrees(jump_bound):.2f}"
                     f" deg per step >= branch gap {math.degrees(gap):.2f} deg")
    return PathReport(len(start), steps, ex, math.degrees(max_jump), math.degrees(jump_bound),
                      math.degrees(gap), lines)


# --- the reachable envelope ---------------------------------------------------------------

PROJECTION_PAIRS = ((0, 1), (0, 2), (1, 2), (3, 4), (0, 4), (1, 3))
"""Axis pairs of the 2-D projections: x-y, x-z, y-z, roll-pitch, surge-pitch, sway-roll
(the last two are the pairs tilt coordination couples)."""

SCAN_LIMIT = np.array([0.6, 0.6, 0.6, math.radians(60.0), math.radians(60.0)])
"""How far from neutral the envelope search looks along each hexapod axis [m, rad]."""


@dataclasses.dataclass(frozen=True)
class AxisRange:
    """The range of one axis with the others at neutral [m or rad]: reachable (IK status 0)
    and usable (also within the margins), against the target (Table 2.1 entire envelope).
    An end equal to neutral +- SCAN_LIMIT means the search found no limit there."""

    axis: str
    reachable: tuple[float, float]
    usable: tuple[float, float]
    target: tuple[float, float]


def axis_coverage(r: AxisRange, neutral: float) -> tuple[float, float]:
    """(low side, high side) usable extent / target extent, measured from neutral (1 = the
    target reached; capped at 1; a target side on the other side of neutral counts 1 when the
    usable range covers it; 0 where neutral itself is not usable)."""
    out = []
    for k, sign in ((0, -1.0), (1, 1.0)):
        want = sign * (r.target[k] - neutral)
        got = sign * (r.usable[k] - neutral)
        if not math.isfinite(got):
            out.append(0.0)
        elif want <= 0.0:
            out.append(1.0 if sign * (r.usable[k] - r.target[k]) >= 0.0 else 0.0)
        else:
            out.append(float(min(max(got / want, 0.0), 1.0)))
    return out[0], out[1]


@dataclasses.dataclass(frozen=True)
class Projection:
    """A 2-D slice of the hexapod workspace through neutral: axes (i, j) of HEXAPOD_AXES,
    grid values u (n,) along i and v (m,) along j [m or rad]; reachable, usable (m, n) bool."""

    axes: tuple[int, int]
    u: np.ndarray
    v: np.ndarray
    reachable: np.ndarray
    usable: np.ndarray


@dataclasses.dataclass(frozen=True)
class Envelope:
    """The reachable envelope: neutral pose (6,), one AxisRange per hexapod axis, projections."""

    neutral: np.ndarray
    ranges: list[AxisRange]
    projections: list[Projection]


def _ray_ok(legs: LegVectors, poses: np.ndarray, margins: Margins | None) -> np.ndarray:
    m = measure_poses(legs, poses)
    return m.reachable if margins is None else m.usable(margins)


def axis_extremes(legs: LegVectors, neutral: np.ndarray, margins: Margins | None,
                  scan_step: float = 0.004, tolerance: float = 1e-5) -> np.ndarray:
    """(5, 2) the lowest and highest value of each hexapod axis, the others at neutral, such
    that every pose from neutral to it is reachable (margins None) or usable.

    Each of the 10 rays is scanned in steps of scan_step * SCAN_LIMIT / 0.6 (4 mm, 0.4 deg)
    up to SCAN_LIMIT, then the first failing step is bisected to tolerance (relative to
    SCAN_LIMIT / 0.6: 0.01 mm, 0.001 deg). A failure narrower than a scan step could be
    missed: the range is a bisection of the first failure the scan sees."""
    neutral = np.asarray(neutral, dtype=float).copy()
    neutral[5] = 0.0
    rays = [(axis, sign) for axis in range(5) for sign in (-1.0, 1.0)]
    direction = np.zeros((len(rays), 6))
    for r, (axis, sign) in enumerate(rays):
        direction[r, axis] = sign * SCAN_LIMIT[axis]
    t = np.linspace(0.0, 1.0, int(round(0.6 / scan_step)) + 1)
    ok = _ray_ok(legs, (neutral + t[None, :, None] * direction[:, None, :]).reshape(-1, 6),
                 margins).reshape(len(rays), len(t))
    good, bad = np.zeros(len(rays)), np.ones(len(rays))
    for r in range(len(rays)):
        fail = np.flatnonzero(~ok[r])
        if fail.size == 0:
            good[r] = bad[r] = 1.0
        elif fail[0] == 0:
            good[r] = bad[r] = math.nan  # neutral itself fails
        else:
            good[r], bad[r] = t[fail[0] - 1], t[fail[0]]
    live = np.isfinite(good) & (good < bad)
    while live.any() and np.max((bad - good)[live]) * 0.6 > tolerance:
        mid = 0.5 * (good + bad)
        mok = _ray_ok(legs, neutral + mid[:, None] * direction, margins)
        good = np.where(live & mok, mid, good)
        bad = np.where(live & ~mok, mid, bad)
    out = np.full((5, 2), math.nan)
    for r, (axis, sign) in enumerate(rays):
        out[axis, 0 if sign < 0 else 1] = neutral[axis] + good[r] * direction[r, axis]
    return out


def projection(legs: LegVectors, neutral: np.ndarray, axes: tuple[int, int],
               limits: np.ndarray, margins: Margins, points: int = 101) -> Projection:
    """The slice over axes (i, j) through neutral on a points x points grid within limits
    (2, 2) [[lo_i, hi_i], [lo_j, hi_j]]."""
    i, j = axes
    u = np.linspace(limits[0][0], limits[0][1], points)
    v = np.linspace(limits[1][0], limits[1][1], points)
    uu, vv = np.meshgrid(u, v)
    poses = np.tile(np.asarray(neutral, dtype=float), (uu.size, 1))
    poses[:, 5] = 0.0
    poses[:, i], poses[:, j] = uu.ravel(), vv.ravel()
    m = measure_poses(legs, poses)
    return Projection(axes, u, v, m.reachable.reshape(uu.shape),
                      m.usable(margins).reshape(uu.shape))


def reachable_envelope(legs: LegVectors, neutral: np.ndarray, target: Box,
                       margins: Margins = Margins(), pairs=PROJECTION_PAIRS,
                       points: int = 101) -> Envelope:
    """The range of each hexapod axis from neutral (reachable and usable) against target, and
    2-D projections over pairs, each spanning the target's range plus 25 % either side."""
    reach = axis_extremes(legs, neutral, None)
    usable = axis_extremes(legs, neutral, margins)
    ranges = [AxisRange(HEXAPOD_AXES[k], (float(reach[k, 0]), float(reach[k, 1])),
                        (float(usable[k, 0]), float(usable[k, 1])),
                        (float(target.lower[k]), float(target.upper[k]))) for k in range(5)]
    span = target.upper[:5] - target.lower[:5]
    lo, hi = target.lower[:5] - 0.25 * span, target.upper[:5] + 0.25 * span
    projections = [projection(legs, neutral, (i, j), np.array([[lo[i], hi[i]], [lo[j], hi[j]]]),
                              margins, points) for i, j in pairs]
    return Envelope(np.asarray(neutral, dtype=float), ranges, projections)
