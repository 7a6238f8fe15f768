"""The live listeners under datagram floods on loopback, from one sender on the same machine at
the highest rate it reaches (no pacing).

- serve-twin, bursts: after a burst of N valid-size frames with an unknown command (default
  2,000, 5,000 and 20,000), how long until a CONNECT is answered (probed every 5 ms from
  the burst's end); then a sustained flood of --flood-seconds while a CONNECT probe runs
  every 50 ms: the probes' worst answer time, the twin's late plant steps (its own deadline
  monitor) and the datagrams it shed.
- cue: the same flood on `sp7 cue`'s plugin port while it is connected to serve-twin: its
  late ticks, the STAT probes' worst answer time, the targets serve-twin executed, and
  whether the cue noticed the controller going silent (events "controller_silent").

    .venv/bin/python benchmarks/bench_flood.py [--bursts 2000 5000 20000] [--flood-seconds 5]

Targets: CONNECT answered within 100 ms after any burst; no late second of the twin and no
probe above 100 ms during a flood.
"""

import argparse
import json
import os
import pathlib
import platform
import subprocess
import sys
import tempfile
import threading
import time

from sp7_drake.live.probes import (LOOPBACK, UNKNOWN_COMMAND, burst, connect_latency, control,
                                   flood, free_ports, wait_for_controller, wait_for_motion_data)
from sp7_drake.live.protocol import Command, encode_frame

KINDS = {"unknown": UNKNOWN_COMMAND,
         "targets": encode_frame(7, Command.EE_TARGETS, b"\1" * 48),
         "short": b"\0" * 20}
"""Flood frames: the right size and magic with an unknown command; EE_TARGETS from a source
that is not the connected client; a datagram of the wrong size."""


def _sp7(*args):
    return subprocess.Popen([sys.executable, "-m", "sp7_drake.cli", *map(str, args)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, "MPLBACKEND": "Agg"})


def _stop(process) -> str:
    if process.poll() is None:
        process.send_signal(2)
    try:
        _, err = process.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        process.kill()
        _, err = process.communicate()
    return err


def serve_twin_figures(bursts, flood_s: float, folder: pathlib.Path, junk: bytes) -> dict:
    (port,) = free_ports(1)
    out = folder / "serve"
    server = _sp7("serve-twin", "--bind", f"{LOOPBACK}:{port}", "--out", out)
    figures = {"bursts": {}}
    try:
        wait_for_controller(port)
        for count in bursts:
            rate = burst(port, count, junk)
            figures["bursts"][count] = {"rate_per_s": rate,
                                        "connect_after_s": connect_latency(port)}
            time.sleep(0.3)
        stop, rates, worst = threading.Event(), [], 0.0
        thread = threading.Thread(target=flood, args=(port, flood_s, stop, rates, junk))
        thread.start()
        probes = 0
        while thread.is_alive():
            worst = max(worst, connect_latency(port, timeout_s=5.0))
            probes += 1
            time.sleep(0.05)
        thread.join()
        figures["flood"] = {"rate_per_s": rates[0] if rates else 0.0, "probes": probes,
                            "worst_connect_s": worst}
    finally:
        err = _stop(server)
    summary = json.loads((out / "summary.json").read_text()) if (out / "summary.json").is_file() \
        else {"error": err[-400:]}
    figures["summary"] = {k: summary.get(k) for k in ("deadline", "datagrams", "shed",
                                                      "session", "error")}
    return figures


def stat_latency(port: int, timeout_s: float = 5.0) -> float:
    """Seconds until `sp7 cue` on control port answers a STAT (inf after timeout_s)."""
    start = time.perf_counter()
    reply = control(port, b"STAT", timeout_s)
    return time.perf_counter() - start if reply else float("inf")


def cue_figures(flood_s: float, folder: pathlib.Path) -> dict:
    """Flood `sp7 cue`'s plugin port while it is connected to serve-twin (no plugin stream:
    ALIVE keeps the session), probing STAT every 50 ms."""
    controller, listen, ctl = free_ports(3)
    server = _sp7("serve-twin", "--bind", f"{LOOPBACK}:{controller}", "--out", folder / "s")
    cue = None
    try:
        wait_for_controller(controller)
        cue = _sp7("cue", "--listen", f"{LOOPBACK}:{listen}", "--control", f"{LOOPBACK}:{ctl}",
                   "--controller", f"{LOOPBACK}:{controller}", "--out", folder / "c")
        wait_for_motion_data(ctl)
        stop, rates, worst, probes = threading.Event(), [], 0.0, 0
        thread = threading.Thread(target=flood, args=(listen, flood_s, stop, rates,
                                                      b"\0" * 76))
        thread.start()
        while thread.is_alive():
            worst = max(worst, stat_latency(ctl))
            probes += 1
            time.sleep(0.05)
        thread.join()
        control(ctl, b"QUIT")
        cue.communicate(timeout=60)
    finally:
        if cue is not None and cue.poll() is None:
            _stop(cue)
        _stop(server)
    c = json.loads((folder / "c" / "summary.json").read_text())
    events = (folder / "s" / "events.csv").read_text()
    return {"rate_per_s": rates[0] if rates else 0.0, "probes": probes, "worst_stat_s": worst,
            "late_tick_share": c["late_tick_share"], "shed": c["intake"]["plugin"]["shed"],
            "controller_silences": c["counts"]["controller_silences"],
            "watchdog_homes": events.count("watchdog")}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bursts", type=int, nargs="+", default=[2000, 5000, 20000])
    parser.add_argument("--flood-seconds", type=float, default=5.0)
    parser.add_argument("--kind", choices=sorted(KINDS), default="unknown",
                        help="what the flood sends (default: frames with an unknown command)")
    args = parser.parse_args(argv)
    print(f"machine: {platform.node()} ({os.cpu_count()} cores)")
    with tempfile.TemporaryDirectory() as tmp:
        figures = serve_twin_figures(args.bursts, args.flood_seconds, pathlib.Path(tmp),
                                     KINDS[args.kind])
    for count, b in figures["bursts"].items():
        print(f"serve-twin: burst of {count} frames at {b['rate_per_s']:,.0f}/s: CONNECT "
              f"answered {1e3 * b['connect_after_s']:.1f} ms after it")
    f = figures["flood"]
    d = figures["summary"].get("deadline") or {}
    print(f"serve-twin: {args.flood_seconds:g} s flood at {f['rate_per_s']:,.0f}/s: worst "
          f"CONNECT probe {1e3 * f['worst_connect_s']:.1f} ms ({f['probes']} probes); late "
          f"steps {d.get('late_steps')} of {d.get('steps')}, worst "
          f"{d.get('worst_lateness_ms') or 0:.2f} ms; shed {figures['summary'].get('shed')}"
          f"; datagrams handled {figures['summary'].get('datagrams')}")
    with tempfile.TemporaryDirectory() as tmp:
        c = cue_figures(args.flood_seconds, pathlib.Path(tmp))
    print(f"cue: {args.flood_seconds:g} s flood of its plugin port at {c['rate_per_s']:,.0f}/s: "
          f"worst STAT {1e3 * c['worst_stat_s']:.1f} ms ({c['probes']} probes); late ticks "
          f"{100 * c['late_tick_share']:.2f} %; shed {c['shed']}; serve-twin's watchdog "
          f"ended the session {c['watchdog_homes']} times; the cue saw the controller fall "
          f"silent {c['controller_silences']} times")
    return 0


if __name__ == "__main__":
    sys.exit(main())
