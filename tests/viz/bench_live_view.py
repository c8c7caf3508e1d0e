"""What one update of the live camera view costs (a benchmark, not a test: run it by hand).

    python tests/viz/bench_live_view.py [--robot allegro_right] [--frames 300] [--no-browser]

A LiveRetargetView on its own meshcat server, with a headless Chromium showing it (unless
``--no-browser``: then the server forwards to no one), is fed the paradigmatic hand closing and
opening and the robot moving, first as fast as it takes them (``max_rate=None``, each update
followed by a wait for the server: the cost of one update in the caller, and the server's time
to work through it), then at a camera's 30 frames a second with the default rate limit (how
many frames are drawn and skipped). Times are wall-clock on this machine.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from browser import CHROMIUM_FLAGS, chromium_path  # noqa: E402  (tests/viz/browser.py)

import synergy_kin as sk  # noqa: E402
from synergy_kin.viz import LiveRetargetView  # noqa: E402
from synergy_kin.viz.live_layout import model_landmarks  # noqa: E402


def _frames(robot: sk.Hand, n: int) -> tuple[np.ndarray, np.ndarray]:
    s = 0.5 - 0.5 * np.cos(np.linspace(0.0, 4.0 * np.pi, n))
    keypoints = np.array([model_landmarks(0.6 * v) for v in s])
    q_r = np.array([robot.clip(robot.start + v * 0.5 * (robot.upper - robot.start)) for v in s])
    return q_r, keypoints


def _browser(url: str) -> tuple[subprocess.Popen, str] | None:
    binary = chromium_path()
    if binary is None:
        print("no chromium on PATH: measuring without a browser")
        return None
    profile = tempfile.mkdtemp(prefix="synergy-kin-bench-")
    proc = subprocess.Popen(
        [binary, *CHROMIUM_FLAGS, f"--user-data-dir={profile}", url],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    time.sleep(5.0)  # let it load the viewer and the scene
    return proc, profile


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", default="allegro_right")
    parser.add_argument("--frames", type=int, default=300)
    parser.add_argument("--no-browser", action="store_true")
    args = parser.parse_args()
    robot = sk.load_hand(args.robot)
    q_r, keypoints = _frames(robot, args.frames)

    with LiveRetargetView(robot, max_rate=None) as view:
        browser = None if args.no_browser else _browser(view.url)
        try:
            cost, drain = [], []
            for k in range(args.frames):
                start = time.perf_counter()
                assert view.update(q_r[k], keypoints[k], k / 30.0)
                mid = time.perf_counter()
                view.flush()
                cost.append(mid - start)
                drain.append(time.perf_counter() - mid)
            ms = 1e3 * np.array(cost)
            server = 1e3 * (np.array(cost) + np.array(drain))
            print(
                f"{args.robot}, {'no browser' if browser is None else 'headless Chromium'}: "
                f"update() {np.median(ms):.2f} ms median, {np.percentile(ms, 90):.2f} ms p90; "
                f"until the server has taken it {np.median(server):.2f} ms median, "
                f"{np.percentile(server, 90):.2f} ms p90"
            )
        finally:
            if browser is not None:
                browser[0].kill()
                browser[0].wait()
                shutil.rmtree(browser[1], ignore_errors=True)

    with LiveRetargetView(robot) as view:  # the default: at most 30 a second
        start = time.perf_counter()
        busy = 0.0
        for k in range(args.frames):
            due = start + k / 30.0
            time.sleep(max(0.0, due - time.perf_counter()))
            t0 = time.perf_counter()
            view.update(q_r[k], keypoints[k], k / 30.0)
            busy += time.perf_counter() - t0
        wall = time.perf_counter() - start
        print(
            f"fed at 30 frames/s for {wall:.1f} s: {view.drawn} drawn, {view.skipped} skipped; "
            f"update() took {100 * busy / wall:.1f} % of the wall time"
        )


if __name__ == "__main__":
    main()
