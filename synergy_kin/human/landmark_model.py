"""Where MediaPipe's hand-landmark model (``hand_landmarker.task``) is found; whether a file is
one.

The model is not shipped (7.8 MB, Apache-2.0, published by MediaPipe). It is looked up, in order:
an explicit path (``--hand-model FILE``), the environment variable :data:`MODEL_ENV`, then the
user's cache, ``$XDG_CACHE_HOME/synergy_kin/hand_landmarker.task`` (``~/.cache/...`` without
``XDG_CACHE_HOME``). Nothing is downloaded: where no model is found, the error says where
MediaPipe publishes it (:data:`MODEL_URL`) and where to put it.

A model file is a zip of ``hand_detector.tflite`` and ``hand_landmarks_detector.tflite``, stored
uncompressed (MediaPipe's Tasks API refuses a compressed one); it is checked before MediaPipe
opens it (a text file, a truncated or corrupt download, another task's bundle), so that each
case is one line saying what is wrong.
"""

from __future__ import annotations

import os
import zipfile
from pathlib import Path

from synergy_kin.errors import ConfigurationError

__all__ = [
    "MODEL_ENV",
    "MODEL_NAME",
    "MODEL_URL",
    "MODEL_PARTS",
    "cache_path",
    "resolve_model",
    "check_model",
]

#: The environment variable that names the model file.
MODEL_ENV = "SYNERGY_KIN_HAND_MODEL"
MODEL_NAME = "hand_landmarker.task"
#: Where MediaPipe publishes the model (float16, the one its documentation uses).
MODEL_URL = (
    "https://storage.googleapis.com/mediapipe-models/hand_landmarker/hand_landmarker/float16/"
    "latest/hand_landmarker.task"
)
#: The two models a HandLandmarker bundle holds.
MODEL_PARTS = ("hand_detector.tflite", "hand_landmarks_detector.tflite")


def cache_path() -> Path:
    """The model's place in the user's cache: ``$XDG_CACHE_HOME`` (else ``~/.cache``)
    ``/synergy_kin/hand_landmarker.task``."""
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "synergy_kin" / MODEL_NAME


def _how_to_get() -> str:
    return f"download {MODEL_URL} to {cache_path()} (or give --hand-model FILE, or set {MODEL_ENV})"


def resolve_model(path: str | Path | None = None) -> Path:
    """The model file to use: ``path``, else ``$SYNERGY_KIN_HAND_MODEL``, else the cache's
    (:func:`cache_path`); checked (:func:`check_model`)."""
    if path is not None:
        return check_model(path, "hand model")
    env = os.environ.get(MODEL_ENV)
    if env:
        return check_model(env, f"hand model of {MODEL_ENV}")
    cached = cache_path()
    if cached.is_file():
        return check_model(cached, "cached hand model")
    raise ConfigurationError(f"no hand-landmark model ({MODEL_NAME}) found; {_how_to_get()}")


def check_model(path: str | Path, what: str = "hand model") -> Path:
    """``path`` if it is a HandLandmarker bundle MediaPipe can open (see the module docstring)."""
    path = Path(path).expanduser()
    if not path.is_file():
        raise ConfigurationError(f"{what} {str(path)!r} not found; {_how_to_get()}")
    try:
        with zipfile.ZipFile(path) as bundle:
            infos = {info.filename: info for info in bundle.infolist()}
            missing = [p for p in MODEL_PARTS if p not in infos]
            if missing:
                raise ConfigurationError(
                    f"{what} {path.name} holds no {' or '.join(missing)}: it is not a "
                    f"HandLandmarker model; {_how_to_get()}"
                )
            if any(infos[p].compress_type != zipfile.ZIP_STORED for p in MODEL_PARTS):
                raise ConfigurationError(
                    f"{what} {path.name} is a compressed zip, which MediaPipe cannot read; store "
                    f"its two .tflite files uncompressed (zip -0) or {_how_to_get()}"
                )
            bad = bundle.testzip()
    except (zipfile.BadZipFile, OSError, EOFError) as exc:
        raise ConfigurationError(
            f"{what} {path.name} is not a MediaPipe model bundle ({exc}: not a zip, or a "
            f"truncated download); {_how_to_get()}"
        ) from None
    if bad is not None:
        raise ConfigurationError(
            f"{what} {path.name} is corrupt ({bad} fails its checksum); {_how_to_get()}"
        )
    return path
