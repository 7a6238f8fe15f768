"""Running a sweep's cases on a local process pool or a Dask distributed cluster.

Each finished case is written at once to DIR/cases/<case_id>.json (whole or not at all), so
an interrupted sweep loses nothing; a rerun skips every case whose file says "ok" and runs
the failed and missing ones again. The results are gathered in the design's order, so
results.csv does not depend on where or in which order the cases ran.
"""

from __future__ import annotations

import concurrent.futures
import json
import multiprocessing
import pathlib
import urllib.parse
from collections.abc import Callable, Sequence

from sp7_drake.outputs import json_safe, staged_file
from sp7_drake.sweep.case import Case, run_case

CASES_PER_WORKER = 50
"""Cases a local worker process runs before a fresh one replaces it. The Diagrams a case
builds are not all freed (pydrake's Python systems and their ports keep each other alive), so
a process grows by about 0.9 MB per case; replacing workers keeps a sweep's memory bounded
whatever its length (a --workers 1 sweep of at most this many cases runs in the process)."""
IN_FLIGHT_PER_WORKER = 2
"""Cases handed to the local pool ahead of the running ones, per worker (the rest wait as
the design's lightweight Case objects)."""
CONNECT_TIMEOUT_S = 10.0
"""How long to wait for a scheduler [s]."""


class SchedulerError(ValueError):
    """A scheduler address that cannot be used (the message names it)."""


def case_path(folder: pathlib.Path, case_id: str) -> pathlib.Path:
    return folder / "cases" / f"{case_id}.json"


def finished(folder: pathlib.Path, case_id: str) -> dict | None:
    """The stored result of a case that ran successfully, else None."""
    path = case_path(folder, case_id)
    try:
        result = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    return result if result.get("status") == "ok" else None


def store(folder: pathlib.Path, result: dict) -> None:
    path = case_path(folder, result["case_id"])
    path.parent.mkdir(parents=True, exist_ok=True)
    with staged_file(path) as stage:
        stage.write_text(json.dumps(json_safe(result), indent=2, allow_nan=False) + "\n")


def check_address(address: str) -> None:
    """SchedulerError unless address is tcp://HOST:PORT: a host name, an IPv4 address or an
    [IPv6] one, and a port in 1-65535, nothing else."""
    try:
        parts = urllib.parse.urlsplit(address)
        port = parts.port
    except ValueError:
        parts, port = urllib.parse.urlsplit(""), None
    if (parts.scheme != "tcp" or not parts.hostname or port is None or not 0 < port < 65536
            or parts.path or parts.query or parts.fragment or "@" in parts.netloc):
        raise SchedulerError(f"--scheduler {address!r}: expected tcp://HOST:PORT (an [IPv6] "
                             "host in brackets, a port in 1-65535)")


def connect(address: str):
    """A dask.distributed Client of the scheduler at address (tcp://HOST:PORT)."""
    from distributed import Client

    check_address(address)
    try:
        return Client(address, timeout=f"{CONNECT_TIMEOUT_S}s", set_as_default=False)
    except (OSError, TimeoutError, ValueError) as e:
        raise SchedulerError(f"--scheduler {address}: no scheduler answers there "
                             f"({type(e).__name__}: {e})") from None


def run_cases(cases: Sequence[Case], folder: pathlib.Path, workers: int = 1, client=None,
              progress: Callable[[int, int], None] | None = None) -> list[dict]:
    """Every case's result in the order of cases: stored ones read back, the others run
    (on client, a dask.distributed Client, or on a pool of workers processes) and stored as
    they finish."""
    results: dict[str, dict] = {}
    todo = []
    for case in cases:
        stored = finished(folder, case.case_id)
        if stored is not None:
            results[case.case_id] = stored
        else:
            todo.append(case)
    done = len(results)
    if progress is not None:
        progress(done, len(cases))
    for result in _execute(todo, workers, client):
        store(folder, result)
        results[result["case_id"]] = result
        done += 1
        if progress is not None:
            progress(done, len(cases))
    return [results[c.case_id] for c in cases]


def _execute(cases: Sequence[Case], workers: int, client):
    if not cases:
        return
    if client is not None:
        from distributed import as_completed

        futures = client.map(run_case, cases, pure=False)
        of = {f.key: c for f, c in zip(futures, cases)}
        try:
            for future in as_completed(futures, loop=client.loop):
                yield _result_of(future, of[future.key])
        finally:
            client.cancel(futures)
        return
    if workers == 1 and len(cases) <= CASES_PER_WORKER:
        for case in cases:
            yield run_case(case)
        return
    with concurrent.futures.ProcessPoolExecutor(
            max_workers=workers, mp_context=multiprocessing.get_context("spawn"),
            max_tasks_per_child=CASES_PER_WORKER) as pool:
        queue = iter(cases)
        pending: dict = {}
        try:
            while True:
                while len(pending) < IN_FLIGHT_PER_WORKER * workers:
                    case = next(queue, None)
                    if case is None:
                        break
                    pending[pool.submit(run_case, case)] = case
                if not pending:
                    return
                done, _ = concurrent.futures.wait(
                    pending, return_when=concurrent.futures.FIRST_COMPLETED)
                for future in done:
                    yield _result_of(future, pending.pop(future))
        finally:
            for future in pending:
                future.cancel()


def _result_of(future, case: Case) -> dict:
    """The future's result; a worker that died or a lost connection fails only its case."""
    try:
        return future.result()
    except Exception as e:
        return {"case_id": case.case_id, "settings": case.settings, "run": case.run,
                "status": "failed", "error": f"the worker failed: {type(e).__name__}: {e}",
                "wall_s": None}
