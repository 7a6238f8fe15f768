"""Smoke tests of the analyses/ scripts: they run and their figures say what they claim."""

import importlib.util
import pathlib
import sys

import numpy as np

REPO = pathlib.Path(__file__).resolve().parents[1]


def load(name):
    spec = importlib.util.spec_from_file_location(name, REPO / "analyses" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # dataclasses resolve annotations through sys.modules
    spec.loader.exec_module(module)
    return module


def test_filter_response_matches_below_a_tenth_of_nyquist(tmp_path, params):
    module = load("filter_response")
    responses = module.channel_responses(params, points=200)
    assert len(responses) == 8
    for r in responses:
        assert r.max_db_error(0.1 * np.pi * params.sample_rate_hz) < 0.5, r.name
    module.main(["--out", str(tmp_path)])
    assert (tmp_path / "filter_response.png").stat().st_size > 10_000
