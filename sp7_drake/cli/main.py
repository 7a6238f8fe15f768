"""The `sp7` parser and entry point: every subcommand, one error policy (errors.py)."""

from __future__ import annotations

import argparse
import signal
import sys

from sp7_drake.cli import (autotune, cue, doe, kinematics, mca, omct, perceive, replay,
                           serve_twin, simulate, sweep, tune, urdf, vive_eval, workspace)
from sp7_drake.cli.errors import EXIT_BAD_INPUT, bad_input_errors

HANDLERS = {
    "mca": mca.run, "scenarios": mca.run_scenarios,
    "simulate": simulate.run, "diagram": simulate.run_diagram,
    "ik": kinematics.run_ik, "fk": kinematics.run_fk,
    "workspace": workspace.run, "urdf": urdf.run,
    "vive-eval": vive_eval.run, "perceive": perceive.run, "omct": omct.run, "tune": tune.run,
    "autotune": autotune.run, "doe": doe.run, "sweep": sweep.run,
    "serve-twin": serve_twin.run, "cue": cue.run, "replay": replay.run,
}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="sp7", description="sp7-drake: simulate and verify the SP7 motion simulator.")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for module in (mca, simulate, perceive, omct, tune, doe, autotune, sweep, serve_twin, cue,
                   replay, kinematics, workspace, urdf, vive_eval):
        module.add_parser(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of `sp7`; returns the exit code."""
    args = build_parser().parse_args(argv)
    # SIGTERM unwinds like Ctrl-C, so that no staging folder or half-written file stays.
    previous = signal.signal(signal.SIGTERM, _terminate)
    _terminated.clear()
    try:
        return HANDLERS[args.command](args)
    except bad_input_errors() as e:
        print(f"error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except OSError as e:  # writing the outputs (readers turn their own OSErrors into messages)
        where = f"{e.filename}: " if e.filename else ""
        print(f"error: cannot write: {where}{e.strerror or e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except Exception:
        # A SystemExit raised inside a library's callback (matplotlib's, numpy's) may come
        # out as another exception: once SIGTERM arrived, the run ends as terminated.
        if _terminated:
            return 128 + _terminated[0]
        raise
    finally:
        signal.signal(signal.SIGTERM, previous)


_terminated: list[int] = []
"""The signal that ended the run, once one arrived."""


def _terminate(signum, _frame):
    _terminated.append(signum)
    raise SystemExit(128 + signum)


if __name__ == "__main__":
    sys.exit(main())
