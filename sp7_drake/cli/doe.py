"""`sp7 doe`: the thesis's 2^3 full factorial of the abstraction layer, judged."""

from __future__ import annotations

import argparse
import math
import pathlib

from sp7_drake.cli.errors import ArgumentError
from sp7_drake.cli.motion_input import add_motion_options

EPILOG = """\
The three factors (intensity, smoothness, truthfulness) go to their low or high level on every
axis at once: a value v of the centre file becomes v + LOW or v + HIGH (kept in 0-100). The 8
corners and the centre are run through the MCA and the cueing judge on every motion (default:
all built-in scenarios).

writes into --out: params/run_N.yaml (for `sp7 mca --params`), values/run_N.yaml, doe.csv
(run, coded factors -1/0/+1, perceived error, per-channel errors, workspace use, tilt),
effects.json (main effects), main_effects.png
"""


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "doe", help="the 2^3 full factorial of intensity, smoothness and truthfulness",
        description="The thesis's design of experiments (Fig. 5.6) around a centre point of "
                    "the abstraction layer, each run judged by the vestibular perception "
                    "models: main effects of the three factors on perceived error, workspace "
                    "use and tilt.",
        epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("abstraction", type=pathlib.Path, metavar="ABSTRACT.yaml",
                   help="the centre point (e.g. params/abstraction.yaml)")
    p.add_argument("inputs", nargs="*", type=pathlib.Path, metavar="INPUT",
                   help="motion files to judge on")
    p.add_argument("--scenario", action="append", default=[], metavar="NAME",
                   help="a built-in scenario to judge on (repeatable)")
    p.add_argument("--levels", nargs=2, type=float, default=[-25.0, 25.0],
                   metavar=("LOW", "HIGH"), help="offsets of the low and high level from the "
                   "centre (default -25 25)")
    from sp7_drake.cli.mca import add_force_option, add_perception_option
    add_perception_option(p)
    add_motion_options(p)
    p.add_argument("--out", type=pathlib.Path, required=True, metavar="DIR",
                   help="folder for the design's table, parameter files and figures")
    add_force_option(p)


def run(args) -> int:
    from sp7_drake.cli.autotune import judged_motions
    from sp7_drake.cli.mca import check_output_folder, check_scenario, load_perception
    from sp7_drake.mca.params import ClassicalMcaParams
    from sp7_drake.mechanism.geometry import Sp7Geometry
    from sp7_drake.motion.scenarios import list_scenarios
    from sp7_drake.outputs import staged_output
    from sp7_drake.tuning.abstraction import load_abstraction
    from sp7_drake.tuning.doe import full_factorial
    from sp7_drake.tuning.doe_report import write_doe_report
    from sp7_drake.tuning.maps import abstraction_to_params
    from sp7_drake.tuning.pool import SetJudge

    low, high = args.levels
    if not (math.isfinite(low) and math.isfinite(high) and -100 <= low < high <= 100):
        raise ArgumentError(f"--levels needs -100 <= LOW < HIGH <= 100, got {low:g} {high:g}")
    for name in args.scenario:
        check_scenario(name)
    check_output_folder(args.out, "doe", args.force)
    centre = load_abstraction(args.abstraction)
    perception = load_perception(args)
    fs = ClassicalMcaParams().sample_rate_hz
    items = [*args.scenario, *args.inputs] or [i.name for i in list_scenarios()]
    motions = judged_motions(args, items, fs, perception)
    points = full_factorial(centre, low, high)
    param_sets = [abstraction_to_params(p.abstraction) for p in points]
    head_m = Sp7Geometry().seat_height_m + perception.head.height_above_seat_m
    with SetJudge(motions, perception, head_m) as judge:
        evaluations = judge(param_sets)
    settings = {"centre": str(args.abstraction), "levels": [low, high],
                "motions": [m.name for m in motions], "perception_model": perception.model}
    with staged_output(args.out, "doe") as stage:
        effects = write_doe_report(stage, points, param_sets, evaluations, settings)
    print(f"2^3 full factorial + centre on {', '.join(settings['motions'])}:")
    for point, e in zip(points, evaluations):
        print(f"  run {point.run} {str(point.coded):12s} perceived error "
              f"{e.perceived_error:6.2f} %, workspace {e.peak_workspace_use_percent.max():5.1f} %, "
              f"tilt {e.peak_tilt_deg:4.2f} deg")
    for response, per_factor in effects["main_effects"].items():
        print(f"main effects on {response}: " + ", ".join(
            f"{f} {v:+.2f}" for f, v in per_factor.items()))
    print(f"wrote {args.out}/params/run_1..{len(points)}.yaml, values/, doe.csv, effects.json, "
          "main_effects.png")
    return 0
