"""The standalone HTML replay of `sp7 simulate --html`, opened in headless Chromium."""

import os
import signal
import subprocess

import numpy as np
from PIL import Image

from conftest import sp7, system_program

CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                  "--no-first-run", "--disable-background-networking",
                  "--disable-component-update", "--disable-sync", "--use-gl=swiftshader",
                  "--enable-unsafe-swiftshader", "--window-size=1000,800", "--timeout=15000"]


def screenshot(chromium, html, shot, profile, attempts=2, timeout_s=60):
    """Headless Chromium's screenshot of `html`; the browser's whole process group is killed
    when it overruns (`--virtual-time-budget` was seen to hang for good, `--timeout` bounds the
    page load), and one more attempt is made before giving up."""
    for attempt in range(attempts):
        browser = subprocess.Popen([chromium, *CHROMIUM_FLAGS,
                                    f"--user-data-dir={profile}-{attempt}",
                                    f"--screenshot={shot}", html.as_uri()],
                                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                   start_new_session=True)
        try:
            browser.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            pass
        finally:
            try:  # the browser's helpers too, whether or not it exited
                os.killpg(browser.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            browser.wait()
        if shot.exists() and shot.stat().st_size > 0:
            return shot
    raise AssertionError(f"headless Chromium wrote no screenshot in {attempts} attempts")


def test_replay_draws_the_model(tmp_path):
    chromium = system_program("chromium", "chromium-browser", package="chromium")
    html = tmp_path / "replay.html"
    result = sp7("simulate", "--scenario", "braking", "--duration", "1", "--html", str(html),
                 "--out", str(tmp_path / "run"))
    assert result.returncode == 0, result.stderr
    assert html.stat().st_size > 100_000 and oct(html.stat().st_mode)[-3:] != "600"
    shot = tmp_path / "shot.png"
    screenshot(chromium, html, shot, tmp_path / "profile")
    pixels = np.asarray(Image.open(shot).convert("RGB")).astype(int)
    red = (pixels[..., 0] > 150) & (pixels[..., 1] < 90) & (pixels[..., 2] < 90)
    blue = (pixels[..., 2] > 120) & (pixels[..., 0] < 90)
    green = (pixels[..., 1] > 150) & (pixels[..., 0] < 190) & (pixels[..., 2] < 190) & \
        (pixels[..., 1] - pixels[..., 0] > 30)
    # The seat (red), the cranks (blue) and the reference ghost (green) are drawn: the scene
    # loaded, not a blank page.
    assert red.sum() > 500 and blue.sum() > 100 and green.sum() > 100, \
        (red.sum(), blue.sum(), green.sum())
