"""A video with the tracked hand drawn on it: the skeleton
(:data:`~synergy_kin.human.landmarks.BONES`) on each frame that has a hand, a red border and "no
hand" on each that has not.

Written as mp4 (MPEG-4 part 2, ``mp4v``: the encoder OpenCV's wheels carry; H.264 is not in
them), atomically: the video is encoded into a temporary directory and moved onto its path by
:func:`synergy_kin.io.atomic.write_atomic` when it is complete, so a failed or interrupted run
leaves nothing half-written.
"""

from __future__ import annotations

import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from synergy_kin._optional import import_cv2
from synergy_kin.errors import OutputError
from synergy_kin.human.frames import Frame
from synergy_kin.human.landmarks import BONES
from synergy_kin.io.atomic import FileKind, prepare_output_file, write_atomic

__all__ = ["OVERLAY_CODEC", "OVERLAY_VIDEO", "draw_frame", "OverlayWriter"]

#: An overlay video: an .mp4 carries no mark of ours, so an existing one is replaced only with
#: ``force`` (``--force``).
OVERLAY_VIDEO = FileKind(
    "overlay video", "an .mp4 holds no mark to recognise", lambda _path: False
)

#: The mp4 codec of overlays.
OVERLAY_CODEC = "mp4v"
_BONE = (80, 220, 80)  # BGR
_JOINT = (255, 255, 255)
_LOST = (40, 40, 230)


def draw_frame(image: np.ndarray, frame: Frame) -> np.ndarray:
    """A copy of ``image`` (H, W, 3) BGR with ``frame``'s hand drawn on it (or marked lost)."""
    cv2 = import_cv2()
    out = np.ascontiguousarray(image).copy()
    h, w = out.shape[:2]
    thick = max(1, round(min(h, w) / 240))
    font = cv2.FONT_HERSHEY_SIMPLEX
    scale = min(h, w) / 720
    pts = frame.image_landmarks
    if frame.detected and np.isfinite(pts).all():
        px = np.round(pts).astype(int)
        for a, b in BONES:
            cv2.line(out, tuple(map(int, px[a])), tuple(map(int, px[b])), _BONE, thick, cv2.LINE_AA)
        for p in px:
            cv2.circle(out, tuple(map(int, p)), thick + 2, _JOINT, -1, cv2.LINE_AA)
        label = f"{frame.handedness} {frame.score:.2f}  t {frame.t:.2f} s"
        cv2.putText(
            out, label, (10, round(30 * scale) + 10), font, scale, _BONE, thick, cv2.LINE_AA
        )
    else:
        cv2.rectangle(out, (0, 0), (w - 1, h - 1), _LOST, 3 * thick)
        label = f"no hand  t {frame.t:.2f} s"
        cv2.putText(
            out, label, (10, round(30 * scale) + 10), font, scale, _LOST, thick, cv2.LINE_AA
        )
    return out


class OverlayWriter:
    """Frames drawn on their images, into an mp4 at ``fps`` [1/s]. A context manager: the file
    appears at ``path`` when the block ends without error (:meth:`close`), never before.

    Parameters
    ----------
    path
        The ``.mp4`` to write.
    fps
        Its frame rate [1/s] (the source's: a camera's dropped images are not in it).
    """

    def __init__(self, path: str | Path, fps: float, *, force: bool = False) -> None:
        path = Path(path)
        if path.suffix.lower() != ".mp4":
            raise OutputError(f"an overlay is written as .mp4, not {str(path)!r}; name it .mp4")
        if not (np.isfinite(fps) and fps > 0):
            raise OutputError(f"overlay frame rate {fps!r}; give a positive number [1/s]")
        self.path = prepare_output_file(path, OVERLAY_VIDEO, force=force)
        self.force = force
        self.fps = float(fps)
        self._tmp = tempfile.TemporaryDirectory(prefix="synergy_kin_overlay_")
        self._file = Path(self._tmp.name) / "overlay.mp4"
        self._writer: Any = None
        self._size: tuple[int, int] | None = None
        self.frames = 0

    def write(self, image: np.ndarray, frame: Frame) -> None:
        """Add ``image`` (H, W, 3) BGR with ``frame`` drawn on it."""
        cv2 = import_cv2()
        size = (int(image.shape[1]), int(image.shape[0]))
        if self._writer is None:
            fourcc = cv2.VideoWriter_fourcc(*OVERLAY_CODEC)
            self._writer = cv2.VideoWriter(str(self._file), fourcc, self.fps, size)
            if not self._writer.isOpened():
                raise OutputError(
                    f"OpenCV cannot encode {OVERLAY_CODEC} video for {self.path.name}; reinstall "
                    "the video extra (pip install 'synergy-kin[video]')"
                )
            self._size = size
        elif size != self._size:
            raise OutputError(
                f"overlay: an image of {size[0]} x {size[1]} px after {self._size}; give images "
                "of one size"
            )
        self._writer.write(draw_frame(image, frame))
        self.frames += 1

    def close(self) -> Path:
        """Finish the video and move it onto its path; returns the path."""
        try:
            if self._writer is None:
                raise OutputError(f"overlay {self.path.name}: no frame was drawn; nothing to write")
            self._writer.release()
            self._writer = None
            return write_atomic(
                self.path, self._file.read_bytes(), OVERLAY_VIDEO, force=self.force
            )
        finally:
            self.discard()

    def discard(self) -> None:
        """Drop what was drawn (nothing is written)."""
        if self._writer is not None:
            self._writer.release()
            self._writer = None
        self._tmp.cleanup()

    def __enter__(self) -> OverlayWriter:
        return self

    def __exit__(self, exc_type: object, *exc: object) -> None:
        if exc_type is None:
            self.close()
        else:
            self.discard()
