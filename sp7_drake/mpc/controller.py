"""The MPC's step, outside any Diagram: from the present state and the vehicle's sample (and,
for preview, its future) to the next platform reference, solving the QP of qp.py on one
persistent DAQP workspace (a dual active-set solver for small dense QPs:
warm-started from the previous active set it needs a few iterations per sample;
benchmarks/bench_mpc.py measures it against OSQP on the same problems).

The controller's state is one flat vector (layout: MpcLayout) that the LeafSystem keeps in
its Context: the groups' model states, the vehicle's organ states (the judge's filters fed
with the vehicle's motion), and the plan (the last solution as per-sample inputs). When the
solver finds no solution within its iteration and time caps (or the QP is infeasible), the plan shifted by one sample is used
(it ends at rest inside the box). Whatever the QP gives, the input applied is projected
onto the exact tilt limits, and the motion envelope after the MPC (as after the classical
MCA) keeps the reference inside the box and the drives' limits.
"""

from __future__ import annotations

import dataclasses
import math
import time

import daqp
import numpy as np
from scipy import signal

from sp7_drake.mca.params import ClassicalMcaParams, box_bounds, envelope_si, neutral_pose
from sp7_drake.mpc.model import CHANNEL_INDEX, group_models, organ_prediction, predict
from sp7_drake.mpc.params import MpcParams
from sp7_drake.mpc.statistics import MpcStatistics
from sp7_drake.mpc.qp import (AxisLimits, GroupFactors, TiltLimits, group_qp, input_scales,
                              row_scales, stacked)
from sp7_drake.perception.metrics import thresholds_si
from sp7_drake.perception.models import canal, discrete, otolith
from sp7_drake.perception.params import PerceptionParams
from sp7_drake.units import REST_SPECIFIC_FORCE

DAQP_EXIT = {1: "solved", 2: "solved (soft constraints)", -1: "infeasible",
             -2: "cycling", -3: "unbounded", -4: "iteration limit", -5: "non-convex",
             -6: "initial point infeasible", -7: "time limit"}
EQUALITY = 5
"""DAQP's sense of an equality row (active and immutable)."""
ORGANS = ("otolith",) * 3 + ("canal",) * 3


def group_factors(mpc: MpcParams, model) -> GroupFactors:
    """The per-axis factors (mpc.axes) of a group's axes."""
    main = model.translation_axis if model.translation_axis is not None else model.rotation_axis
    axis = mpc.axes.of(main)
    if model.translation_axis is None or model.rotation_axis is None:
        return GroupFactors(axis.washout, axis.effort)
    rotation = mpc.axes.of(model.rotation_axis)
    return GroupFactors(axis.washout, axis.effort, rotation.washout, rotation.effort)


@dataclasses.dataclass(frozen=True)
class MpcLayout:
    """Slices of the controller's state vector."""

    groups: tuple[slice, ...]
    vehicle_organs: slice
    plan: slice
    size: int


class MpcController:
    """Built once per parameter set; step() is the per-sample update (pure in its state
    vector, except for the solver's warm start and the statistics)."""

    def __init__(self, mpc: MpcParams, mca: ClassicalMcaParams, perception: PerceptionParams,
                 head_above_platform_m: float, preview: bool = False):
        self.mpc, self.mca, self.perception = mpc, mca, perception
        self.preview = preview
        self.dt = 1.0 / mca.sample_rate_hz
        self.blocks = mpc.blocks(preview)
        self.n_samples = int(sum(self.blocks))
        self.neutral = np.array(neutral_pose(mca))
        lower, upper = box_bounds(mca.workspace)
        speed, acceleration = envelope_si(mca.envelope)
        rel_lower, rel_upper = lower - self.neutral, upper - self.neutral

        def axis(j):
            return AxisLimits(rel_lower[j], rel_upper[j], speed[j], acceleration[j])

        tilts = {}
        for name, tilt_axis in (("lateral", mca.tilt.roll),
                                ("longitudinal", mca.tilt.pitch)):
            tilts[name] = TiltLimits(math.radians(tilt_axis.max_angle_deg),
                                     math.radians(tilt_axis.rate_limit_deg_s),
                                     math.radians(tilt_axis.acceleration_limit_deg_s2))
        self.tilt_limits = tilts
        self.models = group_models(perception, self.dt, head_above_platform_m)
        thresholds = thresholds_si(perception.thresholds)
        parts = []
        for model in self.models:
            prediction = predict(model, self.blocks)
            if model.name in tilts:
                limits = (axis(model.translation_axis), axis(model.rotation_axis),
                          tilts[model.name])
            else:
                limits = (axis(model.translation_axis if model.translation_axis is not None
                               else model.rotation_axis), None, None)
            parts.append(group_qp(model, prediction, self.blocks, *limits, mpc.perceived,
                                  mpc.washout, thresholds, mpc.solver.constraint_margin,
                                  group_factors(mpc, model)))
        self.parts = parts
        self._widths = [g.p.shape[0] for g in parts]
        self._offsets = np.cumsum([0] + self._widths)
        self._row_offsets = np.cumsum([0] + [len(g.lower) for g in parts])
        # OSQP converges in far fewer iterations on a well-scaled problem: every variable in
        # units of its acceleration limit, every constraint row in units of its bound.
        self._scale = np.concatenate([input_scales(g) for g in parts])
        self._row_scale = np.concatenate([row_scales(g) for g in parts])
        p, a = stacked(parts, self._scale, self._row_scale)
        self._lower0 = np.concatenate([g.lower for g in parts]) / self._row_scale
        self._upper0 = np.concatenate([g.upper for g in parts]) / self._row_scale
        self._a = a.toarray()
        hessian = (p + p.T).toarray()
        hessian[np.diag_indices_from(hessian)] *= 0.5
        self.hessian = hessian
        sense = np.zeros(len(self._lower0), dtype=np.int32)
        sense[self._lower0 == self._upper0] = EQUALITY
        self.solver = daqp.Model()
        self.solver.setup(hessian, np.zeros(hessian.shape[0]), self._a, self._upper0.copy(),
                          self._lower0.copy(), sense)
        settings = self.solver.settings
        settings["iter_limit"] = mpc.solver.max_iterations
        settings["time_limit"] = mpc.solver.time_limit_s
        self.solver.settings = settings
        self._organs = [organ_prediction(perception, organ, self.dt, self.n_samples)
                        for organ in ("otolith", "canal")]
        # The vehicle's forced response over the horizon: the judge's own filter (b, a) run
        # on the predicted or previewed inputs from rest (its free response is added apart).
        self._filters = [discrete(otolith(perception), self.dt), discrete(canal(perception), self.dt)]
        steps = np.arange(self.n_samples) * self.dt
        decay = np.exp(-steps / mpc.decay_time_s)
        self._hold_gain = [signal.lfilter(b, a, np.ones(self.n_samples)) for b, a in self._filters]
        self._decay_gain = [signal.lfilter(b, a, decay) for b, a in self._filters]
        self._block_of = np.repeat(np.arange(len(self.blocks)), self.blocks)
        self.layout = self._layout()
        self.statistics = MpcStatistics()

    def _layout(self) -> MpcLayout:
        sizes = [len(m.states) for m in self.models]
        starts = np.cumsum([0] + sizes)
        groups = tuple(slice(starts[i], starts[i + 1]) for i in range(len(sizes)))
        organ_size = sum(self._organs[0 if o == "otolith" else 1][0].shape[0] for o in ORGANS)
        vehicle = slice(starts[-1], starts[-1] + organ_size)
        plan_size = self.n_samples * sum(m.b.shape[1] for m in self.models)
        plan = slice(vehicle.stop, vehicle.stop + plan_size)
        return MpcLayout(groups, vehicle, plan, plan.stop)

    def initial_state(self) -> np.ndarray:
        """At rest at neutral, every filter at rest, an empty plan (rest)."""
        return np.zeros(self.layout.size)

    # -- the vehicle's predicted perceived signals ------------------------------------------

    def _vehicle_organs(self, state: np.ndarray) -> list[np.ndarray]:
        z = state[self.layout.vehicle_organs]
        out, start = [], 0
        for organ in ORGANS:
            n = self._organs[0 if organ == "otolith" else 1][0].shape[0]
            out.append(z[start:start + n])
            start += n
        return out

    def references(self, state: np.ndarray, departure: np.ndarray,
                   future: np.ndarray | None) -> np.ndarray:
        """(N, 6) the vehicle's perceived signals over the horizon (sample 1 = the present
        sample) from the organs' state before it; departure (6): the present sample's
        specific force and angular velocity minus rest; future (N, 6) or None: the
        departures of the samples from the present one on (preview)."""
        z = self._vehicle_organs(state)
        r = np.empty((self.n_samples, 6))
        for c in range(6):
            organ = 0 if ORGANS[c] == "otolith" else 1
            free = self._organs[organ][4]
            if future is not None:
                forced = signal.lfilter(*self._filters[organ], future[:, c])
            elif self.mpc.prediction == "decay":
                forced = self._decay_gain[organ] * departure[c]
            else:
                forced = self._hold_gain[organ] * departure[c]
            r[:, c] = free @ z[c] + forced
        return r

    def _advance_vehicle(self, state: np.ndarray, departure: np.ndarray) -> None:
        start = self.layout.vehicle_organs.start
        for c, organ in enumerate(ORGANS):
            a, b = self._organs[0 if organ == "otolith" else 1][0:2]
            n = a.shape[0]
            z = state[start:start + n]
            state[start:start + n] = a @ z + b[:, 0] * departure[c]
            start += n

    # -- one sample --------------------------------------------------------------------------

    def platform_yaw(self, state: np.ndarray) -> float:
        yaw = self.models[3]
        return float(state[self.layout.groups[3]][yaw.index("position")])

    def step(self, state: np.ndarray, vehicle_motion: np.ndarray,
             future: np.ndarray | None = None) -> np.ndarray:
        """The next state from state and the vehicle's present sample (6: specific force
        [m/s^2] and angular velocity [rad/s] in V); future (N, 6) the samples from the
        present one on, for preview (None: predicted)."""
        started = time.perf_counter()
        state = np.array(state, dtype=float)
        rest = np.r_[REST_SPECIFIC_FORCE, 0.0, 0.0, 0.0]
        departure = np.asarray(vehicle_motion, dtype=float) - rest
        future_departure = None if future is None else np.asarray(future, float) - rest
        r = self.references(state, departure, future_departure)
        yaw = self.platform_yaw(state)
        c, s = math.cos(yaw), math.sin(yaw)
        # The platform's frame turns with the seat: its tilts and translations act on
        # Rz(yaw) of the vehicle's (x, y) signals.
        for i, j in ((0, 1), (3, 4)):
            ri, rj = r[:, i].copy(), r[:, j].copy()
            r[:, i], r[:, j] = c * ri - s * rj, s * ri + c * rj
        q = np.empty(self._offsets[-1])
        lower = self._lower0.copy()
        upper = self._upper0.copy()
        xs = []
        for g, (model, part) in enumerate(zip(self.models, self.parts)):
            x0 = state[self.layout.groups[g]]
            xs.append(x0)
            refs = r[:, [CHANNEL_INDEX[ch] for ch in model.channels]].reshape(-1)
            cols = slice(self._offsets[g], self._offsets[g + 1])
            q[cols] = 2.0 * (part.q_x @ x0 + part.q_r @ refs + part.q_s) * self._scale[cols]
            rows = slice(self._row_offsets[g], self._row_offsets[g + 1])
            shift = (part.a_x @ x0) / self._row_scale[rows]
            lower[rows] -= shift
            upper[rows] -= shift
        self.last_problem = (q, lower, upper)
        self.solver.update(f=q, bupper=upper, blower=lower)
        solve_started = time.perf_counter()
        x, _, exitflag, info = self.solver.solve()
        self.statistics.solve.record(time.perf_counter() - solve_started)
        plan = state[self.layout.plan].reshape(self.n_samples, -1)
        status = DAQP_EXIT.get(exitflag, f"exit {exitflag}")
        self.statistics.statuses[status] = self.statistics.statuses.get(status, 0) + 1
        self.statistics.iterations.record(int(info["iterations"]))
        if exitflag >= 1 and self.accept(x):
            solution = np.asarray(x) * self._scale
            columns = []
            for g, model in enumerate(self.models):
                m = model.b.shape[1]
                u_blocks = solution[self._offsets[g]:self._offsets[g + 1] - 1].reshape(-1, m)
                columns.append(u_blocks[self._block_of])
            plan = np.hstack(columns)
            ax = self._a @ x
            at_lower = (lower > -1e19) & (ax <= lower + 1e-6 + 1e-3 * np.abs(lower))
            at_upper = (upper < 1e19) & (ax >= upper - 1e-6 - 1e-3 * np.abs(upper))
            active = int(np.sum(at_lower | at_upper))
            self.statistics.active_constraints.record(active)
        else:
            self.statistics.fallbacks += 1   # the stored plan already starts at this sample
            self.statistics.active_constraints.record(0)
        applied = plan[0].copy()
        start = 0
        for g, model in enumerate(self.models):
            m = model.b.shape[1]
            u = applied[start:start + m]
            x0 = xs[g]
            if model.name in self.tilt_limits:
                u[1] = self._safe_tilt_acceleration(model, x0, u[1], self.tilt_limits[model.name])
                applied[start + 1] = u[1]
            state[self.layout.groups[g]] = model.a @ x0 + model.b @ u
            start += m
        plan[0] = applied
        # the stored plan starts at the next sample: the applied row is dropped
        state[self.layout.plan] = np.vstack([plan[1:], np.zeros((1, plan.shape[1]))]).reshape(-1)
        self._advance_vehicle(state, departure)
        self.statistics.step.record(time.perf_counter() - started)
        return state

    def accept(self, x) -> bool:
        """Whether a solution is used (a hook for fault injection in tests)."""
        return bool(np.all(np.isfinite(x)))

    def _safe_tilt_acceleration(self, model, x0, alpha, limits: TiltLimits) -> float:
        """alpha [rad/s^2] projected onto the tilt's exact acceleration limit and so that its
        rate stays within the rate limit."""
        alpha = min(max(alpha, -limits.acceleration), limits.acceleration)
        rate = x0[model.index("tilt_rate")]
        new_rate = min(max(rate + alpha * self.dt, -limits.rate), limits.rate)
        return (new_rate - rate) / self.dt

    # -- outputs -----------------------------------------------------------------------------

    def reference(self, state: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(platform reference (12): pose [m, rad] in W and its rates, tilt (2): roll,
        pitch [rad]) of the state."""
        out = np.zeros(12)
        out[0:6] = self.neutral
        tilt = np.zeros(2)
        for g, model in enumerate(self.models):
            x = state[self.layout.groups[g]]
            if model.translation_axis is not None:
                out[model.translation_axis] += x[model.index("position")]
                out[6 + model.translation_axis] = x[model.index("velocity")]
            if model.rotation_axis is not None:
                if "tilt" in model.states:
                    angle = x[model.index("tilt")] + x[model.index("onset")]
                    rate = x[model.index("tilt_rate")] + x[model.index("onset_rate")]
                    tilt[0 if model.rotation_axis == 3 else 1] = x[model.index("tilt")]
                else:
                    angle, rate = x[model.index("position")], x[model.index("velocity")]
                out[model.rotation_axis] += angle
                out[6 + model.rotation_axis] = rate
        return out, tilt

    def follow(self, state: np.ndarray, reference: np.ndarray) -> np.ndarray:
        """The state moved onto the platform reference (12) the motion envelope passed on
        (equal to the MPC's own unless the envelope had to limit it): positions and rates
        taken from it, a tilting group's difference given to its onset part."""
        state = np.array(state, dtype=float)
        relative = np.asarray(reference, float).copy()
        relative[0:6] -= self.neutral
        for g, model in enumerate(self.models):
            x = state[self.layout.groups[g]]
            if model.translation_axis is not None:
                x[model.index("position")] = relative[model.translation_axis]
                x[model.index("velocity")] = relative[6 + model.translation_axis]
            if model.rotation_axis is not None:
                j = model.rotation_axis
                if "tilt" in model.states:
                    x[model.index("onset")] = relative[j] - x[model.index("tilt")]
                    x[model.index("onset_rate")] = relative[6 + j] - x[model.index("tilt_rate")]
                else:
                    x[model.index("position")] = relative[j]
                    x[model.index("velocity")] = relative[6 + j]
            state[self.layout.groups[g]] = x
        return state
