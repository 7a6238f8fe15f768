"""The files of `sp7 replay`: joints.csv, comparison.png and summary.json."""

from __future__ import annotations

import dataclasses
import json
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from sp7_drake.drives.params import ActuatorParams  # noqa: E402
from sp7_drake.mechanism.plant import ACTUATED_JOINTS  # noqa: E402
from sp7_drake.outputs import json_safe, write_csv  # noqa: E402
from sp7_drake.replay.compare import compare, ramps, stops  # noqa: E402
from sp7_drake.replay.run import ReplayRun  # noqa: E402

JOINT_COLUMNS = (("t",) + tuple(f"q{j}" for j in range(1, 8))
                 + tuple(f"real_q{j}" for j in range(1, 8))
                 + tuple(f"real_qref{j}" for j in range(1, 8)))
ZOOM_BEFORE_S, ZOOM_AFTER_S = 0.5, 2.0


def drives_in_use(actuators: ActuatorParams, source: str) -> dict:
    """The drive laws and their parameters, as the summary reports them."""
    def law(drive):
        fields = dataclasses.asdict(drive)
        keep = (("law", "position_gain_1_s", "velocity_feedforward", "velocity_gain_nm_s_rad",
                 "velocity_integral_gain_nm_rad", "delay_s") if drive.law == "servo"
                else ("law", "kp", "ki", "kd", "delay_s"))
        return {k: fields[k] for k in keep}
    return {"source": source, "crank": law(actuators.crank), "seat": law(actuators.seat)}


def replay_summary(run: ReplayRun, actuators: ActuatorParams, drives_source: str) -> dict:
    log = run.log
    summary = {
        "log": log.path, "frames": log.frames, "duration_s": float(log.t[-1]),
        "log_notes": list(log.notes), "targets": run.kind, "targets_sent": run.targets_sent,
        "build_s": run.build_s, "replay_wall_s": run.wall_s,
        "realtime_factor": float(log.t[-1]) / run.wall_s if run.wall_s > 0 else None,
        "events": {kind: sum(e.kind == kind for e in run.events)
                   for kind in sorted({e.kind for e in run.events})},
    }
    summary.update(compare(log.t, run.q, log.q, log.qref, log.qdotref))
    summary["drives"] = drives_in_use(actuators, drives_source)
    return json_safe(summary)


def _zoom_windows(run: ReplayRun, j: int) -> list[tuple[str, float, float]]:
    """Where joint j's motion starts and stops (from the log's reference)."""
    t, log = run.log.t, run.log
    out = []
    for start, _ in ramps(t, log.qref[:, j], log.qdotref[:, j])[:1]:
        out.append(("start", t[start] - ZOOM_BEFORE_S, t[start] + ZOOM_AFTER_S))
    for k in stops(t, log.qref[:, j])[-1:]:
        out.append(("stop", t[k] - ZOOM_BEFORE_S, t[k] + ZOOM_AFTER_S))
    return out


def comparison_figure(run: ReplayRun, title: str) -> plt.Figure:
    """Per joint: real, twin and the log's reference, and twin - real, over the whole log
    and zoomed on where the moving joints start and stop."""
    t, log = run.log.t, run.log
    zooms = {j: _zoom_windows(run, j) for j in range(7)}
    columns = 1 + max(len(z) for z in zooms.values())
    fig, axes = plt.subplots(14, columns, figsize=(5.2 * columns, 24), squeeze=False,
                             gridspec_kw={"height_ratios": [1.4, 1] * 7})
    for j, name in enumerate(ACTUATED_JOINTS):
        windows = [("whole log", t[0], t[-1])] + zooms[j]
        for c in range(columns):
            value, difference = axes[2 * j, c], axes[2 * j + 1, c]
            if c >= len(windows):
                value.axis("off")
                difference.axis("off")
                continue
            label, lo, hi = windows[c]
            inside = (t >= lo) & (t <= hi)
            value.plot(t[inside], np.degrees(log.qref[inside, j]), color="0.6", lw=0.8,
                       drawstyle="steps-post", label="reference (log)")
            value.plot(t[inside], np.degrees(log.q[inside, j]), color="tab:blue", lw=1.0,
                       label="real")
            value.plot(t[inside], np.degrees(run.q[inside, j]), color="tab:orange", lw=1.0,
                       ls="--", label="twin")
            difference.plot(t[inside], np.degrees(run.q[inside, j] - log.q[inside, j]),
                            color="tab:red", lw=0.8)
            difference.axhline(0.0, color="0.5", lw=0.5)
            value.set_title(f"{name}: {label}", fontsize=9)
            value.set_ylabel("angle [deg]", fontsize=8)
            difference.set_ylabel("twin - real [deg]", fontsize=8)
            for ax in (value, difference):
                ax.grid(alpha=0.3)
                ax.tick_params(labelsize=7)
                ax.set_xlim(lo, hi)
            if j == 0 and c == 0:
                value.legend(fontsize=7, loc="best")
    for c in range(columns):
        axes[-1, c].set_xlabel("t [s] from the log's first frame")
    fig.suptitle(title)
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    return fig


def write_replay(out: pathlib.Path, run: ReplayRun, summary: dict) -> None:
    """joints.csv, comparison.png and summary.json into out (a staging folder)."""
    log = run.log
    write_csv(out / "joints.csv", np.column_stack([log.t, run.q, log.q, log.qref]),
              JOINT_COLUMNS)
    seat = summary["joints"]["seat_yaw"]
    title = (f"{pathlib.Path(log.path).name}: twin vs real SP7 ({run.kind} targets); "
             f"seat RMS {seat['rms_deg']:.3f} deg")
    fig = comparison_figure(run, title)
    fig.savefig(out / "comparison.png", dpi=80)
    plt.close(fig)
    (out / "summary.json").write_text(json.dumps(summary, indent=2, allow_nan=False) + "\n")


def summary_lines(summary: dict) -> list[str]:
    """What `sp7 replay` prints."""
    lines = []
    for name, entry in summary["joints"].items():
        lag = entry["lag_s"]
        lines.append(f"  {name:9s} twin - real RMS {entry['rms_deg']:.4f} deg, max "
                     f"{entry['max_deg']:.3f} deg" + (f", lag {1e3 * lag:.1f} ms"
                                                      if lag is not None else ""))
    for ramp in summary["ramps"]:
        lines.append(f"  {ramp['joint']} ramp {ramp['rate_deg_s']:.2f} deg/s from "
                     f"{ramp['t_start_s']:.2f} s: lead real {ramp['real_lead_deg']:+.3f} / twin "
                     f"{ramp['twin_lead_deg']:+.3f} deg; start rate real "
                     f"{ramp['real_start_rate_ratio']:.2f}x / twin "
                     f"{ramp['twin_start_rate_ratio']:.2f}x")
    for stop in summary["stops"]:
        lines.append(f"  {stop['joint']} stop at {stop['t_s']:.2f} s "
                     f"({stop['target_deg']:.3f} deg): overshoot real "
                     f"{stop['real_overshoot_deg']:.3f} / twin {stop['twin_overshoot_deg']:.3f} deg")
    return lines
