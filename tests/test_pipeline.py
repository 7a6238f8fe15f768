"""Pipeline descriptions: the MCA-only pipeline, the tracking margin, the box never left."""

import dataclasses
import pathlib

import pytest
from pydrake.systems.framework import Diagram

from conftest import sp7
from sp7_drake.config import ParameterError
from sp7_drake.mca.params import ClassicalMcaParams, WorkspaceBox
from sp7_drake.mca.summary import workspace_use
from sp7_drake.motion.readers import read_motion
from sp7_drake.motion.signal import resample
from sp7_drake.twin.config import TrackingMargin, commanded_params
from sp7_drake.twin.pipeline import MakePipelineDiagram, load_pipeline_parts
from sp7_drake.twin.simulate import simulate_twin
from sp7_drake.motion.signal import rest_motion

REPO = pathlib.Path(__file__).resolve().parents[1]


def _system_names(diagram) -> set[str]:
    """Names of every system in diagram, nested Diagrams included."""
    names = set()
    for system in diagram.GetSystems():
        names.add(system.get_name())
        if isinstance(system, Diagram):
            names |= _system_names(system)
    return names


def test_mca_only_pipeline_builds_the_mca_without_the_plant():
    parts = load_pipeline_parts(REPO / "diagrams" / "sp7_mca_only.yaml")
    assert parts.config.pipeline == "mca"
    names = _system_names(MakePipelineDiagram(parts, rest_motion(4)))
    assert "mca" in names and "vehicle_motion" in names
    assert not names & {"ik", "joint_drives", "plant", "vive_hmd"}
    full = _system_names(MakePipelineDiagram(load_pipeline_parts(
        REPO / "diagrams" / "sp7_full.yaml"), rest_motion(4)))
    assert {"mca", "ik", "joint_drives", "plant", "vive_hmd", "motion_compensation"} <= full


def test_simulating_the_mca_only_pipeline_writes_what_sp7_mca_writes(tmp_path):
    yaml = REPO / "diagrams" / "sp7_mca_only.yaml"
    a = sp7("simulate", str(yaml), "--scenario", "braking", "--out",
            str(tmp_path / "a"))
    assert a.returncode == 0, a.stderr
    b = sp7("mca", "--scenario", "braking", "--out", str(tmp_path / "b"))
    assert b.returncode == 0, b.stderr
    assert (tmp_path / "a" / "reference.csv").read_text() == \
        (tmp_path / "b" / "reference.csv").read_text()
    assert not (tmp_path / "a" / "platform.csv").exists()
    drawn = sp7("diagram", str(yaml), "--out", str(tmp_path / "mca.dot"))
    assert drawn.returncode == 0, drawn.stderr
    dot = (tmp_path / "mca.dot").read_text()
    assert "mca" in dot and "joint_drives" not in dot
    # The MCA-only pipeline draws its reference live (--meshcat) but has no plant to replay.
    refused = sp7("simulate", str(yaml), "--html", str(tmp_path / "r.html"),
                  "--out", str(tmp_path / "never"))
    assert refused.returncode == 2 and "full pipeline" in refused.stderr
    assert not (tmp_path / "never").exists() and not (tmp_path / "r.html").exists()


def test_tracking_margin_shrinks_every_side_of_the_box():
    params = ClassicalMcaParams()
    shrunk = commanded_params(params, TrackingMargin(position_mm=2.0, orientation_deg=0.5))
    for name in ("surge_mm", "sway_mm", "heave_mm"):
        lo, hi = getattr(params.workspace, name)
        assert getattr(shrunk.workspace, name) == [lo + 2.0, hi - 2.0]
    for name in ("roll_deg", "pitch_deg", "yaw_deg"):
        lo, hi = getattr(params.workspace, name)
        assert getattr(shrunk.workspace, name) == [lo + 0.5, hi - 0.5]
    assert dataclasses.replace(shrunk, workspace=params.workspace) == params


def test_a_margin_that_leaves_the_mca_no_room_is_refused():
    # Roll box ±2.4 deg with the default 2 deg tilt budget: a 0.5 deg margin leaves none.
    params = dataclasses.replace(ClassicalMcaParams(),
                                 workspace=WorkspaceBox(roll_deg=[-2.4, 2.4]))
    with pytest.raises(ParameterError, match="tracking margin.*tilt.roll.max_angle_deg"):
        commanded_params(params, TrackingMargin(orientation_deg=0.5))


def test_bad_margin_in_the_pipeline_is_refused_naming_the_field(tmp_path):
    path = tmp_path / "p.yaml"
    path.write_text("tracking_margin:\n  position_mm: -1.0\n")
    result = sp7("simulate", str(path), "--out", str(tmp_path / "never"))
    assert result.returncode == 2
    assert "p.yaml:2: field 'tracking_margin.position_mm'" in result.stderr


def test_true_pose_stays_in_the_box_where_the_reference_rides_its_boundary():
    # The aerobatic X-Plane flight drives heave to the boundary from t = 38.1 s.
    parts = load_pipeline_parts(REPO / "diagrams" / "sp7_full.yaml")
    motion = resample(read_motion(REPO / "examples" / "xplane_flight.csv",
                                  "xplane-sp7"), 125.0).values
    run = simulate_twin(motion, parts.commanded_mca, parts.geometry, parts.actuators,
                        parts.plant_options, duration_s=42.0, sensors=parts.sensors)
    commanded_use = workspace_use(parts.commanded_mca, run.platform_reference[:, 0:6])
    assert commanded_use[:, 2].max() > 99.9          # the reference is at the boundary ...
    true_use = workspace_use(parts.mca, run.platform_pose)
    assert true_use.max() <= 100.0                   # ... and the plant stays inside the box
