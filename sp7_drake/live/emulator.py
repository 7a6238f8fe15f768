"""A game plugin emulator: a vehicle motion sent as the lab's plugin datagrams, paced to the
wall clock (for tests, benchmarks and trying `sp7 cue` without a simulator game)."""

from __future__ import annotations

import socket
import time

import numpy as np

from sp7_drake.live.plugin import encode_plugin, plugin_sample, propagate_attitude

PLUGIN_RATE_HZ = 60.0
"""X-Plane's plugin rate (docs/sp7_protocol.md section 9)."""


def plugin_datagrams(motion: np.ndarray, fs: float, rate_hz: float = PLUGIN_RATE_HZ,
                     heading_deg: float = 0.0, t0: float = 100.0, layout: str = "xplane"
                     ) -> list[tuple[float, bytes]]:
    """(plugin time [s], datagram) at rate_hz for motion (K, 6) sampled at fs [Hz]: specific
    force and angular velocity in V, the attitude integrated from level at heading_deg; the
    datagrams of the X-Plane or the MSFS plugin (layout, sp7_drake.live.plugin)."""
    from sp7_drake.live.plugin import attitude_rotation

    duration = motion.shape[0] / fs
    times = np.arange(0.0, duration, 1.0 / rate_hz)
    r_wv = attitude_rotation(0.0, 0.0, heading_deg)
    out, previous = [], 0.0
    for t in times:
        k = min(int(round(t * fs)), motion.shape[0] - 1)
        r_wv = propagate_attitude(r_wv, motion[k, 3:6], t - previous)
        previous = t
        out.append((t0 + t, encode_plugin(plugin_sample(t0 + t, motion[k], r_wv,
                                                               layout=layout))))
    return out


def send_paced(datagrams, destination, start: float | None = None, clock=time.monotonic):
    """Send each (t, datagram) at start + (t - t_first) on clock; returns the send times."""
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sent = []
    try:
        start = clock() if start is None else start
        first = datagrams[0][0]
        for t, data in datagrams:
            delay = start + (t - first) - clock()
            if delay > 0:
                time.sleep(delay)
            sock.sendto(data, destination)
            sent.append(clock())
    finally:
        sock.close()
    return sent
