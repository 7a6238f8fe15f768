"""The files of `sp7 autotune`: best_abstract.yaml, best_params.yaml (the MPC: best_mpc.yaml),
history.csv,
convergence.png, holdout.png and report.json (the tuned set against the shipped one on motions
not used for tuning)."""

from __future__ import annotations

import json
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from sp7_drake.mca.summary import POSE_AXES  # noqa: E402
from sp7_drake.outputs import json_safe, write_csv  # noqa: E402
from sp7_drake.perception.models import CHANNELS  # noqa: E402
from sp7_drake.tuning.abstraction import Abstraction, abstraction_yaml  # noqa: E402
from sp7_drake.tuning.autotune import AutotuneResult, improvement_percent  # noqa: E402
from sp7_drake.tuning.evaluate import Evaluation  # noqa: E402
from sp7_drake.tuning.maps import nearest_abstraction  # noqa: E402

FIGURE_COLUMNS = ("perceived_error_percent", "peak_workspace_use_percent", "peak_tilt_deg",
                  "peak_tilt_rate_deg_s", "peak_tilt_acceleration_deg_s2", "violations")


def history_table(result: AutotuneResult) -> tuple[np.ndarray, tuple[str, ...]]:
    """(rows, columns) of history.csv: one row per evaluation."""
    columns = ("evaluation", "generation", "cost") + FIGURE_COLUMNS + result.space.labels
    rows = []
    for c in result.history:
        row = c.evaluation.row()
        rows.append([c.index, c.generation, c.cost, *(row[k] for k in FIGURE_COLUMNS), *c.x])
    return np.array(rows, dtype=float), columns


def best_abstraction(result: AutotuneResult, params) -> tuple[Abstraction, str]:
    """The best point as abstraction values (space full: the nearest ones) and a note."""
    if result.space.name == "abstraction":
        return Abstraction.from_vector(result.best.x), "found by `sp7 autotune` (space abstraction)"
    nearest = nearest_abstraction(params)
    worst = max(nearest.worst_deviation_percent.values())
    return nearest.abstraction, ("nearest values of the set found by `sp7 autotune` (space full); "
                                 f"its levers differ from these by up to {worst:.0f} %")


def comparison(names: list[str], shipped: list[Evaluation], tuned: list[Evaluation]) -> dict:
    """The held-out figures per motion and overall, shipped against tuned."""
    def figures(e: Evaluation) -> dict:
        return {"perceived_error_percent": e.perceived_error,
                "normalised_rms_error": dict(zip(CHANNELS, e.normalised_rms_error.tolist())),
                "false_cue_percent": dict(zip(CHANNELS, e.false_cue_percent.tolist())),
                "peak_workspace_use_percent": dict(zip(POSE_AXES,
                                                       e.peak_workspace_use_percent.tolist())),
                "peak_tilt_deg": e.peak_tilt_deg, "peak_tilt_rate_deg_s": e.peak_tilt_rate_deg_s,
                "violations": list(e.violations)}
    per_motion = {n: {"shipped": figures(s), "tuned": figures(t)}
                  for n, s, t in zip(names, shipped, tuned)}
    before = float(np.mean([s.perceived_error for s in shipped]))
    after = float(np.mean([t.perceived_error for t in tuned]))
    return {"motions": per_motion, "mean_perceived_error_percent": {"shipped": before,
                                                                    "tuned": after},
            "improvement_percent": improvement_percent(before, after)}


def write_autotune_report(folder: pathlib.Path, result: AutotuneResult, params, holdout: dict,
                          settings: dict) -> dict:
    """Write every file into folder; return report.json's content."""
    abstraction, note = best_abstraction(result, params)
    (folder / "best_abstract.yaml").write_text(abstraction_yaml(abstraction, note, exact=True))
    (folder / result.space.params_file).write_text(
        result.space.params_text(params, abstraction, "`sp7 autotune`'s best set"))
    rows, columns = history_table(result)
    write_csv(folder / "history.csv", rows, columns)
    report = {**settings, "evaluations": len(result.history), "interrupted": result.interrupted,
              "candidates_with_violations": result.violations,
              "tuning": {"shipped_perceived_error_percent": result.shipped.cost,
                         "best_perceived_error_percent": result.best.cost,
                         "best_evaluation": result.best.index},
              "holdout": holdout}
    (folder / "report.json").write_text(json.dumps(json_safe(report), indent=2,
                                                   allow_nan=False) + "\n")
    _convergence_figure(result).savefig(folder / "convergence.png", dpi=110)
    _holdout_figure(holdout).savefig(folder / "holdout.png", dpi=110)
    plt.close("all")
    return report


def _convergence_figure(result: AutotuneResult):
    costs = np.array([c.cost for c in result.history])
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(costs, ".", color="0.6", ms=4, label="candidate")
    ax.plot(np.minimum.accumulate(costs), color="C0", lw=2, label="best so far")
    ax.axhline(result.shipped.cost, color="C3", ls="--", label="shipped set")
    top = np.percentile(costs, 95)
    ax.set_ylim(min(costs.min(), result.shipped.cost) * 0.95, max(top, result.shipped.cost) * 1.05)
    ax.set_xlabel("evaluation")
    ax.set_ylabel("perceived error on the tuning motions [%]")
    ax.set_title(f"sp7 autotune: CMA-ES, space {result.space.name}, seed {result.seed}"
                 + (" (interrupted)" if result.interrupted else ""))
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    return fig


def _holdout_figure(holdout: dict):
    motions = holdout["motions"]
    fig, axes = plt.subplots(1, 4, figsize=(18, 4.5))
    width = 0.38
    for k, (key, axis_names, label) in enumerate((
            ("normalised_rms_error", CHANNELS, "normalised perceived RMS error [-]"),
            ("peak_workspace_use_percent", POSE_AXES, "peak workspace use [%]"))):
        ax = axes[k]
        x = np.arange(len(axis_names))
        for j, which in enumerate(("shipped", "tuned")):
            values = np.mean([[m[which][key][a] for a in axis_names] for m in motions.values()],
                             axis=0) if key == "normalised_rms_error" else \
                np.max([[m[which][key][a] for a in axis_names] for m in motions.values()], axis=0)
            ax.bar(x + (j - 0.5) * width, values, width, label=which,
                   color="C3" if which == "shipped" else "C0")
        ax.set_xticks(x, axis_names)
        ax.set_ylabel(label + (" (mean)" if k == 0 else " (max)"))
        ax.grid(axis="y", alpha=0.3)
        ax.legend()
    names = list(motions)
    x = np.arange(len(names))
    for ax, key, label in ((axes[2], "perceived_error_percent", "perceived error [%]"),
                           (axes[3], "peak_tilt_deg", "peak tilt [deg]")):
        for j, which in enumerate(("shipped", "tuned")):
            ax.bar(x + (j - 0.5) * width, [motions[n][which][key] for n in names], width,
                   label=which, color="C3" if which == "shipped" else "C0")
        ax.set_xticks(x, names, rotation=20)
        ax.set_ylabel(label)
        ax.grid(axis="y", alpha=0.3)
        ax.legend()
    mean, gain = holdout["mean_perceived_error_percent"], holdout["improvement_percent"]
    fig.suptitle(f"Held-out motions: perceived error {mean['shipped']:.2f} % (shipped) -> "
                 f"{mean['tuned']:.2f} % (tuned), {abs(gain):.1f} % "
                 f"{'less' if gain >= 0 else 'more'}")
    fig.tight_layout()
    return fig
