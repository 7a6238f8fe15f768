"""Discrete filters: every coefficient against scipy.signal.bilinear, every frequency
response against the continuous transfer function."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy import signal

from sp7_drake.mca import filters
from sp7_drake.mca.channels import iir_step

FS_VALUES = st.sampled_from([60.0, 125.0, 250.0, 1000.0])


@st.composite
def poles_below_nyquist(draw, order: int):
    fs = draw(FS_VALUES)
    nyquist = np.pi * fs
    # Below ~0.1 rad/s scipy itself warns that the low-pass numerator is badly conditioned.
    poles = [draw(st.floats(0.1, 0.9 * nyquist)) for _ in range(order)]
    return poles, fs


DESIGNS = {
    "highpass3": (filters.highpass3_coefficients, filters.continuous_highpass, 3),
    "highpass2": (filters.highpass2_coefficients, filters.continuous_highpass, 2),
    "lowpass3": (filters.lowpass3_coefficients, filters.continuous_lowpass, 3),
}


@pytest.mark.parametrize("name", DESIGNS)
@given(data=st.data())
def test_coefficients_equal_scipy_bilinear(name, data):
    design, continuous, order = DESIGNS[name]
    poles, fs = data.draw(poles_below_nyquist(order))
    b, a = design(poles, fs)
    b_ref, a_ref = signal.bilinear(*continuous(poles), fs=fs)
    np.testing.assert_allclose(b, b_ref, rtol=1e-9, atol=1e-14)
    np.testing.assert_allclose(a, a_ref, rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("name", DESIGNS)
@given(data=st.data())
def test_frequency_response_equals_continuous_at_warped_frequency(name, data):
    design, continuous, order = DESIGNS[name]
    poles, fs = data.draw(poles_below_nyquist(order))
    b, a = design(poles, fs)
    w_digital = np.linspace(0.01, 0.99, 50) * np.pi * fs  # rad/s
    _, h_discrete = signal.freqz(b, a, worN=w_digital, fs=2 * np.pi * fs)
    w_analog = 2 * fs * np.tan(w_digital / (2 * fs))  # the bilinear map's frequency warping
    _, h_continuous = signal.freqs(*continuous(poles), worN=w_analog)
    np.testing.assert_allclose(h_discrete, h_continuous, rtol=1e-6, atol=1e-9)


@pytest.mark.parametrize("name", DESIGNS)
def test_frequency_response_matches_continuous_well_below_nyquist(name):
    design, continuous, _ = DESIGNS[name]
    poles = [4.0, 4.0, 1.0] if name != "highpass2" else [2.0, 2.0]
    fs = 125.0
    b, a = design(poles, fs)
    w = np.logspace(-2, 1, 40)  # 0.01 .. 10 rad/s, far below 393 rad/s
    _, h_d = signal.freqz(b, a, worN=w, fs=2 * np.pi * fs)
    _, h_c = signal.freqs(*continuous(poles), worN=w)
    np.testing.assert_allclose(np.abs(h_d), np.abs(h_c), rtol=2e-3, atol=1e-12)


@given(data=st.data())
def test_highpass_dc_gain_is_zero_and_lowpass_dc_gain_is_one(data):
    """Run the filters the MCA runs (iir_step) on a constant input until they settle."""
    poles3, fs = data.draw(poles_below_nyquist(3))
    poles3 = [max(p, 1.0) for p in poles3]  # settle within the horizon below
    steps = int(60 * fs)
    for design, poles, dc in ((filters.highpass3_coefficients, poles3, 0.0),
                              (filters.highpass2_coefficients, poles3[:2], 0.0),
                              (filters.lowpass3_coefficients, poles3, 1.0)):
        b, a = design(poles, fs)
        w = np.zeros(len(a) - 1)
        y = [iir_step(b, a, w, 1.0) for _ in range(steps)][-1]
        # sum(a) is small and formed by cancellation: the DC gain carries a rounding error
        # of order eps * sum|a| / sum(a) (1e-8 for three 1 rad/s poles at 250 Hz).
        tolerance = max(1e-9, 1e-13 * np.sum(np.abs(a)) / np.sum(a))
        assert y == pytest.approx(dc, abs=tolerance), (design.__name__, poles, fs)


def test_printed_equation_2_2_numerator_is_wrong():
    """The thesis prints (1 - 3z^-2 + 3z^-2 - z^-3); the bilinear transform gives
    (1 - 3z^-1 + 3z^-2 - z^-3) (erratum)."""
    b, a = filters.highpass3_coefficients([4.0, 4.0, 1.0], 125.0)
    b_ref, _ = signal.bilinear(*filters.continuous_highpass([4.0, 4.0, 1.0]), fs=125.0)
    np.testing.assert_allclose(b / b[0], [1, -3, 3, -1], atol=1e-12)
    np.testing.assert_allclose(b, b_ref, rtol=1e-12)


@pytest.mark.parametrize("poles", [[-1.0, 2.0, 3.0], [0.0, 1.0, 1.0], [np.nan, 1.0, 1.0]])
def test_invalid_poles_are_refused(poles):
    with pytest.raises(ValueError, match="> 0"):
        filters.highpass3_coefficients(poles, 125.0)
