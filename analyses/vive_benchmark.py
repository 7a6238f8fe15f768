"""The thesis's Vive experiments (chapter 4) re-run on the calibrated device model, side by
side with the thesis's tables.

Run: .venv/bin/python analyses/vive_benchmark.py --out DIR [--seed N] [--device D ...]
Writes (all or nothing):
  DIR/comparison.csv   table,device,dof,velocity_mm_s,metric,thesis,model,relative_difference
                       (tables 4.3, 4.5, 4.9, sweep = 4.11-4.13, upper_bound); mm, deg, mm/s
  DIR/targets.json     the calibration targets and whether each holds
  DIR/fig_4_9 ... fig_4_18*.png   CDFs like the thesis's Figs. 4.9-4.12 and 4.16-4.18
Targets: RMSE and mean of Tables 4.3 and 4.5 within +-25 %; sweep loss within +-30 % (+-0.2
points below 1 %); upper-bound speed within +-10 %.
"""

from __future__ import annotations

import argparse
import json
import math
import pathlib
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from sp7_drake.outputs import OutputError, check_output_folder, staged_output  # noqa: E402
from sp7_drake.tracking.benchmark import (  # noqa: E402
    BENCHMARK_SEED, COLUMNS, run_benchmark, target_checks)
from sp7_drake.tracking.evaluate import thesis_facts  # noqa: E402
from sp7_drake.tracking.limits import DEVICES, dynamic_limits  # noqa: E402
from sp7_drake.tracking.plots import cdf_figure  # noqa: E402

MM, DEG = 1e3, math.degrees(1.0)
OWNER = "vive-benchmark"
"""The owner name of the output folder (sp7_drake.outputs)."""


def _figures(run) -> dict[str, plt.Figure]:
    figs = {}
    devices = list(run.astm)  # the devices run, in their order
    for number, (test, dof, scale, unit, name) in {
            "4_9": ("4.3", "position", MM, "mm", "Precision: deviation from mean"),
            "4_10": ("4.3", "orientation", DEG, "deg", "Precision: deviation from mean"),
            "4_11": ("4.5", "position", MM, "mm", "Accuracy: position error"),
            "4_12": ("4.5", "orientation", DEG, "deg", "Accuracy: orientation error")}.items():
        figs[f"fig_{number}.png"] = cdf_figure(
            {d: getattr(run.static[(test, d)], dof) * scale for d in devices},
            f"{dof} [{unit}]", f"{name} (model, Table {test}'s experiment)")
    figs["fig_4_16.png"] = cdf_figure(
        {d: run.astm[d].result.position * MM for d in devices}, "position error [mm]",
        "ASTM dynamic test at 1.5 m/s: position error (model)",
        x_max=dynamic_limits("hmd").delta_max_position_m * MM)
    figs["fig_4_17.png"] = cdf_figure(
        {d: run.astm[d].result.orientation * DEG for d in devices}, "orientation error [deg]",
        "ASTM dynamic test at 1.5 m/s: orientation error (model)", x_max=3.0)
    panel = iter("abcdef")
    for device in devices:
        bound = run.upper_bound[device]
        below = [v for v in run.sweep[device]
                 if bound is not None and v.result.average_speed_m_s
                 <= bound.result.average_speed_m_s + 1e-9]
        limits = dynamic_limits(device)
        for dof, scale, unit, x_max in (
                ("position", MM, "mm", limits.delta_max_position_m * MM),
                ("orientation", DEG, "deg", limits.delta_max_orientation_rad * DEG)):
            series = {f"V={1e3 * v.result.average_speed_m_s:.0f} mm/s":
                      getattr(v.result, dof) * scale for v in below}
            if series:
                figs[f"fig_4_18{next(panel)}.png"] = cdf_figure(
                    series, f"{dof} error [{unit}]",
                    f"{device}: sweep runs at or below the upper bound (model)", x_max=x_max)
    return figs


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=pathlib.Path, required=True)
    parser.add_argument("--seed", type=int, default=BENCHMARK_SEED)
    parser.add_argument("--device", choices=DEVICES, action="append",
                        help="a device to run (repeatable; default: all three)")
    args = parser.parse_args(argv)
    try:  # never replace a folder another run wrote
        check_output_folder(args.out, OWNER)
    except OutputError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    facts = thesis_facts()
    start = time.perf_counter()
    devices = tuple(args.device) if args.device else DEVICES
    run = run_benchmark(facts, seed=args.seed, devices=devices, progress=lambda m: print(
        f"[{time.perf_counter() - start:5.1f} s] {m}", flush=True))
    checks = target_checks(run.rows)
    with staged_output(args.out, OWNER) as stage:
        with open(stage / "comparison.csv", "w") as f:
            f.write(",".join(COLUMNS) + "\n")
            for r in run.rows:
                f.write(",".join(v if isinstance(v, str) else f"{v:.6g}" for v in r) + "\n")
        (stage / "targets.json").write_text(json.dumps(
            {"met": sum(c["ok"] for c in checks), "checked": len(checks), "seed": args.seed,
             "checks": checks}, indent=2) + "\n")
        for name, fig in _figures(run).items():
            fig.savefig(stage / name, dpi=110)
            plt.close(fig)
    print(f"targets met: {sum(c['ok'] for c in checks)} of {len(checks)}")
    for c in checks:
        if not c["ok"]:
            print(f"  missed: table {c['table']} {c['device']} {c['dof']} "
                  f"v={c['velocity_mm_s']:g} {c['metric']}: thesis {c['thesis']:.4g}, "
                  f"model {c['model']:.4g} ({c['rule']})")
    for device in devices:
        b = run.upper_bound[device]
        print(f"upper bound {device}: {1e3 * b.result.average_speed_m_s:.1f} mm/s"
              if b else f"upper bound {device}: no sweep speed is reliable")
    print(f"wrote {args.out}/comparison.csv, targets.json and the CDF figures "
          f"({time.perf_counter() - start:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
