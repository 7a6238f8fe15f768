"""A pipeline YAML (diagrams/sp7_full.yaml, diagrams/sp7_mca_only.yaml) -> its parts and its
Diagram. Builds, never simulates and never starts a viewer (the vehicle motion is read by
sp7_drake.cli.motion_input, the same way for every command)."""

from __future__ import annotations

import dataclasses
import pathlib

import numpy as np
from pydrake.systems.framework import Diagram

from sp7_drake.mca.loading import load_mca_params
from sp7_drake.mca.params import ClassicalMcaParams
from sp7_drake.mca.pipeline import MakeMcaPipeline
from sp7_drake.mechanism.geometry import Sp7Geometry
from sp7_drake.mechanism.loading import load_geometry
from sp7_drake.mechanism.plant import PlantOptions
from sp7_drake.drives.params import ActuatorParams, load_actuator_params
from sp7_drake.mpc.params import MpcParams, load_mpc_params
from sp7_drake.vive.params import ViveParams, load_vive_params
from sp7_drake.twin.config import FullPipelineConfig, commanded_params, load_pipeline


@dataclasses.dataclass(frozen=True)
class PipelineParts:
    """A pipeline description with every file it names loaded and validated."""

    config: FullPipelineConfig
    folder: pathlib.Path | None   # the YAML's folder (file fields are relative to it)
    mca: ClassicalMcaParams       # as prescribed: the box the run is judged against
    geometry: Sp7Geometry
    actuators: ActuatorParams
    sensors: ViveParams
    mpc: MpcParams = dataclasses.field(default_factory=MpcParams)

    def cueing(self, perception=None):
        """The sp7_drake.mca.pipeline.Cueing of config.cueing (None: classical), predicting
        with perception (default: the judge's built-in models)."""
        if self.config.cueing == "classical":
            return None
        from sp7_drake.mca.pipeline import Cueing
        from sp7_drake.perception.params import PerceptionParams

        perception = perception or PerceptionParams()
        return Cueing(self.config.cueing, self.mpc, perception,
                      self.geometry.seat_height_m + perception.head.height_above_seat_m)

    @property
    def commanded_mca(self) -> ClassicalMcaParams:
        """The MCA parameters the twin runs: the box shrunk by the tracking margin."""
        return commanded_params(self.mca, self.config.tracking_margin)

    @property
    def plant_options(self) -> PlantOptions:
        return self.config.plant


def _part(folder: pathlib.Path | None, name: str, loader, default):
    if not name or folder is None:
        return default()
    return loader(folder / name)


def load_pipeline_parts(path: str | pathlib.Path | None = None) -> PipelineParts:
    """The pipeline of path (None: the built-in defaults, i.e. diagrams/sp7_full.yaml)."""
    if path is None:
        return PipelineParts(FullPipelineConfig(), None, ClassicalMcaParams(), Sp7Geometry(),
                             ActuatorParams(), ViveParams())
    path = pathlib.Path(path)
    config = load_pipeline(path)
    folder = path.resolve().parent
    full = config.pipeline == "full"
    return PipelineParts(
        config, folder, _part(folder, config.mca_params, load_mca_params, ClassicalMcaParams),
        _part(folder, config.geometry if full else "", load_geometry, Sp7Geometry),
        _part(folder, config.actuators if full else "", load_actuator_params, ActuatorParams),
        _part(folder, config.sensors if full else "", load_vive_params, ViveParams),
        _part(folder, config.mpc_params, load_mpc_params, MpcParams))


def checked_drive_demand(parts: PipelineParts):
    """The drives' demand (sp7_drake.drives.feasibility) of the motion envelope the twin
    commands; ParameterError naming the MCA parameter file when the drives could not follow
    it."""
    from sp7_drake.config import ParameterError, Problem
    from sp7_drake.drives.feasibility import drive_demand, unreachable_box_poses

    unreachable = unreachable_box_poses(parts.commanded_mca, parts.geometry)
    if len(unreachable):
        geometry = (str(parts.folder / parts.config.geometry)
                    if parts.folder is not None and parts.config.geometry
                    else "<built-in geometry>")
        first = ", ".join(f"{v:.4g}" for v in unreachable[0])
        raise ParameterError(geometry, [Problem("<geometry>", (
            f"{len(unreachable)} poses of the MCA's workspace box are out of this mechanism's "
            f"reach, e.g. ({first}) [m, rad] (home at {parts.geometry.home_height_m:g} m): "
            "the box belongs to another geometry"))])
    demand = drive_demand(parts.commanded_mca, parts.geometry, parts.actuators,
                          parts.plant_options)
    problems = demand.problems()
    if problems:
        source = (str(parts.folder / parts.config.mca_params)
                  if parts.folder is not None and parts.config.mca_params
                  else "<built-in MCA parameters>")
        raise ParameterError(source, problems)
    return demand


def MakePipelineDiagram(parts: PipelineParts, vehicle_motion: np.ndarray,
                        meshcat=None) -> Diagram:
    """The Diagram the description asks for, fed by vehicle_motion (K, 6) at the MCA rate:
    the MCA alone, or the whole twin (with Meshcat drawing if a meshcat is given)."""
    if parts.config.pipeline == "mca":
        return MakeMcaPipeline(parts.mca, vehicle_motion, cueing=parts.cueing()).diagram
    from sp7_drake.twin.simulate import MakeTwinHarness

    return MakeTwinHarness(vehicle_motion, parts.commanded_mca, parts.geometry, parts.actuators,
                           parts.plant_options, 1.0 / parts.config.log_rate_hz, meshcat,
                           parts.sensors, parts.config.seed, parts.cueing()).diagram
