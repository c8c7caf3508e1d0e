"""A dataset run's output folder: the pairs' directories and ``summary.csv`` under one root.

The root is made by the first run into it and marked by :data:`ROOT_MARKER` (JSON: the command,
the version, when); a later run into it (a rerun, more recordings, another robot) adds and
replaces only pair directories that are earlier ``retarget`` outputs
(:mod:`synergy_kin.io.atomic`) and ``summary.csv``. A root that exists is accepted when it holds
that marker, or is empty; any other folder is refused, as is the current directory, the home
directory and the folders above them.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

from synergy_kin._version import __version__
from synergy_kin.errors import OutputError
from synergy_kin.io.atomic import prepare_output_dir

__all__ = ["ROOT_MARKER", "check_root", "prepare_root"]

#: The marker file of a batch's output folder.
ROOT_MARKER = ".synergy_kin_batch"


def check_root(out: Path) -> None:
    """Refuse ``out`` as a batch's output folder unless it is new, empty or a batch's (see the
    module docstring); creates nothing.

    Raises
    ------
    OutputError
        It may not be used.
    """
    if out.is_dir() and (out / ROOT_MARKER).is_file():
        return
    if out.exists() and not out.is_dir():
        raise OutputError(f"output folder {str(out)!r} is a file; give a folder path")
    if out.is_dir() and any(out.iterdir()):
        raise OutputError(
            f"output folder {str(out)!r} is not empty and is not a batch's (no {ROOT_MARKER} "
            "file); give a new or empty folder"
        )
    prepare_output_dir(out, "batch")  # the current and home directories refused, writable


def prepare_root(out: Path) -> None:
    """Make the output folder and its marker (once)."""
    check_root(out)
    marker = out / ROOT_MARKER
    if marker.is_file():
        return
    try:
        out.mkdir(parents=True, exist_ok=True)
        stamp = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
        record = {"command": "batch", "version": __version__, "time": stamp}
        marker.write_text(json.dumps(record, indent=2) + "\n")
    except OSError as exc:
        raise OutputError(
            f"cannot create output folder {str(out)!r} ({exc.strerror or exc}); choose a "
            "writable path"
        ) from None
