"""A dataset's manifest: one recording a row, with its own frame rate, hand, robot and settings.

A CSV file with a header row, or JSON lines (``.jsonl``, ``.ndjson``: one object a line). Blank
lines and CSV lines starting with ``#`` are skipped. The columns:

``recording`` (required)
    The recording file, relative to the manifest's folder (or absolute).
``name``
    Its name in outputs (``OUT/<name>/<robot>/``; default: its path without the suffix).
``kind``
    ``keypoints``, ``angles`` or ``video`` (default: told from the file).
``fps``
    The frame rate [1/s] of a file without times.
``hand``
    ``right`` or ``left``: the recorded hand.
``robot`` or ``config``
    The robot hand of this row only (a built-in name, or a URDF, xacro or hand config file
    relative to the manifest); default: every robot of the batch.
``settings``
    A TOML file of retargeting settings for this row (over the batch's).
any field of :class:`~synergy_kin.human.config.RetargetConfig`
    ``route``, ``solver``, ``calibration``, ``tip_weight``, ``human_keypoints`` (``4,8,12``) ...,
    over the batch's and the row's settings file.

An empty cell is a value not given. A CSV cell is read as its field's type (numbers, ``true`` /
``false``, comma lists); a JSON value is taken as it is.
"""

from __future__ import annotations

import csv
import io
import json
import sys
from collections.abc import Callable
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

from synergy_kin.errors import UsageError
from synergy_kin.human.config import RetargetConfig

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

__all__ = ["MANIFEST_COLUMNS", "ManifestRow", "read_manifest", "settings_file", "cell_parsers"]

#: The manifest's own columns (the settings' fields are columns too).
MANIFEST_COLUMNS = ("recording", "name", "kind", "fps", "hand", "robot", "config", "settings")
_JSON_LINES = (".jsonl", ".ndjson")


@dataclass(frozen=True)
class ManifestRow:
    """One row of a manifest (paths resolved against the manifest's folder).

    Attributes
    ----------
    where
        ``FILE row N``, for messages.
    recording
        The recording file.
    name, kind, fps, hand
        As the columns (None: not given).
    robot
        The row's robot hand (a built-in name or a path), or None.
    settings
        A TOML settings file of the row, or None.
    options
        The row's settings columns (field -> value).
    """

    where: str
    recording: Path
    name: str | None = None
    kind: str | None = None
    fps: float | None = None
    hand: str | None = None
    robot: str | None = None
    settings: Path | None = None
    options: dict[str, Any] = field(default_factory=dict)


def _bool(text: str) -> bool:
    lowered = text.strip().lower()
    if lowered in ("true", "yes", "1"):
        return True
    if lowered in ("false", "no", "0"):
        return False
    raise ValueError(f"{text!r} is not true or false")


def _numbers(kind: type) -> Callable[[str], tuple[Any, ...]]:
    def parse(text: str) -> tuple[Any, ...]:
        return tuple(kind(v) for v in text.replace(";", ",").split(",") if v.strip())

    return parse


def _calibration(text: str) -> str | int:
    return int(text) if text.strip().isdigit() else text.strip()


_BY_TYPE: dict[str, Callable[[str], Any]] = {
    "str": str,
    "str | None": str,
    "float": float,
    "float | None": float,
    "int": int,
    "bool": _bool,
    "str | int": _calibration,
    "tuple[int, ...] | None": _numbers(int),
    "tuple[float, ...] | None": _numbers(float),
}


def cell_parsers() -> dict[str, Callable[[str], Any]]:
    """How a CSV cell of each settings field is read, from the field's type.

    Raises
    ------
    TypeError
        A field of a type no parser knows (a new field: add its type here).
    """
    parsers = {}
    for f in fields(RetargetConfig):
        kind = str(f.type)
        if kind not in _BY_TYPE:
            raise TypeError(f"no manifest parser for RetargetConfig.{f.name} of type {kind}")
        parsers[f.name] = _BY_TYPE[kind]
    return parsers


def settings_file(path: Path, where: str) -> dict[str, Any]:
    """The settings a TOML file gives (field -> value), to lay over others."""
    try:
        raw = tomllib.loads(path.read_text())
    except OSError as exc:
        raise UsageError(
            f"{where}: cannot read settings {str(path)!r} ({exc.strerror or exc}); check the path"
        ) from None
    except tomllib.TOMLDecodeError as exc:
        raise UsageError(f"{where}: settings {str(path)!r} are not valid TOML ({exc})") from None
    return raw


def _path(value: Any, base: Path, column: str, where: str) -> Path:
    if not isinstance(value, str) or not value.strip():
        raise UsageError(f"{where}: the {column} column must be a path; fill it in")
    path = Path(value.strip()).expanduser()
    return path if path.is_absolute() else base / path


def _row(raw: dict[str, Any], base: Path, where: str, typed: bool) -> ManifestRow:
    parsers = cell_parsers()
    unknown = sorted(k for k in raw if k not in MANIFEST_COLUMNS and k not in parsers)
    if unknown:
        raise UsageError(
            f"{where}: unknown columns {', '.join(unknown)}; a manifest has "
            f"{', '.join(MANIFEST_COLUMNS)} and the retargeting settings "
            f"({', '.join(sorted(parsers))})"
        )
    given = {k: v for k, v in raw.items() if v is not None and v != ""}
    if "recording" not in given:
        raise UsageError(f"{where}: no recording; every row names its recording file")
    if "robot" in given and "config" in given:
        raise UsageError(f"{where}: give robot or config, not both")
    options: dict[str, Any] = {}
    for key, value in given.items():
        if key in MANIFEST_COLUMNS:
            continue
        try:
            options[key] = value if typed else parsers[key](value)
        except (TypeError, ValueError):
            raise UsageError(f"{where}: {key} {value!r} cannot be read; see the settings") from None
    fps = given.get("fps")
    try:
        fps = None if fps is None else float(fps)
    except (TypeError, ValueError):
        raise UsageError(f"{where}: fps {fps!r} is not a number of frames per second") from None
    robot = given.get("robot", given.get("config"))
    if robot is not None:
        robot = str(robot).strip()
    return ManifestRow(
        where=where,
        recording=_path(given["recording"], base, "recording", where).resolve(),
        name=str(given["name"]).strip().strip("/") if "name" in given else None,
        kind=str(given["kind"]).strip() if "kind" in given else None,
        fps=fps,
        hand=str(given["hand"]).strip().lower() if "hand" in given else None,
        robot=robot,
        settings=_path(given["settings"], base, "settings", where) if "settings" in given else None,
        options=options,
    )


def read_manifest(path: str | Path) -> list[ManifestRow]:
    """The rows of a manifest (see the module docstring).

    Raises
    ------
    UsageError
        The file cannot be read, has no ``recording`` column, an unknown column, a value of the
        wrong type, or no row.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise UsageError(f"cannot read manifest {str(path)!r} ({exc}); check the path") from None
    base = path.resolve().parent
    rows: list[ManifestRow] = []
    if path.suffix.lower() in _JSON_LINES:
        for number, line in enumerate(text.splitlines(), start=1):
            if not line.strip():
                continue
            where = f"{path.name} line {number}"
            try:
                raw = json.loads(line)
            except ValueError as exc:
                raise UsageError(f"{where} is not JSON ({exc}); one object a line") from None
            if not isinstance(raw, dict):
                raise UsageError(f"{where} is not a JSON object; one object a line")
            rows.append(_row(raw, base, where, typed=True))
    elif path.suffix.lower() == ".csv":
        lines = [ln for ln in text.splitlines() if not ln.lstrip().startswith("#")]
        reader = csv.DictReader(io.StringIO("\n".join(lines)))
        if reader.fieldnames is None or "recording" not in [f.strip() for f in reader.fieldnames]:
            raise UsageError(
                f"manifest {path.name} has no recording column; its first row names the columns "
                "(recording, fps, hand, robot, ...)"
            )
        for number, raw in enumerate(reader, start=1):  # data rows, after the header
            if not any((v or "").strip() for v in raw.values() if isinstance(v, str)):
                continue
            if None in raw:
                raise UsageError(f"{path.name} row {number} has more cells than the header")
            cells = {k.strip(): (v or "").strip() for k, v in raw.items()}
            rows.append(_row(cells, base, f"{path.name} row {number}", typed=False))
    else:
        raise UsageError(
            f"manifest {path.name}: give a .csv file, or JSON lines (.jsonl, one object a line)"
        )
    if not rows:
        raise UsageError(f"manifest {path.name} lists no recording; add one row per recording")
    return rows
