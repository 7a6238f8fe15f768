"""Every script in analyses/ and benchmarks/ that neither README.md (test_readme_commands.py)
nor another test runs, in a short mode, as a user runs it (a process of its own,
tests/cli_runner.py): it exits 0 and prints the figures it is for. The figures themselves
are not judged here (benchmarks measure the machine); the analyses with claims have their own
tests (test_analyses.py, test_benchmarks.py)."""

import os
import pathlib

import cli_runner
import pytest
from script_modes import PRINTS, SHORT_ARGUMENTS

REPO = pathlib.Path(__file__).resolve().parents[1]
SCRIPTS = sorted(p.relative_to(REPO).as_posix() for folder in ("analyses", "benchmarks")
                 for p in (REPO / folder).glob("*.py"))


def readme_scripts() -> set[str]:
    """The scripts README.md's command blocks run (test_readme_commands.py runs those)."""
    from test_readme_commands import BLOCKS, script_of

    return {script_of(c) for _, kind, lines in BLOCKS if kind == "commands" for c in lines
            if script_of(c)}


def covered_elsewhere() -> set[str]:
    """The scripts another test file runs (by path or through load("name"))."""
    tested = set()
    for test in (REPO / "tests").glob("test_*.py"):
        if test.name in (pathlib.Path(__file__).name, "test_readme_commands.py"):
            continue
        text = test.read_text()
        tested |= {s for s in SCRIPTS
                   if f'load("{pathlib.Path(s).stem}")' in text or s in text}
    return tested


SHORT_RUNS = sorted(set(SCRIPTS) - readme_scripts() - covered_elsewhere())
"""The scripts run here: neither README.md nor another test runs them."""


def test_every_script_is_run_by_a_test():
    """README.md's blocks, another test or this file runs every script (a new one too)."""
    covered = readme_scripts() | covered_elsewhere() | set(SHORT_RUNS)
    assert set(SCRIPTS) <= covered
    assert all(script in SCRIPTS for script in readme_scripts()), "README names a lost script"


@pytest.mark.parametrize("script", SHORT_RUNS)
def test_script_runs_in_its_short_mode(script, tmp_path):
    arguments, expected = SHORT_ARGUMENTS.get(script, []), PRINTS.get(script, "")
    result = cli_runner.run("script", [REPO / script, *arguments], cwd=tmp_path,
                            env={**os.environ, "MPLBACKEND": "Agg"}, timeout=600)
    assert result.returncode == 0, result.stderr[-3000:]
    assert expected in result.stdout, result.stdout[-3000:]
