"""`sp7 autotune`: tune the cueing (classical MCA or MPC) against the cueing judge on motions,
report on others."""

from __future__ import annotations

import argparse
import functools
import os
import pathlib
import sys

from sp7_drake.cli.errors import ArgumentError
from sp7_drake.cli.motion_input import add_motion_options

MAX_BUDGET = 100_000
EXIT_INTERRUPTED = 130

EPILOG = """\
The cost is the cueing judge's perceived error [%] (100 - overall score, without clipping at
0) averaged over the tuning motions (each with 3 s of rest after it); CMA-ES starts at the
shipped set. Held-out motions (--holdout; default: the built-in scenarios not tuned on) are
judged with the shipped and the tuned set.

--cueing mpc (or mpc-preview) tunes the model-predictive cueing instead: the same 18 values
mapped onto its weights (sp7_drake/mpc/tuning.py), from the set of --mpc-params (default
params/mpc.yaml's); every candidate runs the MPC's Diagram, about 20x real time per core, so
a budget of 40 on the short scenarios takes minutes.

writes into --out: best_abstract.yaml, best_params.yaml (for `sp7 mca --params`; with
--cueing mpc: best_mpc.yaml, for --mpc-params), history.csv (every evaluation: cost, figures,
the point), convergence.png, holdout.png, report.json. Ctrl-C stops the search and writes
the best so far (exit 130).

examples:
  sp7 autotune --scenario braking --scenario lane_change --budget 200 --out tuned
  sp7 autotune --cueing mpc --scenario braking --scenario lane_change --budget 40 --out tuned_mpc
"""


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "autotune", help="tune the cueing automatically against the cueing judge (CMA-ES)",
        description="Minimise the perceived error of the cueing (vestibular models, "
                    "sp7_drake.perception) over a set of motions with CMA-ES, in the "
                    "abstraction layer's 18 values or (classical MCA) its 38 levers, every "
                    "candidate inside the workspace and the tilt limits.",
        epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("inputs", nargs="*", type=pathlib.Path, metavar="INPUT",
                   help="motion files to tune on")
    p.add_argument("--scenario", action="append", default=[], metavar="NAME",
                   help="a built-in scenario to tune on (repeatable)")
    p.add_argument("--holdout", action="append", default=[], metavar="NAME|FILE",
                   help="a scenario or motion file to judge the result on (repeatable)")
    p.add_argument("--space", choices=("abstraction", "full"), default="abstraction",
                   help="the 18 abstraction values (default) or the 38 levers on their own")
    p.add_argument("--budget", type=int, default=300, metavar="N",
                   help="evaluations at most (default 300)")
    p.add_argument("--population", type=int, metavar="P",
                   help="CMA-ES population (default cma's 4 + 3 ln n)")
    p.add_argument("--seed", type=int, default=0, metavar="S", help="random seed (default 0)")
    p.add_argument("--workers", type=int, default=os.cpu_count() or 1, metavar="W",
                   help="processes judging candidates (default: all cores)")
    from sp7_drake.cli.mca import add_cueing_options, add_force_option, add_perception_option
    add_cueing_options(p)
    add_perception_option(p)
    add_motion_options(p)
    p.add_argument("--out", type=pathlib.Path, required=True, metavar="DIR",
                   help="folder for best_abstract.yaml, the best parameter file, history.csv, the figures and report.json")
    add_force_option(p)


def _check_arguments(args) -> None:
    from sp7_drake.cli.mca import check_scenario

    if not args.inputs and not args.scenario:
        raise ArgumentError("give motions to tune on: INPUT files and/or --scenario NAME")
    for name in args.scenario:
        check_scenario(name)
    if not 2 <= args.budget <= MAX_BUDGET:
        raise ArgumentError(f"--budget must lie in [2, {MAX_BUDGET}], got {args.budget}")
    if args.population is not None and not 2 <= args.population <= 10_000:
        raise ArgumentError(f"--population must lie in [2, 10000], got {args.population}")
    if not 0 <= args.seed < 2**63:
        raise ArgumentError(f"--seed must lie in [0, 2^63), got {args.seed}")
    if not 1 <= args.workers <= 64:
        raise ArgumentError(f"--workers must lie in [1, 64], got {args.workers}")
    from sp7_drake.quick import QUICK_BUDGET, QUICK_POPULATION, quick, say

    if quick() and args.budget > QUICK_BUDGET:
        say(f"--budget {args.budget} cut to {QUICK_BUDGET}, population {QUICK_POPULATION}")
        args.budget, args.population = QUICK_BUDGET, QUICK_POPULATION
    if args.cueing != "classical" and args.space == "full":
        raise ArgumentError("--space full is the classical MCA's 38 levers; the MPC's space is "
                            "the 18 values (each moves one weight): leave --space out")


def judged_motions(args, names_or_paths, fs, perception):
    """Built-in scenario names or motion files (read with the motion options of args) as
    JudgedMotions at fs [Hz]."""
    from sp7_drake.cli.motion_input import load_motion
    from sp7_drake.motion.scenarios import list_scenarios, make_scenario
    from sp7_drake.tuning.evaluate import judged_motion

    builtin = {info.name for info in list_scenarios()}
    out = []
    for item in names_or_paths:
        if isinstance(item, str) and item in builtin:
            motion, name = make_scenario(item, fs), item
        else:
            path = pathlib.Path(item)
            if not path.exists():
                raise ArgumentError(f"{item}: neither a built-in scenario "
                                    f"({', '.join(sorted(builtin))}) nor a file")
            motion, name = load_motion(path, args, fs), path.name
        out.append(judged_motion(name, motion.values, fs, perception))
    return out


def run(args) -> int:
    from sp7_drake.cli.mca import check_output_folder, load_cueing, load_perception
    from sp7_drake.cli.simulate import progress_bar
    from sp7_drake.mca.params import ClassicalMcaParams
    from sp7_drake.mechanism.geometry import Sp7Geometry
    from sp7_drake.motion.scenarios import list_scenarios
    from sp7_drake.outputs import staged_output
    from sp7_drake.tuning.autotune import autotune
    from sp7_drake.tuning.autotune_report import comparison, write_autotune_report
    from sp7_drake.tuning.pool import SetJudge
    from sp7_drake.mpc.tuning import MpcSearchSpace
    from sp7_drake.tuning.evaluate import evaluate, evaluate_mpc
    from sp7_drake.tuning.space import search_space

    _check_arguments(args)
    check_output_folder(args.out, "autotune", args.force)
    perception = load_perception(args)
    cueing = load_cueing(args, perception)
    fs = ClassicalMcaParams().sample_rate_hz
    tuning = judged_motions(args, [*args.scenario, *args.inputs], fs, perception)
    holdout_names = args.holdout or [i.name for i in list_scenarios()
                                     if i.name not in args.scenario]
    if not holdout_names:
        raise ArgumentError("no motion left to judge the result on: give --holdout NAME|FILE")
    from sp7_drake.quick import quick, say

    if quick() and not args.holdout and len(holdout_names) > 1:
        say(f"judged held out on {holdout_names[0]} only")
        holdout_names = holdout_names[:1]
    holdout = judged_motions(args, holdout_names, fs, perception)
    head_m = Sp7Geometry().seat_height_m + perception.head.height_above_seat_m
    if cueing is None:
        space, evaluator = search_space(args.space), evaluate
    else:
        space = MpcSearchSpace(base=cueing.mpc)
        evaluator = functools.partial(evaluate_mpc, kind=cueing.kind)
    bar = progress_bar(sys.stderr)

    def progress(done, budget, best):
        if bar is not None:
            bar(done, budget)

    with SetJudge(tuning, perception, head_m, args.workers, evaluator) as judge:
        result = autotune(judge, space, args.budget, args.seed, args.population, progress)
    if bar is not None and result.interrupted:
        sys.stderr.write("\n")
    best_params = space.to_params(result.best.x)
    shipped, tuned = [], []
    for motion in holdout:  # one at a time: the figures per held-out motion
        a, b = SetJudge([motion], perception, head_m, evaluator=evaluator)(
            [space.to_params(space.centre), best_params])
        shipped.append(a)
        tuned.append(b)
    held = comparison([m.name for m in holdout], shipped, tuned)
    settings = {"cueing": args.cueing, "space": space.name, "budget": args.budget, "seed": args.seed,
                "population": args.population, "perception_model": perception.model,
                "tuning_motions": [m.name for m in tuning],
                "holdout_motions": [m.name for m in holdout]}
    with staged_output(args.out, "autotune") as stage:
        report = write_autotune_report(stage, result, best_params, held, settings)
    tune = report["tuning"]
    print(f"{'interrupted after' if result.interrupted else 'done:'} {len(result.history)} "
          f"evaluations; perceived error on the tuning motions {tune['shipped_perceived_error_percent']:.2f} % "
          f"(shipped) -> {tune['best_perceived_error_percent']:.2f} % (best, evaluation "
          f"{tune['best_evaluation']}); {result.violations} candidates broke a limit")
    mean = held["mean_perceived_error_percent"]
    gain = held["improvement_percent"]
    print(f"held out ({', '.join(m.name for m in holdout)}): {mean['shipped']:.2f} % -> "
          f"{mean['tuned']:.2f} % ({abs(gain):.1f} % {'less' if gain >= 0 else 'more'})")
    print(f"wrote {args.out}/best_abstract.yaml, {space.params_file}, history.csv, "
          "convergence.png, holdout.png, report.json")
    return EXIT_INTERRUPTED if result.interrupted else 0
