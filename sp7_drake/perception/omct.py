"""The Objective Motion Cueing Test (OMCT, ICAO Doc 9625, Hosman & Advani) run through the MCA,
and its linear prediction from the parameters alone.

Ten tests: six direct (pitch, roll, yaw angle -> the platform's angle; surge, sway, heave
specific force -> the specific force at the occupant's head) and four cross-couplings (pitch
angle -> surge specific force, roll angle -> sway specific force, surge specific force ->
pitch angle, sway specific force -> roll angle), each at the twelve frequencies
10^(-1 + k/5) rad/s (0.1 .. 15.85). A rotational input is the vehicle turning about the
occupant's head by theta(t) = A sin(w t): its body rate and gravity turning in its specific
force, as a real vehicle gives them; a translational input is f(t) = A sin(w t) on one axis
on top of the specific force at rest. The response's fundamental (least squares over whole
periods after the transient) over the input's gives gain and phase.

Amplitudes: the standard's table (Doc 9625, Attachment F) was not available to this project;
the default amplitudes are small enough that scaling, saturations and the tilt limiter stay
linear (DEFAULT_AMPLITUDES), and a YAML of your own sets others (``amplitudes``). Where the
measured response leaves the linear prediction by more than 1 % or 1 deg, the point is marked
as nonlinear (a saturation or the tilt limiter acted).

The linear prediction (``predicted_response``) is built from the parameters with scipy's
bilinear transform at the MCA rate and the same discrete operators the run uses (trapezoid
integration, the previous sample's orientation in the frame transform, central differences
of the head's position), so that in the linear regime it equals the measurement to rounding.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from sp7_drake.mca import filters
from sp7_drake.mca.batch import run_batch
from sp7_drake.mca.params import ClassicalMcaParams
from sp7_drake.motion.signal import rest_motion
from sp7_drake.perception.head import head_motion
from sp7_drake.units import STANDARD_GRAVITY as G

FREQUENCIES_RAD_S = tuple(float(10.0 ** (-1.0 + k / 5.0)) for k in range(12))
"""The OMCT's twelve frequencies [rad/s]: 0.1 .. 15.85, five per decade."""


@dataclasses.dataclass(frozen=True)
class OmctTest:
    """One test: the input (a rotation angle or a specific force, on one axis) and the
    measured output (a platform angle or the head's specific force, on one axis)."""

    name: str
    input_kind: str    # "angle" [rad] or "force" [m/s^2]
    input_axis: int    # 0 x, 1 y, 2 z (roll, pitch, yaw for angles)
    output_kind: str   # "angle" or "force"
    output_axis: int

    @property
    def direct(self) -> bool:
        return self.input_kind == self.output_kind and self.input_axis == self.output_axis


TESTS = (
    OmctTest("pitch", "angle", 1, "angle", 1),
    OmctTest("roll", "angle", 0, "angle", 0),
    OmctTest("yaw", "angle", 2, "angle", 2),
    OmctTest("surge", "force", 0, "force", 0),
    OmctTest("sway", "force", 1, "force", 1),
    OmctTest("heave", "force", 2, "force", 2),
    OmctTest("pitch_to_surge", "angle", 1, "force", 0),
    OmctTest("roll_to_sway", "angle", 0, "force", 1),
    OmctTest("surge_to_pitch", "force", 0, "angle", 1),
    OmctTest("sway_to_roll", "force", 1, "angle", 0),
)

DEFAULT_AMPLITUDES = {"angle_rad": np.radians(0.05), "force_m_s2": 0.01}
"""Input amplitudes of this project (not the standard's): an angle of 0.05 deg and a specific
force of 0.01 m/s^2 at every frequency keep every nonlinear part of the shipped MCA linear."""

LINEAR_GAIN_TOLERANCE = 0.01
LINEAR_PHASE_TOLERANCE_DEG = 1.0
"""A point is linear when it is within these of the linear prediction (1 %, 1 deg)."""
SETTLE_S = 60.0  # transient left out before the fit [s], at least two periods
PERIODS = 2      # whole periods fitted


def test_motion(test: OmctTest, w: float, amplitude: float, fs: float,
                settle_s: float = SETTLE_S, periods: int = PERIODS) -> tuple[np.ndarray, int]:
    """(K, 6) vehicle motion of one test at w [rad/s] and the first sample of the fit, after
    settle_s [s] (at least `periods` periods) of transient, `periods` periods fitted."""
    period = 2 * np.pi / w
    settle = max(settle_s, periods * period)
    samples = int(np.ceil((settle + periods * period) * fs))
    t = np.arange(samples) / fs
    motion = rest_motion(samples)
    if test.input_kind == "force":
        motion[:, test.input_axis] += amplitude * np.sin(w * t)
        return motion, int(round(settle * fs))
    angle, rate = amplitude * np.sin(w * t), amplitude * w * np.cos(w * t)
    motion[:, 3 + test.input_axis] = rate
    if test.input_axis == 0:      # roll: gravity seen in the body, R_x(phi)^T (0, 0, g)
        motion[:, 1], motion[:, 2] = G * np.sin(angle), G * np.cos(angle)
    elif test.input_axis == 1:    # pitch: R_y(theta)^T (0, 0, g)
        motion[:, 0], motion[:, 2] = -G * np.sin(angle), G * np.cos(angle)
    return motion, int(round(settle * fs))


def fundamental(values: np.ndarray, w: float, fs: float, start: int) -> complex:
    """Complex amplitude c of values[start:] ~ Re(c e^{i w t}) + offset, t = k / fs,
    over whole periods (least squares)."""
    period = int(round(2 * np.pi / w * fs))
    stop = start + ((len(values) - start) // period) * period
    t = np.arange(start, stop) / fs
    basis = np.column_stack([np.cos(w * t), -np.sin(w * t), np.ones_like(t)])
    (re, im, _), *_ = np.linalg.lstsq(basis, values[start:stop], rcond=None)
    return complex(re, im)


def measured_output(test: OmctTest, reference: np.ndarray, fs: float,
                    head_above_platform_m: float) -> np.ndarray:
    """(K,) the test's output from the platform reference (K, 12)."""
    if test.output_kind == "angle":
        return reference[:, 3 + test.output_axis]
    return head_motion(reference[:, :6], 1.0 / fs, head_above_platform_m)[:, test.output_axis]


def amplitude_at(amplitudes: dict, kind: str, index: int) -> float:
    """The input amplitude of kind ("angle" [rad] or "force" [m/s^2]) at frequency index."""
    value = np.atleast_1d(amplitudes["angle_rad" if kind == "angle" else "force_m_s2"])
    return float(value[0] if value.size == 1 else value[index])


def run_omct(params: ClassicalMcaParams, head_above_platform_m: float,
             amplitudes: dict | None = None, tests: tuple[OmctTest, ...] = TESTS,
             cueing=None, frequencies: tuple[float, ...] = FREQUENCIES_RAD_S,
             settle_s: float = SETTLE_S, periods: int = PERIODS) -> list[dict]:
    """Every test at every frequency through the MCA (the batch path, which equals the
    Diagram; the twelve frequencies of a test run as twelve instances at once), with the
    linear prediction beside each point: rows {test, input, output, frequency_rad_s,
    amplitude, gain, phase_deg, predicted_gain, predicted_phase_deg, linear}.

    cueing (sp7_drake.mca.pipeline.Cueing): the MPC's describing function instead, each
    point one run of its Diagram; the predicted columns are then the classical MCA's linear
    prediction (for comparison) and linear is None. settle_s [s], periods: as test_motion."""
    amplitudes = amplitudes or DEFAULT_AMPLITUDES
    fs = params.sample_rate_hz
    rows = []
    for test in tests:
        runs = [test_motion(test, w, amplitude_at(amplitudes, test.input_kind, i), fs,
                            settle_s, periods)
                for i, w in zip(_indices(frequencies), frequencies)]
        if cueing is None:
            longest = max(len(m) for m, _ in runs)
            motion = np.stack([np.vstack([m, np.tile(m[-1], (longest - len(m), 1))])
                               for m, _ in runs])
            references = run_batch(params, motion).platform_reference
        else:
            from sp7_drake.mca.simulate import simulate_mca

            references = [simulate_mca(params, m, cueing=cueing).platform_reference
                          for m, _ in runs]
        for i, w, (m, start), reference in zip(_indices(frequencies), frequencies, runs,
                                                references):
            amplitude = amplitude_at(amplitudes, test.input_kind, i)
            out = measured_output(test, reference[:len(m)], fs, head_above_platform_m)
            response = fundamental(out, w, fs, start) / complex(0.0, -amplitude)
            predicted = predicted_response(params, test, w, head_above_platform_m)
            phase = float(np.degrees(np.angle(response)))
            predicted_phase = float(np.degrees(np.angle(predicted)))
            phase_gap = abs((phase - predicted_phase + 180.0) % 360.0 - 180.0)
            rows.append({
                "test": test.name, "input": _signal_name(test.input_kind, test.input_axis),
                "output": _signal_name(test.output_kind, test.output_axis),
                "frequency_rad_s": w, "amplitude": amplitude, "gain": abs(response),
                "phase_deg": phase, "predicted_gain": abs(predicted),
                "predicted_phase_deg": predicted_phase,
                "linear": None if cueing is not None else bool(
                    abs(abs(response) / abs(predicted) - 1.0) <= LINEAR_GAIN_TOLERANCE
                    and phase_gap <= LINEAR_PHASE_TOLERANCE_DEG)})
    return rows


def _indices(frequencies) -> list[int]:
    """Each frequency's index in FREQUENCIES_RAD_S (amplitude tables are per index)."""
    return [int(np.argmin(np.abs(np.array(FREQUENCIES_RAD_S) - w))) for w in frequencies]


def _signal_name(kind: str, axis: int) -> str:
    if kind == "angle":
        return ("roll", "pitch", "yaw")[axis] + " angle"
    return ("surge", "sway", "heave")[axis] + " specific force"


# --- the linear prediction -------------------------------------------------------------------

def predicted_response(params: ClassicalMcaParams, test: OmctTest, w: float,
                       head_above_platform_m: float) -> complex:
    """The test's linear frequency response at w [rad/s] from the parameters alone (module
    docstring), for small inputs inside every knee and limit."""
    fs = params.sample_rate_hz
    dt = 1.0 / fs
    z = np.exp(1j * w * dt)
    zinv = 1.0 / z
    trap = dt / 2 * (1 + zinv) / (1 - zinv)                       # trapezoid integral
    second = (z ** 2 - 2 + zinv ** 2) / (4 * dt ** 2)             # np.gradient twice (interior)
    sc = params.scaling
    k_force = (sc.surge.gain, sc.sway.gain, sc.heave.gain)
    k_rate = (sc.roll.gain, sc.pitch.gain, sc.yaw.gain)

    def at(b, a):
        return np.polyval(b[::-1], zinv) / np.polyval(a[::-1], zinv)

    def hp3(axis):
        t = getattr(params.translational, ("surge", "sway", "heave")[axis])
        return at(*filters.highpass3_coefficients(t.highpass_poles_rad_s, fs))

    def hp2(axis):
        r = getattr(params.rotational, ("roll", "pitch", "yaw")[axis])
        return at(*filters.highpass2_coefficients(r.highpass_poles_rad_s, fs))

    def lp3(axis):  # axis 0 roll (from sway), 1 pitch (from surge)
        t = getattr(params.tilt, ("roll", "pitch")[axis])
        return at(*filters.lowpass3_coefficients(t.lowpass_poles_rad_s, fs))

    # Per unit input: the platform's angles (roll, pitch, yaw) and the scaled specific force.
    angles = np.zeros(3, dtype=complex)
    force = np.zeros(3, dtype=complex)
    if test.input_kind == "angle":
        i = test.input_axis
        angles[i] += k_rate[i] * (1j * w) * hp2(i) * trap
        if i == 0:     # roll: f_y = g sin(phi) -> roll tilt asin(k f_y L / g)
            force[1] = k_force[1] * G
            angles[0] += k_force[1] * lp3(0)
        elif i == 1:   # pitch: f_x = -g sin(theta) -> pitch tilt -asin(k f_x L / g)
            force[0] = -k_force[0] * G
            angles[1] += k_force[0] * lp3(1)
    else:
        i = test.input_axis
        force[i] = k_force[i]
        if i == 0:
            angles[1] += -k_force[0] * lp3(1) / G
        elif i == 1:
            angles[0] += k_force[1] * lp3(0) / G
    if test.output_kind == "angle":
        return complex(angles[test.output_axis])
    # The translational channel: a_W = R_(k-1) f - g: the previous sample's roll and pitch
    # turn gravity into x (+g pitch) and y (-g roll).
    j = test.output_axis
    accel = force[j]
    if j == 0:
        accel += G * angles[1] * zinv
    elif j == 1:
        accel += -G * angles[0] * zinv
    position = hp3(j) * trap * trap * accel
    if j == 0:     # head: x_H = x_P + h sin(pitch); f_H,x = a_H,x - g pitch
        return complex(second * (position + head_above_platform_m * angles[1]) - G * angles[1])
    if j == 1:     # y_H = y_P - h sin(roll); f_H,y = a_H,y + g roll
        return complex(second * (position - head_above_platform_m * angles[0]) + G * angles[0])
    return complex(second * position)
