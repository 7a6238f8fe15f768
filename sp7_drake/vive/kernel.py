"""The Vive device model's measurement, compiled: one sample at a time, the same equations as
sp7_drake.vive.model (white noise growing with speed, the distortion field, the gross error
of a loss, the orientation error applied on the right), so that the twin's LeafSystem (one
sample per update) and the trajectory tools (whole runs) share one implementation at C speed.

The counter-based random numbers are the model's (splitmix64 of seed, device, stream, index
and slot; Box-Muller for normals), bit for bit.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, uint64

_M1 = uint64(0xBF58476D1CE4E5B9)
_M2 = uint64(0x94D049BB133111EB)
_GOLDEN = uint64(0x9E3779B97F4A7C15)
_FNV = uint64(0x100000001B3)
_SMALL_ANGLE_RAD = 1e-4
NOISE_STREAM, GROSS_STREAM = 0, 3  # as sp7_drake.vive.model


@njit(cache=True)
def _mix(z):
    z = (z ^ (z >> uint64(30))) * _M1
    z = (z ^ (z >> uint64(27))) * _M2
    return z ^ (z >> uint64(31))


@njit(cache=True)
def stream_key(seed, device_id, stream):
    """The key of one random stream (model.uniforms' first step)."""
    return _mix(uint64(seed) * _GOLDEN + uint64(device_id & 0xFFFF) * _FNV
                + uint64(stream & 0xFF))


@njit(cache=True)
def _uniforms(key, index, count, out):
    z0 = _mix(uint64(key) ^ _mix(uint64(index) * _GOLDEN + uint64(1)))  # key may arrive as int64
    for slot in range(count):
        z = _mix(z0 + uint64(slot + 1) * _GOLDEN)
        out[slot] = (float(z >> uint64(11)) + 0.5) / 9007199254740992.0


@njit(cache=True)
def _normals6(key, index, out):
    u = np.empty(6)
    _uniforms(key, index, 6, u)
    for i in range(3):
        radius = math.sqrt(-2.0 * math.log(u[i]))
        angle = 2.0 * math.pi * u[3 + i]
        out[i] = radius * math.cos(angle)
        out[3 + i] = radius * math.sin(angle)


@njit(cache=True)
def _quat_of_rotvec(rx, ry, rz):
    angle = math.sqrt(rx * rx + ry * ry + rz * rz)
    half = 0.5 * angle
    scale = 0.5 - angle * angle / 48.0 if angle < _SMALL_ANGLE_RAD else math.sin(half) / angle
    return math.cos(half), rx * scale, ry * scale, rz * scale


@njit(cache=True)
def measure_one(sigmas, frequencies, phases, field_position, field_rotation, gross,
                noise_key, gross_key, gross_range_key, index, true_pose, speed, lost,
                loss_start, out):
    """Write the reported pose (7) of sample `index` into out.

    sigmas: (position_sigma_mm, position_gain_mm_per_m_s, orientation_sigma_deg,
    orientation_gain_deg_per_m_s); the field: frequencies (M, 3) [rad/m], phases (M,),
    field_position and field_rotation (M, 3); gross: (lo, hi [m], lo, hi [rad]); the three
    stream keys of stream_key; true_pose (7); speed [m/s]; lost: inside a loss that started at
    loss_start."""
    n = np.empty(6)
    _normals6(noise_key, index, n)
    sp = (sigmas[0] + sigmas[1] * speed) * 1e-3
    sr = math.radians(sigmas[2] + sigmas[3] * speed)
    d = np.zeros(6)
    for m in range(frequencies.shape[0]):
        c = math.cos(true_pose[0] * frequencies[m, 0] + true_pose[1] * frequencies[m, 1]
                     + true_pose[2] * frequencies[m, 2] + phases[m])
        for j in range(3):
            d[j] += c * field_position[m, j]
            d[3 + j] += c * field_rotation[m, j]
    position = np.empty(3)
    rotation = np.empty(3)
    for j in range(3):
        position[j] = true_pose[j] + d[j] + n[j] * sp
        rotation[j] = d[3 + j] + n[3 + j] * sr
    if lost:
        g = np.empty(6)
        _normals6(gross_key, loss_start, g)
        u = np.empty(2)
        _uniforms(gross_range_key, loss_start, 2, u)
        norm_p = math.sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2])
        norm_r = math.sqrt(g[3] * g[3] + g[4] * g[4] + g[5] * g[5])
        size_p = gross[0] + (gross[1] - gross[0]) * u[0]
        size_r = gross[2] + (gross[3] - gross[2]) * u[1]
        for j in range(3):
            position[j] += g[j] / norm_p * size_p
            rotation[j] += g[3 + j] / norm_r * size_r
    qn = math.sqrt(true_pose[3] ** 2 + true_pose[4] ** 2 + true_pose[5] ** 2 + true_pose[6] ** 2)
    sign = -1.0 if true_pose[3] / qn < 0.0 else 1.0
    pw, px, py, pz = (sign * true_pose[3] / qn, sign * true_pose[4] / qn,
                      sign * true_pose[5] / qn, sign * true_pose[6] / qn)
    qw, qx, qy, qz = _quat_of_rotvec(rotation[0], rotation[1], rotation[2])
    w = pw * qw - px * qx - py * qy - pz * qz
    x = pw * qx + px * qw + py * qz - pz * qy
    y = pw * qy - px * qz + py * qw + pz * qx
    z = pw * qz + px * qy - py * qx + pz * qw
    norm = math.sqrt(w * w + x * x + y * y + z * z)
    sign = -1.0 if w / norm < 0.0 else 1.0
    out[0], out[1], out[2] = position[0], position[1], position[2]
    out[3], out[4], out[5], out[6] = sign * w / norm, sign * x / norm, sign * y / norm, \
        sign * z / norm


@njit(cache=True)
def measure_many(sigmas, frequencies, phases, field_position, field_rotation, gross,
                 seed, device_id, index, true_poses, speeds, lost, loss_start, out):
    """measure_one for every row k (out (K, 7)) of device device_id of a run with seed."""
    noise_key = stream_key(seed, device_id, NOISE_STREAM)
    gross_key = stream_key(seed, device_id, GROSS_STREAM)
    gross_range_key = stream_key(seed, device_id, GROSS_STREAM + 16)
    for k in range(true_poses.shape[0]):
        measure_one(sigmas, frequencies, phases, field_position, field_rotation, gross,
                    noise_key, gross_key, gross_range_key, index[k], true_poses[k], speeds[k],
                    lost[k], loss_start[k], out[k])


@njit(cache=True)
def loss_start_probability(loss, speed):
    """model.loss_start_probability for one speed [m/s]; loss = (loss_knee_percent,
    loss_knee_speed_m_s, loss_exponent_below, loss_exponent_above, duration in samples)."""
    r = (0.0 if speed < 0.0 else speed) / loss[1]
    share = 0.0
    if r > 0.0:
        share = 2.0 * loss[0] * r ** loss[2] / (1.0 + r ** (loss[2] - loss[3]))
        if math.isnan(share) or share == math.inf:
            share = 100.0
    fraction = min(min(share, 100.0) / 100.0, 1.0 - 1e-12)
    return 1.0 - (1.0 - fraction) ** (1.0 / loss[4])


@njit(cache=True)
def device_update(sigmas, frequencies, phases, field_position, field_rotation, gross, keys,
                  loss, delay, true_pose, speed, memory, measured, tracking):
    """One sample of a ViveDevice, in place (see its docstring for the behaviour).

    keys (4, uint64): stream_key of the noise, gross error, gross range and loss streams;
    loss: as loss_start_probability; delay: the latency in samples n; true_pose (7) and
    speed [m/s] of the sample taken now. memory: [sample count, start index of the last
    loss, the delay line of n + 1 entries [pose (7), speed], oldest first]; measured (7),
    tracking (1): the outputs (a lost sample leaves measured as it was)."""
    k = int(memory[0])
    line = memory[2:]
    size = line.shape[0]
    for i in range(size - 8):
        line[i] = line[i + 8]
    line[size - 8:size - 1] = true_pose
    line[size - 1] = speed
    memory[0] = k + 1
    index = k - delay  # the sample leaving the line now
    if index < 0:
        tracking[0] = 0.0
        return
    u = np.empty(1)
    _uniforms(keys[3], index, 1, u)
    start = int(memory[1])
    if u[0] < loss_start_probability(loss, line[7]):
        start = index
        memory[1] = start
    if index - start < loss[4]:
        tracking[0] = 0.0
        return
    measure_one(sigmas, frequencies, phases, field_position, field_rotation, gross, keys[0],
                keys[1], keys[2], index, line[0:7], line[7], False, start, measured)
    tracking[0] = 1.0
