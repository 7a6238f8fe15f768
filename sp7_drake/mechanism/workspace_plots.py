"""Figures of the workspace (matplotlib, headless): each returns a Figure, the caller saves it.

envelope_figure: the 2-D projections of the reachable envelope (thesis Fig. 2.9 style), the
reachable region shaded, the usable part (within the margins) darker, the prescribed box and
Table 2.1's entire-envelope column drawn. margins_figure: histograms of the margins over the
sampled prescribed box with the thresholds.
"""

from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Patch, Rectangle  # noqa: E402

from sp7_drake.mechanism.workspace import (HEXAPOD_AXES, Box, Envelope, Margins,  # noqa: E402
                                           PoseMeasures)

_SCALE = (1e3, 1e3, 1e3, math.degrees(1.0), math.degrees(1.0))
_UNIT = ("mm", "mm", "mm", "deg", "deg")


def _label(axis: int) -> str:
    return f"{HEXAPOD_AXES[axis]} [{_UNIT[axis]}]"


def _rectangle(box: Box, i: int, j: int, **style) -> Rectangle:
    lo = (box.lower[i] * _SCALE[i], box.lower[j] * _SCALE[j])
    return Rectangle(lo, (box.upper[i] - box.lower[i]) * _SCALE[i],
                     (box.upper[j] - box.lower[j]) * _SCALE[j], fill=False, **style)


def envelope_figure(envelope: Envelope, prescribed: Box, target: Box, title: str) -> plt.Figure:
    """One panel per projection: reachable (light), usable (dark), prescribed box (red),
    entire-envelope target (dashed black), neutral pose (cross)."""
    n = len(envelope.projections)
    cols = 3
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.6 * cols, 4.2 * rows), squeeze=False)
    for ax, proj in zip(axes.ravel(), envelope.projections):
        i, j = proj.axes
        level = proj.reachable.astype(float) + proj.usable.astype(float)
        if level.max() > 0.0:  # contourf warns about an empty region
            ax.contourf(proj.u * _SCALE[i], proj.v * _SCALE[j], level, levels=[0.5, 1.5, 2.5],
                        colors=["#c6dbef", "#4292c6"])
        ax.add_patch(_rectangle(prescribed, i, j, ec="tab:red", lw=1.8))
        ax.add_patch(_rectangle(target, i, j, ec="black", lw=1.0, ls="--"))
        ax.plot(envelope.neutral[i] * _SCALE[i], envelope.neutral[j] * _SCALE[j], "k+", ms=8)
        ax.set_xlabel(_label(i))
        ax.set_ylabel(_label(j))
        ax.grid(alpha=0.3)
    for ax in axes.ravel()[n:]:
        ax.axis("off")
    handles = [Patch(color="#c6dbef", label="reachable"),
               Patch(color="#4292c6", label="within the margins"),
               Patch(fc="none", ec="tab:red", lw=1.8, label="prescribed box (Table 2.1)"),
               Patch(fc="none", ec="black", ls="--", label="entire envelope (Table 2.1)")]
    fig.legend(handles=handles, loc="lower center", ncol=4, frameon=False)
    fig.suptitle(title + " (other axes at neutral)")
    fig.tight_layout(rect=(0, 0.05, 1, 0.96))
    return fig


def margins_figure(measures: PoseMeasures, margins: Margins, title: str,
                   certified: tuple[float, float, float, float] | None = None) -> plt.Figure:
    """Histograms over the sampled box of crank-limit margin [deg], worst transmission,
    sigma_min and condition number, each with its threshold and, if given, the bound the
    certificate proved for the whole box (same order)."""
    ok = measures.reachable
    panels = (("crank-limit margin [deg]", np.degrees(measures.crank_margin[ok]),
               margins.crank_limit_deg),
              ("worst transmission |u.t| [-]", measures.transmission_min[ok],
               margins.transmission),
              ("sigma_min (scaled Jacobian) [-]", measures.sigma_min[ok], margins.sigma_min),
              ("condition number [-]", measures.condition[ok], margins.condition))
    fig, axes = plt.subplots(1, 4, figsize=(17, 3.8))
    for k, (ax, (name, values, threshold)) in enumerate(zip(axes, panels)):
        ax.hist(values, bins=60, color="#4292c6")
        ax.axvline(threshold, color="tab:red", ls="--", label=f"margin {threshold:g}")
        if certified is not None and math.isfinite(certified[k]):
            ax.axvline(certified[k], color="tab:green", ls=":", lw=2,
                       label=f"certified, whole box: {certified[k]:.3g}")
        ax.set_xlabel(name)
        ax.legend(loc="best", fontsize=8)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("sampled poses")
    fig.suptitle(f"{title}: {int(ok.sum())} of {len(ok)} sampled poses reachable")
    fig.tight_layout()
    return fig
