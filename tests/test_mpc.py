"""The model-predictive cueing: its prediction model is the judge's, its QP agrees with an
independent solver, and whatever the motion, the weights or the solver do, the reference
stays inside the box and the tilt below the perception thresholds."""

import dataclasses
import math
import pathlib

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import signal

from conftest import examples
from sp7_drake.config import ParameterError
from sp7_drake.mca.params import ClassicalMcaParams, box_bounds, neutral_pose
from sp7_drake.mca.pipeline import Cueing
from sp7_drake.mca.simulate import simulate_mca
from sp7_drake.mechanism.geometry import Sp7Geometry
from sp7_drake.mpc.controller import MpcController
from sp7_drake.mpc.model import group_models
from sp7_drake.mpc.params import MpcParams, PerceivedWeights, load_mpc_params
from sp7_drake.perception.models import canal, discrete, otolith, perceive
from sp7_drake.perception.params import PerceptionParams
from sp7_drake.units import REST_SPECIFIC_FORCE, STANDARD_GRAVITY

REPO = pathlib.Path(__file__).resolve().parents[1]
MCA = ClassicalMcaParams()
PERCEPTION = PerceptionParams()
HEAD = Sp7Geometry().seat_height_m + PERCEPTION.head.height_above_seat_m
DT = MCA.dt
LOWER, UPPER = box_bounds(MCA.workspace)
SHORT = dataclasses.replace(MpcParams(), horizon_blocks=[1, 1, 2, 4, 8, 16, 32, 64])
UNCAPPED = dataclasses.replace(SHORT, solver=dataclasses.replace(SHORT.solver, time_limit_s=1e3))
"""No wall-clock cap, for tests that compare solutions: on a busy machine a capped solve stops
early or falls back to the previous plan in one run and not in another."""


def test_shipped_yaml_equals_the_dataclass_defaults():
    assert load_mpc_params(REPO / "params" / "mpc.yaml") == MpcParams()


@pytest.mark.parametrize("model_name", ["young_oman", "telban_cardullo"])
def test_the_prediction_model_perceives_as_the_judge(model_name):
    """Each group's perceived channels equal the judge's filters run on the group's own
    specific force and angular velocity (same discrete matrices), to 1e-9."""
    params = dataclasses.replace(PERCEPTION, model=model_name)
    rng = np.random.default_rng(3)
    for model in group_models(params, DT, HEAD):
        k_count = 400
        u = rng.normal(size=(k_count, model.b.shape[1])) * 0.5
        x = np.zeros(len(model.states))
        perceived, force, rate = [], [], []
        for k in range(k_count):
            x, y = model.step(x, u[k])
            perceived.append(y)
            if "tilt" in model.states:
                sign = 1.0 if model.name == "longitudinal" else -1.0
                angle = x[model.index("tilt")] + x[model.index("onset")]
                force.append(u[k, 0] + sign * HEAD * (u[k, 1] + u[k, 2])
                             - sign * STANDARD_GRAVITY * angle)
                rate.append(x[model.index("tilt_rate")] + x[model.index("onset_rate")])
            elif model.name == "vertical":
                force.append(u[k, 0])
            else:
                rate.append(x[model.index("velocity")])
        perceived = np.array(perceived)
        signals = [("otolith", force), ("canal", rate)]
        column = 0
        for organ, values in signals:
            if not values:
                continue
            tf = otolith(params) if organ == "otolith" else canal(params)
            expected = signal.lfilter(*discrete(tf, DT), np.array(values))
            assert np.allclose(perceived[:, column], expected, atol=1e-9, rtol=0), model.name
            column += 1


def test_the_vehicle_prediction_is_the_judges_perception_of_the_future():
    """The references the QP tracks, given the vehicle's future (preview), are what the
    judge perceives of that future from the organs' present state."""
    controller = MpcController(SHORT, MCA, PERCEPTION, HEAD, preview=True)
    n = controller.n_samples
    rng = np.random.default_rng(5)
    motion = np.tile(np.r_[REST_SPECIFIC_FORCE, 0, 0, 0], (300 + n, 1))
    motion += rng.normal(size=motion.shape) * [1.0, 1.0, 1.0, 0.2, 0.2, 0.2]
    state = controller.initial_state()
    for k in range(300):
        state = controller.step(state, motion[k], motion[k:k + n])
    rest = np.r_[REST_SPECIFIC_FORCE, 0, 0, 0]
    predicted = controller.references(state, motion[300] - rest, motion[300:300 + n] - rest)
    judged = perceive(PERCEPTION, motion[:300 + n], DT)[300:]
    assert np.allclose(predicted, judged, atol=1e-9)


def test_the_qp_agrees_with_an_independent_solver():
    """DAQP's solution of sampled QPs against Drake's MathematicalProgram (Clarabel) on the
    same matrices: the same optimum."""
    from pydrake.solvers import ClarabelSolver, MathematicalProgram

    controller = MpcController(UNCAPPED, MCA, PERCEPTION, HEAD)
    rng = np.random.default_rng(11)
    state = controller.initial_state()
    checked = 0
    for k in range(240):
        motion = np.r_[REST_SPECIFIC_FORCE, 0, 0, 0] + rng.normal(size=6) * [2, 2, 1, .3, .3, .3]
        state = controller.step(state, motion)
        if k % 60 != 59:
            continue
        q, lower, upper = controller.last_problem
        x_daqp = controller.solver.solve()[0]
        program = MathematicalProgram()
        x = program.NewContinuousVariables(len(q))
        program.AddQuadraticCost(controller.hessian, q, x, is_convex=True)
        finite = (lower > -1e19) | (upper < 1e19)
        program.AddLinearConstraint(controller._a[finite], np.where(lower > -1e19, lower,
                                    -np.inf)[finite], np.where(upper < 1e19, upper,
                                                               np.inf)[finite], x)
        result = ClarabelSolver().Solve(program)
        assert result.is_success()
        x_ref = result.GetSolution(x)
        cost = 0.5 * x_daqp @ controller.hessian @ x_daqp + q @ x_daqp
        reference_cost = result.get_optimal_cost()
        # the same optimum (the late blocks barely change the cost: compare costs, and the
        # inputs applied now) and DAQP's point is feasible
        assert abs(cost - reference_cost) <= 1e-5 * max(1.0, abs(reference_cost))
        ax = controller._a @ x_daqp
        assert np.all(ax >= lower - 1e-6) and np.all(ax <= upper + 1e-6)
        first = [controller._offsets[g] + j for g in range(4)
                 for j in range(controller.models[g].b.shape[1])]
        assert np.allclose(x_daqp[first], x_ref[first], atol=2e-2)
        checked += 1
    assert checked == 4


def _safe(run) -> None:
    reference = run.platform_reference
    assert np.all(reference[:, 0:6] >= LOWER - 1e-9) and np.all(reference[:, 0:6] <= UPPER + 1e-9)
    rate = np.diff(np.vstack([np.zeros((1, 2)), run.tilt]), axis=0) / DT
    acceleration = np.diff(np.vstack([np.zeros((1, 2)), rate]), axis=0) / DT
    assert np.abs(rate).max() <= math.radians(3.0) + 1e-9
    assert np.abs(acceleration).max() <= math.radians(0.3) + 1e-9


motions = st.builds(
    lambda seed, size, rot: np.r_[REST_SPECIFIC_FORCE, 0, 0, 0] + np.repeat(
        np.random.default_rng(seed).normal(size=(12, 6)), 40, axis=0)
    * np.r_[[size] * 3, [rot] * 3],
    st.integers(0, 2**32 - 1), st.floats(0.1, 20.0), st.floats(0.0, 3.0))
weights = st.builds(PerceivedWeights, *[st.floats(0.0, 10.0)] * 6)


@settings(max_examples=examples(6), deadline=None)
@given(motion=motions, perceived=weights, kind=st.sampled_from(["mpc", "mpc-preview"]))
def test_the_reference_stays_in_the_box_and_below_the_tilt_thresholds(motion, perceived, kind):
    params = dataclasses.replace(SHORT, perceived=perceived,
                                 preview_horizon_blocks=SHORT.horizon_blocks)
    _safe(simulate_mca(MCA, motion, cueing=Cueing(kind, params, PERCEPTION, HEAD)))


class FailingController(MpcController):
    def accept(self, x) -> bool:
        return False


def test_a_solver_that_always_fails_still_gives_a_safe_reference(monkeypatch):
    import sp7_drake.mpc.system as system

    monkeypatch.setattr(system, "MpcController", FailingController)
    motion = np.r_[REST_SPECIFIC_FORCE, 0, 0, 0] + np.repeat(
        np.random.default_rng(2).normal(size=(10, 6)) * [15, 15, 8, 2, 2, 2], 50, axis=0)
    run = simulate_mca(MCA, motion, cueing=Cueing("mpc", SHORT, PERCEPTION, HEAD))
    assert run.mpc["fallbacks"] == run.mpc["solves"]
    _safe(run)


def test_one_iteration_per_sample_still_gives_a_safe_reference():
    params = dataclasses.replace(SHORT, solver=dataclasses.replace(SHORT.solver,
                                                                   max_iterations=1))
    motion = np.r_[REST_SPECIFIC_FORCE, 0, 0, 0] + np.repeat(
        np.random.default_rng(4).normal(size=(10, 6)) * [15, 15, 8, 2, 2, 2], 50, axis=0)
    run = simulate_mca(MCA, motion, cueing=Cueing("mpc", params, PERCEPTION, HEAD))
    assert run.mpc["fallbacks"] > 0
    _safe(run)


def test_at_rest_it_washes_out_to_neutral():
    """From a platform standing off neutral (long enough for the organs to have adapted)
    with the vehicle at rest, the MPC brings every axis back to neutral."""
    controller = MpcController(MpcParams(), MCA, PERCEPTION, HEAD)
    state = controller.initial_state()
    offsets = {0: ("position", 0.03), 1: ("tilt", math.radians(2.0)), 2: ("position", -0.015),
               3: ("position", 1.0)}
    for group, (name, value) in offsets.items():
        model = controller.models[group]
        state[controller.layout.groups[group].start + model.index(name)] = value
    start, _ = controller.reference(state)
    assert np.abs(start[0:6] - neutral_pose(MCA)).max() >= 0.03
    rest = np.r_[REST_SPECIFIC_FORCE, 0, 0, 0]
    yaw = []
    for k in range(int(40.0 / DT)):
        state = controller.step(state, rest)
        yaw.append(controller.reference(state)[0][5])
    final, tilt = controller.reference(state)
    assert np.allclose(final[0:5], neutral_pose(MCA)[0:5], atol=[1e-3] * 3
                       + [math.radians(0.2)] * 2)
    assert np.abs(tilt).max() < math.radians(0.2)
    # The seat's yaw comes back slowly and swings past neutral: returning, the canal adapts
    # to the return's rate, and stopping would be felt as a turn the other way (the model's
    # after-effect), which the cost weighs against the offset.
    assert abs(yaw[-1]) < 0.15 and min(yaw) > -0.5


def test_without_perceived_weights_it_holds_neutral():
    params = dataclasses.replace(SHORT, perceived=PerceivedWeights(0, 0, 0, 0, 0, 0))
    motion = np.r_[REST_SPECIFIC_FORCE, 0, 0, 0] + np.repeat(
        np.random.default_rng(8).normal(size=(6, 6)) * [5, 5, 3, 1, 1, 1], 60, axis=0)
    run = simulate_mca(MCA, motion, cueing=Cueing("mpc", params, PERCEPTION, HEAD))
    assert np.abs(run.platform_reference[:, 0:6] - neutral_pose(MCA)).max() < 1e-9
    assert np.abs(run.tilt).max() < 1e-9


@pytest.mark.parametrize("text, field", [
    ("horizon_blocks: []\n", "horizon_blocks"),
    ("horizon_blocks: [1, 0]\n", "horizon_blocks[1]"),
    ("perceived: {fx: -1.0}\n", "perceived.fx"),
    ("washout: {acceleration: 0.0}\n", "washout.acceleration"),
    ("prediction: oracle\n", "prediction"),
    ("solver: {max_iterations: 0}\n", "solver.max_iterations"),
    ("solver: {constraint_margin: 0.7}\n", "solver.constraint_margin"),
])
def test_bad_parameters_are_refused_naming_the_field(tmp_path, text, field):
    path = tmp_path / "mpc.yaml"
    path.write_text(text)
    with pytest.raises(ParameterError) as error:
        load_mpc_params(path)
    assert field in str(error.value) and "mpc.yaml" in str(error.value)


def test_sp7_mca_with_the_mpc_writes_its_solver_figures(tmp_path):
    import json

    from conftest import sp7

    out = tmp_path / "run"
    result = sp7("mca", "--scenario", "lane_change", "--cueing", "mpc", "--out", out)
    assert result.returncode == 0, result.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["cueing"] == "mpc"
    block = summary["mpc"]
    assert block["solves"] >= summary["samples"]
    assert_only_the_clock_made_it_fall_back(block)
    assert 0 < block["step_ms"]["p50"] <= block["step_ms"]["p99"]
    assert "mpc: step median" in result.stdout


def test_sp7_mca_refuses_bad_mpc_options_and_writes_nothing(tmp_path):
    from conftest import sp7

    bad = tmp_path / "mpc.yaml"
    bad.write_text("washout:\n  position: -1\n")
    out = tmp_path / "run"
    result = sp7("mca", "--scenario", "braking", "--cueing", "mpc", "--mpc-params", bad,
                 "--out", out)
    assert result.returncode == 2
    assert "mpc.yaml:2" in result.stderr and "washout.position" in result.stderr
    assert not out.exists()
    result = sp7("mca", "--scenario", "braking", "--mpc-params", bad, "--out", out)
    assert result.returncode == 2 and "--mpc-params needs --cueing" in result.stderr
    result = sp7("mca", "--scenario", "braking", "--cueing", "oracle", "--out", out)
    assert result.returncode == 2 and "--cueing" in result.stderr
    assert not out.exists()


def assert_only_the_clock_made_it_fall_back(block: dict) -> None:
    """Every fallback of an `mpc` block came from the solver's wall-clock cap (which a busy
    machine may hit), none from a failed or rejected solve."""
    assert block["fallbacks"] <= block["statuses"].get("time limit", 0), block


def test_the_twin_runs_the_mpc_chosen_in_the_pipeline_yaml_inside_the_box(tmp_path):
    import json

    from conftest import sp7

    pipeline = tmp_path / "twin.yaml"
    pipeline.write_text((REPO / "diagrams" / "sp7_full.yaml").read_text()
                        .replace("cueing: classical ", "cueing: mpc-preview ")
                        .replace("../params/", str(REPO / "params") + "/"))
    out = tmp_path / "run"
    result = sp7("simulate", pipeline, "--scenario", "lane_change", "--duration", "3",
                 "--out", out)
    assert result.returncode == 0, result.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["cueing"] == "mpc-preview"
    assert_only_the_clock_made_it_fall_back(summary["mpc"])
    assert summary["limits_respected"], summary["verdicts"]


def test_a_pipeline_with_an_unknown_cueing_is_refused_at_its_line(tmp_path):
    from conftest import sp7

    pipeline = tmp_path / "twin.yaml"
    pipeline.write_text("pipeline: mca\ncueing: oracle\n")
    out = tmp_path / "run"
    result = sp7("simulate", pipeline, "--scenario", "braking", "--out", out)
    assert result.returncode == 2
    assert "twin.yaml:2" in result.stderr and "cueing" in result.stderr
    assert not out.exists()


def test_the_live_cueing_steps_the_mpc_as_the_offline_run_does():
    from sp7_drake.live.cue import LiveMca

    motion = np.r_[REST_SPECIFIC_FORCE, 0, 0, 0] + np.repeat(
        np.random.default_rng(9).normal(size=(8, 6)) * [3, 3, 1, .5, .5, .5], 25, axis=0)
    cueing = Cueing("mpc", UNCAPPED, PERCEPTION, HEAD)
    offline = simulate_mca(MCA, motion, cueing=cueing)
    live = LiveMca(MCA, cueing)
    stepped = np.array([live.step(sample)[0] for sample in motion])
    assert np.allclose(stepped, offline.platform_reference, atol=1e-12)
    assert live.mpc.statistics.summary()["solves"] >= len(motion)
    with pytest.raises(ValueError, match="offline only"):
        LiveMca(MCA, Cueing("mpc-preview", SHORT, PERCEPTION, HEAD))


def test_the_omct_of_the_mpc_is_its_describing_function_beside_the_classical(tmp_path):
    from sp7_drake.perception.omct import TESTS, run_omct

    tests = tuple(t for t in TESTS if t.name in ("yaw", "surge"))
    cueing = Cueing("mpc", MpcParams(), PERCEPTION, HEAD)
    rows = run_omct(MCA, HEAD, tests=tests, cueing=cueing, frequencies=(1.0, 3.98))
    classical = run_omct(MCA, HEAD, tests=tests, frequencies=(1.0, 3.98))
    assert len(rows) == 4
    for mpc_row, classical_row in zip(rows, classical):
        assert mpc_row["linear"] is None
        assert mpc_row["predicted_gain"] == pytest.approx(classical_row["predicted_gain"])
        assert 0.05 < mpc_row["gain"] < 2.0
    yaw = next(r for r in rows if r["test"] == "yaw" and r["frequency_rad_s"] == 1.0)
    classical_yaw = next(r for r in classical if r["test"] == "yaw" and r["frequency_rad_s"] == 1.0)
    assert abs(yaw["gain"] - 1.0) < abs(classical_yaw["gain"] - 1.0)  # wz is cued better


def test_the_solver_statistics_keep_constant_memory_and_percentiles_to_two_percent():
    from sp7_drake.mpc.statistics import CountHistogram, DurationHistogram

    rng = np.random.default_rng(1)
    durations = rng.lognormal(mean=math.log(4e-4), sigma=0.6, size=50_000)
    histogram = DurationHistogram()
    size = histogram._counts.nbytes
    for d in durations:
        histogram.record(d)
    assert histogram._counts.nbytes == size and histogram.count == durations.size
    for q in (50, 90, 99):
        assert histogram.percentile(q) == pytest.approx(np.percentile(durations, q), rel=0.02)
    assert histogram.max == durations.max()
    counts = CountHistogram()
    values = rng.integers(0, 40, size=5000)
    for v in values:
        counts.record(v)
    assert counts.median == np.median(values) and counts.max == values.max()
    assert counts.mean == pytest.approx(values.mean())


@settings(max_examples=examples(3), deadline=None)
@given(seed=st.integers(0, 2**32 - 1), family=st.sampled_from(["steps", "chatter", "square_tilt"]))
def test_hostile_motions_leave_the_reference_in_the_box_and_the_tilt_below_threshold(seed, family):
    from sp7_drake.motion.stress import random_stress_motion

    motion = random_stress_motion(np.random.default_rng(seed), family, 4.0, MCA.sample_rate_hz)
    run = simulate_mca(MCA, motion, cueing=Cueing("mpc", SHORT, PERCEPTION, HEAD))
    _safe(run)
