"""Sweeps: twin runs per minute on the local process pool and on a 2-worker Dask cluster on
loopback, and the overhead per case.

Run: .venv/bin/python benchmarks/bench_sweep.py [--cases 8] [--seconds 4]
Each case is one full twin run of --seconds of the lane change (sensor seeds differ). The
overhead per case is the wall time per case minus the case's own simulation time, measured in
the same run; the ratio pool / cluster says what the distributed engine costs.
"""

import argparse
import os
import platform
import socket
import subprocess
import sys
import tempfile
import pathlib
import time

from sp7_drake.mca.params import ClassicalMcaParams
from sp7_drake.motion.scenarios import make_scenario
from sp7_drake.motion.signal import rest_motion
from sp7_drake.sweep.case import Case, run_case
from sp7_drake.sweep.runner import connect, run_cases

import numpy as np


def cases(count: int, seconds: float) -> list[Case]:
    fs = 125.0
    values = np.vstack([make_scenario("lane_change", fs).values, rest_motion(500)])
    values = values[:int(seconds * fs)]
    return [Case(f"bench{seed:04d}", {"seed": float(seed), "motion": "lane_change"}, "twin",
                 values, ClassicalMcaParams()) for seed in range(count)]


def timed(label, batch, folder, note, **kwargs) -> float:
    start = time.perf_counter()
    results = run_cases(batch, folder, **kwargs)
    wall = time.perf_counter() - start
    assert all(r["status"] == "ok" for r in results), [r.get("error") for r in results]
    own = sum(r["wall_s"] for r in results)
    per_minute = len(batch) / wall * 60
    per_case = wall * 2 / len(batch)
    print(f"{label}: {len(batch)} twin runs in {wall:.1f} s = {per_minute:.1f} runs/min; "
          f"case time {own / len(batch):.2f} s, wall per case per worker {per_case:.2f} s, "
          f"overhead per case {per_case - own / len(batch):.2f} s ({note})")
    return per_minute


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=8)
    parser.add_argument("--seconds", type=float, default=4.0)
    args = parser.parse_args()
    print(f"machine: {platform.node()}, {os.cpu_count()} cores")
    batch = cases(args.cases, args.seconds)
    start = time.perf_counter()
    alone = run_case(batch[0])
    print(f"one twin case in this process: {time.perf_counter() - start:.2f} s "
          f"({args.seconds:g} s simulated)")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        pool = timed("local pool, 2 processes", batch, tmp / "pool",
                     "starting the processes included", workers=2)
        dask = str(pathlib.Path(sys.executable).parent / "dask")
        port = _free_tcp_port()
        scheduler = subprocess.Popen([dask, "scheduler", "--host", "127.0.0.1", "--port",
                                      str(port), "--no-dashboard"], stdout=subprocess.DEVNULL,
                                     stderr=subprocess.DEVNULL)
        workers = None
        try:
            time.sleep(3)
            workers = subprocess.Popen([dask, "worker", f"tcp://127.0.0.1:{port}", "--nworkers",
                                        "2", "--nthreads", "1", "--host", "127.0.0.1",
                                        "--no-dashboard"], stdout=subprocess.DEVNULL,
                                       stderr=subprocess.DEVNULL)
            client = connect(f"tcp://127.0.0.1:{port}")
            client.wait_for_workers(2, timeout=60)
            cluster = timed("dask cluster, 2 workers on loopback", batch, tmp / "dask",
                            "workers started before; their first case loads the code",
                            client=client)
            client.close()
        finally:
            for p in (workers, scheduler):
                if p is not None:
                    p.terminate()
                    p.wait(timeout=30)
    print(f"pool / cluster throughput = {pool / cluster:.2f}; one case alone {alone['wall_s']:.2f} s")


def _free_tcp_port() -> int:
    """A TCP port on loopback that the system has just given out as free."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


if __name__ == "__main__":
    main()
