"""Figures of an MCA run (matplotlib, headless): each returns a Figure, the caller saves it."""

from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from sp7_drake.figure_layout import fixed_layout  # noqa: E402
from sp7_drake.mca.params import TILT_AXES, ClassicalMcaParams, box_si  # noqa: E402
from sp7_drake.mca.simulate import McaRun  # noqa: E402
from sp7_drake.mca.summary import POSE_AXES, tilt_rates, workspace_use  # noqa: E402
from sp7_drake.mca.tilt_limiter import ACTIVE_TOLERANCE_DEG  # noqa: E402
from sp7_drake.units import REST_SPECIFIC_FORCE  # noqa: E402

_INPUT_LABELS = ("fx [m/s²]", "fy [m/s²]", "fz [m/s²]", "ωx [deg/s]", "ωy [deg/s]", "ωz [deg/s]")
_POSE_LABELS = ("x [mm]", "y [mm]", "z [mm]", "roll [deg]", "pitch [deg]", "yaw [deg]")
_POSE_SCALE = (1e3, 1e3, 1e3, math.degrees(1), math.degrees(1), math.degrees(1))


def input_vs_reference(params: ClassicalMcaParams, run: McaRun, title: str) -> plt.Figure:
    """Per axis: the vehicle input (left axis) and the platform reference (right axis) with
    the prescribed workspace limits."""
    fig, axes = plt.subplots(6, 1, figsize=(11, 13), sharex=True)
    box = box_si(params.workspace)
    for j, ax in enumerate(axes):
        scale_in = 1.0 if j < 3 else math.degrees(1)
        ax.plot(run.t, run.vehicle_motion[:, j] * scale_in, color="0.55", lw=1.0)
        ax.set_ylabel(_INPUT_LABELS[j], color="0.35")
        ax.grid(alpha=0.3)
        right = ax.twinx()
        right.plot(run.t, run.platform_reference[:, j] * _POSE_SCALE[j], color="tab:blue",
                   lw=1.4)
        if j in (3, 4):
            right.plot(run.t, run.tilt[:, j - 3] * _POSE_SCALE[j], color="tab:orange", lw=1.0,
                       ls="--")
        lo, hi = box[POSE_AXES[j]]
        for limit in (lo, hi):
            right.axhline(limit * _POSE_SCALE[j], color="tab:red", lw=0.8, ls=":")
        right.set_ylabel(_POSE_LABELS[j], color="tab:blue")
        # Both axes symmetric about their rest value (specific force (0, 0, g)), so that the
        # input at rest and the neutral pose sit on the same line.
        rest = REST_SPECIFIC_FORCE[j] if j < 3 else 0.0
        peak = float(np.max(np.abs(run.vehicle_motion[:, j] * scale_in - rest),
                            initial=0.0)) or 1.0
        ax.set_ylim(rest - 1.1 * peak, rest + 1.1 * peak)
        centre, half = 0.5 * (lo + hi), 0.55 * (hi - lo)
        right.set_ylim((centre - half) * _POSE_SCALE[j], (centre + half) * _POSE_SCALE[j])
    handles = [plt.Line2D([], [], color="0.55", lw=1.0),
               plt.Line2D([], [], color="tab:blue", lw=1.4),
               plt.Line2D([], [], color="tab:orange", lw=1.0, ls="--"),
               plt.Line2D([], [], color="tab:red", ls=":", lw=0.8)]
    fig.legend(handles, ["vehicle input (left axis)", "platform reference (right axis)",
                         "of which tilt", "prescribed workspace"],
               loc="upper center", ncol=4, fontsize=9, bbox_to_anchor=(0.5, 0.965))
    axes[-1].set_xlabel("t [s]")
    fig.suptitle(title, y=0.993)
    fixed_layout(fig, right=0.85, top=0.85, hspace=0.12)
    return fig


def tilt_against_threshold(params: ClassicalMcaParams, run: McaRun, title: str,
                           target: np.ndarray, activity: dict) -> plt.Figure:
    """Per tilt axis: the tilt rate against the perception threshold (top) and, below, the
    tilt the low-passed specific force asks for against the tilt the limiter lets through,
    with the stretches where the limiter holds it back shaded and what that costs."""
    rate, _ = tilt_rates(run.tilt, params.dt)
    fig, axes = plt.subplots(2, 2, figsize=(11, 6.5), sharex=True)
    for i, axis in enumerate(TILT_AXES):
        limits, act = getattr(params.tilt, axis), activity[axis]
        top, bottom = axes[0, i], axes[1, i]
        top.plot(run.t, np.degrees(rate[:, i]), color="tab:blue", lw=1.0)
        for sign in (1, -1):
            top.axhline(sign * limits.rate_limit_deg_s, color="tab:red", ls="--", lw=0.9,
                        label=f"threshold ±{limits.rate_limit_deg_s:g}" if sign > 0 else None)
        top.set_ylabel(f"{axis} tilt rate [deg/s]")
        top.legend(loc="upper right", fontsize=8)
        bottom.plot(run.t, np.degrees(target[:, i]), color="0.45", lw=1.0, ls="--",
                    label="asked for by the low-passed specific force")
        bottom.plot(run.t, np.degrees(run.tilt[:, i]), color="tab:orange", lw=1.3,
                    label=f"tilt (rate <= {limits.rate_limit_deg_s:g} deg/s, acceleration <= "
                          f"{limits.acceleration_limit_deg_s2:g} deg/s²)")
        shortfall = np.abs(target[:, i] - run.tilt[:, i])
        active = shortfall > np.radians(ACTIVE_TOLERANCE_DEG)
        bottom.fill_between(run.t, 0, 1, where=active, transform=bottom.get_xaxis_transform(),
                            color="tab:red", alpha=0.12, lw=0, label="limiter active")
        bottom.set_ylabel(f"{axis} tilt [deg]")
        bottom.text(0.01, 0.97, f"limiter active {act.active_percent:.0f} % of the time, "
                    f"{act.episodes} stretch{'es' if act.episodes != 1 else ''}, longest "
                    f"{act.longest_s:.1f} s\nlag {act.lag_s:.2f} s, largest shortfall "
                    f"{act.max_shortfall_deg:.2f} deg", transform=bottom.transAxes,
                    fontsize=8, va="top",
                    bbox={"facecolor": "white", "alpha": 0.8, "lw": 0})
        for ax in (top, bottom):
            ax.grid(alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    handles, labels = axes[1, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper center", ncol=3, fontsize=8,
               bbox_to_anchor=(0.5, 0.955))
    fig.suptitle(title, y=0.99)
    fixed_layout(fig, left=0.75, top=0.85, hspace=0.12)
    return fig


def workspace_use_figure(params: ClassicalMcaParams, run: McaRun, title: str) -> plt.Figure:
    """Use of each axis's room over time and its peak, against 100 % (the box)."""
    use = workspace_use(params, run.platform_reference[:, 0:6])
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(11, 7),
                                      gridspec_kw={"height_ratios": [2, 1]})
    for j, axis in enumerate(POSE_AXES):
        top.plot(run.t, use[:, j], lw=1.0, label=axis)
    top.axhline(100.0, color="tab:red", ls="--", lw=0.9, label="prescribed workspace")
    top.set_xlabel("t [s]")
    top.set_ylabel("use of the room [%]")
    top.set_ylim(0, 110)
    top.grid(alpha=0.3)
    top.legend(ncol=7, fontsize=8, loc="upper right")
    peaks = use.max(axis=0, initial=0.0)
    bars = bottom.bar(POSE_AXES, peaks, color=["tab:red" if p >= 99.9 else "tab:blue"
                                                for p in peaks])
    bottom.bar_label(bars, fmt="%.0f %%", fontsize=8)
    bottom.axhline(100.0, color="tab:red", ls="--", lw=0.9)
    bottom.set_ylabel("peak use [%]")
    bottom.set_ylim(0, 115)
    fig.suptitle(title)
    fixed_layout(fig, left=0.75, hspace=0.3)
    return fig


def figures(params: ClassicalMcaParams, run: McaRun, title: str, target: np.ndarray,
            activity: dict) -> dict[str, plt.Figure]:
    """The run's figures by file name (target and activity: sp7_drake.mca.tilt_limiter)."""
    return {
        "input_vs_reference.png": input_vs_reference(params, run, title),
        "tilt.png": tilt_against_threshold(params, run, title, target, activity),
        "workspace_use.png": workspace_use_figure(params, run, title),
    }
