"""perception.png: perceived vehicle motion against perceived platform motion, per channel,
with the false cues shaded and each channel's metrics in its title."""

from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from sp7_drake.figure_layout import fixed_layout  # noqa: E402
from sp7_drake.perception.judge import Perception  # noqa: E402
from sp7_drake.perception.metrics import false_and_missing, thresholds_si  # noqa: E402
from sp7_drake.perception.models import CHANNELS  # noqa: E402

_LABELS = ("f_x [m/s²]", "f_y [m/s²]", "f_z [m/s²]", "ω_x [deg/s]", "ω_y [deg/s]", "ω_z [deg/s]")


def _shade(ax, t: np.ndarray, mask: np.ndarray, colour: str, label: str) -> None:
    edges = np.flatnonzero(np.diff(np.r_[0, mask.astype(int), 0]))
    for n, (a, b) in enumerate(zip(edges[0::2], edges[1::2])):
        ax.axvspan(t[a], t[min(b, len(t) - 1)], color=colour, alpha=0.18, lw=0,
                   label=label if n == 0 else None)


def perception_figure(perception: Perception, thresholds, title: str) -> plt.Figure:
    """Six panels (specific force, angular velocity), departures from rest."""
    limits = thresholds_si(thresholds)
    fig, axes = plt.subplots(6, 1, figsize=(11, 13), sharex=True)
    t = perception.t
    channels = perception.block["channels"]
    for j, (ax, name) in enumerate(zip(axes, CHANNELS)):
        scale = 1.0 if j < 3 else math.degrees(1.0)
        v, p = perception.vehicle[:, j], perception.platform[:, j]
        false, missing = false_and_missing(v, p, limits[j])
        _shade(ax, t, false, "tab:red", "false cue")
        _shade(ax, t, missing, "tab:gray", "missing cue")
        ax.plot(t, v * scale, color="0.2", lw=1.2, label="perceived in the vehicle")
        ax.plot(t, p * scale, color="tab:blue", lw=1.0, label="perceived on the platform")
        for sign in (-1, 1):
            ax.axhline(sign * limits[j] * scale, color="tab:orange", lw=0.7, ls=":")
        m = channels[name]
        r = "n/a" if m["correlation"] is None else f"{m['correlation']:.2f}"
        lag = "n/a" if m["lag_s"] is None else f"{m['lag_s']:.2f} s"
        ax.set_title(f"{name}: RMS error {m['rms_error'] * scale:.3g}, normalised "
                     f"{m['normalised_rms_error']:.2f}, r {r}, lag {lag}, false "
                     f"{m['false_cue_percent']:.1f} %, missing {m['missing_cue_percent']:.1f} %",
                     fontsize=9)
        ax.set_ylabel(_LABELS[j])
        ax.grid(alpha=0.3)
    handles, labels = axes[0].get_legend_handles_labels()
    for ax in axes[1:]:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if lab not in labels:
                handles.append(h)
                labels.append(lab)
    fig.legend(handles, labels, loc="upper center", ncol=4, fontsize=9,
               bbox_to_anchor=(0.5, 0.965))
    axes[-1].set_xlabel("t [s]")
    fig.suptitle(f"{title}: perceived motion ({perception.block['model']}; thresholds dotted), "
                 f"score {perception.block['overall_score_percent']:.0f} %", y=0.993)
    fixed_layout(fig, top=1.15, hspace=0.3)
    return fig
