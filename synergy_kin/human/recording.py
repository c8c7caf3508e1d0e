"""Recordings of a real human hand: tracked keypoints or glove joint angles, read and checked.

Keypoints: an array (T, 21, 3) in metres, landmark order and frame of
:mod:`synergy_kin.human.landmarks`, from ``.npy`` (the array, or (T, 63)), ``.npz`` (key
``keypoints``, optional ``t``) or ``.csv`` (T rows of 63 values, an optional leading ``t``
column, an optional header row). Joint angles: (T, 20) in the paradigmatic hand's joint order
[rad], from ``.npy``, ``.npz`` (key ``angles``, optional ``t``) or ``.csv`` (a header of joint
names, in any order, is read by name; an optional ``t`` column). Pickled files are never read.
Time comes from a ``t`` column or key, else from ``fps``; given both, they must agree (the
median frame interval of ``t`` within 1 % of ``1/fps``), or the reading fails naming which to
drop. A frame with NaN values (tracking loss) is kept as it is: the Retargeter holds its last
target through it.
"""

from __future__ import annotations

import csv
import io
import math
import zipfile
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from synergy_kin._files import is_number, numpy_read_error, open_npz, read_npy
from synergy_kin.errors import ConfigurationError
from synergy_kin.human.frames import (
    HAND_SIZE_RANGE,
    check_frame_sizes,
    check_hand_size,
    hand_size,
    keypoint_frames,
)
from synergy_kin.human.landmarks import N_LANDMARKS

__all__ = [
    "HAND_SIZE_RANGE",
    "Recording",
    "read_keypoints",
    "read_joint_angles",
    "check_keypoints",
    "check_angles",
    "frame_times",
]

_SUFFIXES = (".npy", ".npz", ".csv", ".txt")


@dataclass(frozen=True)
class Recording:
    """Frames of a human hand and their times.

    Attributes
    ----------
    kind
        ``"keypoints"`` (frames (T, 21, 3) [m]) or ``"angles"`` (frames (T, 20) [rad]).
    frames
        The frames; NaN where the tracker lost the hand.
    t
        Times [s], strictly increasing.
    source
        Where it came from, for messages.
    time_source
        Where the times came from: ``"fps"`` (a frame rate) or the file's ``t`` column or array
        (``"the t column of FILE"``).
    """

    kind: str
    frames: np.ndarray
    t: np.ndarray
    source: str = "recording"
    time_source: str = "fps"

    def __len__(self) -> int:
        return int(self.frames.shape[0])

    @property
    def frame_rate(self) -> float:
        """The frame rate the times give [1/s]: one over the median frame interval (NaN for a
        single frame)."""
        if len(self.t) < 2:
            return float("nan")
        return float(np.round(1.0 / np.median(np.diff(self.t)), 9))


#: How far a ``t`` column's frame rate may be from a given fps and still agree (relative).
FPS_TOLERANCE = 0.01


def frame_times(n: int, fps: float | None, t: np.ndarray | None, source: str) -> np.ndarray:
    """Times of ``n`` frames from a ``t`` column (checked) or a frame rate; given both, the
    column's rate (one over its median interval) must be within :data:`FPS_TOLERANCE` of fps."""
    if fps is not None and not (math.isfinite(fps) and fps > 0):
        raise ConfigurationError(f"fps must be a positive number of frames per second, got {fps!r}")
    if t is not None:
        t = np.asarray(t, dtype=float).reshape(-1)
        if t.shape != (n,) or not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
            raise ConfigurationError(
                f"{source}: the times t must be {n} finite, strictly increasing values [s]; fix "
                "the t column"
            )
        if fps is not None and n > 1:
            rate = 1.0 / float(np.median(np.diff(t)))
            if abs(rate - fps) > FPS_TOLERANCE * fps:
                raise ConfigurationError(
                    f"{source}: its t column gives {rate:.4g} frames/s but fps {fps:g} is given "
                    "too; drop fps (--fps) to use the file's times, or drop its t column"
                )
        return t
    if fps is None:
        raise ConfigurationError(f"{source} has no times: give the frame rate (fps) or a t column")
    return np.arange(n) / float(fps)


def _times_from(t: np.ndarray | None, path: Path) -> str:
    what = "array" if path.suffix.lower() == ".npz" else "column"
    return "fps" if t is None else f"the t {what} of {path.name}"


def check_keypoints(frames: np.ndarray, source: str = "keypoints") -> np.ndarray:
    """Keypoint frames as a float array (T, 21, 3) [m], checked for shape and units: the
    recording's median hand first (a whole recording in other units says so), then every frame
    (one frame in other units is named by its index), by the rules of one frame
    (:mod:`synergy_kin.human.frames`)."""
    arr = keypoint_frames(frames, source)
    if np.isnan(arr).all(axis=(1, 2)).all():
        raise ConfigurationError(f"{source}: every frame is NaN (no hand tracked); nothing to map")
    # the units from the wrist-to-middle-MCP distance, on the frames that have both points
    sizes = hand_size(arr)
    sized = np.isfinite(sizes)
    if not sized.any():
        raise ConfigurationError(
            f"{source}: no frame has the wrist (0) and the middle finger's MCP (9), which set "
            "the keypoint frame; give them"
        )
    check_hand_size(float(np.median(sizes[sized])), source)
    check_frame_sizes(arr, "keypoint frame" if source == "keypoints" else f"{source} frame")
    return arr


def check_angles(frames: np.ndarray, n_joints: int, source: str = "joint angles") -> np.ndarray:
    """Joint-angle frames as a float array (T, n_joints) [rad], checked for shape and units."""
    try:
        arr = np.asarray(frames, dtype=float)
    except (TypeError, ValueError):
        raise ConfigurationError(f"{source} are not numbers; give (T, {n_joints}) angles") from None
    if arr.ndim == 1 and arr.shape == (n_joints,):
        arr = arr[None]
    if arr.ndim != 2 or arr.shape[1] != n_joints or arr.shape[0] < 1:
        raise ConfigurationError(
            f"{source} have shape {arr.shape}; give (T, {n_joints}): one angle per joint of the "
            "paradigmatic hand per frame [rad]"
        )
    if np.any(np.isinf(arr)):
        raise ConfigurationError(f"{source} contain inf; give finite values (NaN for a lost frame)")
    valid = ~np.isnan(arr).any(axis=1)
    if not valid.any():
        raise ConfigurationError(f"{source}: every frame has NaN; nothing to map")
    if float(np.abs(arr[valid]).max()) > 2.0 * math.pi:
        raise ConfigurationError(
            f"{source} reach {float(np.abs(arr[valid]).max()):.1f}, more than a turn: they look "
            "like degrees; give radians"
        )
    return arr


def _suffix(path: Path, what: str) -> str:
    suffix = path.suffix.lower()
    if suffix in (".pkl", ".pickle", ".pt", ".pth", ".joblib"):
        raise ConfigurationError(
            f"{path.name}: pickled files are not read (loading one can run any code); save the "
            f"{what} as .npy, .npz or .csv"
        )
    if suffix not in _SUFFIXES:
        raise ConfigurationError(
            f"{path.name}: cannot read {what} from a {suffix or 'suffix-less'} file; give .npy, "
            ".npz or .csv"
        )
    return suffix


def _open(path: Path, what: str) -> str:
    if not path.is_file():
        raise ConfigurationError(f"{what} file {str(path)!r} not found; check the path")
    return _suffix(path, what)


def _give(what: str) -> str:
    return f"{what} as a .npy or .npz written by numpy, or a .csv"


def _npz(path: Path, keys: Sequence[str], what: str) -> tuple[np.ndarray, np.ndarray | None]:
    with open_npz(path, ConfigurationError, _give(what)) as npz:
        found = next((k for k in keys if k in npz.files), None)
        if found is None:
            raise ConfigurationError(
                f"{path.name} has no array {' or '.join(keys)} (found: "
                f"{', '.join(npz.files) or 'none'}); store the {what} under {keys[0]!r}"
            )
        try:
            return npz[found], (npz["t"] if "t" in npz.files else None)
        except (OSError, ValueError, zipfile.BadZipFile) as exc:
            raise ConfigurationError(
                numpy_read_error(path, ".npz", exc, f"numeric arrays of {what}")
            ) from None


def _npy(path: Path, what: str) -> np.ndarray:
    return read_npy(path, ConfigurationError, _give(what))


def _csv(path: Path, what: str) -> tuple[list[str] | None, np.ndarray]:
    """The header (if any) and the numbers of a CSV file ('#' comments skipped)."""
    try:
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigurationError(f"cannot read {path.name}: {exc}; give a text CSV file") from None
    rows = [r for r in csv.reader(io.StringIO(text)) if r and not r[0].lstrip().startswith("#")]
    header = None
    if rows and not is_number(rows[0][0]):
        header = [c.strip() for c in rows.pop(0)]
    try:
        values = np.array([[float(c) for c in row] for row in rows], dtype=float)
    except ValueError:
        raise ConfigurationError(
            f"{path.name}: a row holds something that is not a number; give comma-separated "
            f"{what}, one frame per row"
        ) from None
    if values.ndim != 2 or values.shape[0] == 0:
        raise ConfigurationError(f"{path.name} holds no rows of {what} (or rows of unequal length)")
    return header, values


def read_keypoints(path: str | Path, fps: float | None = None) -> Recording:
    """Read tracked keypoints (see the module docstring)."""
    path = Path(path)
    arr, t = _keypoint_arrays(path)
    times = frame_times(len(arr), fps, t, path.name)
    return Recording("keypoints", arr, times, path.name, _times_from(t, path))


def read_keypoint_frames(path: str | Path) -> np.ndarray:
    """The keypoint frames (T, 21, 3) [m] of a file read as :func:`read_keypoints` reads it,
    without their times (for what needs none: fitting postures)."""
    return _keypoint_arrays(Path(path))[0]


def _keypoint_arrays(path: Path) -> tuple[np.ndarray, np.ndarray | None]:
    """A keypoint file's checked frames, and its times where it has them."""
    suffix = _open(path, "keypoints")
    t = None
    if suffix == ".npy":
        frames = _npy(path, "keypoints")
    elif suffix == ".npz":
        frames, t = _npz(path, ("keypoints",), "keypoints")
    else:
        header, values = _csv(path, "keypoints")
        has_t = values.shape[1] == 3 * N_LANDMARKS + 1 or bool(header and header[0] == "t")
        if values.shape[1] not in (3 * N_LANDMARKS, 3 * N_LANDMARKS + 1):
            raise ConfigurationError(
                f"{path.name} has {values.shape[1]} values per row; give 63 (21 landmarks x "
                "x y z [m]), after an optional t column"
            )
        t, frames = (values[:, 0], values[:, 1:]) if has_t else (None, values)
    return check_keypoints(frames, path.name), t


def read_joint_angles(
    path: str | Path, joint_names: Sequence[str], fps: float | None = None
) -> Recording:
    """Read joint angles of the hand whose joints are ``joint_names`` (see the module
    docstring); a CSV header of joint names is matched by name."""
    path = Path(path)
    suffix = _open(path, "joint angles")
    t = None
    n = len(joint_names)
    if suffix == ".npy":
        frames = _npy(path, "joint angles")
    elif suffix == ".npz":
        frames, t = _npz(path, ("angles", "q"), "joint angles")
    else:
        header, values = _csv(path, "joint angles")
        if header is not None:
            if "t" in header:
                t = values[:, header.index("t")]
            missing = [j for j in joint_names if j not in header]
            extra = [h for h in header if h not in joint_names and h != "t"]
            if missing or extra:
                raise ConfigurationError(
                    f"{path.name}: its header lacks joints {', '.join(missing[:4]) or 'none'} and "
                    f"has unknown columns {', '.join(extra[:4]) or 'none'}; name one column per "
                    "joint of the paradigmatic hand (and optionally t)"
                )
            frames = values[:, [header.index(j) for j in joint_names]]
        else:
            has_t = values.shape[1] == n + 1
            t, frames = (values[:, 0], values[:, 1:]) if has_t else (None, values)
    arr = check_angles(frames, n, path.name)
    times = frame_times(len(arr), fps, t, path.name)
    return Recording("angles", arr, times, path.name, _times_from(t, path))
