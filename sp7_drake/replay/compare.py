"""The twin against the real machine, joint by joint: what `sp7 replay` reports.

All figures are computed on the log's own frames (the real controller's 80 Hz clock), in
degrees: twin minus real, RMS and max; the lag of the twin behind the real joint (the peak
of the cross-correlation of the two rates, within +-MAX_LAG_S, refined by a parabola through
the peak; positive: the twin moves later); and, from the reference the log holds, its stops
(where the position reference stops changing) and its ramps (a constant reference rate):
the overshoot past the final target and the time back within SETTLED_DEG, the lead of the
position over the reference on the ramp (after its first RAMP_SETTLE_S), and the peak rate
in the first START_WINDOW_S over the commanded rate.
"""

from __future__ import annotations

import math

import numpy as np

from sp7_drake.mechanism.plant import ACTUATED_JOINTS

MAX_LAG_S = 0.5
STILL_DEG = 0.05
"""A joint whose real range is below this [deg] does not move: no lag, stop or ramp."""
SETTLED_DEG = 0.05
STOP_WINDOW_S = 3.0
"""How long after a stop its overshoot is looked for [s]."""
RAMP_MIN_S = 1.0
RAMP_SETTLE_S = 1.0
START_WINDOW_S = 0.5


def _deg(x):
    return np.degrees(x)


def lag_s(t: np.ndarray, twin: np.ndarray, real: np.ndarray) -> float | None:
    """The twin's lag behind real [s] (module docstring), or None when the peak lies at
    the edge of the search window (no estimate)."""
    step = float(np.median(np.diff(t)))
    grid = np.arange(t[0], t[-1], step)
    a = np.gradient(np.interp(grid, t, twin), step)
    b = np.gradient(np.interp(grid, t, real), step)
    a, b = a - a.mean(), b - b.mean()
    shifts = np.arange(-int(MAX_LAG_S / step), int(MAX_LAG_S / step) + 1)
    n = grid.size
    score = np.array([a[max(s, 0):n + min(s, 0)] @ b[max(-s, 0):n - max(s, 0)]
                      for s in shifts])
    k = int(np.argmax(score))
    if k in (0, shifts.size - 1):
        return None
    y0, y1, y2 = score[k - 1:k + 2]
    curvature = y0 - 2.0 * y1 + y2
    offset = 0.5 * (y0 - y2) / curvature if curvature != 0.0 else 0.0
    return float((shifts[k] + offset) * step)


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """[start, stop) index ranges where mask is true."""
    edges = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    return list(zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)))


def ramps(t, qref, qdotref) -> list[tuple[int, int]]:
    """[start, stop) frames of a constant, non-zero reference rate lasting RAMP_MIN_S."""
    out = []
    for start, stop in _runs(qdotref != 0.0):
        values = qdotref[start:stop]
        if np.all(values == values[0]) and t[stop - 1] - t[start] >= RAMP_MIN_S:
            out.append((start, stop))
    return out


HOLD_S = 0.5
"""A position reference that then holds this long [s] has stopped."""


def stops(t, qref) -> list[int]:
    """Frames where the position reference changes and then holds for HOLD_S."""
    changes = np.flatnonzero(np.diff(qref) != 0.0) + 1
    following = np.append(t[changes[1:]], t[-1]) if changes.size else changes
    return [int(k) for k, then in zip(changes, following) if then - t[k] >= HOLD_S]


def _overshoot(t, q, target, direction, k, end):
    """(overshoot past target [deg], time from t[k] back within SETTLED_DEG [s] or None)."""
    window = slice(k, end)
    past = _deg(direction * (q[window] - target))
    far = np.flatnonzero(np.abs(past) > SETTLED_DEG)
    settle = None if far.size and far[-1] == past.size - 1 else \
        float(t[k + far[-1] + 1] - t[k]) if far.size else 0.0
    return float(max(past.max(), 0.0)), settle


def compare(t: np.ndarray, twin_q: np.ndarray, real_q: np.ndarray, qref: np.ndarray,
            qdotref: np.ndarray) -> dict:
    """The comparison of one replay (module docstring): (N,) times [s], (N, 7) twin and real
    joints [rad], the log's references (N, 7) [rad, rad/s]."""
    joints, stop_rows, ramp_rows = {}, [], []
    for j, name in enumerate(ACTUATED_JOINTS):
        twin, real = twin_q[:, j], real_q[:, j]
        difference = _deg(twin - real)
        entry = {"rms_deg": float(np.sqrt(np.mean(difference ** 2))),
                 "max_deg": float(np.abs(difference).max()),
                 "real_range_deg": float(_deg(real.max() - real.min()))}
        if entry["real_range_deg"] < STILL_DEG:
            entry.update(lag_s=None, lag_note="the joint does not move")
        else:
            lag = lag_s(t, twin, real)
            entry.update(lag_s=lag, lag_note=None if lag is not None else
                         f"the correlation peaks at the +-{MAX_LAG_S:g} s edge: no estimate")
            for k in stops(t, qref[:, j]):
                end = int(np.searchsorted(t, t[k] + STOP_WINDOW_S))
                direction = math.copysign(1.0, qref[k, j] - qref[k - 1, j])
                real_over, real_settle = _overshoot(t, real, qref[k, j], direction, k, end)
                twin_over, twin_settle = _overshoot(t, twin, qref[k, j], direction, k, end)
                stop_rows.append({"joint": name, "t_s": float(t[k]),
                                  "target_deg": float(_deg(qref[k, j])),
                                  "real_overshoot_deg": real_over,
                                  "twin_overshoot_deg": twin_over,
                                  "real_settle_s": real_settle, "twin_settle_s": twin_settle})
            real_rate, twin_rate = np.gradient(real, t), np.gradient(twin, t)
            for start, stop in ramps(t, qref[:, j], qdotref[:, j]):
                rate = qdotref[start, j]
                steady = (t >= t[start] + RAMP_SETTLE_S) & (t < t[stop - 1])
                early = (t >= t[start]) & (t < t[start] + START_WINDOW_S)
                ramp_rows.append({
                    "joint": name, "t_start_s": float(t[start]), "t_end_s": float(t[stop - 1]),
                    "rate_deg_s": float(_deg(rate)),
                    "real_lead_deg": float(_deg(np.mean((real - qref[:, j])[steady]))),
                    "twin_lead_deg": float(_deg(np.mean((twin - qref[:, j])[steady]))),
                    "real_start_rate_ratio": float(np.max(real_rate[early] * np.sign(rate))
                                                   / abs(rate)),
                    "twin_start_rate_ratio": float(np.max(twin_rate[early] * np.sign(rate))
                                                   / abs(rate)),
                })
        entry["final_deg"] = {"real": float(_deg(real[-1])), "twin": float(_deg(twin[-1]))}
        joints[name] = entry
    return {"joints": joints, "stops": stop_rows, "ramps": ramp_rows}
