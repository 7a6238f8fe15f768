"""Every script in analyses/ and benchmarks/ that no other test runs, in a short mode, as a
user runs it (a subprocess): it exits 0 and prints the figures it is for. The figures
themselves are not judged here (benchmarks measure the machine); the analyses with claims
have their own tests (test_analyses.py, test_benchmarks.py)."""

import os
import pathlib
import subprocess
import sys

import pytest

REPO = pathlib.Path(__file__).resolve().parents[1]

SHORT_RUNS = {
    # script: (arguments, a piece of what it prints)
    "analyses/stress_twin.py": (["--inputs", "1", "--seconds", "1"], "worst true pose"),
    "analyses/vive_benchmark.py": (["--device", "tracker", "--out", "{tmp}/vive"],
                                   "targets met:"),
    "analyses/vive_calibration.py": (["--device", "tracker", "--static-only"], "tracker:"),
    "benchmarks/bench_autotune.py": (["--evaluations", "4", "--workers", "1"], "evaluations"),
    "benchmarks/bench_batch.py": (["--sets", "4", "--seconds", "2"], "sets"),
    "benchmarks/bench_kinematics.py": ([], "FK, warm start"),
    "benchmarks/bench_live.py": (["--seconds", "3", "--steps", "0.002"], "late steps"),
    "benchmarks/bench_mca.py": (["--seconds", "5", "--repeats", "1"], "real time"),
    "benchmarks/bench_plant.py": (["--seconds", "0.2", "--repeats", "1"], "x"),
    "benchmarks/bench_readers.py": ([], "rows/s"),
    "benchmarks/bench_sweep.py": (["--cases", "2", "--seconds", "1"], "runs/min"),
    "benchmarks/bench_twin.py": (["--repeats", "1", "--seconds", "0.5"], "twin/replay"),
    "benchmarks/bench_workspace.py": (["--repeat", "1"], "certificate"),
}


def test_every_script_has_a_smoke_run():
    """A new script gets a short run here or a test of its own elsewhere."""
    scripts = {p.relative_to(REPO).as_posix() for folder in ("analyses", "benchmarks")
               for p in (REPO / folder).glob("*.py")}
    tested = set()
    for test in (REPO / "tests").glob("test_*.py"):
        if test.name == pathlib.Path(__file__).name:
            continue  # SHORT_RUNS is counted apart
        text = test.read_text()
        for script in scripts:
            name = pathlib.Path(script).stem
            if f'load("{name}")' in text or script in text:
                tested.add(script)
    missing = sorted(scripts - tested - set(SHORT_RUNS))
    assert missing == [], f"scripts without a smoke run: {missing}"


@pytest.mark.parametrize("script", sorted(SHORT_RUNS))
def test_script_runs_in_its_short_mode(script, tmp_path):
    arguments, expected = SHORT_RUNS[script]
    arguments = [a.replace("{tmp}", str(tmp_path)) for a in arguments]
    result = subprocess.run([sys.executable, str(REPO / script), *arguments], cwd=tmp_path,
                            capture_output=True, text=True, timeout=600,
                            env={**os.environ, "MPLBACKEND": "Agg"})
    assert result.returncode == 0, result.stderr[-3000:]
    assert expected in result.stdout, result.stdout[-3000:]
