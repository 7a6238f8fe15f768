"""Shared fixtures and hypothesis strategies (valid values by construction)."""

import math
import os

import numpy as np
import pytest
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

from sp7_drake.mca.params import ClassicalMcaParams

settings.register_profile("ci", deadline=None, max_examples=40, derandomize=True,
                          suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("dev", deadline=None, max_examples=40,
                          suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("nightly", deadline=None, max_examples=1000,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "dev"))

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
    """A (K, 6) vehicle motion within |a| <= 40 m/s^2, |w| <= 5 rad/s, built from random
    steps, ramps, sines and spikes per axis."""
    pieces = []
    for _ in range(draw(st.integers(1, segments))):
        samples = draw(st.integers(10, int(max_seconds * FS / segments)))
        columns = [draw(motion_segment(samples, ACC_BOUND if j < 3 else RATE_BOUND))
                   for j in range(6)]
        pieces.append(np.column_stack(columns))
    return np.vstack(pieces)
