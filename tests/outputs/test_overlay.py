"""The overlay video (synergy_kin.outputs.overlay): the skeleton drawn where the hand is, lost
frames marked, an mp4 that decodes, written atomically."""

from __future__ import annotations

import numpy as np
import pytest

import synergy_kin as sk
from synergy_kin.human.frames import Frame
from synergy_kin.human.landmarks import BONES

cv2 = pytest.importorskip("cv2")

from synergy_kin.outputs.overlay import OverlayWriter, draw_frame  # noqa: E402

W, H = 320, 240


def _hand_frame(t: float) -> Frame:
    """A hand whose 21 image landmarks form a fan [px]."""
    pts = np.zeros((21, 2))
    pts[0] = (160, 220)
    for f, base in enumerate((1, 5, 9, 13, 17)):
        angle = np.radians(-60 + 30 * f)
        for k in range(4):
            r = 40 + 25 * k
            pts[base + k] = (160 + r * np.sin(angle), 220 - r * np.cos(angle))
    return Frame(
        t=t,
        image_landmarks=pts,
        keypoints=np.zeros((21, 3)),
        detected=True,
        handedness="right",
        score=0.9,
    )


def test_the_skeleton_is_drawn_and_a_lost_frame_marked():
    image = np.zeros((H, W, 3), np.uint8)
    frame = _hand_frame(0.0)
    drawn = draw_frame(image, frame)
    assert image.max() == 0  # the input is not drawn on
    for a, b in BONES:  # the middle of every bone is painted
        mid = np.round((frame.image_landmarks[a] + frame.image_landmarks[b]) / 2).astype(int)
        assert drawn[mid[1] - 1 : mid[1] + 2, mid[0] - 1 : mid[0] + 2, 1].max() > 150  # green
    lost = draw_frame(image, Frame.lost(0.0))
    b, g, r = lost[H // 2, 1]  # the border, red (BGR)
    assert r > 150 and g < 100 and b < 100
    assert drawn[H // 2, 1].max() == 0  # no border on a frame with a hand


def test_the_overlay_is_an_mp4_of_every_frame(tmp_path):
    path = tmp_path / "out" / "overlay.mp4"
    with OverlayWriter(path, fps=15.0) as writer:
        for i in range(12):
            frame = _hand_frame(i / 15.0) if i % 4 else Frame.lost(i / 15.0)
            writer.write(np.full((H, W, 3), 30, np.uint8), frame)
    cap = cv2.VideoCapture(str(path))
    n = 0
    while cap.read()[0]:
        n += 1
    assert n == 12 and cap.get(cv2.CAP_PROP_FPS) == pytest.approx(15.0)
    assert (cap.get(cv2.CAP_PROP_FRAME_WIDTH), cap.get(cv2.CAP_PROP_FRAME_HEIGHT)) == (W, H)
    assert sorted(p.name for p in path.parent.iterdir()) == ["overlay.mp4"]  # no temporaries


def test_a_failed_overlay_writes_nothing(tmp_path):
    path = tmp_path / "overlay.mp4"
    with pytest.raises(RuntimeError, match="stop"):
        with OverlayWriter(path, fps=30.0) as writer:
            writer.write(np.zeros((H, W, 3), np.uint8), Frame.lost(0.0))
            raise RuntimeError("stop")
    assert not path.exists() and list(tmp_path.iterdir()) == []
    with pytest.raises(sk.OutputError, match="one size"):
        with OverlayWriter(path, fps=30.0) as writer:
            writer.write(np.zeros((H, W, 3), np.uint8), Frame.lost(0.0))
            writer.write(np.zeros((H + 2, W, 3), np.uint8), Frame.lost(0.1))
    assert not path.exists()
    with pytest.raises(sk.OutputError, match=".mp4"):
        OverlayWriter(tmp_path / "overlay.avi", fps=30.0)
    with pytest.raises(sk.OutputError, match="no frame"):
        OverlayWriter(path, fps=30.0).close()
