"""Shared by the video tests: the shared video and model (skipped without them), one detection
run over the whole video (computed once per test process), short clips."""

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
def raw_run():
    """The whole video through the detector, without smoothing: (TrackedRecording, stats)."""
    from synergy_kin.human.detection import HandDetector
    from synergy_kin.human.sources.tracked import collect

    with HandDetector(MODEL, smoothing=None) as det:
        rec = collect(det.frames(VIDEO), VIDEO.name)
        return rec, det.stats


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
