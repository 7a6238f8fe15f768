"""Bode plots of every MCA channel filter: the discrete bilinear filter against its
continuous transfer function, for a parameter file (default: the shipped defaults).

Run: .venv/bin/python analyses/filter_response.py [--params FILE] [--out DIR]
Writes DIR/filter_response.png (default DIR: outputs/analyses) and prints, per filter, the
largest magnitude difference [dB] below a tenth of the Nyquist frequency.
"""

from __future__ import annotations

import argparse
import dataclasses
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy import signal  # noqa: E402

from sp7_drake.mca import filters  # noqa: E402
from sp7_drake.mca.loading import load_mca_params  # noqa: E402
from sp7_drake.mca.params import (  # noqa: E402
    ROTATION_AXES, TILT_AXES, TRANSLATION_AXES, ClassicalMcaParams)


@dataclasses.dataclass(frozen=True)
class FilterResponse:
    name: str                 # e.g. "translational surge HP3"
    poles_rad_s: tuple
    w_rad_s: np.ndarray       # frequencies [rad/s]
    discrete: np.ndarray      # complex response of the discrete filter
    continuous: np.ndarray    # complex response of the continuous filter

    def max_db_error(self, below_rad_s: float) -> float:
        """Largest |magnitude difference| [dB] below below_rad_s, where the response is above
        -100 dB (deeper in the stop band both are rounding noise)."""
        keep = (self.w_rad_s <= below_rad_s) & (np.abs(self.continuous) > 1e-5)
        return float(np.max(np.abs(20 * np.log10(np.abs(self.discrete[keep]) /
                                                  np.abs(self.continuous[keep])))))


def channel_responses(params: ClassicalMcaParams, points: int = 400) -> list[FilterResponse]:
    """The frequency response of each channel's filter, discrete and continuous."""
    fs = params.sample_rate_hz
    w = np.logspace(-2, np.log10(0.999 * np.pi * fs), points)
    specs = (
        [(f"translational {a} HP3", getattr(params.translational, a).highpass_poles_rad_s,
          filters.highpass3_coefficients, filters.continuous_highpass) for a in TRANSLATION_AXES]
        + [(f"rotational {a} HP2", getattr(params.rotational, a).highpass_poles_rad_s,
            filters.highpass2_coefficients, filters.continuous_highpass) for a in ROTATION_AXES]
        + [(f"tilt {a} LP3", getattr(params.tilt, a).lowpass_poles_rad_s,
            filters.lowpass3_coefficients, filters.continuous_lowpass) for a in TILT_AXES])
    out = []
    for name, poles, design, continuous in specs:
        b, a = design(poles, fs)
        _, h_d = signal.freqz(b, a, worN=w, fs=2 * np.pi * fs)
        _, h_c = signal.freqs(*continuous(poles), worN=w)
        out.append(FilterResponse(name, tuple(poles), w, h_d, h_c))
    return out


def bode_figure(responses: list[FilterResponse], fs: float, columns: int = 4) -> plt.Figure:
    """Magnitude over phase for each filter, `columns` filters per row."""
    rows = -(-len(responses) // columns)
    fig, axes = plt.subplots(2 * rows, columns, figsize=(3.6 * columns, 3.2 * rows),
                             squeeze=False)
    nyquist = np.pi * fs
    for j, r in enumerate(responses):
        mag, phase = axes[2 * (j // columns), j % columns], axes[2 * (j // columns) + 1, j % columns]
        mag.semilogx(r.w_rad_s, 20 * np.log10(np.abs(r.continuous)), color="0.3", lw=2.2,
                     label="continuous")
        mag.semilogx(r.w_rad_s, 20 * np.log10(np.abs(r.discrete)), color="tab:orange", lw=1.1,
                     ls="--", label=f"bilinear, {fs:g} Hz")
        phase.semilogx(r.w_rad_s, np.degrees(np.unwrap(np.angle(r.continuous))), color="0.3",
                       lw=2.2)
        phase.semilogx(r.w_rad_s, np.degrees(np.unwrap(np.angle(r.discrete))),
                       color="tab:orange", lw=1.1, ls="--")
        for ax in (mag, phase):
            ax.axvline(nyquist, color="tab:red", lw=0.8, ls=":")
            ax.grid(alpha=0.3, which="both")
        mag.set_title(f"{r.name}: poles {', '.join(f'{p:g}' for p in r.poles_rad_s)} rad/s",
                      fontsize=9)
        mag.set_ylim(-100, 10)
        mag.set_ylabel("magnitude [dB]", fontsize=8)
        phase.set_ylabel("phase [deg]", fontsize=8)
        phase.set_xlabel("ω [rad/s]", fontsize=8)
        if j == 0:
            mag.legend(fontsize=7, loc="lower right")
    for j in range(len(responses), rows * columns):
        axes[2 * (j // columns), j % columns].set_visible(False)
        axes[2 * (j // columns) + 1, j % columns].set_visible(False)
    fig.suptitle("MCA channel filters: discrete (bilinear) vs continuous transfer function; "
                 "red: Nyquist")
    fig.tight_layout()
    return fig


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--params", type=pathlib.Path)
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("outputs/analyses"))
    args = parser.parse_args(argv)
    params = load_mca_params(args.params) if args.params else ClassicalMcaParams()
    responses = channel_responses(params)
    args.out.mkdir(parents=True, exist_ok=True)
    fig = bode_figure(responses, params.sample_rate_hz)
    path = args.out / "filter_response.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    tenth = 0.1 * np.pi * params.sample_rate_hz
    for r in responses:
        print(f"{r.name:26s} max |discrete - continuous| below {tenth:.0f} rad/s (> -100 dB): "
              f"{r.max_db_error(tenth):.3f} dB")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
