"""`sp7 sweep`: many MCA or twin runs from one sweep file, on a local pool or a Dask cluster."""

from __future__ import annotations

import argparse
import hashlib
import os
import pathlib
import shutil
import sys
import time

import numpy as np

from sp7_drake.cli.errors import ArgumentError
from sp7_drake.cli.motion_input import add_motion_options

EPILOG = """\
a sweep file (YAML), e.g. (copy it as it is; 3 x 2 x 2 = 12 twin runs of 4 s each):
  design: grid                  # grid: every combination; random: `samples` draws (seed)
  run: twin                     # twin: one full twin run per case; mca: one `sp7 mca`
  motions: [braking]            # built-in scenarios or motion files (beside the file)
  duration_s: 4                 # cut each motion [s] (0: whole); tail_s: 3 rest after it
  factors:
    - {field: abstraction.surge.intensity, values: [25, 50, 75]}
    - {field: plant.time_step_s, values: [0.001, 0.002]}      # plant.*: run: twin only
    - {field: seed, values: [0, 1]}                           # the sensors' noise
  other fields: "mca.translational.surge.highpass_poles_rad_s[2]" (any MCA parameter),
  plant.loop_model with choices: [massless_rods, rods]
  (random: range: [low, high] instead of values)

writes into --out: cases/<id>.json per case as it finishes (a rerun skips the finished ones and
retries the failed), results.csv (one row per case: settings, status, figures, error),
tradeoff.png, factors.png. Without --scheduler the cases run on a local process pool;
with it, on that dask.distributed scheduler's workers.
"""


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "sweep", help="a grid or random design of MCA or twin runs (local pool or Dask)",
        description="Run a design over MCA parameters (raw or abstraction values), motions, "
                    "plant options and sensor seeds; gather every case's summary figures, "
                    "the cueing judge's included, into one table.",
        epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("sweep", type=pathlib.Path, metavar="SWEEP.yaml",
                   help="the sweep: the parameters varied, their values or ranges, the motions")
    p.add_argument("--out", type=pathlib.Path, required=True, metavar="DIR",
                   help="folder for the cases' table, their summaries and the figures")
    p.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                   help="run on this dask.distributed scheduler (default: a local pool)")
    p.add_argument("--workers", type=int, default=os.cpu_count() or 1, metavar="W",
                   help="local pool processes (default: all cores)")
    add_motion_options(p)
    from sp7_drake.cli.mca import add_force_option
    add_force_option(p)


def _motion_values(spec, folder: pathlib.Path, args, fs: float) -> dict[str, np.ndarray]:
    from sp7_drake.cli.motion_input import load_motion
    from sp7_drake.motion.scenarios import list_scenarios, make_scenario
    from sp7_drake.motion.signal import rest_motion

    from sp7_drake.cli.simulate import MIN_SAMPLES

    if 0 < spec.duration_s < MIN_SAMPLES / fs:
        raise ArgumentError(f"{args.sweep}: field 'duration_s': at least {MIN_SAMPLES} MCA "
                            f"samples ({MIN_SAMPLES / fs:g} s at {fs:g} Hz), or 0 for the whole "
                            f"motion; got {spec.duration_s:g}")
    builtin = {i.name for i in list_scenarios()}
    out = {}
    for name in spec.motions:
        if name in builtin:
            values = make_scenario(name, fs).values
        else:
            path = folder / name
            if folder.resolve() not in (folder / name).resolve().parents:
                raise ArgumentError(f"{args.sweep}: motions: {name!r} lies outside the sweep "
                                    "file's folder; motion files are given relative to it, "
                                    "inside it")
            if not path.is_file():
                raise ArgumentError(f"{args.sweep}: motions: {name!r} is neither a built-in "
                                    f"scenario ({', '.join(sorted(builtin))}) nor a file "
                                    f"beside the sweep file")
            values = load_motion(path, args, fs).values
        values = np.vstack([values, rest_motion(int(round(spec.tail_s * fs)))])
        if spec.duration_s > 0:
            values = values[:int(round(spec.duration_s * fs))]
        out[name] = values
    return out


def build_cases(spec, base, motions: dict[str, np.ndarray]):
    """The Case of every design point (ids from settings, run, base set and motion data)."""
    from pydrake.common.yaml import yaml_dump_typed

    from sp7_drake.sweep.case import Case
    from sp7_drake.sweep.spec import case_id, design_settings

    base_digest = hashlib.sha1(yaml_dump_typed(base).encode()).hexdigest()
    digests = {k: hashlib.sha1(np.ascontiguousarray(v).tobytes()).hexdigest()
               for k, v in motions.items()}
    cases = []
    for settings in design_settings(spec):
        cid = case_id(settings, spec.run, base_digest + digests[settings["motion"]],
                      spec.duration_s, spec.tail_s)
        cases.append(Case(cid, settings, spec.run, motions[settings["motion"]], base))
    return cases


def keep_only_cases(out: pathlib.Path, case_ids: set[str]) -> None:
    """Clear out for this design: remove everything in it but the stored results of its
    cases (cases/ID.json), which a rerun reuses; another design's cases, an earlier table and
    figures, and (with --force) another command's files go."""
    from sp7_drake.sweep.runner import case_path

    if not out.is_dir():
        return
    keep = {case_path(out, cid).name for cid in case_ids}
    for entry in out.iterdir():
        if entry.name == "cases" and entry.is_dir() and not entry.is_symlink():
            for case in entry.iterdir():
                if case.name not in keep or not case.is_file() or case.is_symlink():
                    _remove(case)
        else:
            _remove(entry)


def _remove(path: pathlib.Path) -> None:
    if path.is_dir() and not path.is_symlink():
        shutil.rmtree(path)
    else:
        path.unlink()


def run(args) -> int:
    from sp7_drake.cli.mca import check_output_folder
    from sp7_drake.cli.simulate import progress_bar
    from sp7_drake.mca.loading import load_mca_params
    from sp7_drake.mca.params import ClassicalMcaParams
    from sp7_drake.outputs import OWNER_FILE
    from sp7_drake.sweep.report import write_plots, write_results
    from sp7_drake.sweep.runner import (SchedulerError, check_address, connect, finished,
                                        run_cases)
    from sp7_drake.sweep.spec import load_sweep

    if not 1 <= args.workers <= 256:
        raise ArgumentError(f"--workers must lie in [1, 256], got {args.workers}")
    if args.scheduler is not None:
        try:
            check_address(args.scheduler)
        except SchedulerError as e:
            raise ArgumentError(str(e)) from None
    spec = load_sweep(args.sweep)
    folder = args.sweep.resolve().parent
    base = load_mca_params(folder / spec.mca_params) if spec.mca_params else ClassicalMcaParams()
    check_output_folder(args.out, "sweep", args.force)
    motions = _motion_values(spec, folder, args, base.sample_rate_hz)
    cases = build_cases(spec, base, motions)
    client = None
    if args.scheduler is not None:
        try:
            client = connect(args.scheduler)
        except SchedulerError as e:
            raise ArgumentError(str(e)) from None
    keep_only_cases(args.out, {c.case_id for c in cases})
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / OWNER_FILE).write_text("sweep\n")
    bar = progress_bar(sys.stderr)
    where = args.scheduler or f"a local pool of {args.workers}"
    skipped = sum(finished(args.out, c.case_id) is not None for c in cases)
    print(f"{len(cases)} cases ({spec.run}; {skipped} finished before) on {where}", flush=True)
    start = time.perf_counter()
    try:
        results = run_cases(cases, args.out, args.workers, client,
                            (lambda done, total: bar(done, total)) if bar else None)
    finally:
        if client is not None:
            client.close()
    wall = time.perf_counter() - start
    fields = [f.field for f in spec.factors]
    write_results(args.out / "results.csv", results, fields, spec.run)
    plots = write_plots(args.out, results, fields)
    failed = sum(r["status"] != "ok" for r in results)
    fresh = len(cases) - skipped
    rate = f"{fresh / wall * 60:.1f} cases per minute" if fresh and wall > 0 else "nothing to run"
    print(f"{len(results) - failed} ok, {failed} failed; {fresh} run in {wall:.1f} s ({rate})")
    print(f"wrote {args.out}/results.csv, cases/, " + ", ".join(plots))
    return 0
