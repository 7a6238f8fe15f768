"""Smoke runs of benchmarks/ scripts in their short modes: they run and print their figures."""

import importlib.util
import pathlib
import sys

REPO = pathlib.Path(__file__).resolve().parents[1]


def load(name):
    spec = importlib.util.spec_from_file_location(name, REPO / "benchmarks" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


def test_bench_replay_short_run_reports_its_figures(capsys):
    figures = load("bench_replay").main(["--seconds", "2"])
    assert 150 < figures["frames"] < 200  # 80 Hz frames over the first 2 s
    assert figures["replay_s"] > 0 and figures["at_rest_s"] > 0
    assert figures["replay_over_rest"] > 0
    out = capsys.readouterr().out
    assert "replay / at rest" in out and "seat-axis model" in out


def test_bench_mpc_short_run_reports_both_solvers(capsys):
    figures = load("bench_mpc").main(["--seconds", "3"])
    # a busy machine may run a solve past its wall-clock cap; nothing else may fall back
    assert figures["mpc"]["fallbacks"] <= figures["mpc"]["time_limit_exits"]
    assert figures["mpc"]["realtime"] > 0
    assert figures["daqp_ms"] > 0 and figures["osqp_ms"] > 0
    out = capsys.readouterr().out
    assert "OSQP / DAQP" in out and "mpc-preview: step median" in out
