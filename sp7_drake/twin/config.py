"""The typed description of the full pipeline (diagrams/sp7_full.yaml).

File fields are paths relative to the YAML file's folder; an empty string means the built-in
defaults of that part.
"""

import dataclasses
import pathlib

from sp7_drake.config import Problem, load_typed

LOOP_MODELS = ("rods", "massless_rods")
MOTION_FORMATS = ("native", "xplane-sp7")


@dataclasses.dataclass
class SourceConfig:
    """The vehicle motion: a built-in scenario, or a file (which then wins)."""

    scenario: str = "tunnel_pitch"
    file: str = ""
    format: str = "native"
    max_gap_s: float = 0.1


@dataclasses.dataclass
class PlantConfig:
    """The multibody plant: discrete SAP time step [s] and how the rods are modelled."""

    time_step_s: float = 0.002
    loop_model: str = "massless_rods"


@dataclasses.dataclass
class FullPipelineConfig:
    """Source -> MCA -> IK -> drives -> plant -> sensors, and what to log."""

    source: SourceConfig = dataclasses.field(default_factory=SourceConfig)
    mca_params: str = "classical_mca.yaml"
    geometry: str = "sp7_geometry.yaml"
    actuators: str = "sp7_actuators.yaml"
    sensors: str = "sp7_sensors.yaml"
    plant: PlantConfig = dataclasses.field(default_factory=PlantConfig)
    seed: int = 0
    duration_s: float = 0.0       # simulated time [s]; 0 = the whole input
    tail_s: float = 0.0           # rest appended after the input [s] (watch the washout)
    log_rate_hz: float = 125.0    # rate of the logs [Hz]


def problems_of(c: FullPipelineConfig) -> list[Problem]:
    """Every reason why c cannot run."""
    problems = []
    if c.source.format not in MOTION_FORMATS:
        problems.append(Problem("source.format", f"must be one of {MOTION_FORMATS}"))
    if not c.source.file and not c.source.scenario:
        problems.append(Problem("source.scenario", "set a scenario or a file"))
    if c.plant.loop_model not in LOOP_MODELS:
        problems.append(Problem("plant.loop_model", f"must be one of {LOOP_MODELS}"))
    if not 1e-4 <= c.plant.time_step_s <= 0.01:
        problems.append(Problem("plant.time_step_s", "must lie in [0.0001, 0.01] s"))
    for name in ("duration_s", "tail_s"):
        if not getattr(c, name) >= 0.0:
            problems.append(Problem(name, "must be >= 0 s"))
    if not 1.0 <= c.log_rate_hz <= 1000.0:
        problems.append(Problem("log_rate_hz", "must lie in [1, 1000] Hz"))
    return problems


def load_pipeline(path: str | pathlib.Path) -> FullPipelineConfig:
    """The pipeline described by path (fields it leaves out keep the defaults)."""
    return load_typed(path, FullPipelineConfig, defaults=FullPipelineConfig(),
                      validate=problems_of)
