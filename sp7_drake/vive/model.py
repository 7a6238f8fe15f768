"""The Vive device model as pure, vectorised functions (the equations are in vive_params).

One implementation serves the twin's ViveDevice LeafSystem (one sample per update) and the
evaluation tools (whole trajectories at once): both call measure_samples.

Pose vectors (7) are [x, y, z] [m] of the device frame in W, then its orientation as a unit
quaternion [w, x, y, z] (sp7_drake.frames); arrays of them are (K, 7).

Randomness is counter-based: every random number is a hash of (seed, device_id, stream,
index, slot), so sample k's noise depends only on (seed, device_id, k) and never on call order,
and no generator state lives anywhere. Streams: noise, the distortion field, loss starts and
gross errors. The distortion field is keyed by the parameters' distortion_seed instead.
"""

from __future__ import annotations

import math

import numpy as np

from sp7_drake.frames import quat_multiply, quat_positive_w, rotvec_to_quat
from sp7_drake.vive.params import DeviceParams

NOISE_STREAM, FIELD_STREAM, LOSS_STREAM, GROSS_STREAM = 0, 1, 2, 3
FIELD_FEATURES = 64
_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)
_GOLDEN = np.uint64(0x9E3779B97F4A7C15)


def _mix(z: np.ndarray) -> np.ndarray:
    """The splitmix64 finaliser (a bijection of uint64 with full avalanche)."""
    z = (z ^ (z >> np.uint64(30))) * _M1
    z = (z ^ (z >> np.uint64(27))) * _M2
    return z ^ (z >> np.uint64(31))


def uniforms(seed: int, device_id: int, stream: int, index, count: int) -> np.ndarray:
    """(K, count) uniform numbers in (0, 1), a pure function of their key and position."""
    index = np.atleast_1d(np.asarray(index, dtype=np.int64)).astype(np.uint64)
    with np.errstate(over="ignore"):
        key = _mix(np.array([seed], dtype=np.int64).astype(np.uint64) * _GOLDEN
                   + np.uint64(device_id & 0xFFFF) * np.uint64(0x100000001B3)
                   + np.uint64(stream & 0xFF))
        z = _mix(key ^ _mix(index * _GOLDEN + np.uint64(1)))[:, None]
        z = _mix(z + np.arange(1, count + 1, dtype=np.uint64)[None, :] * _GOLDEN)
    # The top 53 bits as a double, shifted off 0 so that log() is finite.
    return ((z >> np.uint64(11)).astype(np.float64) + 0.5) / float(1 << 53)


def normals(seed: int, device_id: int, stream: int, index, count: int) -> np.ndarray:
    """(K, count) standard normal numbers (Box-Muller on counter-based uniforms)."""
    pairs = (count + 1) // 2
    u = uniforms(seed, device_id, stream, index, 2 * pairs)
    radius = np.sqrt(-2.0 * np.log(u[:, :pairs]))
    angle = 2.0 * math.pi * u[:, pairs:]
    return np.hstack([radius * np.cos(angle), radius * np.sin(angle)])[:, :count]


# --- the model -------------------------------------------------------------------------------

def delay_samples(params: DeviceParams) -> int:
    """The latency as a whole number of device periods (rounded to the nearest)."""
    return int(round(params.latency_s * params.rate_hz))


def loss_duration_samples(params: DeviceParams) -> int:
    """How many samples one loss of tracking lasts (>= 1)."""
    return max(1, int(round(params.loss_duration_s * params.rate_hz)))


def sigmas(params: DeviceParams, speed) -> tuple[np.ndarray, np.ndarray]:
    """Per-axis white-noise sigma (position [m], orientation [rad]) at linear speed [m/s]."""
    speed = np.asarray(speed, dtype=float)
    position = (params.position_sigma_mm + params.position_gain_mm_per_m_s * speed) * 1e-3
    angle = np.radians(params.orientation_sigma_deg + params.orientation_gain_deg_per_m_s * speed)
    return position, angle


def loss_fraction(params: DeviceParams, speed) -> np.ndarray:
    """The share of lost samples [0, 1] at a steady linear speed [m/s] (broken power law)."""
    r = np.maximum(np.asarray(speed, dtype=float), 0.0) / params.loss_knee_speed_m_s
    k1, k2 = params.loss_exponent_below, params.loss_exponent_above
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        share = 2.0 * params.loss_knee_percent * r ** k1 / (1.0 + r ** (k1 - k2))
    share = np.where(r > 0.0, np.nan_to_num(share, nan=100.0, posinf=100.0), 0.0)
    return np.minimum(share, 100.0) / 100.0


def loss_start_probability(params: DeviceParams, speed) -> np.ndarray:
    """Probability that a loss starts at a sample, so that with losses lasting D samples the
    steady share of lost samples is loss_fraction: 1 - (1 - p)^D = fraction."""
    fraction = np.minimum(loss_fraction(params, speed), 1.0 - 1e-12)
    return 1.0 - (1.0 - fraction) ** (1.0 / loss_duration_samples(params))


def loss_starts(params: DeviceParams, seed: int, device_id: int, index, speed) -> np.ndarray:
    """(K,) whether a loss of tracking starts at each sample index (at its speed [m/s])."""
    u = uniforms(seed, device_id, LOSS_STREAM, index, 1)[:, 0]
    return u < loss_start_probability(params, speed)


def gross_errors(params: DeviceParams, seed: int, device_id: int, start_index
                 ) -> tuple[np.ndarray, np.ndarray]:
    """The wrong pose reported during the loss that started at start_index: position offset
    (K, 3) [m] and rotation vector (K, 3) [rad], random directions, magnitudes uniform in the
    gross_error ranges."""
    n = normals(seed, device_id, GROSS_STREAM, start_index, 6)
    u = uniforms(seed, device_id, GROSS_STREAM + 16, start_index, 2)
    lo, hi = params.gross_error_m
    a_lo, a_hi = np.radians(params.gross_error_deg)
    position = n[:, :3] / np.linalg.norm(n[:, :3], axis=1, keepdims=True) * \
        (lo + (hi - lo) * u[:, :1])
    rotation = n[:, 3:] / np.linalg.norm(n[:, 3:], axis=1, keepdims=True) * \
        (a_lo + (a_hi - a_lo) * u[:, 1:])
    return position, rotation


class DistortionField:
    """The installation's static distortion d_p(p) [m], d_r(p) [rad] for one kind of device:
    random Fourier features of a stationary Gaussian field with squared-exponential
    correlation exp(-|dp|^2 / (2 L^2)) and per-axis scales sigma_p, sigma_r, drawn from
    params.distortion_seed (not from the run's seed: the distortion is the room's)."""

    def __init__(self, params: DeviceParams):
        m = np.arange(FIELD_FEATURES)
        n = normals(params.distortion_seed, 0, FIELD_STREAM, m, 9)
        u = uniforms(params.distortion_seed, 0, FIELD_STREAM + 16, m, 1)
        self._frequencies = n[:, 0:3] / params.distortion_length_m      # (M, 3) rad/m
        self._phases = 2.0 * math.pi * u[:, 0]                          # (M,)
        scale = math.sqrt(2.0 / FIELD_FEATURES)
        self._position = n[:, 3:6] * scale * params.distortion_position_mm * 1e-3
        self._rotation = n[:, 6:9] * scale * math.radians(params.distortion_orientation_deg)

    def __call__(self, positions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(d_p (K, 3) [m], d_r (K, 3) [rad]) at positions (K, 3) [m]."""
        c = np.cos(np.atleast_2d(positions) @ self._frequencies.T + self._phases)   # (K, M)
        return c @ self._position, c @ self._rotation


def measure_samples(params: DeviceParams, field: DistortionField, seed: int, device_id: int,
                    index, true_poses: np.ndarray, speeds, lost: np.ndarray,
                    loss_start: np.ndarray) -> np.ndarray:
    """The reported poses (K, 7) of samples `index` of true_poses (K, 7) at linear speeds (K,)
    [m/s]; lost (K,) marks the samples inside a loss of tracking, loss_start (K,) the index at
    which that loss started (its gross error). Compiled (sp7_drake.vive.kernel): the true pose
    plus the distortion field and white noise (sigmas), plus the loss's gross error, the
    orientation error applied as q_true * q(rotation vector), w >= 0."""
    from sp7_drake.vive import kernel

    true_poses = np.array(np.atleast_2d(np.asarray(true_poses, dtype=float)))
    k = true_poses.shape[0]
    # Writable copies: numba types read-only (broadcast) arrays through a slow path.
    index, speeds, lost, loss_start = (
        np.array(np.broadcast_to(np.atleast_1d(np.asarray(v, dtype=t)), (k,)))
        for v, t in ((index, np.int64), (speeds, float), (lost, bool), (loss_start, np.int64)))
    out = np.empty((k, 7))
    kernel.measure_many(*measurement_arrays(params, field), int(seed), int(device_id),
                        index, true_poses, speeds, lost, loss_start, out)
    return out


def measurement_arrays(params: DeviceParams, field: DistortionField) -> tuple:
    """The device's model as the compiled kernel's first arguments: (sigmas, field
    frequencies, phases, position and rotation scales, gross-error ranges), see
    sp7_drake.vive.kernel.measure_one."""
    sigmas = np.array([params.position_sigma_mm, params.position_gain_mm_per_m_s,
                       params.orientation_sigma_deg, params.orientation_gain_deg_per_m_s])
    gross = np.array([*params.gross_error_m, *np.radians(params.gross_error_deg)])
    return (sigmas, field._frequencies, field._phases, field._position, field._rotation, gross)


def loss_windows(params: DeviceParams, seed: int, device_id: int, index: np.ndarray,
                 speeds: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(lost (K,), loss start index (K,)) for consecutive sample indices: sample k is lost
    when a loss started at one of the D samples up to k."""
    starts = loss_starts(params, seed, device_id, index, speeds)
    last = np.maximum.accumulate(np.where(starts, index, np.iinfo(np.int64).min // 2))
    lost = index - last < loss_duration_samples(params)
    return lost, last


def measure_trajectory(params: DeviceParams, true_poses: np.ndarray, speeds: np.ndarray,
                       seed: int, device_id: int) -> tuple[np.ndarray, np.ndarray]:
    """The device on a trajectory sampled at its rate: true_poses (K, 7) at samples 0..K-1,
    linear speeds (K,) [m/s]. Returns (reported poses (K, 7), valid (K,) bool) as the device
    outputs them at those sample times: output k is sample k - n (n = the latency in samples);
    the first n outputs have no sample yet (identity pose, invalid). During a loss the
    reported pose is grossly wrong and invalid (the twin's ViveDevice holds its last valid
    sample instead)."""
    k_count = true_poses.shape[0]
    delay = delay_samples(params)
    taken = np.arange(max(k_count - delay, 0))
    lost, start = loss_windows(params, seed, device_id, taken, speeds[:taken.size])
    field = DistortionField(params)
    reported = np.tile([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0], (k_count, 1))
    valid = np.zeros(k_count, dtype=bool)
    if taken.size:
        reported[delay:] = measure_samples(params, field, seed, device_id, taken,
                                           true_poses[:taken.size], speeds[:taken.size],
                                           lost, start)
        valid[delay:] = ~lost
    return reported, valid
