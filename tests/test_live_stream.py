"""A valid plugin stream lost, duplicated, reordered and jittered on its way to the cueing
manager: what it sends stays smooth and inside the limits (the manager's own code, driven by
a simulated clock instead of its sockets' loop)."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from conftest import examples
from live_processes import csv_rows
from sp7_drake.live.cue import CueManager, CueOptions, Link
from sp7_drake.live.emulator import plugin_datagrams
from sp7_drake.live.protocol import Command, CommandReply, ReplyCode, encode_frame
from sp7_drake.mca.params import box_bounds, envelope_si
from sp7_drake.motion.scenarios import make_scenario
from sp7_drake.twin.pipeline import load_pipeline_parts

PARTS = load_pipeline_parts()
FS = PARTS.mca.sample_rate_hz
DT = 1.0 / FS
MOTION = make_scenario("lane_change", FS).values[: int(6 * FS)]
DATAGRAMS = plugin_datagrams(MOTION, FS)
SPEED, ACCELERATION = (np.array(v) for v in envelope_si(PARTS.commanded_mca.envelope))
LOWER, UPPER = box_bounds(PARTS.mca.workspace)


START = 1000.0    # the fake clock's reading when the manager starts [s]


class FakeClock:
    def __init__(self):
        self.t = START

    def __call__(self):
        return self.t


def replay(arrivals, out, seconds: float = 8.0, **options) -> None:
    """Feed (time since start [s], datagram) arrivals to a cueing manager connected to a
    controller (its CONNECT answered here) and tick it at its rate for seconds, on a fake
    clock; its logs go to out. The controller endpoint is loopback's discard port."""
    clock = FakeClock()
    manager = CueManager(PARTS.commanded_mca, PARTS.mca, CueOptions(
        listen=("127.0.0.1", 0), control=("127.0.0.1", 0), controller=("127.0.0.1", 9),
        grace_ticks=0, **options), out, PARTS.geometry, clock=clock)
    try:
        manager.start_clock()
        manager.connect()
        manager.tick(0.0)                  # sends CONNECT
        reply = CommandReply(Command.CONNECT, int(ReplyCode.OK)).payload()
        manager.controller_datagram(encode_frame(manager.connect_id, Command.CMD_REPLY, reply),
                                    ("127.0.0.1", 9))
        assert manager.link == Link.CONNECTED and manager.started
        i = 0
        for tick in range(1, int(seconds * FS)):
            now = tick / FS
            while i < len(arrivals) and arrivals[i][0] <= now:
                clock.t = START + arrivals[i][0]
                manager.plugin_datagram(arrivals[i][1], ("127.0.0.1", 1))
                i += 1
            clock.t = START + now
            manager.tick(now)
    finally:
        manager.close()


def test_msfs_datagrams_give_the_motion_they_carry(tmp_path):
    """The MSFS plugin's slots (body-frame acceleration, radians) read with --plugin msfs give
    the MCA the same input as the X-Plane plugin's datagrams of the same motion."""
    inputs = {}
    for layout in ("xplane", "msfs"):
        datagrams = plugin_datagrams(MOTION, FS, heading_deg=40.0, layout=layout)
        arrivals = [(t - datagrams[0][0], data) for t, data in datagrams]
        (tmp_path / layout).mkdir()
        replay(arrivals, tmp_path / layout, seconds=5.0, plugin=layout)
        inputs[layout] = np.array([[float(r[c]) for c in ("fx", "fy", "fz", "wx", "wy", "wz")]
                                   for r in csv_rows(tmp_path / layout / "reference.csv")])
    assert inputs["msfs"].shape == inputs["xplane"].shape and len(inputs["msfs"]) > 3 * FS
    assert np.abs(inputs["xplane"][:, 1]).max() > 1.0       # a lane change: sway moves
    np.testing.assert_allclose(inputs["msfs"], inputs["xplane"], atol=1e-4)


@settings(max_examples=examples(6), deadline=None)
@given(loss=st.floats(0.0, 0.3), duplicate=st.floats(0.0, 0.3), reorder=st.floats(0.0, 0.3),
       jitter_s=st.floats(0.0, 0.03), seed=st.integers(0, 2**32 - 1))
def test_a_disturbed_stream_gives_smooth_targets_inside_the_limits(
        tmp_path_factory, loss, duplicate, reorder, jitter_s, seed):
    rng = np.random.default_rng(seed)
    arrivals = []
    for k, (t, data) in enumerate(DATAGRAMS):
        if rng.random() < loss:
            continue
        at = (t - DATAGRAMS[0][0]) + rng.uniform(0.0, jitter_s)
        if rng.random() < reorder:
            at += 1.5 / 60.0            # overtaken by the next one
        arrivals.append((at, data))
        if rng.random() < duplicate:
            arrivals.append((at + rng.uniform(0.0, 0.01), data))
    arrivals.sort(key=lambda a: a[0])
    out = tmp_path_factory.mktemp("stream")
    replay(arrivals, out)
    targets = np.array([[float(r[f"v{i}"]) for i in range(12)]
                        for r in csv_rows(out / "sent.csv") if r["command"] == "EE_TARGETS"])
    assert len(targets) > 4.0 * FS
    assert np.all(targets[:, :6] >= LOWER) and np.all(targets[:, :6] <= UPPER)
    # Smooth: per tick the pose moves at most the envelope's speed, its rate changes at most
    # by the envelope's acceleration (Q16.16 adds at most one LSB per value).
    lsb = 2.0 / 65536
    step = np.abs(np.diff(targets[:, :6], axis=0))
    assert np.all(step <= SPEED * DT + lsb)
    rate = np.diff(targets[:, :6], axis=0) / DT
    assert np.all(np.abs(np.diff(rate, axis=0)) <= ACCELERATION * DT + 2 * lsb / DT)
    # The tilt the MCA commands keeps to the perception thresholds.
    tilt = np.degrees(np.array([[float(r["tilt_roll"]), float(r["tilt_pitch"])]
                                for r in csv_rows(out / "reference.csv")]))
    tilt_rate = np.diff(tilt, axis=0) / DT
    assert np.abs(tilt_rate).max() <= 3.0 + 1e-6
    assert np.abs(np.diff(tilt_rate, axis=0) / DT).max() <= 0.3 + 1e-6

