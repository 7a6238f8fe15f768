"""Live operation on loopback: a plugin emulator -> `sp7 cue` (60 Hz) -> `sp7 serve-twin`.

Per plant step (default 1 ms and 2 ms): serve-twin's step deadline misses while it streams
MOTION_DATA, the cueing manager's late ticks, the end-to-end latency from a plugin datagram
to the twin's motion (the lag that best aligns the live platform with the offline twin on
the same input, with the RMS difference left at that lag) and the link's own delay (a
target's arrival at the server after the manager sent it). With --soak S one run of S
seconds (the scenarios replayed back to back) also samples both processes' resident memory
every 10 s and accounts for every target.

    .venv/bin/python benchmarks/bench_live.py [--seconds 30] [--steps 0.001 0.002]
    .venv/bin/python benchmarks/bench_live.py --soak 600 [--steps 0.002] [--cueing mpc]
    (--keep DIR keeps the outputs: events.csv logs each late period; --realtime runs
    serve-twin at SCHED_FIFO priority)

Targets: deadline misses < 0.1 % of steps; no growth in memory; every target accounted for.
"""

import argparse
import csv
import dataclasses
import json
import os
import pathlib
import platform
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time

import numpy as np

from sp7_drake.live.compare import agreement, ideal_mca_input
from sp7_drake.live.emulator import plugin_datagrams, send_paced
from sp7_drake.live.probes import LOOPBACK, free_ports, wait_for_controller, wait_for_motion_data
from sp7_drake.motion.scenarios import make_scenario
from sp7_drake.twin.pipeline import load_pipeline_parts
from sp7_drake.twin.simulate import simulate_twin

SCENARIOS = ("braking", "lane_change", "takeoff", "tunnel_pitch")


def _sp7(*args):
    return subprocess.Popen([sys.executable, "-m", "sp7_drake.cli", *map(str, args)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, "MPLBACKEND": "Agg"})


def _rss_mb(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    return float("nan")


def _stream(seconds, fs):
    """Scenarios back to back until seconds, as one continuous plugin stream."""
    parts, total = [], 0
    while total < seconds * fs:
        for name in SCENARIOS:
            values = make_scenario(name, fs).values
            parts.append(values)
            total += len(values)
    motion = np.vstack(parts)[: int(seconds * fs)]
    return motion, plugin_datagrams(motion, fs)


def run_once(step, seconds, out, soak=False, realtime=False, cueing="classical"):
    parts = load_pipeline_parts()
    parts = dataclasses.replace(parts, config=dataclasses.replace(parts.config, cueing=cueing))
    fs = parts.mca.sample_rate_hz
    motion, datagrams = _stream(seconds, fs)
    controller, listen, control = free_ports(3)
    server = _sp7("serve-twin", "--bind", f"{LOOPBACK}:{controller}", "--time-step", step,
                  "--out", out / "server", *(["--realtime"] if realtime else []))
    cue = None
    memory = []
    try:
        wait_for_controller(controller, timeout=300.0)
        cue = _sp7("cue", "--listen", f"{LOOPBACK}:{listen}", "--control",
                   f"{LOOPBACK}:{control}", "--controller", f"{LOOPBACK}:{controller}",
                   "--rate", "60", "--cueing", cueing, "--out", out / "cue")
        wait_for_motion_data(control, timeout=300.0)
        stop = threading.Event()

        def sample_memory():
            while not stop.wait(10.0):
                memory.append((time.monotonic(), _rss_mb(server.pid), _rss_mb(cue.pid)))
        sampler = threading.Thread(target=sample_memory, daemon=True)
        sampler.start()
        sent = send_paced(datagrams, (LOOPBACK, listen))
        time.sleep(3.0)
        stop.set()
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            s.sendto(b"QUIT", (LOOPBACK, control))
        cue.communicate(timeout=120)
    finally:
        for process in (cue, server):
            if process is not None and process.poll() is None:
                process.send_signal(signal.SIGINT)
                process.communicate(timeout=120)
    server_summary = json.loads((out / "server" / "summary.json").read_text())
    cue_summary = json.loads((out / "cue" / "summary.json").read_text())
    result = {"step_ms": step * 1e3, "server": server_summary["deadline"],
              "cue_late_tick_share": cue_summary["late_tick_share"],
              "targets_sent": cue_summary["counts"]["targets_sent"],
              "targets_received": server_summary["targets_logged"],
              "motion_data_received": cue_summary["counts"]["motion_data"]}
    with open(out / "cue" / "sent.csv") as f:
        sent_at = {r["packet_id"]: float(r["t"]) for r in csv.DictReader(f)
                   if r["command"] == "EE_TARGETS"}
    with open(out / "server" / "targets.csv") as f:
        arrived = {r["packet_id"]: float(r["t"]) for r in csv.DictReader(f)}
    shift = server_summary["clock_origin_monotonic_s"] - cue_summary["clock_origin_monotonic_s"]
    delays = [arrived[k] + shift - sent_at[k] for k in sent_at if k in arrived]
    result["link_delay_ms"] = {"median": 1e3 * float(np.median(delays)),
                               "p99": 1e3 * float(np.percentile(delays, 99))}
    if soak:
        result["memory_mb"] = {"server": [m[1] for m in memory], "cue": [m[2] for m in memory]}
    else:
        fs_mca = cue_summary["rate_hz"]
        commanded = dataclasses.replace(parts.commanded_mca, sample_rate_hz=fs_mca)
        plant = dataclasses.replace(parts.plant_options, time_step_s=step)
        offline = simulate_twin(ideal_mca_input(datagrams, fs_mca, 6.0), commanded,
                                parts.geometry, parts.actuators, plant, log_rate_hz=125.0,
                                sensors=parts.sensors, cueing=parts.cueing())
        live = np.loadtxt(out / "server" / "platform.csv", delimiter=",", skiprows=1)
        since_first = live[:, 0] + server_summary["clock_origin_monotonic_s"] - sent[0]
        match = agreement(since_first, live[:, 1:], offline.t, offline.platform_pose, 2.0)
        result["latency_ms"] = 1e3 * match.lag_s
        result["rms_after_lag_mm_deg"] = [*(1e3 * match.rms[:3]),
                                          *np.degrees(match.rms[3:])]
    return result


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=30.0)
    parser.add_argument("--steps", type=float, nargs="+", default=[0.001, 0.002])
    parser.add_argument("--soak", type=float, metavar="S")
    parser.add_argument("--realtime", action="store_true",
                        help="serve-twin at real-time priority (needs root or CAP_SYS_NICE)")
    parser.add_argument("--cueing", choices=("classical", "mpc"), default="classical",
                        help="the cueing manager's cueing (sp7 cue --cueing)")
    parser.add_argument("--keep", type=pathlib.Path, metavar="DIR",
                        help="keep both programs' outputs in DIR/step_<ms>/{server,cue}")
    args = parser.parse_args()
    print(f"machine: {platform.node()}, {os.cpu_count()} cores; serve-twin "
          f"{'at real-time priority' if args.realtime else 'at normal priority'}; "
          f"{args.cueing} cueing")
    for step in args.steps:
        with tempfile.TemporaryDirectory() as folder:
            out = pathlib.Path(folder) if args.keep is None else \
                args.keep / f"step_{step * 1e3:g}"
            r = run_once(step, args.soak or args.seconds, out, soak=args.soak is not None,
                         realtime=args.realtime, cueing=args.cueing)
        d = r["server"]
        print(f"step {r['step_ms']:.0f} ms: late steps {d['late_steps']} of {d['steps']} "
              f"({100 * d['late_share']:.3f} %, worst {d['worst_lateness_ms']:.1f} ms); cue "
              f"late ticks {100 * r['cue_late_tick_share']:.3f} %; targets sent "
              f"{r['targets_sent']}, received {r['targets_received']}; MOTION_DATA received "
              f"{r['motion_data_received']}; link delay median "
              f"{r['link_delay_ms']['median']:.2f} ms, p99 {r['link_delay_ms']['p99']:.2f} ms")
        if "latency_ms" in r:
            rms = r["rms_after_lag_mm_deg"]
            print(f"  plugin datagram -> twin motion: {r['latency_ms']:.0f} ms; RMS difference "
                  f"to the offline twin after the lag: {rms[0]:.2f}/{rms[1]:.2f}/{rms[2]:.2f} "
                  f"mm, {rms[3]:.3f}/{rms[4]:.3f}/{rms[5]:.3f} deg")
        if "memory_mb" in r:
            for name, values in r["memory_mb"].items():
                if values:
                    print(f"  {name} RSS: first {values[0]:.1f} MB, last {values[-1]:.1f} MB, "
                          f"max {max(values):.1f} MB over {len(values)} samples")


if __name__ == "__main__":
    main()
