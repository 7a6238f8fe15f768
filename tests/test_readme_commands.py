"""Every command block of README.md, run as written.

A command block is a fenced block whose every line (``\\`` continuations joined) is a command:
``sp7 ...``, ``.venv/bin/python ...``, ``python -m ...`` or ``make ...``; a ``python`` fence is a
program. Each block runs in a fresh folder that holds what a clone has beside README.md
(examples/, params/, diagrams/, data/, analyses/, benchmarks/, a copy of urdf/, the virtual
environment as .venv), line after line as a user pastes it; every line must exit 0. A line of
plain words ``sp7 ARGS`` or ``.venv/bin/python SCRIPT ARGS`` runs as the program would, in a
process of its own forked from one that has imported the package (tests/cli_runner.py: the
interpreter's start is ~3.5 s of each); a line with shell syntax runs through bash, as do the
serving commands and ``make demo`` (the installed ``sp7`` program). The only changes to what is
written:

* a script of analyses/ or benchmarks/ gets its short mode's arguments appended
  (tests/script_modes.py: seconds, not minutes; the README's own arguments are kept);
* the commands that serve until stopped (``sp7 serve-twin``, ``sp7 cue``, the model
  visualizer) run side by side, must still be serving (or have exited 0) after a while, and
  are then stopped with Ctrl-C (SIGINT), which must end them with exit 0;
* ``make test`` is this suite itself and is not run from inside it;
* a command the README repeats in a later block (a list of every analysis, say) runs in the
  first block that has it (the comparison ignores ``#`` comments);
* ``SP7_QUICK=1`` is set: ``sp7 omct`` settles and fits one period (not 60 s and two),
  ``sp7 autotune``
  stops after 6 evaluations judged held out on one motion, and a ``--meshcat`` run is not
  paced to the wall clock (sp7_drake/quick.py; each says so).
"""

from __future__ import annotations

import contextlib
import fcntl
import os
import pathlib
import re
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile
import time

import pytest

import cli_runner
from conftest import system_program
from script_modes import PRINTS, SHORT_ARGUMENTS

REPO = pathlib.Path(__file__).resolve().parents[1]
README = REPO / "README.md"
VENV = pathlib.Path(sys.prefix)
"""The virtual environment running the suite (the README's .venv, with its `sp7`)."""
LINKED = ("examples", "params", "diagrams", "data", "analyses", "benchmarks")
COPIED = ("urdf",)
COMMAND = re.compile(r"^(sp7 |\.venv/bin/python |python -m |make )")
SERVING = re.compile(r"^(sp7 (serve-twin|cue)\b|python -m pydrake\.visualization)")
PYTHON = ".venv/bin/python"
SHELL_SYNTAX = re.compile(r"[|&;<>()$`*?~\\\[\]{}]")
"""A line with any of these goes through bash; others are plain words (see run_line)."""
GRAPHVIZ = re.compile(r"^sp7 diagram\b.*\.svg\b")
"""A line that renders with Graphviz's dot (a system program: see tests/conftest.py)."""
SERVE_S = 8.0       # a serving command must still run (or have exited 0) this long
LINE_TIMEOUT_S = 900.0


def fenced_blocks(text: str) -> list[tuple[int, str, list[str]]]:
    """(first line number, fence language, lines) of every fenced block of a Markdown text."""
    blocks, current, start, language = [], None, 0, ""
    for number, line in enumerate(text.splitlines(), start=1):
        if line.startswith("```"):
            if current is None:
                current, start, language = [], number + 1, line[3:].strip()
            else:
                blocks.append((start, language, current))
                current = None
        elif current is not None:
            current.append(line)
    return blocks


def logical_lines(lines: list[str]) -> list[str]:
    """The block's lines with ``\\`` continuations joined, blank lines dropped."""
    out, pending = [], ""
    for line in lines:
        if line.rstrip().endswith("\\"):
            pending += line.rstrip()[:-1] + " "
            continue
        joined = (pending + line).strip()
        pending = ""
        if joined:
            out.append(joined)
    return out


def command_blocks() -> list[tuple[int, str, list[str]]]:
    """("commands" | "python", lines) of every block that README.md asks a user to run."""
    found = []
    for start, language, lines in fenced_blocks(README.read_text()):
        if language == "python":
            found.append((start, "python", lines))
            continue
        commands = logical_lines(lines)
        if language in ("", "sh", "bash") and commands and all(COMMAND.match(c)
                                                                 for c in commands):
            found.append((start, "commands", commands))
    return found


def script_of(command: str) -> str | None:
    words = shlex.split(command, comments=True)
    if len(words) >= 2 and words[0].endswith("python") and words[1].endswith(".py"):
        return words[1]
    return None


def as_run(command: str) -> str:
    """The command as the test runs it: a script with its short mode's arguments added."""
    script = script_of(command)
    words = shlex.split(command, comments=True)
    if script in SHORT_ARGUMENTS:
        words += SHORT_ARGUMENTS[script]
    return shlex.join(words)


def sandbox(folder: pathlib.Path) -> pathlib.Path:
    """A folder laid out like a clone's root for the README's relative paths."""
    for name in LINKED:
        (folder / name).symlink_to(REPO / name)
    for name in COPIED:
        shutil.copytree(REPO / name, folder / name)
    (folder / ".venv").symlink_to(VENV)
    return folder


def environment() -> dict:
    return {**os.environ, "MPLBACKEND": "Agg", "SP7_QUICK": "1",
            "PATH": f"{VENV / 'bin'}{os.pathsep}{os.environ.get('PATH', '')}"}


@contextlib.contextmanager
def default_ports_lock():
    """The serving commands listen on their default ports (18004, 22608, 22609): one such block
    at a time on this machine, whichever suite runs it."""
    path = pathlib.Path(tempfile.gettempdir()) / "sp7-readme-default-ports.lock"
    with open(path, "w") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)


def run_line(command: str, cwd: pathlib.Path) -> None:
    words = shlex.split(as_run(command))
    if SHELL_SYNTAX.search(command.split("#")[0]) or not words[0] in ("sp7", PYTHON):
        result = subprocess.run(["bash", "-c", as_run(command)], cwd=cwd, env=environment(),
                                capture_output=True, text=True, timeout=LINE_TIMEOUT_S)
    elif words[0] == "sp7":
        result = cli_runner.run("sp7", words[1:], cwd, environment(), LINE_TIMEOUT_S)
    else:
        result = cli_runner.run("script", words[1:], cwd, environment(), LINE_TIMEOUT_S)
    assert result.returncode == 0, (f"README line `{command}` exited {result.returncode}:\n"
                                    f"{result.stdout[-2000:]}\n{result.stderr[-3000:]}")
    expected = PRINTS.get(script_of(command) or "", "")
    assert expected in result.stdout, (command, result.stdout[-2000:])


def run_serving(commands: list[str], cwd: pathlib.Path) -> None:
    processes = []
    try:
        for command in commands:
            processes.append((command, subprocess.Popen(
                ["bash", "-c", "exec " + as_run(command)], cwd=cwd, env=environment(),
                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)))
            time.sleep(2.0)
        deadline = time.monotonic() + SERVE_S
        while time.monotonic() < deadline:
            if any(p.poll() not in (None, 0) for _, p in processes):
                break
            time.sleep(0.5)
        for _, process in processes:
            if process.poll() is None:
                process.send_signal(signal.SIGINT)
        for command, process in processes:
            out, err = process.communicate(timeout=120)
            assert process.returncode == 0, (f"README line `{command}` ended with "
                                             f"{process.returncode}:\n{out[-2000:]}\n"
                                             f"{err[-3000:]}")
    finally:
        for _, process in processes:
            if process.poll() is None:
                process.kill()
                process.communicate()


BLOCKS = command_blocks()
FIRST_BLOCK: dict[str, int] = {}
"""Each command's first block (its line): a command that the README repeats further down runs
in that block only."""
for _start, _kind, _lines in BLOCKS:
    for _command in _lines:
        FIRST_BLOCK.setdefault(shlex.join(shlex.split(_command, comments=True)), _start)


def first_seen(command: str, start: int) -> bool:
    return FIRST_BLOCK[shlex.join(shlex.split(command, comments=True))] == start


def test_the_readme_has_its_command_blocks():
    """The parser finds the blocks (a README rewrite that breaks the fences fails here)."""
    commands = [c for _, kind, lines in BLOCKS if kind == "commands" for c in lines]
    assert len(BLOCKS) >= 15 and len(commands) >= 60, (len(BLOCKS), len(commands))
    assert any(c.startswith("make demo") for c in commands)


@pytest.mark.parametrize("start,kind,lines", BLOCKS,
                         ids=[f"line{start}-{kind}" for start, kind, _ in BLOCKS])
def test_a_readme_block_runs_as_written(start, kind, lines, tmp_path):
    cwd = sandbox(tmp_path)
    if kind == "python":
        program = tmp_path / "block.py"
        program.write_text("\n".join(lines) + "\n")
        run_line(f".venv/bin/python {program.name}", cwd)
        return
    lines = [c for c in lines if first_seen(c, start)]
    serving = [c for c in lines if SERVING.match(c)]
    if any(GRAPHVIZ.match(c) for c in lines):
        system_program("dot", package="graphviz")
    for command in lines:
        if command.startswith("make test"):
            continue   # the suite itself
        if command.startswith("make "):
            run_line(command.replace("make ", f"make -C {shlex.quote(str(REPO))} ", 1), cwd)
        elif not SERVING.match(command):
            run_line(command, cwd)
    if serving:
        lock = default_ports_lock() if any(c.startswith("sp7 ") for c in serving) else \
            contextlib.nullcontext()
        with lock:
            run_serving(serving, cwd)
