"""A video file as timed images: anything OpenCV's decoder reads (mp4, mov, avi, mkv, gif, ...).

Times come from the decoder's timestamps where it gives them (strictly increasing), else from the
file's frame rate. A file OpenCV cannot open (not a video, a text file named ``.mp4``, an mp4 cut
before its index) is an error at once; a file whose frames end before the count its header
promises (cut short) is an error when its images run out, so that nothing built from it is
written.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from synergy_kin._optional import import_cv2
from synergy_kin.errors import ConfigurationError
from synergy_kin.human.sources.images import TimedImage

__all__ = ["DEFAULT_FPS", "VideoFile"]

#: The frame rate assumed for a file that states none [1/s].
DEFAULT_FPS = 30.0
#: A file may decode this many frames fewer than its header's (estimated) count without being
#: called truncated: at least 2, and 2 % of the count.
_SHORT_FRAMES, _SHORT_FRACTION = 2, 0.02


class VideoFile:
    """The images of a video file, in order (iterate more than once to read it again).

    Parameters
    ----------
    path
        The video file.

    Attributes
    ----------
    fps
        Its frame rate [1/s] (:data:`DEFAULT_FPS` when the file states none).
    frame_count
        The number of frames its header states (an estimate for some containers; 0 if none).
    size
        (width, height) [px].
    """

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self.name = self.path.name
        if not self.path.is_file():
            raise ConfigurationError(f"video file {str(self.path)!r} not found; check the path")
        cv2 = import_cv2()
        cap = self._open()
        try:
            fps = float(cap.get(cv2.CAP_PROP_FPS))
            count = float(cap.get(cv2.CAP_PROP_FRAME_COUNT))
            width, height = cap.get(cv2.CAP_PROP_FRAME_WIDTH), cap.get(cv2.CAP_PROP_FRAME_HEIGHT)
        finally:
            cap.release()
        self.fps = fps if math.isfinite(fps) and 0.0 < fps < 1000.0 else DEFAULT_FPS
        self.frame_count = int(count) if math.isfinite(count) and count > 0 else 0
        self.size = (int(width), int(height))

    def _open(self) -> Any:
        """An open ``cv2.VideoCapture`` of the file."""
        cv2 = import_cv2()
        cap = cv2.VideoCapture(str(self.path))
        if not cap.isOpened():
            cap.release()
            raise ConfigurationError(
                f"cannot read {self.name} as a video (OpenCV's decoder opens no stream in it: not "
                "a video, or cut short before its index); give an mp4, mov, avi or gif file"
            )
        return cap

    def __len__(self) -> int:
        return self.frame_count

    def __iter__(self) -> Iterator[TimedImage]:
        cv2 = import_cv2()
        cap = self._open()
        n, last = 0, -math.inf
        try:
            while True:
                ok, image = cap.read()
                if not ok or image is None:
                    break
                t = float(cap.get(cv2.CAP_PROP_POS_MSEC)) / 1000.0
                if not (math.isfinite(t) and t > last):  # no usable timestamp: the frame rate
                    t = n / self.fps if last == -math.inf else max(n / self.fps, last + 1e-3)
                last = t
                yield TimedImage(t, image, n)
                n += 1
        finally:
            cap.release()
        self._check_complete(n)

    def _check_complete(self, decoded: int) -> None:
        if decoded == 0:
            raise ConfigurationError(
                f"{self.name}: OpenCV opened it but decoded no frame; re-encode the video (e.g. "
                "as H.264 mp4)"
            )
        allowed = max(_SHORT_FRAMES, math.ceil(_SHORT_FRACTION * self.frame_count))
        if self.frame_count and decoded + allowed < self.frame_count:
            raise ConfigurationError(
                f"{self.name}: the video ends after {decoded} of the {self.frame_count} frames its "
                "header states (truncated or corrupt); give the whole file, or re-encode it"
            )
