"""The typed description of the full pipeline (diagrams/sp7_full.yaml).

File fields are paths relative to the YAML file's folder; an empty string means the built-in
defaults of that part.
"""

import dataclasses
import pathlib

from sp7_drake.config import Problem, load_typed
from sp7_drake.motion.signal import MAX_DURATION_S, MAX_TAIL_S
from sp7_drake.mca.params import ROTATION_AXES, TRANSLATION_AXES, ClassicalMcaParams
from sp7_drake.mca.validate import check
from sp7_drake.mechanism.plant import LOOP_MODELS, PlantOptions
from sp7_drake.mpc.params import CUEING
from sp7_drake.motion.readers import READERS
from sp7_drake.motion.scenarios import list_scenarios

SCENARIO_NAMES = tuple(s.name for s in list_scenarios())

PIPELINES = ("full", "mca")


@dataclasses.dataclass
class SourceConfig:
    """The vehicle motion: a built-in scenario, or a file (which then wins)."""

    scenario: str = "tunnel_pitch"
    file: str = ""                # a motion file, relative to the YAML's folder
    format: str = "native"        # its format (sp7_drake.motion.readers.READERS)
    max_gap_s: float = 0.0        # gap threshold [s]; 0 = 3 of the file's median steps


@dataclasses.dataclass
class TrackingMargin:
    """Room kept between the box the MCA commands and the prescribed box, for the plant's
    tracking error: the true pose stays inside the prescribed box when the MCA drives its
    reference to the (shrunk) boundary. The defaults cover the worst excursion measured
    over hostile motions (diagrams/sp7_full.yaml says how)."""

    position_mm: float = 6.0
    orientation_deg: float = 0.8


@dataclasses.dataclass
class FullPipelineConfig:
    """Source -> MCA -> IK -> drives -> plant -> sensors, and what to log.

    pipeline "mca" stops after the MCA (source -> MCA -> loggers); the mechanism, actuator,
    sensor, plant, margin and seed fields are then unused."""

    pipeline: str = "full"
    source: SourceConfig = dataclasses.field(default_factory=SourceConfig)
    cueing: str = "classical"     # classical | mpc | mpc-preview (sp7_drake.mpc)
    mpc_params: str = ""          # the MPC's parameters (params/mpc.yaml) for mpc, mpc-preview
    mca_params: str = ""          # parameter files, relative to the YAML's folder;
    geometry: str = ""            # "" = the built-in defaults (those of params/*.yaml)
    actuators: str = ""
    sensors: str = ""
    plant: PlantOptions = dataclasses.field(default_factory=PlantOptions)
    tracking_margin: TrackingMargin = dataclasses.field(default_factory=TrackingMargin)
    seed: int = 0
    duration_s: float = 0.0       # simulated time [s]; 0 = the whole input
    tail_s: float = 0.0           # rest appended after the input [s] (watch the washout)
    log_rate_hz: float = 125.0    # rate of the logs [Hz]


def problems_of(c: FullPipelineConfig) -> list[Problem]:
    """Every reason why c cannot run."""
    problems = []
    if c.pipeline not in PIPELINES:
        problems.append(Problem("pipeline", f"must be one of {PIPELINES}"))
    if c.cueing not in CUEING:
        problems.append(Problem("cueing", f"must be one of {CUEING}, got {c.cueing!r}"))
    if c.mpc_params and c.cueing == "classical":
        problems.append(Problem("mpc_params", "needs cueing: mpc or mpc-preview"))
    if not 0.0 <= c.tracking_margin.position_mm <= 10.0:
        problems.append(Problem("tracking_margin.position_mm", "must lie in [0, 10] mm"))
    if not 0.0 <= c.tracking_margin.orientation_deg <= 1.0:
        problems.append(Problem("tracking_margin.orientation_deg", "must lie in [0, 1] deg"))
    if c.source.format not in READERS:
        problems.append(Problem("source.format", f"must be one of {tuple(READERS)}"))
    if not c.source.max_gap_s >= 0.0:
        problems.append(Problem("source.max_gap_s", "must be >= 0 s (0: relative to the "
                                "file's median step)"))
    if not c.source.file and not c.source.scenario:
        problems.append(Problem("source.scenario", "set a scenario or a file"))
    elif not c.source.file and c.source.scenario not in SCENARIO_NAMES:
        problems.append(Problem("source.scenario", f"unknown scenario {c.source.scenario!r}; "
                                f"known: {', '.join(SCENARIO_NAMES)}"))
    if c.plant.loop_model not in LOOP_MODELS:
        problems.append(Problem("plant.loop_model", f"must be one of {LOOP_MODELS}"))
    if not 1e-4 <= c.plant.time_step_s <= 0.01:
        problems.append(Problem("plant.time_step_s", "must lie in [0.0001, 0.01] s"))
    for name, limit in (("duration_s", MAX_DURATION_S), ("tail_s", MAX_TAIL_S)):
        if not 0.0 <= getattr(c, name) <= limit:
            problems.append(Problem(name, f"must lie in [0, {limit:g}] s"))
    if not 1.0 <= c.log_rate_hz <= 1000.0:
        problems.append(Problem("log_rate_hz", "must lie in [1, 1000] Hz"))
    return problems


def load_pipeline(path: str | pathlib.Path) -> FullPipelineConfig:
    """The pipeline described by path (fields it leaves out keep the defaults)."""
    return load_typed(path, FullPipelineConfig, defaults=FullPipelineConfig(),
                      validate=problems_of)


def commanded_params(params: ClassicalMcaParams, margin: TrackingMargin) -> ClassicalMcaParams:
    """params with the workspace box shrunk by margin on every side: what the MCA inside the
    twin commands. Raises ParameterError if the shrunk box leaves the MCA no valid room."""
    box = params.workspace

    def shrink(interval, by):
        return [interval[0] + by, interval[1] - by]

    shrunk = dataclasses.replace(
        box, **{f"{a}_mm": shrink(getattr(box, f"{a}_mm"), margin.position_mm)
                for a in TRANSLATION_AXES},
        **{f"{a}_deg": shrink(getattr(box, f"{a}_deg"), margin.orientation_deg)
           for a in ROTATION_AXES})
    return check(dataclasses.replace(params, workspace=shrunk),
                 f"MCA parameters with the tracking margin ({margin.position_mm} mm, "
                 f"{margin.orientation_deg} deg)")
