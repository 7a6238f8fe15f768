"""``SP7_QUICK=1``: the documented long commands in a short form, for smoke runs of their
command lines (the test that runs every command block of README.md sets it).

Only these are affected, and each says so on stderr when it applies (live_rate below too):
``sp7 omct`` settles one period instead of 60 s and fits one period instead of two (figures
of a transient, not the describing function), and ``sp7 autotune`` stops after QUICK_BUDGET
evaluations (population QUICK_POPULATION) and judges its result held out on one motion
(without --holdout).
"""

from __future__ import annotations

import os
import sys

ENVIRONMENT_VARIABLE = "SP7_QUICK"
QUICK_PERIODS = 1
"""The OMCT's periods of transient left out, and then fitted, under SP7_QUICK (otherwise
60 s, at least two periods, and two periods)."""
QUICK_BUDGET = 6
"""The most evaluations `sp7 autotune` makes under SP7_QUICK."""
QUICK_POPULATION = 3
"""Its CMA-ES population then (two generations)."""


def quick() -> bool:
    """True when SP7_QUICK=1 is set."""
    return os.environ.get(ENVIRONMENT_VARIABLE, "") == "1"


def say(what: str) -> None:
    """Tell the user a figure comes from the short form."""
    print(f"note: {ENVIRONMENT_VARIABLE}=1: {what} (a smoke run: not the real figures)",
          file=sys.stderr, flush=True)


def live_rate() -> float:
    """The pace of a run shown live in Meshcat: wall-clock time (1.0), or as fast as it goes
    (0.0) under SP7_QUICK, said."""
    if quick():
        say("the live view runs as fast as it can, not at wall-clock pace")
        return 0.0
    return 1.0
