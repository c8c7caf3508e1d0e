"""``--camera`` of ``retarget`` and ``track`` as a user runs it: a camera that is not there is said
at once, in one line, before anything slower starts; Ctrl-C ends a live run, which is written.

A camera is played by the shared video: OpenCV's ``VideoCapture(INDEX)`` is replaced by a
:class:`~synergy_kin.human.sources.camera.ReplayCapture` of it, which sends SIGINT to the main
thread after a number of images, as a user's Ctrl-C would arrive. Signals are the command
line's: the Ctrl-C handling is :func:`synergy_kin.cli.detection.ctrl_c_stops`.
"""

from __future__ import annotations

import json
import signal
import threading

import numpy as np
import pytest
from cli_cases import error_lines, run
from video_cases import MODEL, VIDEO, need_video

#: An index no test machine has a camera at (OpenCV's open of /dev/video97 fails at once).
ABSENT = "97"
#: The images a replayed camera delivers before its Ctrl-C (at 30 per second: over a second for
#: the run to take its first image, however loaded the machine).
CTRL_C_AFTER = 40


def _never(what: str):
    def fail(*args, **kwargs):
        raise AssertionError(f"{what} started before the camera was checked")

    return fail


def test_retarget_with_no_camera_says_so_first_in_one_line(capsys, tmp_path, monkeypatch):
    """Nothing slower than opening the camera runs: no robot is loaded, no kernel starts, no
    live view is served; one line, exit 2, nothing written."""
    pytest.importorskip("cv2")
    monkeypatch.setattr("synergy_kin.cli.retarget.load", _never("loading the robot"))
    monkeypatch.setattr("synergy_kin.cli.retarget.start_kernels", _never("the kernels"))
    monkeypatch.setattr("synergy_kin.cli.retarget._live_view", _never("the live view"))
    work = tmp_path / "work"
    work.mkdir()
    code, out, err = run(
        capsys, "retarget", "--robot", "modular", "--camera", ABSENT, "--out", work / "run",
        "--html", work / "view.html", "--hand-model", MODEL,
    )  # fmt: skip
    assert code == 2 and out == "", err
    assert err.splitlines() == error_lines(err) and len(err.splitlines()) == 1, err
    assert f"no camera at index {ABSENT}" in err and "connect a camera" in err
    assert "live view at" not in err
    assert list(work.iterdir()) == []


def test_track_with_no_camera_says_so_before_the_detector_loads(capsys, tmp_path, monkeypatch):
    pytest.importorskip("cv2")
    monkeypatch.setattr("synergy_kin.cli.track.detector", _never("the hand detector"))
    code, out, err = run(
        capsys, "track", "--camera", ABSENT, "--out", tmp_path / "r.npz", "--hand-model", MODEL
    )
    assert code == 2 and out == "" and len(err.splitlines()) == 1, err
    assert f"no camera at index {ABSENT}" in err
    assert list(tmp_path.iterdir()) == []


# ------------------------------------------------------------------------------------ Ctrl-C


def _replayed_camera(monkeypatch, ctrl_c_after: int) -> list:
    """``cv2.VideoCapture(index)`` plays the shared video at its rate and sends SIGINT to the
    main thread once it has delivered ``ctrl_c_after`` images; the captures made, returned."""
    import cv2

    from synergy_kin.human.sources.camera import ReplayCapture

    made: list = []
    original = cv2.VideoCapture

    class CtrlCAfter(ReplayCapture):
        def read(self):
            item = super().read()
            if self.delivered == ctrl_c_after:
                signal.pthread_kill(threading.main_thread().ident, signal.SIGINT)
            return item

    def video_capture(source, *args):
        if not isinstance(source, int):  # the replay's own reading of the file
            return original(source, *args)
        made.append(CtrlCAfter(VIDEO))
        return made[-1]

    monkeypatch.setattr(cv2, "VideoCapture", video_capture)
    return made


def test_ctrl_c_ends_a_camera_and_puts_the_handler_back():
    """Inside ctrl_c_stops, the first Ctrl-C ends the camera's iteration after the current
    image, the second goes to the handler that was there before; after it, that handler is
    back."""
    need_video()
    from synergy_kin.cli.detection import ctrl_c_stops
    from synergy_kin.human.sources.camera import Camera, ReplayCapture

    calls = []
    before = signal.signal(signal.SIGINT, lambda signum, frame: calls.append(signum))
    try:
        camera = Camera(capture=lambda: ReplayCapture(VIDEO, fps=100.0))
        got = []
        with ctrl_c_stops(camera) as ctrl_c:
            for item in camera:  # no KeyboardInterrupt: the iteration ends after this image
                got.append(item.index)
                if len(got) == 3:
                    signal.raise_signal(signal.SIGINT)
            assert ctrl_c.interrupted and len(got) == 3 and calls == []
            signal.raise_signal(signal.SIGINT)  # a second Ctrl-C: the handler before
            assert calls == [signal.SIGINT]
        assert signal.getsignal(signal.SIGINT) is not before  # ours, then put back:
        signal.raise_signal(signal.SIGINT)
        assert calls == [signal.SIGINT, signal.SIGINT]
    finally:
        signal.signal(signal.SIGINT, before)


def test_ctrl_c_stops_a_track_camera_run_which_is_written(capsys, tmp_path, monkeypatch):
    need_video()
    from synergy_kin.human.sources.tracked import TrackedRecording

    made = _replayed_camera(monkeypatch, ctrl_c_after=CTRL_C_AFTER)
    out = tmp_path / "rec.npz"
    code, stdout, err = run(capsys, "track", "--camera", "0", "--out", out, "--hand-model", MODEL)
    assert code == 0, err
    assert len(made) == 1  # checked and iterated through one opening of the camera
    assert "error" not in err and "stopped by Ctrl-C after" in err
    rec = TrackedRecording.load(out)
    assert 0 < len(rec) < CTRL_C_AFTER and stdout.startswith(f"camera 0: {len(rec)} frames")


def test_ctrl_c_stops_a_live_retarget_run_which_is_written(capsys, tmp_path, monkeypatch):
    """The frames tracked until Ctrl-C are retargeted and written (the live view is left out:
    tests/viz/test_viz_live_retarget.py has it)."""
    need_video()
    made = _replayed_camera(monkeypatch, ctrl_c_after=CTRL_C_AFTER)
    monkeypatch.setattr("synergy_kin.cli.retarget._live_view", lambda retargeter, args: None)
    out = tmp_path / "run"
    code, stdout, err = run(
        capsys, "retarget", "--robot", "modular", "--camera", "0", "--out", out,
        "--hand-model", MODEL,
    )  # fmt: skip
    assert code == 0, err
    assert len(made) == 1 and "error" not in err and "frames recorded" in err
    record = json.loads((out / "retarget.json").read_text())
    with np.load(out / "keypoints.npz") as npz:
        frames = len(npz["t"])
    assert 0 < frames < CTRL_C_AFTER and record["frames"] == frames
    assert stdout.startswith("camera 0 -> modular")
