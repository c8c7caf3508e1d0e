"""What a dataset's recording file holds, told from the file, and reading it.

A dataset mixes keypoint recordings, glove joint angles and videos; each file says which it is:
a video by its suffix; a ``.npy`` by its array's shape ((T, 21, 3) or (T, 63): keypoints;
(T, 20): angles); a ``.npz`` by its keys (``keypoints``; ``angles`` or ``q``); a CSV by its values
per row (63, after an optional ``t``: keypoints; 20: angles) or its header (joint names: angles).
Only the header of a ``.npy`` and the first rows of a CSV are read to tell; the reading itself is
:func:`synergy_kin.human.read_keypoints` / :func:`~synergy_kin.human.read_joint_angles`, which
check everything (shape, units, times).
"""

from __future__ import annotations

import hashlib
import zipfile
from pathlib import Path

from synergy_kin._files import numpy_file_problem, numpy_read_error
from synergy_kin.errors import ConfigurationError

__all__ = [
    "KINDS",
    "VIDEO_SUFFIXES",
    "FILE_SUFFIXES",
    "DATASET_SUFFIXES",
    "recording_kind",
    "file_digest",
]

#: What a recording holds.
KINDS = ("keypoints", "angles", "video")
#: The suffixes of the files a video is read from (anything OpenCV decodes; these when found in
#: a folder).
VIDEO_SUFFIXES = (".mp4", ".mov", ".avi", ".mkv", ".webm", ".m4v", ".gif")
#: The suffixes of keypoint and angle files.
FILE_SUFFIXES = (".npy", ".npz", ".csv", ".txt")
#: Every suffix a folder of recordings is searched for.
DATASET_SUFFIXES = FILE_SUFFIXES + VIDEO_SUFFIXES

_N_KEYPOINT_VALUES = 63
_N_ANGLES = 20


def _from_shape(shape: tuple[int, ...], name: str) -> str:
    if len(shape) == 3 and shape[1:] == (21, 3):
        return "keypoints"
    if len(shape) == 2 and shape[1] == _N_KEYPOINT_VALUES:
        return "keypoints"
    if len(shape) == 2 and shape[1] == _N_ANGLES:
        return "angles"
    raise ConfigurationError(
        f"{name} holds an array of shape {shape}: neither keypoints (T, 21, 3) [m] nor joint "
        f"angles (T, {_N_ANGLES}) [rad]; give one of them"
    )


_GIVE = "a numeric array of keypoints or joint angles written by numpy, or a .csv"


def _not_numpy(path: Path, kind: str) -> None:
    """Refuse a file named as NumPy's that is not (text, a pickle, empty ...), naming it."""
    problem = numpy_file_problem(path, kind)
    if problem is not None:
        raise ConfigurationError(
            f"cannot read {path.name}: it is not a NumPy {kind} file ({problem}); give {_GIVE}"
        )


def _npy_kind(path: Path) -> str:
    import numpy as np

    _not_numpy(path, ".npy")
    try:
        arr = np.load(path, mmap_mode="r", allow_pickle=False)
    except (OSError, ValueError, EOFError) as exc:
        raise ConfigurationError(numpy_read_error(path, ".npy", exc, _GIVE)) from None
    return _from_shape(tuple(arr.shape), path.name)


def _npz_kind(path: Path) -> str:
    _not_numpy(path, ".npz")
    try:
        with zipfile.ZipFile(path) as zf:
            names = {n.removesuffix(".npy") for n in zf.namelist()}
    except (OSError, zipfile.BadZipFile) as exc:
        raise ConfigurationError(
            f"cannot read {path.name} as .npz ({exc}); check the file"
        ) from None
    if "keypoints" in names:
        return "keypoints"
    if names & {"angles", "q"}:
        return "angles"
    found = ", ".join(sorted(names)) or "none"
    raise ConfigurationError(
        f"{path.name} has no array keypoints, angles or q (found: {found}); store the recording "
        "under one of them"
    )


def _csv_kind(path: Path) -> str:
    try:
        with open(path, encoding="utf-8") as fh:
            lines = [ln for ln in (fh.readline() for _ in range(64)) if ln]
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigurationError(f"cannot read {path.name}: {exc}; give a text CSV file") from None
    rows = [ln.strip() for ln in lines if ln.strip() and not ln.lstrip().startswith("#")]
    if not rows:
        raise ConfigurationError(f"{path.name} holds no rows; give one frame per row")
    cells = [c.strip() for c in rows[0].split(",")]
    try:
        [float(c) for c in cells]
        header = False
    except ValueError:
        header = True
    values = [c for c in cells if c != "t"] if header else cells
    n = len(values)
    if n == _N_KEYPOINT_VALUES or (not header and n == _N_KEYPOINT_VALUES + 1):
        return "keypoints"
    if header or n in (_N_ANGLES, _N_ANGLES + 1):
        return "angles"
    raise ConfigurationError(
        f"{path.name} has {n} values per row: neither keypoints ({_N_KEYPOINT_VALUES} values, "
        f"after an optional t) nor joint angles ({_N_ANGLES}); give one of them"
    )


def recording_kind(path: str | Path) -> str:
    """``"keypoints"``, ``"angles"`` or ``"video"``: what the file at ``path`` holds (see the
    module docstring).

    Raises
    ------
    ConfigurationError
        The file is missing, cannot be read, or holds neither.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix in VIDEO_SUFFIXES:
        return "video"
    if not path.is_file():
        raise ConfigurationError(f"recording {str(path)!r} not found; check the path")
    if suffix == ".npy":
        return _npy_kind(path)
    if suffix == ".npz":
        return _npz_kind(path)
    if suffix in (".csv", ".txt"):
        return _csv_kind(path)
    raise ConfigurationError(
        f"{path.name}: cannot read a recording from a {suffix or 'suffix-less'} file; give "
        f"{', '.join(DATASET_SUFFIXES)}, or name its kind in a manifest"
    )


def file_digest(path: str | Path) -> str:
    """The SHA-256 of a file's bytes (hex), read in blocks."""
    digest = hashlib.sha256()
    try:
        with open(path, "rb") as fh:
            for block in iter(lambda: fh.read(1 << 20), b""):
                digest.update(block)
    except OSError as exc:
        raise ConfigurationError(
            f"cannot read {Path(path).name} ({exc.strerror or exc}); check the file"
        ) from None
    return digest.hexdigest()
