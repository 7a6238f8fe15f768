"""Typed parameters of the model-predictive cueing (params/mpc.yaml carries the reasoning; the
field defaults are the same, a test keeps them equal).

What the MPC shares with the classical MCA comes from the classical parameter set, so the two
cue on the same machine: the sample rate, the neutral pose, the box, the motion envelope and
the tilt limits (tilt_coordination: the tilt angle budget, and its rate and acceleration
below the perception thresholds). The judge's vestibular models and thresholds come from
the perception parameters. Weights are dimensionless: each perceived error is divided by its
channel's perception threshold, each washout term by its limit (half the box, the envelope's
speed or acceleration).
"""


import dataclasses

CHANNEL_NAMES = ("fx", "fy", "fz", "wx", "wy", "wz")
CUEING = ("classical", "mpc", "mpc-preview")
"""The cueing algorithms of `--cueing` and the pipeline's `cueing:`."""
PREDICTIONS = ("hold", "decay")


@dataclasses.dataclass
class PerceivedWeights:
    """Weight of each perceived channel's error (normalised by its threshold)."""

    fx: float = 1.0
    fy: float = 1.0
    fz: float = 1.0
    wx: float = 1.0
    wy: float = 1.0
    wz: float = 1.0


@dataclasses.dataclass
class WashoutWeights:
    """Weights that bring the platform back to neutral: position / half the box, velocity /
    the envelope's speed, tilt / its budget, onset angle / half the box, acceleration / the
    envelope's acceleration (input effort); terminal: the state weights once more at the
    horizon's end, times this (a cost-to-go)."""

    position: float = 0.05
    velocity: float = 0.05
    tilt: float = 0.002
    onset: float = 0.05
    yaw: float = 5.0
    acceleration: float = 0.001
    terminal: float = 10.0


@dataclasses.dataclass
class AxisFactors:
    """One input axis's factors on the terms of its pose axes (1 = the weights above):
    washout scales its washout weights (translation: position, velocity and, for surge and
    sway, the tilt that sustains their specific force; roll and pitch: the onset rotation;
    yaw: the seat's yaw), effort its input-effort weights (surge and sway: the translation's
    and the tilt's accelerations). The tuning abstraction layer moves these
    (sp7_drake.mpc.tuning)."""

    washout: float = 1.0
    effort: float = 1.0


@dataclasses.dataclass
class AxisWeights:
    """AxisFactors per input axis of the MCA."""

    surge: AxisFactors = dataclasses.field(default_factory=AxisFactors)
    sway: AxisFactors = dataclasses.field(default_factory=AxisFactors)
    heave: AxisFactors = dataclasses.field(default_factory=AxisFactors)
    roll: AxisFactors = dataclasses.field(default_factory=AxisFactors)
    pitch: AxisFactors = dataclasses.field(default_factory=AxisFactors)
    yaw: AxisFactors = dataclasses.field(default_factory=AxisFactors)

    def of(self, pose_axis: int) -> AxisFactors:
        """The factors of pose axis pose_axis (0..5: x, y, z, roll, pitch, yaw)."""
        return getattr(self, AXIS_NAMES[pose_axis])


AXIS_NAMES = ("surge", "sway", "heave", "roll", "pitch", "yaw")
"""The input axes, in the order of the pose axes they move (x, y, z, roll, pitch, yaw)."""


@dataclasses.dataclass
class SolverSettings:
    """DAQP on one persistent workspace: at most max_iterations active-set iterations and
    time_limit_s [s] per sample (beyond either, the previous plan is used);
    constraint_margin: the fraction by which every hard limit is tightened inside the QP (the
    applied input is then projected onto the exact tilt limits, and the motion envelope
    after the MPC enforces the exact box and drive limits)."""

    max_iterations: int = 200
    time_limit_s: float = 0.004
    constraint_margin: float = 0.02


@dataclasses.dataclass
class MpcParams:
    """horizon_blocks: the horizon as blocks of MCA samples over which each input is held
    (move blocking: fine first, coarse later; their sum is the horizon); preview_horizon_blocks:
    the same for mpc-preview, which knows the vehicle's future and gains from seeing further;
    prediction: how the vehicle's motion is predicted over the horizon when its future is
    unknown ("hold": held at its present value; "decay": decaying from it toward rest with
    decay_time_s)."""

    horizon_blocks: list[int] = dataclasses.field(
        default_factory=lambda: [1, 1, 1, 1, 2, 2, 2, 2, 4, 4, 4, 4, 8, 8, 8, 8,
                                 16, 16, 16, 16, 32, 32, 32, 32])
    preview_horizon_blocks: list[int] = dataclasses.field(
        default_factory=lambda: [1, 1, 1, 1, 2, 2, 2, 2, 4, 4, 4, 4, 8, 8, 8, 8,
                                 16, 16, 16, 16, 32, 32, 32, 32, 64, 64, 64, 64, 128, 128])
    perceived: PerceivedWeights = dataclasses.field(default_factory=PerceivedWeights)
    washout: WashoutWeights = dataclasses.field(default_factory=WashoutWeights)
    axes: AxisWeights = dataclasses.field(default_factory=AxisWeights)
    prediction: str = "decay"
    decay_time_s: float = 1.0
    solver: SolverSettings = dataclasses.field(default_factory=SolverSettings)

    def blocks(self, preview: bool = False) -> list[int]:
        return list(self.preview_horizon_blocks if preview else self.horizon_blocks)


MAX_HORIZON_SAMPLES = 2000
"""Longest horizon [MCA samples] (16 s at 125 Hz): the condensed matrices grow with it."""


def problems_of(p: MpcParams) -> list:
    """Every reason why p cannot be used, as config.Problem with dotted field names."""
    from sp7_drake.config import Problem, is_finite_number

    problems = []
    for field in ("horizon_blocks", "preview_horizon_blocks"):
        blocks = getattr(p, field)
        if not blocks:
            problems.append(Problem(field, "needs at least one block"))
        for i, n in enumerate(blocks):
            if not (isinstance(n, int) and not isinstance(n, bool) and n >= 1):
                problems.append(Problem(f"{field}[{i}]", f"must be an integer >= 1, got {n!r}"))
        if all(isinstance(n, int) for n in blocks) and sum(blocks) > MAX_HORIZON_SAMPLES:
            problems.append(Problem(field, f"sum to {sum(blocks)} samples, more than "
                                    f"{MAX_HORIZON_SAMPLES}"))

    def non_negative(name, value):
        if not (is_finite_number(value) and value >= 0.0):
            problems.append(Problem(name, f"must be a finite number >= 0, got {value!r}"))

    for name in CHANNEL_NAMES:
        non_negative(f"perceived.{name}", getattr(p.perceived, name))
    for field in dataclasses.fields(WashoutWeights):
        non_negative(f"washout.{field.name}", getattr(p.washout, field.name))
    for name in AXIS_NAMES:
        factors = getattr(p.axes, name)
        non_negative(f"axes.{name}.washout", factors.washout)
        if not (is_finite_number(factors.effort) and factors.effort > 0.0):
            problems.append(Problem(f"axes.{name}.effort", "must be a finite number > 0 (it "
                                    f"keeps the QP strictly convex), got {factors.effort!r}"))
    if is_finite_number(p.washout.acceleration) and p.washout.acceleration <= 0.0:
        problems.append(Problem("washout.acceleration", "must be > 0 (it keeps the QP strictly "
                                "convex)"))
    if p.prediction not in PREDICTIONS:
        problems.append(Problem("prediction", f"must be one of {PREDICTIONS}, got "
                                f"{p.prediction!r}"))
    if not (is_finite_number(p.decay_time_s) and p.decay_time_s > 0.0):
        problems.append(Problem("decay_time_s", f"must be a finite number > 0, got "
                                f"{p.decay_time_s!r}"))
    s = p.solver
    if not (isinstance(s.max_iterations, int) and s.max_iterations >= 1):
        problems.append(Problem("solver.max_iterations", f"must be an integer >= 1, got "
                                f"{s.max_iterations!r}"))
    if not (is_finite_number(s.time_limit_s) and s.time_limit_s > 0.0):
        problems.append(Problem("solver.time_limit_s", f"must be a finite number > 0, got "
                                f"{s.time_limit_s!r}"))
    if not (is_finite_number(s.constraint_margin) and 0.0 <= s.constraint_margin < 0.5):
        problems.append(Problem("solver.constraint_margin", f"must lie in [0, 0.5), got "
                                f"{s.constraint_margin!r}"))
    return problems


def load_mpc_params(path) -> MpcParams:
    """params/mpc.yaml-style file -> MpcParams (missing fields: defaults)."""
    from sp7_drake.config import load_typed

    return load_typed(path, MpcParams, defaults=MpcParams(), validate=problems_of)
