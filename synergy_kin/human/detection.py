"""Hand detection in images: MediaPipe Tasks' HandLandmarker, to tracked frames in the wrist frame.

:class:`HandDetector` runs ``mediapipe.tasks.python.vision.HandLandmarker`` in its VIDEO running
mode (synchronous, tracking the hand from one image to the next) on each image, picks the hand to
follow, and builds a :class:`~synergy_kin.human.frames.Frame` from MediaPipe's *world* landmarks
(metres, about the hand's centre) aligned to the wrist's keypoint frame
(:mod:`synergy_kin.human.alignment`), then smoothed (:mod:`synergy_kin.human.smoothing`, on by
default).

Choices, measured on the shared video (a right hand, 1280 x 720, 621 frames; ``mediapipe`` 1.5,
2 cores, ``scripts/bench_video.py``):

- Running mode VIDEO for files and cameras alike. A camera
  (:class:`~synergy_kin.human.sources.camera.Camera`) hands the detector its newest image each
  time, dropping the ones it had no time for. Replayed at 30 fps, VIDEO mode behind the camera
  detected 30.0 frames/s with none dropped, latency from grab to frame 14 ms (median; p90 16 ms);
  MediaPipe's LIVE_STREAM mode on the same replay gave the same (29.3 results/s, 14 / 16 ms),
  with results on another thread and MediaPipe's own dropping. VIDEO is synchronous, so a frame
  is ready when ``detect`` returns and a test can feed a file through the camera's code.
- ``max_hands`` 1: MediaPipe runs its palm detector on every image while it tracks fewer hands
  than it may; with one hand in view, 2 doubles the time (13.4 against 26.4 ms of CPU an image).
  Give 2 when both hands are in view, and ``hand`` picks the one to follow.
- ``min_score`` 0.5, MediaPipe's default, is the palm detector's and the hand-presence model's
  threshold: below it an image has no hand. The video cannot tune it: every frame has its hand at
  any threshold from 0.3 to 0.95. The handedness confidence there is 0.70-1.00 (median 0.97),
  recorded as ``score``.
- Handedness: the Tasks API names a non-mirrored right hand ``Right`` (the older
  ``solutions.hands`` assumed a mirrored selfie image); ``selfie=True`` swaps the names for a
  mirrored camera image. The keypoints of a hand MediaPipe names ``Left`` in the image are
  mirrored into a right hand, whatever ``selfie`` says: the image of a right hand in a mirror is
  a left hand. On the video flipped left to right (its first 60 frames), the hand is named
  ``Left`` and its mirrored keypoints are the unflipped ones within 6 mm (median; p95 11 mm,
  largest 20 mm): MediaPipe's own error.
- MediaPipe's start-up and shut-down lines on stderr are silenced (``SYNERGY_KIN_NATIVE_LOGS=1``
  shows them).
"""

from __future__ import annotations

import contextlib
import math
import os
import sys
import time
import warnings
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from synergy_kin._optional import import_cv2, import_mediapipe
from synergy_kin._text import counted
from synergy_kin.errors import ConfigurationError, SynergyKinWarning
from synergy_kin.human.alignment import SIDE_MARGIN, align, thumb_side
from synergy_kin.human.frames import Frame
from synergy_kin.human.landmark_model import MODEL_URL, resolve_model
from synergy_kin.human.landmarks import N_LANDMARKS
from synergy_kin.human.smoothing import OneEuroFilter, Smoothing
from synergy_kin.human.sources.images import TimedImage

__all__ = [
    "DEFAULT_MIN_SCORE",
    "DEFAULT_MAX_HANDS",
    "HANDS",
    "DetectionStats",
    "HandDetector",
]

DEFAULT_MIN_SCORE = 0.5
DEFAULT_MAX_HANDS = 1
#: The hands a detector follows.
HANDS = ("right", "left")
_NATIVE_LOGS = "SYNERGY_KIN_NATIVE_LOGS"  # set to 1 to see MediaPipe's own start-up lines


@dataclass
class DetectionStats:
    """Counts of a detector's images since it was made (or :meth:`HandDetector.frames` began).

    Attributes
    ----------
    frames, detected
        Images seen, and those with the hand followed.
    other_hand
        Images in which only the other hand (or a hand of the other name) was seen.
    degenerate
        Hands whose palm gave no wrist frame (counted lost).
    side_mismatch
        Detected frames whose keypoints look like the other side (the thumb on the back of the
        palm): MediaPipe's handedness is doubtful there.
    seconds
        Wall time inside MediaPipe [s].
    """

    frames: int = 0
    detected: int = 0
    other_hand: int = 0
    degenerate: int = 0
    side_mismatch: int = 0
    seconds: float = 0.0

    @property
    def fps(self) -> float:
        """Images detected per second of MediaPipe's time [1/s]."""
        return self.frames / self.seconds if self.seconds > 0 else math.nan


@contextlib.contextmanager
def _native_stderr_quiet() -> Iterator[None]:
    """Silence what native code writes on file descriptor 2 (MediaPipe's and TFLite's start-up
    and shut-down lines), unless ``SYNERGY_KIN_NATIVE_LOGS`` is set."""
    if os.environ.get(_NATIVE_LOGS):
        yield
        return
    try:
        sys.stderr.flush()
        saved = os.dup(2)
    except (OSError, ValueError):  # no usable descriptor 2: nothing to silence
        yield
        return
    try:
        with open(os.devnull, "wb") as null:
            os.dup2(null.fileno(), 2)
        yield
    finally:
        os.dup2(saved, 2)
        os.close(saved)


class HandDetector:
    """MediaPipe's hand landmarker, frame by frame, to wrist-frame keypoints (see the module
    docstring). A context manager; :meth:`close` frees MediaPipe's graph.

    Parameters
    ----------
    model
        The ``hand_landmarker.task`` file (default: ``$SYNERGY_KIN_HAND_MODEL``, else the user's
        cache; :func:`~synergy_kin.human.landmark_model.resolve_model`).
    hand
        ``"right"`` or ``"left"``: the person's hand to follow; an image with only the other one
        has no hand.
    selfie
        The images are mirrored (a selfie camera): MediaPipe's handedness is swapped.
    min_score
        Confidence 0-1 of the palm detector and of the hand's presence below which an image has
        no hand.
    smoothing
        One-Euro settings of the keypoints; None: raw.
    max_hands
        Hands MediaPipe looks for (1-4); more costs time while fewer are in view.
    """

    def __init__(
        self,
        model: str | Path | None = None,
        *,
        hand: str = "right",
        selfie: bool = False,
        min_score: float = DEFAULT_MIN_SCORE,
        smoothing: Smoothing | None = Smoothing(),  # noqa: B008 - frozen settings
        max_hands: int = DEFAULT_MAX_HANDS,
    ) -> None:
        if hand not in HANDS:
            raise ConfigurationError(f"hand {hand!r} is not 'right' or 'left'; give one of them")
        ok = isinstance(min_score, (int, float)) and math.isfinite(min_score)
        if not ok or not 0.0 <= min_score <= 1.0:
            raise ConfigurationError(f"minimum score {min_score!r}; give a number from 0 to 1")
        if isinstance(max_hands, bool) or not isinstance(max_hands, int) or not 1 <= max_hands <= 4:
            raise ConfigurationError(f"max_hands {max_hands!r}; give 1 to 4 hands")
        self.hand, self.selfie, self.min_score = hand, bool(selfie), float(min_score)
        self.smoothing, self.max_hands = smoothing, max_hands
        self.model = resolve_model(model)
        self._cv2 = import_cv2()
        self._mp = import_mediapipe()
        self._landmarker: Any = self._create()
        self._filter: OneEuroFilter | None = smoothing.filter() if smoothing is not None else None
        self._last_ms = -1
        self.stats = DetectionStats()

    def _create(self) -> Any:
        vision = self._mp.tasks.vision
        options = vision.HandLandmarkerOptions(
            base_options=self._mp.tasks.BaseOptions(model_asset_path=str(self.model)),
            running_mode=vision.RunningMode.VIDEO,
            num_hands=self.max_hands,
            min_hand_detection_confidence=self.min_score,
            min_hand_presence_confidence=self.min_score,
        )
        try:
            with _native_stderr_quiet():
                return vision.HandLandmarker.create_from_options(options)
        except (RuntimeError, ValueError, OSError) as exc:
            msg = " ".join(str(exc).split())[:200]
            raise ConfigurationError(
                f"MediaPipe cannot open the hand model {self.model.name} ({msg}); download "
                f"{MODEL_URL}"
            ) from None

    def close(self) -> None:
        """Free MediaPipe's graph (the detector cannot detect after)."""
        landmarker, self._landmarker = self._landmarker, None
        if landmarker is not None:
            with _native_stderr_quiet():
                landmarker.close()

    def __enter__(self) -> HandDetector:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def reset(self) -> None:
        """Start afresh (a new video): the counts, MediaPipe's tracking (a new graph, once it
        has seen an image) and the smoothing forget the past, so that a source gives the same
        frames whatever the detector saw before."""
        if self._landmarker is None:
            raise ConfigurationError("this hand detector is closed; make a new one")
        if self._last_ms >= 0:
            self.close()
            self._landmarker = self._create()
            self._last_ms = -1
        self.stats = DetectionStats()
        if self._filter is not None:
            self._filter.reset()

    def _rgb(self, image: np.ndarray, bgr: bool) -> np.ndarray:
        arr = np.asarray(image)
        if arr.dtype != np.uint8 or arr.ndim != 3 or arr.shape[2] != 3 or arr.size == 0:
            raise ConfigurationError(
                f"an image of shape {arr.shape} and type {arr.dtype}; give (H, W, 3) uint8 colour "
                "images"
            )
        if bgr:
            return self._cv2.cvtColor(arr, self._cv2.COLOR_BGR2RGB)
        return np.ascontiguousarray(arr)

    def _timestamp_ms(self, t: float) -> int:
        """MediaPipe's VIDEO mode wants strictly increasing integer milliseconds."""
        ms = max(int(round(t * 1000.0)), self._last_ms + 1)
        self._last_ms = ms
        return ms

    def detect(self, image: np.ndarray, t: float, *, bgr: bool = False, index: int = -1) -> Frame:
        """The frame of one image (H, W, 3) uint8 at time ``t`` [s] (later than the last one's);
        ``bgr``: OpenCV's channel order (default RGB)."""
        if self._landmarker is None:
            raise ConfigurationError("this hand detector is closed; make a new one")
        rgb = self._rgb(image, bgr)
        start = time.perf_counter()
        result = self._landmarker.detect_for_video(
            self._mp.Image(image_format=self._mp.ImageFormat.SRGB, data=rgb),
            self._timestamp_ms(t),
        )
        self.stats.seconds += time.perf_counter() - start
        self.stats.frames += 1
        frame = self._frame(result, float(t), index, (rgb.shape[1], rgb.shape[0]))
        self.stats.detected += frame.detected
        if self._filter is not None:
            frame = self._filter.frame(frame)
        return frame

    def _frame(self, result: Any, t: float, index: int, size: tuple[int, int]) -> Frame:
        """The followed hand of a HandLandmarkerResult, as a frame."""
        best, best_score, seen = -1, -1.0, False
        for k, classes in enumerate(result.handedness):
            label = classes[0].category_name.lower() if classes else ""
            if label not in HANDS:  # an unnamed hand cannot be told from the other one
                continue
            seen = True
            person = {"right": "left", "left": "right"}[label] if self.selfie else label
            if person == self.hand and classes[0].score > best_score:
                best, best_score = k, float(classes[0].score)
        if best < 0:
            self.stats.other_hand += seen
            return Frame.lost(t, index)
        image_left = result.handedness[best][0].category_name.lower() == "left"
        world = np.array([(p.x, p.y, p.z) for p in result.hand_world_landmarks[best]], float)
        aligned = align(world, left=image_left) if world.shape == (N_LANDMARKS, 3) else None
        if aligned is None:
            self.stats.degenerate += 1
            return Frame.lost(t, index)
        keypoints, rotation = aligned
        if float(thumb_side(keypoints)) < -SIDE_MARGIN:
            self.stats.side_mismatch += 1
        pixels = np.array([(p.x * size[0], p.y * size[1]) for p in result.hand_landmarks[best]])
        return Frame(
            t=t,
            keypoints=keypoints,
            image_landmarks=pixels,
            wrist_rotation=rotation,
            handedness=self.hand,
            score=best_score,
            detected=True,
            index=index,
        )

    def track(self, video: str | Path | Iterable[TimedImage]) -> Iterator[tuple[TimedImage, Frame]]:
        """Each image of a video file (or of timed BGR images, e.g. a camera's) with its frame,
        in order. A source in which no image has the hand is an error at its end; one whose
        keypoints often look like the other hand warns (:meth:`check`)."""
        from synergy_kin.human.sources.video import VideoFile

        images = VideoFile(video) if isinstance(video, (str, Path)) else video
        self.reset()
        for item in images:
            yield item, self.detect(item.image, item.t, bgr=True, index=item.index)
        self.check(getattr(images, "name", "the images"))

    def frames(self, video: str | Path | Iterable[TimedImage]) -> Iterator[Frame]:
        """The frames of a video file (or of timed BGR images), in order (see :meth:`track`)."""
        for _, frame in self.track(video):
            yield frame

    def check(self, name: str) -> None:
        """After a source: no hand in any image is an error naming the likely cause; keypoints
        that look like the other side in a tenth of the frames or more, a warning."""
        s = self.stats
        if s.frames and not s.detected:
            other = {"right": "left", "left": "right"}[self.hand]
            if s.other_hand:
                mirror = (
                    "or no --selfie if the camera does not mirror the image"
                    if self.selfie
                    else "or --selfie if the camera mirrors the image"
                )
                hint = (
                    f"a {other} hand was seen in {s.other_hand} of them: give hand={other!r} "
                    f"(--hand {other}), {mirror}"
                )
            elif s.degenerate:
                hint = (
                    f"{counted(s.degenerate, 'hand')} showed no palm (edge on to the camera): "
                    "turn it"
                )
            else:
                hint = "film the whole hand in view, or lower the minimum score (--min-score)"
            raise ConfigurationError(
                f"{name}: no {self.hand} hand in its {counted(s.frames, 'frame')}; {hint}"
            )
        if s.detected and s.side_mismatch >= 0.1 * s.detected:
            warnings.warn(
                f"{name}: in {s.side_mismatch} of {counted(s.detected, 'frame')} the keypoints "
                "look like the other hand (the thumb behind the palm); MediaPipe's handedness is "
                "doubtful: check --hand and --selfie",
                SynergyKinWarning,
                stacklevel=2,
            )
