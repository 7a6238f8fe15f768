"""Typed parameters of the classical motion cueing algorithm (MCA).

One dataclass tree holds every parameter of thesis eqs. 2.10-2.12 (scaling K, limits S,
filters F) plus the sigmoid velocity saturation (eqs. 2.16-2.20), the tilt perception
limits, the sample rate, the neutral pose and the prescribed workspace box.

Units are SI unless a field name ends in ``_deg``, ``_deg_s``, ``_deg_s2`` or ``_mm``.
The field defaults are the shipped defaults of ``params/classical_mca.yaml`` (a test keeps
the two equal); the YAML file carries the source of each value.

Axis names: the six vehicle inputs are surge (ax), sway (ay), heave (az) [m/s^2] and
roll (wx), pitch (wy), yaw (wz) [rad/s], all in the vehicle body frame V (x forward, y left,
z up).
"""


import dataclasses
import math

import numpy as np

SCALING_MODES = ("linear", "knee")
TRANSLATION_AXES = ("surge", "sway", "heave")
ROTATION_AXES = ("roll", "pitch", "yaw")
TILT_AXES = ("roll", "pitch")
INPUT_AXES = TRANSLATION_AXES + ROTATION_AXES
POSE_AXES = TRANSLATION_AXES + ROTATION_AXES   # a platform pose: x, y, z, roll, pitch, yaw


@dataclasses.dataclass
class AxisScaling:
    """Input scaling and limiting of one vehicle input axis (eqs. 1.5, 1.6, 2.13-2.15).

    The raw input u is first clamped to [hard_min, hard_max] (eqs. 2.13-2.15), then scaled:
    ``linear`` (eq. 1.5): y = gain * clamp(u, knee_min, knee_max);
    ``knee`` (eq. 1.6):   y = gain * u inside [knee_min, knee_max] and slope
    gain * (1 - knee_factor) beyond it.
    Units are the input's: m/s^2 for surge/sway/heave, rad/s for roll/pitch/yaw.
    """

    mode: str = "knee"
    gain: float = 1.0
    knee_min: float = -1.0
    knee_max: float = 1.0
    knee_factor: float = 0.7
    hard_min: float = -10.0
    hard_max: float = 10.0

    @property
    def slope_beyond_knee(self) -> float:
        """The slope beyond [knee_min, knee_max] as a share of gain (dimensionless): 0 for
        ``linear`` (the input is clamped there), 1 - knee_factor for ``knee``."""
        return 0.0 if self.mode == "linear" else 1.0 - self.knee_factor


@dataclasses.dataclass
class Scaling:
    """Scaling of the six vehicle inputs (set K of eq. 2.10, input limits of set S)."""

    surge: AxisScaling = dataclasses.field(
        default_factory=lambda: AxisScaling(
            gain=0.2, knee_min=-4.0, knee_max=4.0, hard_min=-40.0, hard_max=40.0))
    sway: AxisScaling = dataclasses.field(
        default_factory=lambda: AxisScaling(
            gain=0.2, knee_min=-4.0, knee_max=4.0, hard_min=-40.0, hard_max=40.0))
    heave: AxisScaling = dataclasses.field(
        default_factory=lambda: AxisScaling(
            gain=0.15, knee_min=-4.0, knee_max=4.0, hard_min=-40.0, hard_max=40.0))
    roll: AxisScaling = dataclasses.field(
        default_factory=lambda: AxisScaling(
            gain=0.5, knee_min=-0.5, knee_max=0.5, hard_min=-5.0, hard_max=5.0))
    pitch: AxisScaling = dataclasses.field(
        default_factory=lambda: AxisScaling(
            gain=0.5, knee_min=-0.5, knee_max=0.5, hard_min=-5.0, hard_max=5.0))
    yaw: AxisScaling = dataclasses.field(
        default_factory=lambda: AxisScaling(
            gain=0.7, knee_min=-1.0, knee_max=1.0, hard_min=-5.0, hard_max=5.0))


@dataclasses.dataclass
class TranslationalAxis:
    """One axis of the translational channel (eq. 1.7, eqs. 2.16-2.20).

    highpass_poles_rad_s: a_h, b_h, c_h of H_f(s) = s^3 / ((s+a_h)(s+b_h)(s+c_h)) [rad/s].
    velocity_limit_m_s: V of the sigmoid band [V/(1+exp(alpha x)) - V, V/(1+exp(alpha x))] [m/s].
    sigmoid_alpha_1_m: alpha [1/m], x being the excursion from the neutral pose.
    return_gain_1_s: gain [1/s] with which the saturated platform rejoins the linear washout
        trajectory once the saturation releases (anti-windup follower).
    """

    highpass_poles_rad_s: list[float] = dataclasses.field(
        default_factory=lambda: [4.0, 4.0, 1.0])
    velocity_limit_m_s: float = 1.0
    sigmoid_alpha_1_m: float = 60.0
    return_gain_1_s: float = 2.0


@dataclasses.dataclass
class TranslationalChannel:
    """The translational channel: frame transform, HP3, two integrations, saturation."""

    surge: TranslationalAxis = dataclasses.field(default_factory=TranslationalAxis)
    sway: TranslationalAxis = dataclasses.field(default_factory=TranslationalAxis)
    heave: TranslationalAxis = dataclasses.field(
        default_factory=lambda: TranslationalAxis(sigmoid_alpha_1_m=100.0))


@dataclasses.dataclass
class RotationalAxis:
    """One axis of the rotational channel (eq. 1.8 and a sigmoid band on the Euler rate).

    highpass_poles_rad_s: a_r, b_r of H_w(s) = s^2 / ((s+a_r)(s+b_r)) [rad/s].
    rate_limit_rad_s: V of the sigmoid band on the Euler-angle rate [rad/s].
    sigmoid_alpha_1_rad: alpha [1/rad], the angle being this channel's own excursion.
    return_gain_1_s: gain [1/s] of the anti-windup follower (see TranslationalAxis).
    """

    highpass_poles_rad_s: list[float] = dataclasses.field(default_factory=lambda: [2.0, 2.0])
    rate_limit_rad_s: float = 1.0
    sigmoid_alpha_1_rad: float = 60.0
    return_gain_1_s: float = 2.0


@dataclasses.dataclass
class RotationalChannel:
    """The rotational channel: Euler-rate transform, HP2, integration, saturation."""

    roll: RotationalAxis = dataclasses.field(default_factory=RotationalAxis)
    pitch: RotationalAxis = dataclasses.field(default_factory=RotationalAxis)
    yaw: RotationalAxis = dataclasses.field(
        default_factory=lambda: RotationalAxis(
            highpass_poles_rad_s=[0.1, 0.1], rate_limit_rad_s=2.0, sigmoid_alpha_1_rad=1.0))


@dataclasses.dataclass
class TiltAxis:
    """One tilt-coordination axis (eq. 1.9, eqs. 1.12/1.13 and the perception limits).

    lowpass_poles_rad_s: a_L, b_L, c_L of L_f(s) = a_L b_L c_L / ((s+a_L)(s+b_L)(s+c_L)).
    max_angle_deg: the tilt angle budget [deg]; the rotational channel gets the rest of the box.
    rate_limit_deg_s, acceleration_limit_deg_s2: perception threshold of tilt (thesis
        section 1.3.1: 3 deg/s and 0.3 deg/s^2).
    """

    lowpass_poles_rad_s: list[float] = dataclasses.field(
        default_factory=lambda: [2.0, 2.0, 2.0])
    max_angle_deg: float = 3.0
    rate_limit_deg_s: float = 3.0
    acceleration_limit_deg_s2: float = 0.3


@dataclasses.dataclass
class TiltCoordination:
    """Tilt coordination: low-passed scaled acceleration -> roll/pitch of the platform.

    exact: True uses eq. 1.12 (asin), False the small-angle form eq. 1.13.
    Roll is driven by the sway (y) acceleration, pitch by the surge (x) acceleration.
    """

    exact: bool = True
    roll: TiltAxis = dataclasses.field(default_factory=TiltAxis)
    pitch: TiltAxis = dataclasses.field(default_factory=lambda: TiltAxis(max_angle_deg=4.0))


@dataclasses.dataclass
class TranslationEnvelope:
    """Speed [m/s] and acceleration [m/s^2] the platform may have along one axis of W."""

    speed_m_s: float = 0.25
    acceleration_m_s2: float = 1.0


@dataclasses.dataclass
class RotationEnvelope:
    """Rate [deg/s] and acceleration [deg/s^2] of one RollPitchYaw angle."""

    speed_deg_s: float = 30.0
    acceleration_deg_s2: float = 90.0


@dataclasses.dataclass
class MotionEnvelope:
    """The last stage of the MCA: the platform reference follows the washout's pose with at
    most these speeds and accelerations per pose axis, braking in time to stop at the
    boundary of the box. Sized so that SP7's drives can follow any reference it lets
    through (sp7_drake.drives.feasibility checks a set against the drives and the plant);
    cueing motion stays below it and passes unchanged."""

    surge: TranslationEnvelope = dataclasses.field(default_factory=TranslationEnvelope)
    sway: TranslationEnvelope = dataclasses.field(default_factory=TranslationEnvelope)
    heave: TranslationEnvelope = dataclasses.field(
        default_factory=lambda: TranslationEnvelope(acceleration_m_s2=2.0))
    roll: RotationEnvelope = dataclasses.field(default_factory=RotationEnvelope)
    pitch: RotationEnvelope = dataclasses.field(default_factory=RotationEnvelope)
    yaw: RotationEnvelope = dataclasses.field(
        default_factory=lambda: RotationEnvelope(speed_deg_s=180.0, acceleration_deg_s2=720.0))


@dataclasses.dataclass
class WorkspaceBox:
    """The prescribed workspace (thesis Table 2.1, bounded column), [min, max] per axis.

    Positions in mm in the base frame W (heave measured from the floor), angles in deg
    (Drake RollPitchYaw of the seat frame)."""

    surge_mm: list[float] = dataclasses.field(default_factory=lambda: [-50.0, 50.0])
    sway_mm: list[float] = dataclasses.field(default_factory=lambda: [-55.0, 55.0])
    heave_mm: list[float] = dataclasses.field(default_factory=lambda: [396.0, 451.0])
    roll_deg: list[float] = dataclasses.field(default_factory=lambda: [-5.0, 5.0])
    pitch_deg: list[float] = dataclasses.field(default_factory=lambda: [-7.0, 7.0])
    yaw_deg: list[float] = dataclasses.field(default_factory=lambda: [-180.0, 180.0])


@dataclasses.dataclass
class NeutralPose:
    """The pose the washout returns to: position of the platform in W [mm], level."""

    surge_mm: float = 0.0
    sway_mm: float = 0.0
    heave_mm: float = 423.5


@dataclasses.dataclass
class ClassicalMcaParams:
    """Every parameter of the classical MCA."""

    sample_rate_hz: float = 125.0
    scaling: Scaling = dataclasses.field(default_factory=Scaling)
    translational: TranslationalChannel = dataclasses.field(default_factory=TranslationalChannel)
    rotational: RotationalChannel = dataclasses.field(default_factory=RotationalChannel)
    tilt: TiltCoordination = dataclasses.field(default_factory=TiltCoordination)
    workspace: WorkspaceBox = dataclasses.field(default_factory=WorkspaceBox)
    neutral: NeutralPose = dataclasses.field(default_factory=NeutralPose)
    envelope: MotionEnvelope = dataclasses.field(default_factory=MotionEnvelope)

    @property
    def dt(self) -> float:
        """Sample period [s]."""
        return 1.0 / self.sample_rate_hz


def box_si(box: WorkspaceBox) -> dict[str, tuple[float, float]]:
    """The workspace box in SI: {axis: (min, max)} in m and rad."""
    out = {}
    for axis in TRANSLATION_AXES:
        lo, hi = getattr(box, f"{axis}_mm")
        out[axis] = (lo * 1e-3, hi * 1e-3)
    for axis in ROTATION_AXES:
        lo, hi = getattr(box, f"{axis}_deg")
        out[axis] = (math.radians(lo), math.radians(hi))
    return out


def box_bounds(box: WorkspaceBox) -> tuple[np.ndarray, np.ndarray]:
    """The workspace box as (lower (6), upper (6)) in POSE_AXES order [m, rad]."""
    si = box_si(box)
    return (np.array([si[axis][0] for axis in POSE_AXES]),
            np.array([si[axis][1] for axis in POSE_AXES]))


def neutral_position_m(params: ClassicalMcaParams) -> tuple[float, float, float]:
    """The neutral platform position p_WP [m]."""
    n = params.neutral
    return (n.surge_mm * 1e-3, n.sway_mm * 1e-3, n.heave_mm * 1e-3)


def neutral_pose(params: ClassicalMcaParams | None = None) -> tuple[float, ...]:
    """The neutral task pose (x, y, z [m], roll, pitch, yaw [rad]): the neutral position,
    level, yaw 0. params None: the defaults (those of params/classical_mca.yaml)."""
    if params is None:
        params = ClassicalMcaParams()
    return (*neutral_position_m(params), 0.0, 0.0, 0.0)


def envelope_si(envelope: MotionEnvelope) -> tuple[list[float], list[float]]:
    """(speeds, accelerations) per pose axis (surge, sway, heave, roll, pitch, yaw) in SI:
    m/s and m/s^2, rad/s and rad/s^2."""
    speeds, accelerations = [], []
    for axis in TRANSLATION_AXES:
        e = getattr(envelope, axis)
        speeds.append(e.speed_m_s)
        accelerations.append(e.acceleration_m_s2)
    for axis in ROTATION_AXES:
        e = getattr(envelope, axis)
        speeds.append(math.radians(e.speed_deg_s))
        accelerations.append(math.radians(e.acceleration_deg_s2))
    return speeds, accelerations
