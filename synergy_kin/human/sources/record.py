"""A video or camera run through a hand detector into a tracked recording, the overlay drawn on
the way (by any :class:`FrameSink`: the overlay video of :mod:`synergy_kin.outputs.overlay` is
one, written by the layer above)."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, Protocol

from synergy_kin.human.sources.tracked import TrackedRecording, collect

if TYPE_CHECKING:
    import numpy as np

    from synergy_kin.human.detection import HandDetector
    from synergy_kin.human.frames import Frame

__all__ = ["FrameSink", "record"]


class FrameSink(Protocol):
    """Where each image goes with its frame, as an overlay video: written when the run ends,
    dropped when it fails."""

    def write(self, image: np.ndarray, frame: Frame) -> None:
        """Take ``image`` (H, W, 3) BGR and the ``frame`` detected in it."""

    def close(self) -> object:
        """Finish: the run ended without error."""

    def discard(self) -> None:
        """Drop what was taken: the run failed."""


def record(
    source: Any,
    detector: HandDetector,
    overlay: FrameSink | None = None,
    progress: Callable[[int, int], None] | None = None,
    on_frame: Callable[[Frame], None] | None = None,
) -> tuple[TrackedRecording, float]:
    """Detect the hand in every image of ``source`` (a :class:`~synergy_kin.human.sources.
    video.VideoFile` or :class:`~synergy_kin.human.sources.camera.Camera`).

    Parameters
    ----------
    source
        The images.
    detector
        The hand detector.
    overlay
        Each image and its frame go to it, as an overlay video (closed here; discarded on an
        error).
    progress
        Called with (frames done, frames expected) after each frame.
    on_frame
        Called with each frame as it is detected (a live retargeting's step).

    Returns
    -------
    (TrackedRecording, float)
        The recording and the wall time of the loop [s].
    """
    total = len(source) if hasattr(source, "__len__") else 0
    frames, size = [], (0, 0)
    start = time.perf_counter()
    try:
        for item, frame in detector.track(source):
            frames.append(frame)
            size = item.size
            if overlay is not None:
                overlay.write(item.image, frame)
            if on_frame is not None:
                on_frame(frame)
            if progress is not None:
                progress(len(frames), max(total, len(frames)))
        wall = time.perf_counter() - start
        recording = collect(frames, source.name, size, getattr(source, "dropped", 0))
        if overlay is not None:
            overlay.close()
    except BaseException:
        if overlay is not None:
            overlay.discard()
        raise
    return recording, wall
