"""QUIT ends `sp7 cue` only after the plugin's datagrams that came before it are counted: the
two arrive on different sockets, so the loop may read QUIT first (a busy machine makes it)."""

import socket

from sp7_drake.live.cue import CueManager, CueOptions
from sp7_drake.live.emulator import plugin_datagrams
from sp7_drake.motion.scenarios import make_scenario
from sp7_drake.twin.pipeline import load_pipeline_parts

PARTS = load_pipeline_parts()
LATE = 30   # plugin datagrams that arrive while the manager reads its control socket


def test_quit_counts_the_plugin_datagrams_that_came_before_it(tmp_path):
    fs = PARTS.mca.sample_rate_hz
    datagrams = plugin_datagrams(make_scenario("lane_change", fs).values[:int(2 * fs)], fs)
    manager = CueManager(PARTS.commanded_mca, PARTS.mca, CueOptions(
        listen=("127.0.0.1", 0), control=("127.0.0.1", 0), controller=("127.0.0.1", 9),
        wait_for_control=True, duration_s=20.0), tmp_path, PARTS.geometry)
    plugin_port = manager.plugin_sock.getsockname()[1]
    read_control = manager._control
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as game, \
            socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as operator:

        def control_with_late_plugin_datagrams(data, source):
            if data.startswith(b"QUIT"):   # they reach the plugin socket meanwhile
                for _, datagram in datagrams[:LATE]:
                    game.sendto(datagram, ("127.0.0.1", plugin_port))
            read_control(data, source)

        manager._control = control_with_late_plugin_datagrams
        operator.sendto(b"QUIT", manager.control_sock.getsockname())
        summary = manager.run()
    assert summary["counts"]["control_words"] == 1
    assert summary["counts"]["plugin_datagrams"] == LATE
