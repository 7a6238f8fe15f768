"""The model-predictive cueing against the classical washout, judged: every built-in scenario,
the lab's X-Plane recording and a held-out motion through `sp7 mca`'s Diagram with --cueing
classical, mpc and mpc-preview, and the classical set autotuned on the scenarios and the
recording (sp7 autotune's CMA-ES over the abstraction layer: the classical MCA at its best on
them), each run judged by the cueing judge (sp7_drake.perception, Young & Oman).

Held out: the car + flight mix of sp7_drake.motion.holdout, which neither the autotuner nor
the choice of the MPC's shipped weights has seen. (The only real recording in the repository
is the X-Plane flight, which the MPC's weights were chosen on.)

Per input and channel the normalised perceived RMS error; over all inputs the mean of the
specific-force errors (fx, fy), each rotational channel's mean, the overall score, the
reference's peak use of the box and the tilt's peak rate and acceleration (the perception
thresholds: 3 deg/s, 0.3 deg/s^2), and the MPC's step times.

Writes mpc_cueing.csv and mpc_cueing.png into --out.
Run: .venv/bin/python analyses/mpc_cueing.py [--out outputs/mpc_cueing] [--quick]
"""

from __future__ import annotations

import argparse
import math
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from sp7_drake.mca.params import ClassicalMcaParams, box_bounds, neutral_pose  # noqa: E402
from sp7_drake.mca.pipeline import Cueing  # noqa: E402
from sp7_drake.mca.simulate import simulate_mca  # noqa: E402
from sp7_drake.mechanism.geometry import Sp7Geometry  # noqa: E402
from sp7_drake.mpc.params import MpcParams  # noqa: E402
from sp7_drake.perception.judge import judge_cueing  # noqa: E402
from sp7_drake.perception.models import CHANNELS  # noqa: E402
from sp7_drake.perception.params import PerceptionParams  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from perceived_cueing import inputs  # noqa: E402

from sp7_drake.motion.holdout import NAME, car_flight_mix  # noqa: E402

REPO = pathlib.Path(__file__).resolve().parents[1]
KINDS = ("classical", "autotuned", "mpc", "mpc-preview")


def autotuned(motions: dict, perception: PerceptionParams, head: float, evaluations: int):
    """The classical MCA autotuned (sp7_drake.tuning, CMA-ES over the abstraction layer) on
    these very motions: the classical set at its best on them."""
    from sp7_drake.tuning.autotune import autotune
    from sp7_drake.tuning.evaluate import judged_motion
    from sp7_drake.tuning.pool import SetJudge
    from sp7_drake.tuning.space import search_space

    fs = ClassicalMcaParams().sample_rate_hz
    judged = [judged_motion(name, values, fs, perception) for name, values in motions.items()]
    space = search_space("abstraction")
    with SetJudge(judged, perception, head, workers=1) as judge:
        result = autotune(judge, space, evaluations, seed=0)
    print(f"autotuned classical: {evaluations} evaluations, perceived error "
          f"{result.shipped.cost:.2f} % -> {result.best.cost:.2f} %")
    return space.to_params(result.best.x)


def judged_runs(quick: bool = False, evaluations: int = 200) -> list[dict]:
    """One row per (input, cueing): per channel nrmse, score, box use, tilt peaks, timing;
    held_out says whether the input was left out of the tuning."""
    mca, perception = ClassicalMcaParams(), PerceptionParams()
    seat = Sp7Geometry().seat_height_m
    head = seat + perception.head.height_above_seat_m
    lower, upper = box_bounds(mca.workspace)
    neutral = np.array(neutral_pose(mca))
    motions = inputs(mca.sample_rate_hz)
    held_out = {NAME: car_flight_mix(mca.sample_rate_hz).values}
    if quick:
        motions = {name: motions[name][:int(6 * mca.sample_rate_hz)]
                   for name in ("braking", "lane_change")}
        held_out = {NAME: held_out[NAME][int(42 * mca.sample_rate_hz):]}  # the turn, landing
    tuned = autotuned(motions, perception, head, evaluations)
    rows = []
    for name, motion in {**motions, **held_out}.items():
        for kind in KINDS:
            cueing = None if kind in ("classical", "autotuned") else \
                Cueing(kind, MpcParams(), perception, head)
            run = simulate_mca(tuned if kind == "autotuned" else mca, motion, cueing=cueing)
            pose = run.platform_reference[:, 0:6]
            block = judge_cueing(perception, run.t, motion, pose, seat).block
            half = np.where(pose >= neutral, upper - neutral, neutral - lower)
            use = 100.0 * np.abs(pose - neutral) / half
            rate = np.diff(np.vstack([np.zeros((1, 2)), run.tilt]), axis=0) / mca.dt
            acceleration = np.diff(np.vstack([np.zeros((1, 2)), rate]), axis=0) / mca.dt
            row = {"input": name, "cueing": kind, "held_out": name in held_out,
                   "score": block["overall_score_percent"],
                   "peak_box_use_percent": float(use[:, 0:5].max()),
                   "outside_box": int(np.sum((pose < lower - 1e-9) | (pose > upper + 1e-9))),
                   "tilt_rate_deg_s": math.degrees(float(np.abs(rate).max())),
                   "tilt_acceleration_deg_s2": math.degrees(float(np.abs(acceleration).max())),
                   "realtime": run.realtime_factor}
            for channel in CHANNELS:
                row[f"{channel}_nrmse"] = block["channels"][channel]["normalised_rms_error"]
            if run.mpc is not None:
                row["step_p50_ms"] = run.mpc["step_ms"]["p50"]
                row["step_p99_ms"] = run.mpc["step_ms"]["p99"]
                row["fallbacks"] = run.mpc["fallbacks"]
            rows.append(row)
    return rows


def means(rows: list[dict], held_out: bool | None = None) -> dict:
    """Per cueing: the mean over the inputs (held_out True/False: only those; None: all) of
    (fx, fy), of each channel, the score."""
    out = {}
    for kind in KINDS:
        mine = [r for r in rows if r["cueing"] == kind
                and (held_out is None or r["held_out"] == held_out)]
        out[kind] = {"specific_force": float(np.mean([(r["fx_nrmse"] + r["fy_nrmse"]) / 2
                                                      for r in mine])),
                     "score": float(np.mean([r["score"] for r in mine]))}
        for channel in CHANNELS:
            out[kind][channel] = float(np.mean([r[f"{channel}_nrmse"] for r in mine]))
    return out


def figure(rows: list[dict]) -> plt.Figure:
    names = list(dict.fromkeys(r["input"] for r in rows))
    fig, axes = plt.subplots(2, 3, figsize=(15, 7), sharey=True)
    width = 0.2
    for ax, channel in zip(axes.flat, CHANNELS):
        for i, kind in enumerate(KINDS):
            values = [next(r[f"{channel}_nrmse"] for r in rows
                           if r["input"] == n and r["cueing"] == kind) for n in names]
            ax.bar(np.arange(len(names)) + (i - 1.5) * width, values, width, label=kind)
        ax.set_title(f"{channel}: normalised perceived RMS error")
        ax.set_xticks(np.arange(len(names)))
        ax.set_xticklabels(names, rotation=40, ha="right", fontsize=8)
        ax.grid(axis="y", alpha=0.3)
    axes.flat[0].legend(fontsize=8)
    fig.tight_layout()
    return fig


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=pathlib.Path, default=REPO / "outputs" / "mpc_cueing")
    parser.add_argument("--quick", action="store_true",
                        help="two scenarios, 6 s each, 12 autotuning evaluations (a smoke run)")
    parser.add_argument("--evaluations", type=int, default=200,
                        help="autotuning evaluations of the classical set (default 200)")
    args = parser.parse_args(argv)
    rows = judged_runs(args.quick, 12 if args.quick else args.evaluations)
    args.out.mkdir(parents=True, exist_ok=True)
    columns = list(rows[0].keys() | set().union(*(r.keys() for r in rows)))
    order = ["input", "cueing", "score"] + [f"{c}_nrmse" for c in CHANNELS]
    columns = order + sorted(c for c in columns if c not in order)
    with open(args.out / "mpc_cueing.csv", "w") as f:
        f.write(",".join(columns) + "\n")
        for r in rows:
            f.write(",".join("" if r.get(c) is None else (f"{r[c]:.5g}" if isinstance(r[c], float)
                                                          else str(r[c])) for c in columns) + "\n")
    fig = figure(rows)
    fig.savefig(args.out / "mpc_cueing.png", dpi=90)
    plt.close(fig)
    print(f"{'input':14s} {'cueing':12s} score " + " ".join(f"{c:>5s}" for c in CHANNELS)
          + "  box%  tilt deg/s, deg/s^2")
    for r in rows:
        print(f"{r['input']:14s} {r['cueing']:12s} {r['score']:5.1f} "
              + " ".join(f"{r[f'{c}_nrmse']:5.2f}" for c in CHANNELS)
              + f"  {r['peak_box_use_percent']:4.0f}  {r['tilt_rate_deg_s']:.2f}, "
                f"{r['tilt_acceleration_deg_s2']:.3f}")
    summary = means(rows)
    for label, part in (("over every input", summary), ("held out", means(rows, True))):
        base = part["classical"]
        for kind in KINDS:
            m = part[kind]
            below = 100.0 * (1.0 - m["specific_force"] / base["specific_force"])
            print(f"mean {label}, {kind}: (fx, fy) {m['specific_force']:.3f} ({below:+.1f} % "
                  f"below classical), wx {m['wx']:.3f}, wy {m['wy']:.3f}, wz {m['wz']:.3f}, "
                  f"fz {m['fz']:.3f}, score {m['score']:.1f}")
    outside = sum(r["outside_box"] for r in rows)
    print(f"samples outside the box: {outside}; wrote {args.out}/mpc_cueing.csv, mpc_cueing.png")
    return {"rows": rows, "means": summary, "held_out_means": means(rows, True)}


if __name__ == "__main__":
    main()
