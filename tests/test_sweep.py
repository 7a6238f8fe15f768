"""`sp7 sweep`: the same results.csv from a local pool, a LocalCluster and a scheduler and worker
started as processes on loopback; resuming; failing cases kept; refusals."""

import contextlib
import csv
import json
import os
import socket
import subprocess
import sys
import time

import pytest
from conftest import sp7

SWEEP = """\
design: grid
run: mca
motions: [braking, lane_change]
duration_s: 3
tail_s: 1
factors:
  - {field: abstraction.surge.intensity, values: [25, 75]}
  - {field: "mca.translational.surge.highpass_poles_rad_s[2]", values: [0.5, 2.0]}
"""
BIN = os.path.dirname(sys.executable)




def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@contextlib.contextmanager
def processes(*commands):
    """Start commands as processes; stop (and if need be kill) every one on exit."""
    started = []
    try:
        for command in commands:
            started.append(subprocess.Popen(command, stdout=subprocess.DEVNULL,
                                            stderr=subprocess.DEVNULL, start_new_session=True))
        yield started
    finally:
        for p in started:
            p.terminate()
        for p in started:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()


def wait_for_workers(address: str, count: int, timeout_s: float = 60.0) -> None:
    from distributed import Client

    with Client(address, timeout="20s", set_as_default=False) as client:
        client.wait_for_workers(count, timeout=timeout_s)


def rows(path):
    with open(path) as f:
        return list(csv.reader(f))


@pytest.fixture(scope="module")
def pool_results(tmp_path_factory):
    folder = tmp_path_factory.mktemp("pool")
    (folder / "sweep.yaml").write_text(SWEEP)
    result = sp7("sweep", folder / "sweep.yaml", "--out", folder / "out", "--workers", "2")
    assert result.returncode == 0, result.stderr
    return folder


def test_the_pool_writes_one_row_per_case(pool_results):
    table = rows(pool_results / "out" / "results.csv")
    header, body = table[0], table[1:]
    assert len(body) == 8 and {r[header.index("status")] for r in body} == {"ok"}
    assert header[:4] == ["case_id", "motion", "abstraction.surge.intensity",
                          "mca.translational.surge.highpass_poles_rad_s[2]"]
    assert len({r[0] for r in body}) == 8
    assert len(list((pool_results / "out" / "cases").iterdir())) == 8
    # A lower washout pole keeps more surge: more of the box used, same cue otherwise.
    use = {(r[1], r[2], r[3]): float(r[header.index("peak_workspace_use_percent")]) for r in body}
    assert use[("braking", "75.0", "0.5")] > use[("braking", "75.0", "2.0")]
    assert (pool_results / "out" / "tradeoff.png").exists()


def test_a_local_cluster_gives_the_same_results(pool_results, tmp_path):
    from distributed import LocalCluster

    (tmp_path / "sweep.yaml").write_text(SWEEP)
    # the dashboard on a free loopback port: a fixed one (8787) collides with any other
    # cluster on the machine, another test run's included
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address="127.0.0.1:0") as cluster:
        result = sp7("sweep", tmp_path / "sweep.yaml", "--out", tmp_path / "out",
                     "--scheduler", cluster.scheduler_address)
    assert result.returncode == 0, result.stderr
    assert rows(tmp_path / "out" / "results.csv") == rows(pool_results / "out" / "results.csv")


def test_a_scheduler_and_a_worker_process_give_the_same_results(pool_results, tmp_path):
    (tmp_path / "sweep.yaml").write_text(SWEEP)
    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    scheduler = [os.path.join(BIN, "dask"), "scheduler", "--host", "127.0.0.1", "--port",
                 str(port), "--no-dashboard"]
    worker = [os.path.join(BIN, "dask"), "worker", address, "--nworkers", "1", "--nthreads",
              "1", "--host", "127.0.0.1", "--no-dashboard"]
    with processes(scheduler) as started:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            with contextlib.suppress(OSError), socket.create_connection(("127.0.0.1", port), 1):
                break
            time.sleep(0.2)
        with processes(worker) as workers:
            wait_for_workers(address, 1)
            result = sp7("sweep", tmp_path / "sweep.yaml", "--out", tmp_path / "out",
                         "--scheduler", address)
        assert all(p.poll() is not None for p in workers)
    assert all(p.poll() is not None for p in started)
    assert result.returncode == 0, result.stderr
    assert rows(tmp_path / "out" / "results.csv") == rows(pool_results / "out" / "results.csv")


def test_a_rerun_skips_finished_cases_and_failures_are_kept(tmp_path):
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(SWEEP.replace("values: [0.5, 2.0]", "values: [0.5, -1.0]"))
    out = tmp_path / "out"
    first = sp7("sweep", sweep, "--out", out, "--workers", "1")
    assert first.returncode == 0, first.stderr
    table = rows(out / "results.csv")
    header = table[0]
    failed = [r for r in table[1:] if r[header.index("status")] == "failed"]
    assert len(failed) == 4 and all("highpass_poles_rad_s[2]" in r[-1] for r in failed)
    stamps = {p.name: p.stat().st_mtime_ns for p in (out / "cases").iterdir()}
    ok_case = next(r[0] for r in table[1:] if r[header.index("status")] == "ok")
    (out / "cases" / f"{ok_case}.json").unlink()
    again = sp7("sweep", sweep, "--out", out, "--workers", "1")
    assert again.returncode == 0, again.stderr
    assert "3 finished before" in again.stdout  # 4 ok, one of them deleted
    after = {p.name: p.stat().st_mtime_ns for p in (out / "cases").iterdir()}
    rerun = {name for name in after if after[name] != stamps.get(name)}
    failed_names = {f"{r[0]}.json" for r in failed}
    assert rerun == failed_names | {f"{ok_case}.json"}
    assert rows(out / "results.csv") == table
    stored = json.loads((out / "cases" / f"{ok_case}.json").read_text())
    assert stored["status"] == "ok" and stored["settings"]["motion"] in ("braking", "lane_change")


def test_a_twin_case_runs(tmp_path):
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text("run: twin\nmotions: [braking]\nduration_s: 0.5\ntail_s: 0\nfactors:\n"
                     "  - {field: plant.loop_model, choices: [massless_rods]}\n"
                     "  - {field: seed, values: [3]}\n")
    result = sp7("sweep", sweep, "--out", tmp_path / "out", "--workers", "1")
    assert result.returncode == 0, result.stderr
    header, row = rows(tmp_path / "out" / "results.csv")
    assert row[header.index("status")] == "ok"
    assert float(row[header.index("limits_respected")]) == 1.0
    assert 0.0 <= float(row[header.index("tracking_position_max_mm")]) < 4.0


@pytest.mark.parametrize("text, where", [
    (SWEEP + "  - {field: mca.scaling.surf.gain, values: [1]}\n", ":9: field 'factors[2].field'"),
    (SWEEP + "  - {field: plant.time_step_s, values: [0.001]}\n", "needs run: twin"),
    (SWEEP.replace("values: [25, 75]", "values: [25, 175]"), "factors[0].values"),
    (SWEEP.replace("design: grid", "design: random"), "needs range"),
    (SWEEP + "colour: red\n", "field 'colour': unknown field"),
    (SWEEP.replace("duration_s: 3", "duration_s: 0.008"), "field 'duration_s': at least 4"),
    (SWEEP.replace("run: mca", "run: twin") + "  - {field: plant.loop_model, choices: [wires]}\n",
     "unknown loop models"),
])
def test_bad_sweep_files_are_refused_with_file_line_and_field(tmp_path, text, where):
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(text)
    result = sp7("sweep", sweep, "--out", tmp_path / "out")
    assert result.returncode == 2 and where in result.stderr, result.stderr
    assert "Traceback" not in result.stderr and not (tmp_path / "out").exists()


def test_an_unreachable_scheduler_is_refused_naming_the_address(tmp_path):
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(SWEEP)
    address = f"tcp://127.0.0.1:{free_port()}"
    result = sp7("sweep", sweep, "--out", tmp_path / "out", "--scheduler", address)
    assert result.returncode == 2 and address in result.stderr, result.stderr
    assert not (tmp_path / "out").exists()


def test_the_sweep_file_in_the_help_loads_as_copied(tmp_path):
    """The example of `sp7 sweep --help`, copied from its YAML lines, is a valid sweep."""
    from sp7_drake.cli.sweep import EPILOG
    from sp7_drake.sweep.spec import case_count, load_sweep

    lines = EPILOG.split("a sweep file (YAML)")[1].splitlines()[1:]
    example = [line[2:] for line in lines[:lines.index(next(l for l in lines
                                                            if l.startswith("  other")))]]
    path = tmp_path / "sweep.yaml"
    path.write_text("\n".join(example) + "\n")
    assert case_count(load_sweep(path)) == 12
