"""`sp7 vive-eval`: the thesis's Vive evaluation (sections 4.6.2, 4.6.3) for a custom
application, on measured data or on the calibrated device model."""

from __future__ import annotations

import argparse
import json
import math
import pathlib

from sp7_drake.cli.errors import ArgumentError
from sp7_drake.cli.mca import add_force_option, check_output_folder
from sp7_drake.vive.params import DEVICES

_EPILOG = """\
trajectory files: CSV with the header t,x,y,z,qw,qx,qy,qz (s, m, unit quaternion), at least
33 rows (the thesis's N > 32), t strictly increasing.
outputs in DIR:
  report.json          reliable, loss_percent, position_mean_mm, average_speed_mm_s, the
                       statistics (RMSE, E(50), E(95), E(99.7), mean, variance, max), the AET
                       and MPET verdicts, the limits used
  measured.csv         the simulated measurement (without --measured)
  cdf_position.png, cdf_orientation.png
"""


def add_parser(subparsers) -> argparse.ArgumentParser:
    p = subparsers.add_parser(
        "vive-eval", help="evaluate a Vive device on a trajectory (thesis 4.6.2 / 4.6.3)",
        description="Evaluate a Vive device for a custom application as the SP7 thesis does "
                    "(static: AET and MPET; dynamic: AET, loss of tracking, reliability): on "
                    "real measurements (--measured) or on the calibrated device model.",
        epilog=_EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--device", required=True, choices=DEVICES,
                   help="the Vive device the trajectory is judged for (its limits)")
    p.add_argument("--reference", required=True, type=pathlib.Path, metavar="GROUND_TRUTH.csv",
                   help="the ground-truth trajectory (t, position, orientation)")
    p.add_argument("--measured", type=pathlib.Path, metavar="MEASURED.csv",
                   help="the device's measurements (interpolated ground truth at its times); "
                        "without it, the calibrated model simulates the device")
    p.add_argument("--seed", type=int, default=0, help="seed of the simulated device (0)")
    p.add_argument("--procedure", choices=("auto", "static", "dynamic"), default="auto",
                   help="static (4.6.2) or dynamic (4.6.3); auto: dynamic if the ground truth "
                        "moves faster than 1 mm/s on average")
    p.add_argument("--sensors", type=pathlib.Path, metavar="FILE",
                   help="sensor-model YAML (default: params/sp7_sensors.yaml values)")
    for name, unit in (("delta-avg-mm", "mm"), ("delta-avg-deg", "deg"),
                       ("delta-max-mm", "mm"), ("delta-max-deg", "deg")):
        p.add_argument(f"--{name}", type=float, metavar=unit.upper(),
                       help=f"required {name[:9].replace('-', ' ')} error [{unit}] (default: "
                            "the thesis's Table 4.5 limits (static) or Table 4.8 (dynamic))")
    p.add_argument("--reference-sample", type=int, default=0, metavar="K",
                   help="index of the pose the relative errors (eq. 4.10) refer to (0)")
    p.add_argument("--out", type=pathlib.Path, required=True, metavar="DIR",
                   help="folder for the evaluation's tables and figures")
    add_force_option(p)
    return p


def run(args) -> int:
    import dataclasses

    import matplotlib.pyplot as plt
    import numpy as np

    from sp7_drake.outputs import json_safe, staged_output
    from sp7_drake.vive.params import ViveParams, load_vive_params
    from sp7_drake.tracking.evaluate import evaluate, interpolate_poses, simulate_measurement
    from sp7_drake.tracking.limits import dynamic_limits, static_accuracy_limits
    from sp7_drake.tracking.plots import cdf_figure
    from sp7_drake.tracking.trajectory_io import (
        TrajectoryInputError, read_trajectory, write_trajectory)

    check_output_folder(args.out, "vive-eval", args.force)
    if not 0 <= args.seed < 2**63:
        raise ArgumentError(f"--seed must lie in [0, 2^63), got {args.seed}")
    reference = read_trajectory(args.reference)
    params = getattr(load_vive_params(args.sensors) if args.sensors else ViveParams(),
                     args.device)
    if args.measured is not None:
        measured = read_trajectory(args.measured)
        outside = np.flatnonzero((measured.t < reference.t[0]) | (measured.t > reference.t[-1]))
        if outside.size:
            raise TrajectoryInputError(
                args.measured, int(measured.lines[outside[0]]),
                f"t = {float(measured.t[outside[0]])!r} s lies outside the ground truth's "
                f"[{float(reference.t[0])!r}, {float(reference.t[-1])!r}] s")
        t, reported = measured.t, measured.poses
        truth = interpolate_poses(reference.t, reference.poses, t)
    else:
        t, truth, reported = simulate_measurement(params, reference, args.seed)
    if not 0 <= args.reference_sample < len(t):
        raise ArgumentError(f"--reference-sample must lie in [0, {len(t) - 1}], "
                         f"got {args.reference_sample}")
    moving = float(np.mean(np.linalg.norm(np.gradient(truth[:, :3], t, axis=0), axis=1)))
    procedure = args.procedure if args.procedure != "auto" else \
        ("dynamic" if moving > 1e-3 else "static")
    limits = static_accuracy_limits() if procedure == "static" else dynamic_limits(args.device)
    overrides = {"delta_avg_position_m": args.delta_avg_mm, "delta_max_position_m": args.delta_max_mm}
    changes = {k: v * 1e-3 for k, v in overrides.items() if v is not None}
    changes.update({k: math.radians(v) for k, v in (
        ("delta_avg_orientation_rad", args.delta_avg_deg),
        ("delta_max_orientation_rad", args.delta_max_deg)) if v is not None})
    for name, value in changes.items():
        if not (math.isfinite(value) and value > 0.0):
            raise ArgumentError(f"the {name} limit must be > 0")
    limits = dataclasses.replace(limits, **changes)
    report, e_p, e_o = evaluate(args.device, truth, reported, t, procedure, limits,
                                args.reference_sample)
    report.update({"reference": str(args.reference),
                   "measured": str(args.measured) if args.measured else None,
                   "simulated": args.measured is None,
                   "seed": args.seed if args.measured is None else None})
    with staged_output(args.out, "vive-eval") as stage:
        (stage / "report.json").write_text(
            json.dumps(json_safe(report), indent=2, allow_nan=False) + "\n")
        if args.measured is None:
            write_trajectory(stage / "measured.csv", t, reported)
        lim = report["limits"]
        for name, errors, unit, scale, keys in (
                ("cdf_position.png", e_p, "mm", 1e3, ("delta_avg_mm", "delta_max_mm")),
                ("cdf_orientation.png", e_o, "deg", math.degrees(1.0),
                 ("delta_avg_deg", "delta_max_deg"))):
            fig = cdf_figure({args.device: errors * scale},
                             f"{'position' if unit == 'mm' else 'orientation'} error [{unit}]",
                             f"{args.device}: {procedure} evaluation ({len(t)} samples)",
                             limits={"delta_avg": lim[keys[0]], "delta_max": lim[keys[1]]},
                             x_max=lim[keys[1]] * 1.2)
            fig.savefig(stage / name, dpi=110)
            plt.close(fig)
    verdict = "RELIABLE" if report["reliable"] else "NOT reliable"
    print(f"{args.device} ({procedure}, {report['samples']} samples, average speed "
          f"{report['average_speed_mm_s']:.1f} mm/s): {verdict}; position mean "
          f"{report['position_mean_mm']:.2f} mm, loss of tracking {report['loss_percent']:.3f} %"
          f"; AET {'accepted' if report['aet']['position']['accepted'] else 'rejected'} / "
          f"{'accepted' if report['aet']['orientation']['accepted'] else 'rejected'}")
    print(f"wrote {args.out}/report.json, cdf_position.png, cdf_orientation.png"
          + ("" if args.measured else ", measured.csv"))
    return 0
