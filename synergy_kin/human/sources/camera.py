"""A live camera as timed images, that keeps up by dropping images rather than lagging.

A thread reads the camera as fast as it delivers (``cv2.VideoCapture(index)``) and keeps only the
newest image; the iteration takes the newest each time it asks, so a consumer slower than the
camera (a detector at 20 frames per second behind a 30 fps camera) gets the current image, never a
queue of old ones, and :attr:`Camera.dropped` counts the images it never saw. Times are the grab
times since the first image [s]. :meth:`Camera.stop` (from any thread, or a signal handler: the
command line's Ctrl-C) ends the iteration after the current image, cleanly: what was tracked so
far can still be written. :meth:`Camera.check` opens the camera and reads an image before the
iteration, so that a missing camera is said at once, before slower set-up.

The capture is injectable (any object with OpenCV's ``isOpened()``, ``read()``, ``release()``),
so that the code a camera runs can be fed a video file: :class:`ReplayCapture` delivers a file's
images at its frame rate, as a camera does.
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Protocol

import numpy as np

from synergy_kin._optional import import_cv2
from synergy_kin.errors import ConfigurationError
from synergy_kin.human.sources.images import TimedImage

__all__ = ["Capture", "ReplayCapture", "Camera", "FIRST_IMAGE_TIMEOUT"]

#: How long a camera may take to deliver its first image [s] before it is an error.
FIRST_IMAGE_TIMEOUT = 10.0
_POLL = 0.05  # [s] how often a waiting iteration looks for a stop request


class Capture(Protocol):
    """What a camera is to :class:`Camera`: OpenCV's ``VideoCapture`` interface, in part."""

    def isOpened(self) -> bool: ...  # noqa: N802 - OpenCV's name

    def read(self) -> tuple[bool, np.ndarray | None]: ...

    def release(self) -> None: ...


class ReplayCapture:
    """A video file delivered at its frame rate (times ``speed``), as a camera delivers images:
    a :class:`Capture` for :class:`Camera` without a camera.

    Parameters
    ----------
    path
        The video file.
    fps
        The rate to deliver at [1/s] (default: the file's); None or 0 with ``speed`` 0: as
        fast as it decodes.
    speed
        A factor on the rate (0: no pacing).
    """

    def __init__(
        self,
        path: str | Path,
        fps: float | None = None,
        speed: float = 1.0,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        from synergy_kin.human.sources.video import VideoFile

        self._video = VideoFile(path)
        rate = (fps or self._video.fps) * speed
        self.period = 1.0 / rate if rate > 0 else 0.0
        self._clock = clock
        self._images: Iterator[TimedImage] | None = iter(self._video)
        self._next = -math.inf
        self.delivered = 0

    def isOpened(self) -> bool:  # noqa: N802 - OpenCV's name
        return self._images is not None

    def read(self) -> tuple[bool, np.ndarray | None]:
        if self._images is None:
            return False, None
        now = self._clock()
        if self._next == -math.inf:
            self._next = now
        if self._next > now:
            time.sleep(self._next - now)
        self._next = max(self._next + self.period, self._clock() - self.period)
        item = next(self._images, None)
        if item is None:
            self.release()
            return False, None
        self.delivered += 1
        return True, item.image

    def release(self) -> None:
        if self._images is not None:
            close = getattr(self._images, "close", None)
            if close is not None:
                close()
        self._images = None


class _Latest:
    """The newest image, shared between the grabbing thread and the iteration."""

    def __init__(self) -> None:
        self.cond = threading.Condition()
        self.item: TimedImage | None = None
        self.done = False
        self.error: BaseException | None = None


class Camera:
    """A camera's images, the newest each time (see the module docstring).

    Parameters
    ----------
    index
        The camera's index for ``cv2.VideoCapture`` (0: the first).
    capture
        Instead of a camera: a :class:`Capture`, or a function that makes one (e.g.
        ``lambda: ReplayCapture("hand.mp4")``).
    clock
        The clock of the grab times [s].

    Attributes
    ----------
    grabbed, dropped
        Images read from the camera, and those of them the iteration never took (both counted
        over the last iteration).
    """

    def __init__(
        self,
        index: int = 0,
        *,
        capture: Capture | Callable[[], Capture] | None = None,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        if isinstance(index, bool) or not isinstance(index, int) or index < 0:
            raise ConfigurationError(f"camera index {index!r}; give an integer >= 0 (0: the first)")
        self.index = index
        self.name = f"camera {index}" if capture is None else "camera (injected capture)"
        self._capture = capture
        self._clock = clock
        self._stop = threading.Event()
        self._checked: Capture | None = None  # opened by check(), for the next iteration
        self.grabbed = self.dropped = 0

    def _open(self) -> Capture:
        if self._capture is None:
            cap: Capture = import_cv2().VideoCapture(self.index)
        elif callable(self._capture) and not hasattr(self._capture, "read"):
            cap = self._capture()
        else:
            cap = self._capture  # type: ignore[assignment]
        if not cap.isOpened():
            cap.release()
            raise ConfigurationError(
                f"no camera at index {self.index} (OpenCV opens none); connect a camera, or give "
                "the index of one that is (0 is the first)"
            )
        return cap

    def check(self) -> None:
        """Open the camera and read one image from it, within :data:`FIRST_IMAGE_TIMEOUT`
        (the image is not kept); the camera stays open for the next iteration (or until
        :meth:`close`).

        Raises
        ------
        ConfigurationError
            No camera at the index, or one that gives no image.
        """
        if self._checked is not None:
            return
        cap = self._open()
        read: list[tuple[bool, np.ndarray | None]] = []
        reader = threading.Thread(target=lambda: read.append(cap.read()), daemon=True)
        reader.start()
        reader.join(FIRST_IMAGE_TIMEOUT)
        if not read or not read[0][0] or read[0][1] is None:
            if not reader.is_alive():  # a read still waiting cannot be released under it
                cap.release()
            raise ConfigurationError(self._no_image())
        self._checked = cap

    def close(self) -> None:
        """Release a camera :meth:`check` opened and no iteration has used."""
        if self._checked is not None:
            self._checked.release()
            self._checked = None

    def stop(self) -> None:
        """End the iteration after the current image (from any thread, or a signal handler);
        called before an iteration, it ends that one at its start."""
        self._stop.set()

    def _no_image(self) -> str:
        return (
            f"{self.name} opened but gave no image in {FIRST_IMAGE_TIMEOUT:g} s; check that no "
            "other program uses it"
        )

    def _grab(self, cap: Capture, latest: _Latest) -> None:
        t0: float | None = None
        try:
            while not self._stop.is_set():
                ok, image = cap.read()
                now = self._clock()
                if not ok or image is None:
                    break
                t0 = now if t0 is None else t0
                with latest.cond:
                    if latest.item is not None:
                        self.dropped += 1
                    latest.item = TimedImage(now - t0, image, self.grabbed)
                    self.grabbed += 1
                    latest.cond.notify()
        except BaseException as exc:  # re-raised by the iteration
            latest.error = exc
        finally:
            with latest.cond:
                latest.done = True
                latest.cond.notify()

    def _take(self, latest: _Latest, first: bool) -> TimedImage | None:
        """The newest image not taken yet; None at the end."""
        start = time.monotonic()
        with latest.cond:
            while latest.item is None and not latest.done and not self._stop.is_set():
                latest.cond.wait(_POLL)
                if first and time.monotonic() - start > FIRST_IMAGE_TIMEOUT:
                    raise ConfigurationError(self._no_image())
            if latest.error is not None:
                raise latest.error
            if self._stop.is_set():
                return None
            item, latest.item = latest.item, None
            return item

    def __iter__(self) -> Iterator[TimedImage]:
        self.grabbed = self.dropped = 0
        cap, self._checked = (self._checked or self._open()), None
        latest = _Latest()
        thread = threading.Thread(target=self._grab, args=(cap, latest), daemon=True)
        try:
            thread.start()
            first = True
            while (item := self._take(latest, first)) is not None:
                first = False
                yield item
        finally:
            self._stop.set()
            thread.join(timeout=2.0)
            cap.release()
            with latest.cond:  # grabbed but never taken
                self.dropped += latest.item is not None
            self._stop.clear()  # here, not at the start: a stop() before it is not lost
