"""Parameters of the Vive Lighthouse sensor model (SP7 thesis, chapter 4; facts in
sp7_drake/data/vive_tracking.yaml). Typed dataclasses for sp7_drake.config.load_typed;
diagrams/sp7_sensors.yaml holds the same defaults with their sources (a test keeps them equal).

Per device (tracker on the platform, hmd on the head), one measured sample k is

    p_meas = p_true + b_p + sigma_p(v) n_p                 [m]
    R_meas = R_true Exp(b_r + sigma_r(v) n_r)              (error in the device frame)
    sigma(v) = sigma0 + gain * v                           v = |linear velocity| [m/s]

with n_p, n_r standard normal per axis (fresh each sample), b_p, b_r a per-run bias drawn once
(normal per axis, sigma = the bias sigma), and the sample is lost with probability
loss(v) (linear interpolation of the loss table, clamped at its ends).

Mapping from the tables (3-D isotropic Gaussian of per-axis sigma: the RMSE of the error norm is
sigma*sqrt(3), its median 1.5382 sigma):
- position_sigma_mm / orientation_sigma_deg = RMSE of static precision (Table 4.3) / sqrt(3):
  precision is the spread about the mean pose, i.e. the white noise.
- *_bias_sigma_* = sqrt(RMSE_accuracy^2 - RMSE_precision^2) / sqrt(3) (Table 4.5 minus 4.3):
  the static accuracy error beyond the spread is a constant offset for a given placement.
- *_gain_* = slope of a straight-line fit of e50 / 1.5382 against v_avg over the velocity
  sweep (Tables 4.11-4.13). The median is used because the tracker's RMSE is dominated by the
  lost samples, which the loss term models separately.
- loss table = loss_percent / 100 of the velocity sweep against v_avg (the thesis counts a sample
  lost when its error exceeds delta_max; that share is taken as the loss probability per sample).
"""

import dataclasses
import math

from sp7_drake.config import ParameterError, Problem

DEVICES = ("tracker", "hmd")


@dataclasses.dataclass
class DeviceParams:
    """One Vive device. Units in the field names; speeds are the device's linear speed [m/s]."""

    rate_hz: float = 100.0
    latency_s: float = 0.02
    position_sigma_mm: float = 0.309
    orientation_sigma_deg: float = 0.0346
    position_bias_sigma_mm: float = 1.885
    orientation_bias_sigma_deg: float = 0.287
    position_gain_mm_per_m_s: float = 26.6
    orientation_gain_deg_per_m_s: float = 1.16
    loss_speed_m_s: list[float] = dataclasses.field(default_factory=lambda: [0.0])
    loss_probability: list[float] = dataclasses.field(default_factory=lambda: [0.0])


def tracker_defaults() -> DeviceParams:
    """Vive Tracker: Tables 4.3, 4.5, 4.11 (see the module docstring for the mapping)."""
    return DeviceParams(
        position_sigma_mm=0.309, orientation_sigma_deg=0.0346,
        position_bias_sigma_mm=1.885, orientation_bias_sigma_deg=0.287,
        position_gain_mm_per_m_s=26.6, orientation_gain_deg_per_m_s=1.16,
        loss_speed_m_s=[0.00999, 0.02499, 0.04998, 0.07494, 0.09984, 0.12465, 0.1346,
                        0.14942, 0.1741, 0.18394, 0.19867, 0.24759, 0.48401, 0.84472],
        loss_probability=[0.0, 0.0, 0.000079, 0.000109, 0.00141, 0.004424, 0.004921,
                          0.010116, 0.023105, 0.023936, 0.022547, 0.074551, 0.156401,
                          0.337519])


def hmd_defaults() -> DeviceParams:
    """Vive Pro HMD: Tables 4.3, 4.5, 4.13. No loss in the sweep up to 0.853 m/s."""
    return DeviceParams(
        position_sigma_mm=0.0912, orientation_sigma_deg=0.0467,
        position_bias_sigma_mm=0.901, orientation_bias_sigma_deg=0.127,
        position_gain_mm_per_m_s=28.7, orientation_gain_deg_per_m_s=0.147,
        loss_speed_m_s=[0.0, 0.85346], loss_probability=[0.0, 0.0])


@dataclasses.dataclass
class Mounts:
    """Where the devices sit. tracker: frame T in the platform frame P; hmd: frame H in the
    seat frame S (fixed in this version: no head motion). xyz [m], rpy [deg] (RollPitchYaw)."""

    tracker_in_platform_xyz_m: list[float] = dataclasses.field(
        default_factory=lambda: [0.25, 0.0, 0.02])
    tracker_in_platform_rpy_deg: list[float] = dataclasses.field(
        default_factory=lambda: [0.0, 0.0, 0.0])
    hmd_in_seat_xyz_m: list[float] = dataclasses.field(default_factory=lambda: [0.0, 0.0, 0.75])
    hmd_in_seat_rpy_deg: list[float] = dataclasses.field(default_factory=lambda: [0.0, 0.0, 0.0])


@dataclasses.dataclass
class ViveParams:
    """The sensor set: the platform tracker, the HMD and their mounts."""

    tracker: DeviceParams = dataclasses.field(default_factory=tracker_defaults)
    hmd: DeviceParams = dataclasses.field(default_factory=hmd_defaults)
    mounts: Mounts = dataclasses.field(default_factory=Mounts)


def _device_problems(d: DeviceParams, prefix: str) -> list[Problem]:
    problems = []

    def bad(name: str, reason: str) -> None:
        problems.append(Problem(f"{prefix}.{name}", reason))

    if not (math.isfinite(d.rate_hz) and 1.0 <= d.rate_hz <= 2000.0):
        bad("rate_hz", f"must lie in [1, 2000] Hz, got {d.rate_hz!r}")
    if not (math.isfinite(d.latency_s) and 0.0 <= d.latency_s <= 1.0):
        bad("latency_s", f"must lie in [0, 1] s, got {d.latency_s!r}")
    for name in ("position_sigma_mm", "orientation_sigma_deg", "position_bias_sigma_mm",
                 "orientation_bias_sigma_deg", "position_gain_mm_per_m_s",
                 "orientation_gain_deg_per_m_s"):
        value = getattr(d, name)
        if not (math.isfinite(value) and value >= 0.0):
            bad(name, f"must be >= 0, got {value!r}")
    speeds, probs = d.loss_speed_m_s, d.loss_probability
    if len(speeds) == 0 or len(speeds) != len(probs):
        bad("loss_probability", f"needs one probability per speed (>= 1), got {len(probs)} "
            f"for {len(speeds)} speeds")
    else:
        if any(not (math.isfinite(s) and s >= 0.0) for s in speeds) or any(
                b <= a for a, b in zip(speeds, speeds[1:])):
            bad("loss_speed_m_s", f"must be >= 0 and strictly increasing, got {speeds!r}")
        if any(not (math.isfinite(p) and 0.0 <= p < 1.0) for p in probs):
            bad("loss_probability", f"each must lie in [0, 1), got {probs!r}")
    return problems


def problems_of(p: ViveParams) -> list[Problem]:
    """Every reason why p is not a usable sensor model, by dotted field name."""
    problems = []
    for name in DEVICES:
        problems += _device_problems(getattr(p, name), name)
    for name in ("tracker_in_platform_xyz_m", "tracker_in_platform_rpy_deg", "hmd_in_seat_xyz_m",
                 "hmd_in_seat_rpy_deg"):
        value = getattr(p.mounts, name)
        if len(value) != 3 or not all(math.isfinite(v) for v in value):
            problems.append(Problem(f"mounts.{name}", f"needs 3 finite numbers, got {value!r}"))
    return problems


def check_vive_params(p: ViveParams, source: str = "<vive params>") -> ViveParams:
    problems = problems_of(p)
    if problems:
        raise ParameterError(source, problems)
    return p


def load_vive_params(path) -> ViveParams:
    """The sensor parameters in path (e.g. diagrams/sp7_sensors.yaml); omitted fields keep
    the defaults."""
    from sp7_drake.config import load_typed
    return load_typed(path, ViveParams, defaults=ViveParams(), validate=problems_of)
