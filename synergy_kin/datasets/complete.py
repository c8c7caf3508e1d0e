"""Whether a pair's output from an earlier run is complete, so that a rerun keeps it.

A pair's directory ``OUT/<recording>/<robot>/`` is complete when

- its marker (:data:`synergy_kin.io.atomic.MARKER`) is there, names ``retarget``, and every file it
  lists is there (the marker is written last, after every file: a directory with one is whole);
- it lists ``retarget.json`` and ``trajectory.npz`` (and ``trajectory.png`` when plots are asked
  for, ``keypoints.npz`` for a video);
- ``retarget.json`` is readable JSON whose ``settings`` are this pair's settings, and whose
  ``inputs.batch`` is this pair's fingerprint: the recording's SHA-256, kind, frame rate and hand,
  the robot (its name, or its file's SHA-256) and, for a video, the detection's settings;
- ``trajectory.npz`` is a zip holding ``q_r``.

Anything else (no directory, a write cut short, other settings, a changed recording) is redone;
the earlier output is replaced as :mod:`synergy_kin.io.atomic` allows (it is a ``retarget``
output).
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from synergy_kin.io.atomic import npz_has_array, read_marker

__all__ = ["REQUIRED_FILES", "json_normal", "completed_record"]

#: The files every complete pair's directory holds.
REQUIRED_FILES = ("retarget.json", "trajectory.npz")


def json_normal(value: Any) -> Any:
    """``value`` as it reads back from JSON (tuples as lists), for comparing with a record."""
    return json.loads(json.dumps(value))


def completed_record(
    directory: str | Path,
    settings: Mapping[str, Any],
    fingerprint: Mapping[str, Any],
    files: Iterable[str] = REQUIRED_FILES,
) -> dict[str, Any] | None:
    """The ``retarget.json`` record of a complete output at ``directory`` (see the module
    docstring), or None when it is not complete."""
    directory = Path(directory)
    marker = read_marker(directory)
    if marker is None or marker.get("command") != "retarget":
        return None
    listed = set(marker["files"])
    if not set(files) <= listed or not all((directory / f).is_file() for f in listed):
        return None
    try:
        record = json.loads((directory / "retarget.json").read_text())
    except (OSError, UnicodeDecodeError, ValueError):
        return None
    if not isinstance(record, dict) or not isinstance(record.get("inputs"), dict):
        return None
    if record.get("settings") != json_normal(dict(settings)):
        return None
    if record["inputs"].get("batch") != json_normal(dict(fingerprint)):
        return None
    if not npz_has_array(directory / "trajectory.npz", "q_r"):
        return None
    return record
