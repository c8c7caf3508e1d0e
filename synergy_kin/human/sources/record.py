"""A video or camera run through a hand detector into a tracked recording, the overlay drawn on
the way."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from synergy_kin.human.sources.tracked import TrackedRecording, collect

if TYPE_CHECKING:
    from synergy_kin.human.detection import HandDetector
    from synergy_kin.human.frames import Frame
    from synergy_kin.io.overlay import OverlayWriter

__all__ = ["record"]


def record(
    source: Any,
    detector: HandDetector,
    overlay: OverlayWriter | None = None,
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
        Draw each frame onto its image into this video (closed here; discarded on an error).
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
