"""The items of a dataset run: one (recording, robot hand) pair each, and where they come from.

A recording is a file (keypoints, joint angles or a video, :mod:`synergy_kin.datasets.reading`)
given as itself, as a folder (every recording file under it, recursively; hidden files left out)
or as a glob (``data/*.npy``, ``data/**/*.csv``). Its *name*, the folder of its outputs
(``OUT/<name>/<robot>/``), is its path relative to the folder or the glob's fixed part, without
its suffix (``subject1/trial2``); a file given as itself is named by its stem. Two recordings of
one name (``a.npy`` and ``a.csv``), or two robot hands of one name, are a usage error: give a
manifest with a ``name`` column.
"""

from __future__ import annotations

import glob
import os
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

from synergy_kin.datasets.reading import DATASET_SUFFIXES
from synergy_kin.errors import UsageError
from synergy_kin.hands.builtin import BUILTIN_HANDS
from synergy_kin.human.config import RetargetConfig

__all__ = ["HAND_SIDES", "Item", "find_recordings", "robot_name", "robot_source", "check_names"]

#: The sides a recorded hand may be.
HAND_SIDES = ("right", "left")
_GLOB = set("*?[")


@dataclass(frozen=True)
class Item:
    """One (recording, robot hand) pair of a dataset run.

    Attributes
    ----------
    recording
        The recording file (absolute).
    name
        The recording's name: its outputs go to ``OUT/<name>/<robot_name>/``.
    robot
        The robot hand: a built-in name, or an absolute path to a URDF, xacro or hand config.
    robot_name
        Its name in outputs (a built-in name, else the file's stem).
    config
        The retargeting settings of this pair (the batch's, a manifest row's over them).
    kind
        ``"keypoints"``, ``"angles"`` or ``"video"``; None: told from the file.
    fps
        The frame rate [1/s] of a file without a ``t`` column; None: the file's times.
    hand
        The recorded hand: ``"right"`` or ``"left"`` (a left keypoint file is mirrored, a video's
        detector follows the left hand).
    row
        Where the pair came from, for messages (a manifest's row), or None.
    """

    recording: Path
    name: str
    robot: str
    robot_name: str
    config: RetargetConfig
    kind: str | None = None
    fps: float | None = None
    hand: str = "right"
    row: str | None = None

    def out_dir(self, root: str | Path) -> Path:
        """The pair's output directory under the batch's ``root``."""
        return Path(root) / self.name / self.robot_name

    @property
    def output(self) -> str:
        """The pair's output directory relative to the batch's root."""
        return f"{self.name}/{self.robot_name}"


def robot_source(source: str, base: Path | None = None) -> str:
    """A robot hand as the workers load it: a built-in name as it is, a file as an absolute path
    (relative to ``base`` when given, else the current directory)."""
    if source in BUILTIN_HANDS:
        return source
    path = Path(source)
    if not path.is_absolute() and base is not None:
        path = base / path
    if not path.is_file():
        raise UsageError(
            f"robot hand {source!r} is neither a built-in hand ({', '.join(BUILTIN_HANDS)}) nor "
            "a file; check the name or the path"
        )
    return str(path.resolve())


def robot_name(source: str) -> str:
    """The name of a robot hand in outputs: a built-in name, else its file's stem."""
    return source if source in BUILTIN_HANDS else Path(source).stem


def _is_recording(path: Path) -> bool:
    return path.is_file() and path.suffix.lower() in DATASET_SUFFIXES and not path.name.startswith(
        "."
    )


def _inside(path: Path, folders: Sequence[Path]) -> bool:
    return any(path == f or f in path.parents for f in folders)


def _name(path: Path, base: Path) -> str:
    relative = path.relative_to(base)
    return relative.with_suffix("").as_posix()


def _glob_base(pattern: str) -> Path:
    """The fixed folder of a glob pattern (the part before its first wildcard)."""
    parts = Path(pattern).parts
    fixed = []
    for part in parts:
        if _GLOB & set(part):
            break
        fixed.append(part)
    return Path(*fixed) if fixed else Path(".")


def find_recordings(
    inputs: Iterable[str | os.PathLike[str]], exclude: Sequence[Path] = ()
) -> list[tuple[Path, str]]:
    """The recordings of ``inputs`` (files, folders, globs) as (absolute path, name), in order,
    each once; anything under ``exclude`` (the batch's own output folder) left out.

    Raises
    ------
    UsageError
        An input that does not exist, a folder or glob with no recording, or two recordings of
        one name.
    """
    excluded = [Path(e).resolve() for e in exclude]
    found: list[tuple[Path, str]] = []
    for given in inputs:
        text = os.fspath(given)
        if _GLOB & set(text) and not Path(text).exists():
            base = _glob_base(text).resolve()
            paths = [Path(p).resolve() for p in sorted(glob.glob(text, recursive=True))]
            paths = [p for p in paths if _is_recording(p) and not _inside(p, excluded)]
            if not paths:
                raise UsageError(
                    f"no recording matches {text!r} ({', '.join(DATASET_SUFFIXES)}); check the "
                    "pattern (quote it, so that the shell leaves it alone)"
                )
            found += [(p, _name(p, base)) for p in paths]
            continue
        path = Path(text)
        if path.is_dir():
            base = path.resolve()
            paths = sorted(
                p
                for p in base.rglob("*")
                if _is_recording(p)
                and not _inside(p, excluded)
                and not any(part.startswith(".") for part in p.relative_to(base).parts)
            )
            if not paths:
                raise UsageError(
                    f"no recording in folder {text!r} (files ending {', '.join(DATASET_SUFFIXES)}"
                    "); give the folder that holds them"
                )
            found += [(p, _name(p, base)) for p in paths]
        elif path.is_file():
            found.append((path.resolve(), path.stem))
        else:
            raise UsageError(f"recording {text!r} not found; check the path")
    first: dict[Path, str] = {}
    for path, name in found:
        first.setdefault(path, name)  # a file given twice (as itself and in its folder): once
    return list(first.items())


def check_names(items: Sequence[Item]) -> None:
    """Refuse two pairs with one output directory (two recordings, or two robot hands, of one
    name)."""
    seen: dict[str, Item] = {}
    for item in items:
        other = seen.setdefault(item.output, item)
        if other is item:
            continue
        if other.recording != item.recording:
            raise UsageError(
                f"recordings {str(other.recording)!r} and {str(item.recording)!r} are both named "
                f"{item.name!r} (outputs in OUT/{item.name}/); rename one, or give a manifest with "
                "a name column"
            )
        raise UsageError(
            f"robot hands {other.robot!r} and {item.robot!r} are both named {item.robot_name!r}; "
            f"give each once, or rename one's file"
            if other.robot != item.robot
            else f"the pair {item.name} x {item.robot_name} is given twice; give it once"
        )
