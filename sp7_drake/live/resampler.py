"""The plugin's samples, arriving when the network delivers them, resampled at the MCA's
ticks (pure logic: the caller passes the wall time).

The plugin time base (X-Plane's network time) is mapped onto the wall clock by the smallest
arrival - t seen (the least delayed sample), so jitter does not move the mapping; a tick at
wall time w reads the input at plugin time w - offset - delay, linearly interpolated between
the samples around it (delay: how much jitter the stream may have before a tick has to hold
the last sample). A sample whose time does not increase is dropped (stale, duplicated or
reordered); a plugin clock that jumps (pause, restart) re-anchors the mapping.
"""

from __future__ import annotations

import collections

import numpy as np

REANCHOR_S = 0.5
"""Mapping error [s] beyond which the plugin clock is taken to have jumped."""


class PluginResampler:
    def __init__(self, delay_s: float = 0.025, keep: int = 32):
        self.delay_s = delay_s
        self._samples: collections.deque = collections.deque(maxlen=keep)
        self._offset: float | None = None
        self.last_arrival: float | None = None
        self.counts = {"accepted": 0, "stale": 0, "held": 0, "reanchored": 0}

    def add(self, t: float, values: np.ndarray, arrival: float) -> str | None:
        """Take one sample (plugin time t [s], values (6)) that arrived at wall time
        arrival [s]; returns None, or why it was dropped."""
        if self._samples and t <= self._samples[-1][0]:
            if t < self._samples[-1][0] - REANCHOR_S and self.last_arrival is not None \
                    and arrival - self.last_arrival > REANCHOR_S:
                self._restart()
            else:
                self.counts["stale"] += 1
                return (f"plugin time {t:.6f} s does not follow {self._samples[-1][0]:.6f} s "
                        "(stale, duplicated or reordered)")
        offset = arrival - t
        if self._offset is None or abs(offset - self._offset) > REANCHOR_S:
            if self._offset is not None:
                self.counts["reanchored"] += 1
            self._offset = offset
        else:
            self._offset = min(self._offset, offset)
        self._samples.append((t, np.asarray(values, dtype=float)))
        self.last_arrival = arrival
        self.counts["accepted"] += 1
        return None

    def _restart(self) -> None:
        self._samples.clear()
        self._offset = None
        self.counts["reanchored"] += 1

    def at(self, wall: float) -> np.ndarray | None:
        """(6) the input at wall time wall, or None before the first sample."""
        if not self._samples:
            return None
        tau = wall - self._offset - self.delay_s
        newest_t, newest = self._samples[-1]
        if tau >= newest_t:
            if tau > newest_t + 1e-9:
                self.counts["held"] += 1
            return newest.copy()
        previous_t, previous = self._samples[0]
        if tau <= previous_t:
            return previous.copy()
        for t, values in self._samples:
            if t >= tau:
                w = (tau - previous_t) / (t - previous_t)
                return previous + w * (values - previous)
            previous_t, previous = t, values
        return newest.copy()
