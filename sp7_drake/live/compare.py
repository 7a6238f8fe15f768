"""A live run against the offline twin on the same input: what the cueing manager should
have seen, and how far (and how late) the live platform followed the offline one."""

from __future__ import annotations

import dataclasses

import numpy as np

from sp7_drake.live.plugin import decode_plugin, sample_attitude, vehicle_motion
from sp7_drake.units import REST_SPECIFIC_FORCE


def ideal_mca_input(datagrams, fs: float, tail_s: float, layout: str = "xplane") -> np.ndarray:
    """(K, 6) at fs [Hz] from the first datagram's time on: the plugin samples (with their
    own attitude) linearly interpolated, then tail_s of the vehicle at rest (a stream that
    stops is washed out with rest)."""
    samples = [decode_plugin(data) for _, data in datagrams]
    t = np.array([s.t for s in samples])
    motion = np.array([vehicle_motion(s, sample_attitude(s, layout), layout) for s in samples])
    ticks = np.arange(0.0, t[-1] - t[0] + tail_s, 1.0 / fs)
    out = np.column_stack([np.interp(ticks + t[0], t, motion[:, j]) for j in range(6)])
    out[ticks > t[-1] - t[0]] = [*REST_SPECIFIC_FORCE, 0.0, 0.0, 0.0]
    return out


@dataclasses.dataclass(frozen=True)
class Agreement:
    lag_s: float              # the live platform is this much later than the offline one
    rms: np.ndarray           # (6) per pose axis [m, rad]
    max: np.ndarray           # (6)
    samples: int


def agreement(live_t, live_pose, offline_t, offline_pose, start_s: float,
              max_lag_s: float = 0.3, lag_step_s: float = 0.001) -> Agreement:
    """The lag in [0, max_lag_s] that best aligns live (times on the offline clock, i.e.
    since the first plugin datagram was sent) with offline poses (K, 6), and the
    differences at that lag over live samples after start_s."""
    best = None
    for lag in np.arange(0.0, max_lag_s + 1e-12, lag_step_s):
        tau = np.asarray(live_t) - lag
        sel = (tau >= start_s) & (tau <= offline_t[-1])
        if sel.sum() < 10:
            continue
        offline = np.column_stack([np.interp(tau[sel], offline_t, offline_pose[:, j])
                                   for j in range(6)])
        error = live_pose[sel] - offline
        rms = np.sqrt(np.mean(error ** 2, axis=0))
        score = rms[:3].sum() / 1e-3 + np.degrees(rms[3:]).sum()
        if best is None or score < best[0]:
            best = (score, Agreement(float(lag), rms, np.abs(error).max(axis=0),
                                     int(sel.sum())))
    if best is None:
        raise ValueError("the live and offline runs do not overlap")
    return best[1]
