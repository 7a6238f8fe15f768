"""Work bounded by the information in the input: every amplification (rest appended, logs
kept, a sweep's length) has a limit, refused up front with a message that names it."""

import json
import pathlib

import numpy as np

from sp7_drake.cli.main import main
from sp7_drake.outputs import write_csv

REPO = pathlib.Path(__file__).resolve().parents[1]


def test_a_tail_beyond_the_bound_is_refused_naming_it(tmp_path, capsys):
    from sp7_drake.motion.signal import MAX_TAIL_S

    out = tmp_path / "out"
    assert main(["mca", "--scenario", "braking", "--tail", str(MAX_TAIL_S + 1),
                 "--out", str(out)]) == 2
    assert f"between 0 and {MAX_TAIL_S:g} s" in capsys.readouterr().err
    assert not out.exists()


def test_logs_beyond_the_row_bound_are_refused_before_the_run(tmp_path, capsys):
    from sp7_drake.cli.simulate import MAX_LOGGED_ROWS

    t = np.arange(0.0, 2101.0, 1.0)  # 35 min at 1 Hz: a small file
    rows = np.column_stack([t, np.zeros((len(t), 2)), np.full(len(t), 9.80665),
                            np.zeros((len(t), 3))])
    motion = tmp_path / "long.csv"
    write_csv(motion, rows, ("t", "fx", "fy", "fz", "wx", "wy", "wz"))
    pipeline = tmp_path / "fast_logs.yaml"
    text = (REPO / "diagrams" / "sp7_full.yaml").read_text().replace("../params/",
                                                                    str(REPO / "params") + "/")
    assert "log_rate_hz: 125.0" in text
    pipeline.write_text(text.replace("log_rate_hz: 125.0", "log_rate_hz: 1000.0"))
    out = tmp_path / "out"
    assert main(["simulate", str(pipeline), str(motion), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "log_rate_hz" in err and f"{MAX_LOGGED_ROWS:,}" in err and "fast_logs.yaml" in err
    assert not out.exists()


def test_local_sweep_workers_are_replaced_after_their_share_of_cases(tmp_path, monkeypatch):
    """The pool gives each worker process at most CASES_PER_WORKER cases, so the Diagrams
    that pydrake does not free cannot grow a long sweep's memory without bound."""
    import sp7_drake.sweep.runner as runner

    monkeypatch.setattr(runner, "CASES_PER_WORKER", 2)
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text("design: random\nsamples: 6\nrun: mca\nmotions: [braking]\n"
                     "duration_s: 0.2\ntail_s: 0\nfactors:\n"
                     "  - field: abstraction.surge.intensity\n    range: [0, 100]\n")
    out = tmp_path / "out"
    assert main(["sweep", str(sweep), "--workers", "1", "--out", str(out)]) == 0
    cases = [json.loads(p.read_text()) for p in (out / "cases").iterdir()]
    assert len(cases) == 6 and all(c["status"] == "ok" for c in cases)
    per_worker = {}
    for case in cases:
        per_worker[case["worker_pid"]] = per_worker.get(case["worker_pid"], 0) + 1
    assert max(per_worker.values()) <= 2 and len(per_worker) >= 3
