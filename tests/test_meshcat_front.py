"""The validating Meshcat front: malformed browser messages never reach Drake's Meshcat (one of
them used to end its websocket thread and abort the run), well-formed control events do."""

import asyncio
import json
import math
import os
import pathlib
import subprocess
import sys
import time
import urllib.request

import msgpack
from hypothesis import given
from hypothesis import strategies as st

from sp7_drake.meshcat_front import MAX_MESSAGE_BYTES, GuardedMeshcat, sanitized_control_event

REPO = pathlib.Path(__file__).resolve().parents[1]

ATTACKS = [b"\xc1", b"", b"\xff" * 9, msgpack.packb({"type": "slider", "name": 1, "value": 2}),
           msgpack.packb({"type": "slider", "name": "s", "value": "x"}),
           msgpack.packb({"type": "slider", "name": "s", "value": float("nan")}),
           msgpack.packb({"type": "slider", "name": "s", "value": True}),
           msgpack.packb({"type": "button", "name": ["b"]}),
           msgpack.packb({"type": "gamepad", "name": "", "gamepad": {"index": "x"}}),
           msgpack.packb([1, 2, 3]), msgpack.packb({1: 2}), b"\x91" * 5000,
           msgpack.packb({"type": "slider", "name": "s" * 10_000, "value": 1.0})]


def _event(message):
    return None if message is None else msgpack.unpackb(message, raw=False)


@given(st.binary(max_size=64))
def test_arbitrary_bytes_become_nothing_or_a_well_formed_event(message):
    event = _event(sanitized_control_event(message))
    if event is not None:
        assert set(event) in ({"type", "name"}, {"type", "name", "value"})
        assert event["type"] in ("slider", "button") and isinstance(event["name"], str)
        if event["type"] == "slider":
            assert isinstance(event["value"], float) and math.isfinite(event["value"])


@given(st.text(max_size=40), st.floats(allow_nan=False, allow_infinity=False, width=64,
                                       min_value=-1e300, max_value=1e300))
def test_well_formed_events_pass_with_their_values(name, value):
    slider = {"type": "slider", "name": name, "value": value}
    assert _event(sanitized_control_event(msgpack.packb(slider))) == slider
    button = {"type": "button", "name": name, "extra": [1]}
    assert _event(sanitized_control_event(msgpack.packb(button))) == \
        {"type": "button", "name": name}


def test_every_attack_is_refused():
    assert all(sanitized_control_event(a) is None for a in ATTACKS)
    assert sanitized_control_event(msgpack.packb({"type": "button", "name": "b"})) is not None
    assert len(b"\x91" * 5000) > MAX_MESSAGE_BYTES


async def _send(url: str, messages, wait_s: float = 0.5) -> None:
    from tornado.websocket import websocket_connect

    connection = await asyncio.wait_for(websocket_connect(url), 10.0)
    for message in messages:
        await connection.write_message(message, binary=isinstance(message, bytes))
    await asyncio.sleep(wait_s)
    connection.close()
    while await connection.read_message() is not None:  # until the close handshake ends
        pass


def test_drakes_meshcat_survives_every_attack_through_the_front():
    front = GuardedMeshcat()
    try:
        meshcat = front.meshcat
        meshcat.AddSlider("s", 0.0, 1.0, 0.01, 0.5)
        meshcat.AddButton("b")
        with urllib.request.urlopen(front.web_url() + "/", timeout=10) as response:
            page = response.read()
        assert b"meshcat" in page.lower()
        ws = front.web_url().replace("http://", "ws://") + "/"
        good = [msgpack.packb({"type": "slider", "name": "s", "value": 0.25}),
                msgpack.packb({"type": "button", "name": "b"})]
        asyncio.run(_send(ws, [*ATTACKS, "text frame", *good]))
        deadline = time.monotonic() + 10.0
        while meshcat.GetButtonClicks("b") < 1 and time.monotonic() < deadline:
            time.sleep(0.05)
        assert meshcat.GetSliderValue("s") == 0.25
        assert meshcat.GetButtonClicks("b") == 1
        meshcat.SetProperty("/Background", "visible", False)  # its thread still runs
        assert front.dropped == len(ATTACKS) + 1 and front.passed == 2
    finally:
        front.close()


def test_a_live_tuning_run_survives_malformed_frames_and_records_the_slider(tmp_path):
    """`sp7 simulate --meshcat --tune` in real time: 0xC1 and type-confused frames sent to
    the announced port, then a slider move; the run ends normally and records the move."""
    out = tmp_path / "run"
    env = {k: v for k, v in os.environ.items() if k != "SP7_QUICK"}
    process = subprocess.Popen(
        [sys.executable, "-m", "sp7_drake.cli", "simulate", REPO / "diagrams" /
         "sp7_mca_only.yaml", "--scenario", "lane_change", "--duration", "6", "--meshcat",
         "--tune", "--out", out], env={**env, "MPLBACKEND": "Agg"}, stdin=subprocess.DEVNULL,
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        url = None
        for line in process.stdout:
            if line.startswith("live view: "):
                url = line.split(": ", 1)[1].strip()
            if "18 sliders" in line:
                break
        assert url is not None
        ws = url.replace("http://", "ws://") + "/"
        move = msgpack.packb({"type": "slider", "name": "surge intensity", "value": 80.0})
        asyncio.run(_send(ws, [*ATTACKS, move], wait_s=1.0))
        _, err = process.communicate(timeout=120)
    finally:
        if process.poll() is None:
            process.kill()
            process.communicate()
    assert process.returncode == 0, err
    changes = json.loads((out / "summary.json").read_text())["live_tuning"]["changes"]
    assert [(c["value"], c["level"]) for c in changes] == [("surge.intensity", 80.0)]


def test_the_front_listens_on_loopback_only():
    front = GuardedMeshcat()
    try:
        assert front.web_url().startswith("http://127.0.0.1:")
        assert front.meshcat.web_url().startswith("http://127.0.0.1:")
        assert front.meshcat.port() != front.port
    finally:
        front.close()
