"""The optional dependencies of the ``video`` extra (OpenCV, MediaPipe), imported on first use.

``import synergy_kin`` and every command but the video ones never import them; a module that needs
one calls :func:`import_cv2` or :func:`import_mediapipe` inside the function that uses it, and a
missing extra is one :class:`~synergy_kin.errors.ConfigurationError` naming
``pip install 'synergy-kin[video]'``.
The native libraries' own logging (FFmpeg's, OpenCV's) is turned down to errors the library
reports itself; a user's ``OPENCV_LOG_LEVEL`` / ``OPENCV_FFMPEG_LOGLEVEL`` is kept.
"""

from __future__ import annotations

import importlib
import os
from types import ModuleType

from synergy_kin.errors import ConfigurationError

__all__ = ["VIDEO_EXTRA", "import_cv2", "import_mediapipe", "missing_extra"]

#: How a user installs what the video commands need.
VIDEO_EXTRA = "pip install 'synergy-kin[video]'"


def missing_extra(package: str, exc: BaseException | None = None) -> ConfigurationError:
    """The one-line error of a missing ``package`` of the video extra."""
    why = f" ({exc})" if exc is not None and str(exc) and package not in str(exc) else ""
    return ConfigurationError(
        f"reading video needs {package}, which is not installed{why}; install the video extra: "
        f"{VIDEO_EXTRA}"
    )


def _import(name: str, package: str) -> ModuleType:
    try:
        return importlib.import_module(name)
    except ImportError as exc:
        raise missing_extra(package, exc) from None


def import_cv2() -> ModuleType:
    """The ``cv2`` module (OpenCV), its native logging quieted unless the user set it."""
    user_level = "OPENCV_LOG_LEVEL" in os.environ
    # FFmpeg's level is read when OpenCV opens a stream: quiet unless the user asked otherwise
    os.environ.setdefault("OPENCV_FFMPEG_LOGLEVEL", "-8")
    module = _import("cv2", "OpenCV (cv2)")
    if not user_level:
        logging = getattr(getattr(module, "utils", None), "logging", None)
        if logging is not None:  # the failures are reported by the library, one line each
            logging.setLogLevel(logging.LOG_LEVEL_FATAL)
    return module


def import_mediapipe() -> ModuleType:
    """The ``mediapipe`` package with its Tasks vision API loaded (``mediapipe.tasks.vision``,
    ``mediapipe.tasks.BaseOptions``, ``mediapipe.Image``)."""
    _import("mediapipe.tasks.python.vision", "mediapipe")
    return _import("mediapipe", "mediapipe")
