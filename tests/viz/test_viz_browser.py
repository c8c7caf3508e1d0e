"""The meshcat view in a real browser: the static HTML (file://) and the live server.

The browser tests open the exported HTML (file://) and a live meshcat server (http://127.0.0.1)
in headless Chromium and look at the screenshots: both hands' colour families must be present,
the human left of the robot, and the animation must move the scene. They skip only where no
Chromium is installed (``.ci/run`` installs it). Set ``SYNERGY_KIN_SCREENSHOTS=DIR`` to keep the
screenshots.
"""

from __future__ import annotations

import io
import os
import time
from pathlib import Path

import numpy as np
import pytest
import viz_cases as cases  # tests/viz/viz_cases.py
from browser import Chromium, chromium_path, meshcat_ready_js  # tests/viz/browser.py
from PIL import Image

import synergy_kin as sk
from synergy_kin import viz

CHROMIUM = chromium_path()
needs_chromium = pytest.mark.skipif(CHROMIUM is None, reason="chromium is not installed")
BROWSER_TIMEOUT = 60.0  # seconds per Chromium session


@pytest.fixture(scope="module")
def hands() -> tuple[sk.Hand, sk.Hand]:
    return cases.hands()


@pytest.fixture(scope="module")
def traj() -> sk.Trajectory:
    return cases.trajectory()


@pytest.fixture(scope="module")
def html_file(tmp_path_factory, traj, hands) -> Path:
    human, robot = hands
    return viz.export_html(traj, human, robot, tmp_path_factory.mktemp("html") / "scene.html")


HUMAN_HUE = (10.0, 40.0)  # degrees: skin tone
ROBOT_HUE = (205.0, 235.0)  # degrees: steel blue
WIDTH, HEIGHT = 960, 640  # software WebGL: its cost grows with the pixels
MIN_PIXELS = 3000  # of WIDTH x HEIGHT, for each hand


SIZE = {"width": WIDTH, "height": HEIGHT}


def _families(png: bytes) -> dict[str, np.ndarray]:
    """Masks of the pixels in each hand's colour family (by hue, saturated enough)."""
    hsv = np.asarray(Image.open(io.BytesIO(png)).convert("RGB").convert("HSV"), dtype=float)
    hue, sat, val = hsv[..., 0] * 360.0 / 255.0, hsv[..., 1] / 255.0, hsv[..., 2] / 255.0
    lit = (val > 0.25) & (sat > 0.25)
    return {
        "human": lit & (hue >= HUMAN_HUE[0]) & (hue <= HUMAN_HUE[1]),
        "robot": lit & (hue >= ROBOT_HUE[0]) & (hue <= ROBOT_HUE[1]) & (sat > 0.35),
    }


def _check_two_hands(png: bytes, name: str) -> dict[str, int]:
    _keep(png, name)
    masks = _families(png)
    counts = {side: int(m.sum()) for side, m in masks.items()}
    assert counts["human"] > MIN_PIXELS, f"{name}: too few human-coloured pixels {counts}"
    assert counts["robot"] > MIN_PIXELS, f"{name}: too few robot-coloured pixels {counts}"
    cols = {side: np.nonzero(m)[1].mean() for side, m in masks.items()}
    assert cols["human"] < cols["robot"], f"{name}: the human hand should be left of the robot"
    grey = np.asarray(Image.open(io.BytesIO(png)).convert("L"), dtype=float)
    assert grey.std() > 10, f"{name}: the canvas looks blank"
    return counts


def _keep(png: bytes, name: str) -> None:
    out = os.environ.get("SYNERGY_KIN_SCREENSHOTS")
    if out:
        Path(out).mkdir(parents=True, exist_ok=True)
        (Path(out) / name).write_bytes(png)


def _changed_fraction(a: bytes, b: bytes) -> float:
    ia = np.asarray(Image.open(io.BytesIO(a)).convert("RGB"), dtype=int)
    ib = np.asarray(Image.open(io.BytesIO(b)).convert("RGB"), dtype=int)
    return float((np.abs(ia - ib).sum(axis=2) > 30).mean())


def _seek(t: float) -> str:
    return f"viewer.animator.pause(); viewer.animator.seek({t}); viewer.set_dirty(); true"


def _min_meshes(traj, hands) -> int:
    human, robot = hands
    return sum(h.geometry_model("visual").ngeoms + h.n_points + 1 for h in (human, robot))


@needs_chromium
def test_browser_opens_the_static_html_offline(html_file, traj, hands):
    ready = meshcat_ready_js(_min_meshes(traj, hands))
    url = html_file.resolve().as_uri()
    duration = float(traj.t[-1] - traj.t[0])
    t0 = time.monotonic()
    with Chromium(CHROMIUM, timeout=BROWSER_TIMEOUT) as browser:
        start = browser.screenshot(url, **SIZE, ready_js=ready, script=_seek(0.0))
        end = browser.screenshot(url, **SIZE, ready_js=ready, script=_seek(duration))
    elapsed = time.monotonic() - t0
    for shot in (start, end):
        assert not shot.exceptions, shot.exceptions
        external = [u for u in shot.requests if not u.startswith(("file:", "data:"))]
        assert not external, f"the static HTML requested {external}"
    _check_two_hands(start.png, "static_start.png")
    _check_two_hands(end.png, "static_end.png")
    assert _changed_fraction(start.png, end.png) > 0.005, "the animation does not move the scene"
    assert elapsed < BROWSER_TIMEOUT


@needs_chromium
def test_browser_shows_the_live_meshcat_server(traj, hands):
    human, robot = hands
    with viz.show(traj, human, robot) as view:
        assert view.url.startswith("http://127.0.0.1:")
        proc = view.visualizer.window.server_proc
        with Chromium(CHROMIUM, timeout=BROWSER_TIMEOUT) as browser:
            shot = browser.screenshot(
                view.url,
                **SIZE,
                ready_js=meshcat_ready_js(_min_meshes(traj, hands)),
                script=_seek(0.5 * float(traj.t[-1] - traj.t[0])),
            )
        assert not shot.exceptions, shot.exceptions
        origin = view.url.split("/static/", 1)[0]  # http://127.0.0.1:PORT
        elsewhere = [u for u in shot.requests if not u.startswith((origin, "data:"))]
        assert not elsewhere, f"the live page requested {elsewhere}"
        _check_two_hands(shot.png, "live.png")
    assert view.closed and proc.poll() is not None  # the server is gone
