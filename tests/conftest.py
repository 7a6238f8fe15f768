"""Shared fixtures and hypothesis strategies (valid values by construction)."""

import math
import os
import shutil
import subprocess

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, settings
from hypothesis import strategies as st

import cli_runner
from sp7_drake.mca.params import ClassicalMcaParams
from sp7_drake.units import STANDARD_GRAVITY

settings.register_profile("ci", deadline=None, max_examples=40, derandomize=True,
                          suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("dev", deadline=None, max_examples=40,
                          suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("nightly", deadline=None, max_examples=1000,
                          suppress_health_check=[HealthCheck.too_slow])
PROFILE = os.environ.get("HYPOTHESIS_PROFILE", "dev")
settings.load_profile(PROFILE)


def system_program(*names: str, package: str) -> str:
    """The path of the first of names on PATH. Missing: skipped with the Debian package to
    install, except in CI (CI=true), where .ci/run installs it and its absence is a failure."""
    for name in names:
        path = shutil.which(name)
        if path:
            return path
    reason = f"needs {names[0]} (Debian package {package}: apt-get install {package})"
    if os.environ.get("CI") == "true":
        pytest.fail(f"{reason}; .ci/run installs it, so CI must have it")
    pytest.skip(reason)


def sp7(*args, cwd=None, timeout=300) -> subprocess.CompletedProcess:
    """The `sp7` command as a user runs it (a process of its own, headless plots), output
    captured (tests/cli_runner.py)."""
    return cli_runner.run("sp7", args, cwd=cwd, env={**os.environ, "MPLBACKEND": "Agg"},
                          timeout=timeout)


def examples(count: int) -> int:
    """Example count of a costly property: as given in CI, 25x in the nightly profile."""
    return count * (25 if PROFILE == "nightly" else 1)

FS = 125.0
ACC_BOUND = 40.0   # m/s^2, the wide input bounds of the workspace invariant
RATE_BOUND = 5.0   # rad/s


@pytest.fixture
def params() -> ClassicalMcaParams:
    return ClassicalMcaParams()


@st.composite
def motion_segment(draw, samples: int, bound: float) -> np.ndarray:
    """One axis's piece of signal: a step, ramp, sine or spike train within +-bound."""
    kind = draw(st.sampled_from(["step", "ramp", "sine", "spikes", "zero"]))
    amplitude = draw(st.floats(-bound, bound))
    k = np.arange(samples)
    if kind == "step":
        return np.full(samples, amplitude)
    if kind == "ramp":
        return amplitude * k / max(samples - 1, 1)
    if kind == "sine":
        freq = draw(st.floats(0.02, 10.0))
        return amplitude * np.sin(2 * math.pi * freq * k / FS)
    if kind == "spikes":
        out = np.zeros(samples)
        every = draw(st.integers(5, 200))
        out[::every] = amplitude
        return out
    return np.zeros(samples)


@st.composite
def vehicle_motion(draw, max_seconds: float = 20.0, segments: int = 4) -> np.ndarray:
    """A (K, 6) vehicle motion (specific force, angular velocity) departing from rest
    (0, 0, g, 0, 0, 0) by at most 40 m/s^2 and 5 rad/s, built from random steps, ramps,
    sines and spikes per axis."""
    pieces = []
    for _ in range(draw(st.integers(1, segments))):
        samples = draw(st.integers(10, int(max_seconds * FS / segments)))
        columns = [draw(motion_segment(samples, ACC_BOUND if j < 3 else RATE_BOUND))
                   for j in range(6)]
        pieces.append(np.column_stack(columns))
    departure = np.vstack(pieces)
    return departure + [0.0, 0.0, STANDARD_GRAVITY, 0.0, 0.0, 0.0]


@st.composite
def mca_params(draw) -> ClassicalMcaParams:
    """A parameter set far from the defaults that passes validation: gains, modes, cut-offs,
    sigmoid bands, follower gains, tilt budgets and limits, sample rate."""
    from sp7_drake.mca.validate import problems_of

    p = ClassicalMcaParams(sample_rate_hz=draw(st.sampled_from([60.0, 125.0, 250.0])))
    pole = st.floats(0.05, 15.0)
    for axis in ("surge", "sway", "heave", "roll", "pitch", "yaw"):
        s = getattr(p.scaling, axis)
        s.mode = draw(st.sampled_from(["linear", "knee"]))
        s.gain = draw(st.floats(0.01, 2.0))
        s.knee_min, s.knee_max = -draw(st.floats(0.0, 10.0)), draw(st.floats(0.01, 10.0))
        s.knee_factor = draw(st.floats(0.0, 1.0))
    for axis in ("surge", "sway", "heave"):
        t = getattr(p.translational, axis)
        t.highpass_poles_rad_s = [draw(pole) for _ in range(3)]
        t.velocity_limit_m_s = draw(st.floats(0.01, 5.0))
        t.sigmoid_alpha_1_m = draw(st.floats(1.0, 500.0))
        t.return_gain_1_s = draw(st.floats(0.05, 10.0))
    for axis in ("roll", "pitch", "yaw"):
        r = getattr(p.rotational, axis)
        r.highpass_poles_rad_s = [draw(pole) for _ in range(2)]
        r.rate_limit_rad_s = draw(st.floats(0.01, 5.0))
        r.sigmoid_alpha_1_rad = draw(st.floats(0.5, 500.0))
        r.return_gain_1_s = draw(st.floats(0.05, 10.0))
    p.tilt.exact = draw(st.booleans())
    for axis, room in (("roll", 5.0), ("pitch", 7.0)):
        t = getattr(p.tilt, axis)
        t.lowpass_poles_rad_s = [draw(pole) for _ in range(3)]
        t.max_angle_deg = draw(st.floats(0.0, room - 0.1))
        t.rate_limit_deg_s = draw(st.floats(0.1, 30.0))
        t.acceleration_limit_deg_s2 = draw(st.floats(0.01, 1e4))
    assume(not problems_of(p))
    return p


PRESCRIBED_LOWER = (-0.050, -0.055, 0.396, -math.radians(5), -math.radians(7), -math.pi)
PRESCRIBED_UPPER = (0.050, 0.055, 0.451, math.radians(5), math.radians(7), math.pi)


@st.composite
def prescribed_pose(draw) -> np.ndarray:
    """A task pose (x, y, z, roll, pitch, yaw) inside the prescribed box (Table 2.1)."""
    return np.array([draw(st.floats(lo, hi)) for lo, hi in
                     zip(PRESCRIBED_LOWER, PRESCRIBED_UPPER)])


SLOW_FIRST = ("test_readme_commands.py", "test_script_smoke.py", "test_analyses.py")
"""Test files whose tests take the longest: run first, so that the suite's workers finish
together instead of one working through them alone at the end."""


def pytest_collection_modifyitems(config, items):
    items.sort(key=lambda item: item.path.name not in SLOW_FIRST)
