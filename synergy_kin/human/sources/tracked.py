"""A tracked recording: the frames of a video or camera collected into arrays, as ``.npz``.

Keys (T frames): ``t`` (T,) [s], strictly increasing; ``keypoints`` (T, 21, 3) [m] in the
keypoint frame (a left hand mirrored into a right one), NaN rows for lost frames;
``image_landmarks`` (T, 21, 2) [px]; ``wrist_rotation`` (T, 3, 3), the keypoint frame's axes in
MediaPipe's world (camera) frame, NaN when lost; ``handedness`` (T,) ``"right"``/``"left"``/``""``;
``score`` (T,) the handedness confidence, 0-1; ``detected`` (T,) bool; ``index`` (T,) each
frame's image number in its source; and ``source`` (the file or camera), ``image_size`` (width,
height) [px], ``dropped`` (images a live camera dropped). The keys ``keypoints`` and ``t`` make it
a keypoint recording: :func:`synergy_kin.human.recording.read_keypoints` reads it as one.
"""

from __future__ import annotations

import io
import zipfile
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from synergy_kin._files import numpy_read_error, open_npz
from synergy_kin._text import counted
from synergy_kin.errors import ConfigurationError, OutputError
from synergy_kin.human.frames import Frame
from synergy_kin.human.landmarks import N_LANDMARKS
from synergy_kin.human.recording import Recording
from synergy_kin.io.atomic import FileKind, npz_has_array, write_atomic

__all__ = ["RECORDING_KEYS", "TRACKED_RECORDING", "TrackedRecording", "collect"]

# the array a saved recording carries, so that a later save may replace it
_MARK = "synergy_kin_recording"
#: A tracked recording file (``track --out``, a video retarget's ``keypoints.npz``).
TRACKED_RECORDING = FileKind(
    "tracked recording",
    f"a recording is recognised by its array {_MARK!r}",
    lambda path: npz_has_array(path, _MARK),
)

#: The per-frame arrays of a tracked recording file.
RECORDING_KEYS = (
    "t",
    "keypoints",
    "image_landmarks",
    "wrist_rotation",
    "handedness",
    "score",
    "detected",
    "index",
)


@dataclass(frozen=True)
class TrackedRecording:
    """Tracked frames as arrays (see the module docstring for each)."""

    t: np.ndarray
    keypoints: np.ndarray
    image_landmarks: np.ndarray
    wrist_rotation: np.ndarray
    handedness: np.ndarray
    score: np.ndarray
    detected: np.ndarray
    index: np.ndarray
    source: str = ""
    image_size: tuple[int, int] = (0, 0)
    dropped: int = 0

    def __post_init__(self) -> None:
        n = len(self.t)
        shapes = {
            "t": (self.t.shape, (n,)),
            "keypoints": (self.keypoints.shape, (n, N_LANDMARKS, 3)),
            "image_landmarks": (self.image_landmarks.shape, (n, N_LANDMARKS, 2)),
            "wrist_rotation": (self.wrist_rotation.shape, (n, 3, 3)),
            "handedness": (self.handedness.shape, (n,)),
            "score": (self.score.shape, (n,)),
            "detected": (self.detected.shape, (n,)),
            "index": (self.index.shape, (n,)),
        }
        for key, (shape, wanted) in shapes.items():
            if shape != wanted:
                raise ConfigurationError(
                    f"{self.source or 'a tracked recording'}: {key} has shape {shape}, expected "
                    f"{wanted} for {n} frames; give one row per frame"
                )
        if n == 0:
            raise ConfigurationError(f"{self.source or 'a tracked recording'} holds no frame")
        if not np.all(np.isfinite(self.t)) or np.any(np.diff(self.t) <= 0):
            raise ConfigurationError(
                f"{self.source or 'a tracked recording'}: the times t are not strictly "
                "increasing [s]; give one time per frame, in order"
            )

    def __len__(self) -> int:
        return len(self.t)

    @property
    def n_detected(self) -> int:
        """Frames with a hand."""
        return int(self.detected.sum())

    def __iter__(self) -> Iterator[Frame]:
        """The frames, one :class:`~synergy_kin.human.frames.Frame` each."""
        for i in range(len(self)):
            yield Frame(
                t=float(self.t[i]),
                keypoints=self.keypoints[i],
                image_landmarks=self.image_landmarks[i],
                wrist_rotation=self.wrist_rotation[i],
                handedness=str(self.handedness[i]),
                score=float(self.score[i]),
                detected=bool(self.detected[i]),
                index=int(self.index[i]),
            )

    def save(self, path: str | Path, *, force: bool = False) -> Path:
        """Write the recording to ``path`` (``.npz``), atomically; returns the path."""
        path = Path(path)
        if path.suffix.lower() != ".npz":
            raise OutputError(
                f"a tracked recording is written as .npz, not {str(path)!r}; name it .npz"
            )
        return write_atomic(path, self.npz_bytes(), TRACKED_RECORDING, force=force)

    def as_recording(self) -> Recording:
        """The keypoints and times as a keypoint :class:`~synergy_kin.Recording` (what
        :meth:`synergy_kin.Retargeter.run` and ``retarget --keypoints`` take)."""
        return Recording("keypoints", self.keypoints, self.t, self.source, "the video's times")

    def npz_bytes(self) -> bytes:
        """The recording as the contents of an ``.npz`` file (:meth:`save`'s)."""
        buffer = io.BytesIO()
        np.savez_compressed(
            buffer,
            t=self.t,
            keypoints=self.keypoints,
            image_landmarks=self.image_landmarks,
            wrist_rotation=self.wrist_rotation,
            handedness=self.handedness.astype("U5"),
            score=self.score,
            detected=self.detected,
            index=self.index,
            source=np.array(self.source),
            image_size=np.array(self.image_size, dtype=int),
            dropped=np.array(self.dropped, dtype=int),
            synergy_kin_recording=np.array(True),  # _MARK: what a later save recognises
        )
        return buffer.getvalue()

    @classmethod
    def load(cls, path: str | Path) -> TrackedRecording:
        """Read a recording written by :meth:`save` (never unpickled)."""
        path = Path(path)
        if not path.is_file():
            raise ConfigurationError(f"tracked recording {str(path)!r} not found; check the path")
        give = "a recording written by synergy-kin track"
        with open_npz(path, ConfigurationError, give) as npz:
            missing = [k for k in RECORDING_KEYS if k not in npz.files]
            if missing:
                raise ConfigurationError(
                    f"{path.name} has no {', '.join(missing)}: it is not a tracked recording; "
                    "make one with synergy-kin track"
                )
            try:
                arrays = {k: npz[k] for k in RECORDING_KEYS}
                source = str(npz["source"]) if "source" in npz.files else path.name
                size = npz["image_size"] if "image_size" in npz.files else np.zeros(2, int)
                dropped = int(npz["dropped"]) if "dropped" in npz.files else 0
            except (OSError, ValueError, zipfile.BadZipFile) as exc:
                raise ConfigurationError(numpy_read_error(path, ".npz", exc, give)) from None
        return cls(
            t=arrays["t"].astype(float),
            keypoints=arrays["keypoints"].astype(float),
            image_landmarks=arrays["image_landmarks"].astype(float),
            wrist_rotation=arrays["wrist_rotation"].astype(float),
            handedness=arrays["handedness"].astype(str),
            score=arrays["score"].astype(float),
            detected=arrays["detected"].astype(bool),
            index=arrays["index"].astype(int),
            source=source,
            image_size=(int(size[0]), int(size[1])),
            dropped=dropped,
        )


def collect(
    frames: Iterable[Frame],
    source: str = "video",
    image_size: tuple[int, int] = (0, 0),
    dropped: int = 0,
) -> TrackedRecording:
    """The frames of a source as a :class:`TrackedRecording`; a source with no frame, or none
    with a hand, is an error (there is nothing to retarget)."""
    rows = list(frames)
    if not rows:
        raise ConfigurationError(f"{source} gave no frame; check that it plays")
    rec = TrackedRecording(
        t=np.array([f.t for f in rows], dtype=float),
        keypoints=np.stack([f.keypoints for f in rows]).astype(float),
        image_landmarks=np.stack([f.image_landmarks for f in rows]).astype(float),
        wrist_rotation=np.stack([f.wrist_rotation for f in rows]).astype(float),
        handedness=np.array([f.handedness for f in rows], dtype="U5"),
        score=np.array([f.score for f in rows], dtype=float),
        detected=np.array([f.detected for f in rows], dtype=bool),
        index=np.array([f.index for f in rows], dtype=int),
        source=source,
        image_size=image_size,
        dropped=dropped,
    )
    if rec.n_detected == 0:
        raise ConfigurationError(
            f"{source}: no hand in any of its {counted(len(rec), 'frame')}; film the hand in view "
            "(the whole palm), or lower the minimum score"
        )
    return rec
