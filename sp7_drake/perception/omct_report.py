"""The files of `sp7 omct`: omct.csv, omct.png (the OMCT's layout: gain and phase against
frequency, one column per test), sinacori.csv and sinacori.png (the fidelity point at 1 rad/s
of every direct channel)."""

from __future__ import annotations

import csv
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from sp7_drake.perception.omct import TESTS  # noqa: E402

OMCT_COLUMNS = ("test", "input", "output", "frequency_rad_s", "gain", "phase_deg", "amplitude",
                "predicted_gain", "predicted_phase_deg", "linear")
SINACORI_COLUMNS = ("channel", "gain", "phase_distortion_deg", "predicted_gain",
                    "predicted_phase_distortion_deg")
LOW_FIDELITY_GAIN = 0.3
"""Schroeder (1999, NASA/TP-1999-208766): a gain of 0.3 is low fidelity whatever the phase."""
PHASE_GUIDANCE_DEG = 30.0
"""Schroeder (1999): less than 30 deg of phase error at the task frequency."""


def _write_rows(path: pathlib.Path, columns, rows) -> None:
    with open(path, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(columns)
        for row in rows:
            writer.writerow([repr(v) if isinstance(v, float) else v for v in
                             (row[c] for c in columns)])


def sinacori_points(rows: list[dict]) -> list[dict]:
    """Gain and phase distortion at 1 rad/s of the six direct tests."""
    points = []
    for test in TESTS:
        if not test.direct:
            continue
        row = next(r for r in rows if r["test"] == test.name and abs(r["frequency_rad_s"] - 1.0) < 1e-9)
        points.append({"channel": test.name, "gain": row["gain"],
                       "phase_distortion_deg": row["phase_deg"],
                       "predicted_gain": row["predicted_gain"],
                       "predicted_phase_distortion_deg": row["predicted_phase_deg"]})
    return points


def omct_figure(rows: list[dict], title: str) -> plt.Figure:
    fig, axes = plt.subplots(2, len(TESTS), figsize=(2.3 * len(TESTS), 5.6), sharex=True)
    for col, test in enumerate(TESTS):
        rr = [r for r in rows if r["test"] == test.name]
        w = np.array([r["frequency_rad_s"] for r in rr])
        gain = np.array([r["gain"] for r in rr])
        phase = np.array([r["phase_deg"] for r in rr])
        mpc = any(r["linear"] is None for r in rr)
        linear = np.array([r["linear"] is not False for r in rr])
        top, bottom = axes[0, col], axes[1, col]
        top.loglog(w, [r["predicted_gain"] for r in rr], color="0.6", lw=1.0,
                   label="classical MCA (linear prediction)" if mpc else "linear prediction")
        bottom.semilogx(w, [r["predicted_phase_deg"] for r in rr], color="0.6", lw=1.0)
        top.loglog(w, gain, "o-", color="tab:blue", ms=3, lw=1.0,
                   label="measured (MPC)" if mpc else "measured (MCA)")
        bottom.semilogx(w, phase, "o-", color="tab:blue", ms=3, lw=1.0)
        if np.any(~linear):
            top.loglog(w[~linear], gain[~linear], "x", color="tab:red", ms=7, label="nonlinear")
            bottom.semilogx(w[~linear], phase[~linear], "x", color="tab:red", ms=7)
        top.set_title(test.name.replace("_", " "), fontsize=9)
        bottom.set_xlabel("ω [rad/s]", fontsize=8)
        bottom.set_ylim(-200, 200)
        for ax in (top, bottom):
            ax.grid(alpha=0.3, which="both")
            ax.tick_params(labelsize=7)
    axes[0, 0].set_ylabel("gain")
    axes[1, 0].set_ylabel("phase [deg]")
    axes[0, 0].legend(fontsize=7, loc="lower left")
    fig.suptitle(title + " (red x: a saturation or the tilt limiter acted: > 1 % / 1 deg from "
                 "the linear prediction)", fontsize=10)
    fig.tight_layout()
    return fig


def sinacori_figure(points: list[dict], title: str, compare: bool = False) -> plt.Figure:
    """Sinacori's plane; compare: the predicted columns (the classical MCA's) beside."""
    fig, ax = plt.subplots(figsize=(7, 5))
    if compare:
        ax.plot([p["predicted_gain"] for p in points],
                [abs(p["predicted_phase_distortion_deg"]) for p in points], "s", ms=7,
                mfc="none", color="0.5", label="classical MCA")
        for p in points:
            ax.annotate(p["channel"], (p["predicted_gain"], abs(p["predicted_phase_distortion_deg"])),
                        textcoords="offset points", xytext=(5, -10), fontsize=8, color="0.5")
    ax.axvspan(0.0, LOW_FIDELITY_GAIN, color="tab:red", alpha=0.12,
               label=f"gain < {LOW_FIDELITY_GAIN}: low fidelity (Schroeder 1999)")
    ax.axhline(PHASE_GUIDANCE_DEG, color="tab:orange", ls="--", lw=1.0,
               label=f"{PHASE_GUIDANCE_DEG:.0f} deg phase guidance (Schroeder 1999)")
    groups: dict[tuple[float, float], list[str]] = {}
    for p in points:  # channels at the same point (roll and pitch, surge and sway) share a label
        key = (round(p["gain"], 4), round(abs(p["phase_distortion_deg"]), 2))
        groups.setdefault(key, []).append(p["channel"])
    for (gain, phase), names in groups.items():
        ax.plot(gain, phase, "o", ms=7)
        ax.annotate(", ".join(names), (gain, phase), textcoords="offset points",
                    xytext=(5, 5), fontsize=9)
    ax.set_xlim(0.0, 1.1)
    ax.set_ylim(0.0, 180.0)
    ax.set_xlabel("gain at 1 rad/s")
    ax.set_ylabel("|phase distortion| at 1 rad/s [deg]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper right")
    ax.set_title(title + "\n(Sinacori's high/medium regions: see the note in the README)",
                 fontsize=10)
    fig.tight_layout()
    return fig


def write_omct_report(folder: pathlib.Path, rows: list[dict], title: str) -> list[dict]:
    """Write the four files into folder; return the Sinacori points (an MPC's rows carry the
    classical MCA's prediction, drawn beside it)."""
    _write_rows(folder / "omct.csv", OMCT_COLUMNS, rows)
    points = sinacori_points(rows)
    _write_rows(folder / "sinacori.csv", SINACORI_COLUMNS, points)
    compare = any(r["linear"] is None for r in rows)
    for name, fig in (("omct.png", omct_figure(rows, title)),
                      ("sinacori.png", sinacori_figure(points, title, compare))):
        fig.savefig(folder / name, dpi=110)
        plt.close(fig)
    return points
