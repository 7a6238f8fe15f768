"""`sp7 ARGS` and `python SCRIPT ARGS` as a user runs them, without the interpreter's start.

Starting Python and importing Drake, SciPy, matplotlib and sp7_drake takes ~3.5 s of the ~5 s
of a short `sp7 mca`, and the suite runs a few hundred commands. Each command here runs in a
process of its own, forked from a server process that made those imports once
(multiprocessing's forkserver): its own working folder, environment,
argv, stdout and stderr, and exit code; nothing passes from one command to the next. What the
interpreter's start adds (the `sp7` console script, `python -m sp7_drake.cli`) is tested where
a program is started as such (tests/live_processes.py, the README's serving commands and
`make demo`, tests/test_readme_commands.py).
"""

from __future__ import annotations

import io
import multiprocessing
import os
import pathlib
import runpy
import subprocess
import sys
import tempfile
import traceback

PRELOAD = ["matplotlib.pyplot", "pydrake.all", "scipy.integrate", "scipy.optimize",
           "scipy.signal", "scipy.stats", "sp7_drake.cli.main", "sp7_drake.mca.report",
           "sp7_drake.mca.simulate", "sp7_drake.perception.report", "sp7_drake.twin.report",
           "sp7_drake.twin.simulate"]
"""What the server imports once (installed modules: Python 3.11's forkserver starts with the
interpreter's own sys.path)."""
_CONTEXT = multiprocessing.get_context("forkserver")
_CONTEXT.set_forkserver_preload(PRELOAD)


def _exit_code(code) -> int:
    """The exit status Python gives sys.exit(code)."""
    if code is None:
        return 0
    if isinstance(code, int):
        return code & 0xFF
    print(code, file=sys.stderr)
    return 1


def _child(kind: str, argv: list[str], cwd: str, env: dict, out: str, err: str) -> None:
    os.chdir(cwd)
    os.environ.clear()
    os.environ.update(env)
    for fd, path in ((1, out), (2, err)):
        handle = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
        os.dup2(handle, fd)
        os.close(handle)
    sys.stdout = io.TextIOWrapper(open(1, "wb", closefd=False), encoding="utf-8")
    sys.stderr = io.TextIOWrapper(open(2, "wb", closefd=False), encoding="utf-8",
                                  errors="backslashreplace", line_buffering=True)
    try:
        if kind == "sp7":
            sys.argv = ["sp7", *argv]
            from sp7_drake.cli.main import main

            code = main(argv)
        else:
            sys.argv = list(argv)
            sys.path.insert(0, str(pathlib.Path(argv[0]).resolve().parent))
            runpy.run_path(argv[0], run_name="__main__")
            code = 0
    except SystemExit as e:
        code = e.code
    except BaseException:  # as the interpreter does: the traceback, exit 1
        traceback.print_exc()
        code = 1
    code = _exit_code(code)
    sys.stdout.flush()
    sys.stderr.flush()
    sys.exit(code)


def run(kind: str, argv: list[str], cwd=None, env: dict | None = None,
        timeout: float = 300.0) -> subprocess.CompletedProcess:
    """Run `sp7 ARGV` (kind "sp7") or `python ARGV` (kind "script", ARGV[0] the script) in cwd
    with env (default this process's), output captured as text; subprocess.TimeoutExpired
    (the process killed) after timeout [s]."""
    env = dict(os.environ if env is None else env)
    cwd = str(cwd or os.getcwd())
    with tempfile.TemporaryDirectory(prefix="sp7-cli-") as folder:
        out, err = os.path.join(folder, "stdout"), os.path.join(folder, "stderr")
        process = _CONTEXT.Process(target=_child, args=(kind, list(map(str, argv)), cwd, env,
                                                        out, err))
        process.start()
        process.join(timeout)
        if process.exitcode is None:
            process.kill()
            process.join()
            raise subprocess.TimeoutExpired([kind, *map(str, argv)], timeout)
        def read(path: str) -> str:  # absent if the process died before it started
            path = pathlib.Path(path)
            return path.read_bytes().decode("utf-8", "replace") if path.exists() else ""
        return subprocess.CompletedProcess([kind, *map(str, argv)], process.exitcode,
                                           read(out), read(err))
