"""Shared by the video tests: the shared video and model (skipped without them), one detection
run over the whole video (computed once per test process, raw and as the default settings smooth
it), short clips."""

from __future__ import annotations

import functools
import itertools
from pathlib import Path

import numpy as np
import pytest
from conftest import SHARED

VIDEO_DIR = SHARED / "video"
VIDEO = VIDEO_DIR / "human_hand_video.mp4"
MODEL = VIDEO_DIR / "hand_landmarker.task"
N_FRAMES, FPS, SIZE = 621, 30.0, (1280, 720)


def need_video() -> None:
    """Skip unless the shared video, its model and the video extra are there."""
    if not (VIDEO.is_file() and MODEL.is_file()):
        pytest.skip(f"the shared video and hand model are not at {VIDEO_DIR}")
    pytest.importorskip("cv2")
    pytest.importorskip("mediapipe")


@functools.lru_cache(maxsize=1)
def raw_frames():
    """The whole video through the detector, without smoothing: (frames, stats); MediaPipe's
    one pass over it in a test process, shared by the tests that need the whole video."""
    from synergy_kin.human.detection import HandDetector

    with HandDetector(MODEL, smoothing=None) as det:
        return tuple(det.frames(VIDEO)), det.stats


def raw_run():
    """The whole video through the detector, without smoothing: (TrackedRecording, stats)."""
    from synergy_kin.human.sources.tracked import collect

    frames, stats = raw_frames()
    return collect(frames, VIDEO.name), stats


@functools.lru_cache(maxsize=1)
def tracked_run():
    """The whole video as the detector with its default settings gives it (a TrackedRecording):
    its smoothing filters the raw frames (:func:`raw_frames`) in order, exactly as the detector's
    own filter does (``tests/human/test_detection.py`` checks that they agree), so MediaPipe's
    pass is not run twice."""
    from synergy_kin.human.smoothing import Smoothing, smooth
    from synergy_kin.human.sources.tracked import collect

    frames, _ = raw_frames()
    return collect(smooth(frames, Smoothing()), VIDEO.name)


def clip(n: int):
    """The first ``n`` timed images of the video."""
    from synergy_kin.human.sources.video import VideoFile

    return list(itertools.islice(VideoFile(VIDEO), n))


def write_video(path: Path, images, fps: float = 30.0, fourcc: str = "MJPG") -> Path:
    """Images (H, W, 3) BGR as a video file (MJPG .avi by default: exact enough, no H.264)."""
    import cv2

    h, w = images[0].shape[:2]
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*fourcc), fps, (w, h))
    assert writer.isOpened()
    for image in images:
        writer.write(np.ascontiguousarray(image))
    writer.release()
    return path
