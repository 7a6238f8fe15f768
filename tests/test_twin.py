"""The digital twin: pipeline description, a short closed-loop run, `sp7 simulate`."""

import dataclasses
import json
import math
import pathlib

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from conftest import sp7, system_program
from sp7_drake.config import ParameterError
from sp7_drake.mca.params import ClassicalMcaParams
from sp7_drake.mechanism.geometry import Sp7Geometry
from sp7_drake.mechanism.plant import PlantOptions
from sp7_drake.motion.scenarios import make_scenario
from sp7_drake.drives.params import ActuatorParams
from sp7_drake.drives.joint_drives import drive_arrays
from sp7_drake.twin.config import FullPipelineConfig, load_pipeline
from sp7_drake.twin.pipeline import load_pipeline_parts
from sp7_drake.twin.poses import tracking_errors
from sp7_drake.mca.pipeline import motion_source
from sp7_drake.twin.builder import MakeSp7Twin
from sp7_drake.twin.simulate import LOGGED_PORTS, initial_state, simulate_twin

REPO = pathlib.Path(__file__).resolve().parents[1]


def test_shipped_pipeline_equals_the_defaults():
    shipped = load_pipeline_parts(REPO / "diagrams" / "sp7_full.yaml")
    files = {"mca_params": "../params/classical_mca.yaml",
             "geometry": "../params/sp7_geometry.yaml",
             "actuators": "../params/sp7_actuators.yaml", "sensors": "../params/sp7_sensors.yaml"}
    assert shipped.config == dataclasses.replace(FullPipelineConfig(), **files)
    built_in = load_pipeline_parts(None)
    assert (shipped.mca, shipped.geometry, shipped.actuators, shipped.sensors) == \
        (built_in.mca, built_in.geometry, built_in.actuators, built_in.sensors)


@pytest.mark.parametrize("text, where", [
    ("plant:\n  loop_model: springs\n", "p.yaml:2: field 'plant.loop_model'"),
    ("plant:\n  loop_model: rods\n  time_step_s: 0.5\n", "p.yaml:3: field 'plant.time_step_s'")])
def test_bad_pipeline_is_refused_naming_the_field(tmp_path, text, where):
    path = tmp_path / "p.yaml"
    path.write_text(text)
    with pytest.raises(ParameterError, match=where):
        load_pipeline(path)


@pytest.mark.parametrize("loop_model", ["massless_rods", "rods"])
def test_short_run_tracks_the_reference_within_limits(loop_model):
    motion = make_scenario("lane_change", 125.0).values
    run = simulate_twin(motion, ClassicalMcaParams(), Sp7Geometry(), ActuatorParams(),
                        PlantOptions(time_step_s=2e-3, loop_model=loop_model), duration_s=5.0)
    position, angle = tracking_errors(run.platform_reference[:, 0:6], run.platform_pose)
    assert np.sqrt(np.mean(position ** 2)) <= 5e-3 and np.sqrt(np.mean(angle ** 2)) <= \
        math.radians(0.3)
    assert np.abs(run.platform_reference[:, 1]).max() > 0.01  # the platform really moved
    limits = drive_arrays(ActuatorParams())
    assert np.all(np.abs(run.actuation).max(axis=0) <= limits.torque_limit)
    assert np.all(np.abs(run.joint_state[:, 7:]).max(axis=0) <= limits.speed_limit)
    assert not np.any(run.reachability)
    assert run.hmd_tracking[-1] == 1.0 and np.all(np.isfinite(run.view_error))


def test_a_run_repeats_exactly_from_its_seed():
    motion = make_scenario("braking", 125.0).values
    args = (motion, ClassicalMcaParams(), Sp7Geometry(), ActuatorParams(),
            PlantOptions(time_step_s=2e-3, loop_model="massless_rods"))
    first = simulate_twin(*args, duration_s=2.0, seed=7)
    again = simulate_twin(*args, duration_s=2.0, seed=7)
    other = simulate_twin(*args, duration_s=2.0, seed=8)
    np.testing.assert_array_equal(first.hmd_pose, again.hmd_pose)
    np.testing.assert_array_equal(first.view_error, again.view_error)
    assert not np.array_equal(first.hmd_pose, other.hmd_pose)


def _logged_twin(sample_after_step: bool, loop_model: str, time_step_s: float) -> dict:
    """2 s of braking through MakeSp7Twin, every logged port at 125 Hz."""
    parts = load_pipeline_parts()
    twin = MakeSp7Twin(parts.commanded_mca, parts.geometry, parts.actuators,
                       PlantOptions(time_step_s, loop_model), parts.sensors,
                       sample_after_step=sample_after_step)
    builder = DiagramBuilder()
    source = builder.AddSystem(motion_source(make_scenario("braking", 125.0).values, 1 / 125))
    system = builder.AddSystem(twin.diagram)
    builder.Connect(source.get_output_port(), system.GetInputPort("vehicle_motion"))
    loggers = {port: LogVectorOutput(system.GetOutputPort(port), builder, 1 / 125)
               for port in set(LOGGED_PORTS.values())}
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    initial_state(twin, parts.actuators, context)
    Simulator(diagram, context).AdvanceTo(2.0)
    return {port: logger.FindLog(context).data() for port, logger in loggers.items()}


@pytest.mark.parametrize("loop_model, time_step_s",
                         [("massless_rods", 2e-3), ("rods", 2e-3), ("massless_rods", 1e-3)])
def test_sampling_half_a_step_after_the_plant_equals_sampled_plant_ports(loop_model,
                                                                         time_step_s):
    live = _logged_twin(True, loop_model, time_step_s)
    sampled = _logged_twin(False, loop_model, time_step_s)
    assert np.ptp(live["plant_state"], axis=1).max() > 1e-3  # the platform moved
    for port in live:
        np.testing.assert_array_equal(live[port], sampled[port], err_msg=port)


def test_simulate_command_writes_every_output(tmp_path):
    out = tmp_path / "sim"
    result = sp7("simulate", "--scenario", "braking", "--duration", "3", "--out", str(out))
    assert result.returncode == 0, result.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["duration_s"] == pytest.approx(3.0)
    assert summary["tracking_error"]["position_rms_mm"] <= 5.0
    assert summary["limits_respected"] is True
    platform = np.loadtxt(out / "platform.csv", delimiter=",", skiprows=1)
    reference = np.loadtxt(out / "reference.csv", delimiter=",", skiprows=1)
    assert platform.shape[1] == 7 and reference.shape[1] == 15
    assert platform.shape[0] == reference.shape[0] == summary["samples"]
    assert (out / "joints.csv").read_text().splitlines()[0].startswith("t,crank_0_target")
    view = summary["view_error"]
    assert view["fk"]["position_rms_mm"] < view["tracker"]["position_rms_mm"] < 50.0
    assert (out / "sensors.csv").read_text().splitlines()[0].startswith("t,tracker_x")
    for name in ("tracking.png", "joints.png", "sensors.png"):
        assert (out / name).read_bytes()[:4] == b"\x89PNG"
    bad = sp7("simulate", "--scenario", "braking", "--duration", "99", "--out",
              str(tmp_path / "never"))
    assert bad.returncode == 2 and "--duration" in bad.stderr
    assert not (tmp_path / "never").exists()


def _draw_diagram(path: pathlib.Path) -> str:
    result = sp7("diagram", "--out", str(path))
    assert result.returncode == 0, result.stderr
    text = path.read_text()
    for stage in ("mca", "ik", "joint_drives", "vive_tracker", "vive_hmd",
                  "motion_compensation"):
        assert stage in text, (path.name, stage)
    return text


def test_diagram_command_writes_graphviz_source_of_every_stage(tmp_path):
    assert _draw_diagram(tmp_path / "twin.dot").lstrip().startswith("digraph")


def test_diagram_command_renders_svg_with_graphviz(tmp_path):
    system_program("dot", package="graphviz")
    assert _draw_diagram(tmp_path / "twin.svg").lstrip().startswith(("<?xml", "<svg"))


def test_progress_is_reported_once_per_simulated_second_up_to_the_end():
    calls = []
    motion = make_scenario("braking", 125.0).values
    simulate_twin(motion, ClassicalMcaParams(), Sp7Geometry(), ActuatorParams(),
                  PlantOptions(time_step_s=2e-3, loop_model="massless_rods"), duration_s=2.5,
                  progress=lambda t, d: calls.append((t, d)))
    assert calls == [(1.0, 2.5), (2.0, 2.5), (2.5, 2.5)]


def test_progress_bar_draws_only_on_a_terminal():
    import io

    from sp7_drake.cli.simulate import progress_bar

    class Terminal(io.StringIO):
        def isatty(self):
            return True

    assert progress_bar(io.StringIO()) is None
    screen = Terminal()
    show = progress_bar(screen)
    show(16.0, 32.0)
    show(32.0, 32.0)
    assert "[###############...............]    16.0 / 32.0 s" in screen.getvalue()
    assert screen.getvalue().endswith("32.0 / 32.0 s\n")


def test_limits_respected_turns_false_with_weakened_drives():
    """Drives of a tenth of their torque cannot follow a braking cue: the verdicts say so,
    each from what it judges."""
    from sp7_drake.twin.report import twin_summary

    motion = make_scenario("braking", 125.0).values
    strong = ActuatorParams()
    weak = dataclasses.replace(strong, crank=dataclasses.replace(
        strong.crank, torque_limit_nm=strong.crank.torque_limit_nm / 10))
    plant = PlantOptions(time_step_s=2e-3, loop_model="massless_rods")
    verdicts = {}
    for name, drives in (("strong", strong), ("weak", weak)):
        run = simulate_twin(motion, ClassicalMcaParams(), Sp7Geometry(), drives, plant,
                            duration_s=4.0)
        summary = twin_summary(ClassicalMcaParams(), drives, run)
        verdicts[name] = summary["verdicts"]
        assert summary["limits_respected"] == all(summary["verdicts"].values())
    assert all(verdicts["strong"].values())
    assert not verdicts["weak"]["drive_torques_below_limits"]
    assert verdicts["weak"]["tilt_within_thresholds"]  # the reference did not change
