"""Reading option values: numbers, comma lists of numbers or names, files of numbers, NAME=VALUE.

Every malformed value is a :class:`~synergy_kin.errors.UsageError` (or, for argparse types, an
``ArgumentTypeError``) naming the option and the fix, never an exception of the parsing itself.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from synergy_kin._files import is_number
from synergy_kin.errors import UsageError

__all__ = [
    "positive_int",
    "positive_float",
    "nonnegative_float",
    "finite_float",
    "existing_file",
    "floats",
    "float_rows",
    "names",
    "xacro_args",
]


def positive_int(text: str) -> int:
    """argparse type: an integer >= 1."""
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"{text!r} is not a positive integer")
    return value


def _number(check: Callable[[float], bool], wanted: str) -> Callable[[str], float]:
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            value = math.nan
        if not (math.isfinite(value) and check(value)):
            raise argparse.ArgumentTypeError(f"{text!r} is not {wanted}")
        return value

    parse.__name__ = wanted  # argparse names the type in its messages
    return parse


#: argparse types: a finite number > 0, >= 0, or any finite number.
positive_float = _number(lambda v: v > 0, "a positive number")
nonnegative_float = _number(lambda v: v >= 0, "a number >= 0")
finite_float = _number(lambda v: True, "a finite number")


def existing_file(text: str) -> Path | None:
    """``text`` as a path when such a file exists, else None: a value that cannot be a path
    (too long for the file system, a NUL byte) is simply not a file."""
    try:
        path = Path(text)
        return path if path.is_file() else None
    except (OSError, ValueError):
        return None


def _load(path: Path, what: str, rows: bool) -> np.ndarray:
    delimiter = "," if path.suffix == ".csv" else None
    try:
        if rows:
            return np.loadtxt(path, delimiter=delimiter, comments="#", ndmin=2)
        return np.loadtxt(path, delimiter=delimiter, comments="#", ndmin=1)
    except (ValueError, OSError, UnicodeDecodeError) as exc:
        msg = " ".join(str(exc).split())
        raise UsageError(
            f"{what} file {str(path)!r} is not a table of numbers ({msg}); give comma- or "
            "space-separated numbers, '#' for comments"
        ) from None


def _finite(values: np.ndarray, what: str, text: str) -> np.ndarray:
    if values.size == 0:
        raise UsageError(f"{what} {_shown(text)} holds no numbers; give at least one")
    if not np.all(np.isfinite(values)):
        raise UsageError(f"{what} {_shown(text)} contains NaN or inf; give finite numbers")
    return values


def _shown(text: str, limit: int = 60) -> str:
    """The value as it is quoted in a message: whole when short, else its start."""
    return repr(text) if len(text) <= limit else repr(text[:limit]) + f"... ({len(text)} chars)"


def floats(text: str, what: str) -> np.ndarray:
    """Finite numbers from a comma list (empty entries skipped) or from a file of them (CSV or
    whitespace-separated, '#' comments), as a flat array."""
    path = existing_file(text)
    if path is not None:
        return _finite(_load(path, what, rows=False).reshape(-1), what, text)
    cells = [c.strip() for c in text.split(",")]
    try:
        values = np.array([float(c) for c in cells if c], dtype=float)
    except ValueError:
        bad = next(c for c in cells if c and not is_number(c))
        raise UsageError(
            f"{what} {_shown(text)}: {_shown(bad, 20)} is not a number; give a comma list of "
            "numbers or the name of a file of them"
        ) from None
    return _finite(values, what, text)


def float_rows(text: str, what: str) -> np.ndarray | None:
    """A file of rows of finite numbers (one row per step) as a 2-D array, or None when
    ``text`` names no file."""
    path = existing_file(text)
    if path is None:
        return None
    return _finite(_load(path, what, rows=True), what, text)


def names(text: str | None, what: str) -> list[str] | None:
    """A comma list of names (None when the option is not given)."""
    if text is None:
        return None
    out = [n.strip() for n in text.split(",") if n.strip()]
    if not out:
        raise UsageError(f"{what} {_shown(text)} names nothing; give comma-separated frame names")
    return out


def xacro_args(pairs: Sequence[str] | None) -> dict[str, str]:
    """``--xacro-arg NAME=VALUE`` options as a dict."""
    out = {}
    for pair in pairs or ():
        name, sep, value = pair.partition("=")
        if not sep or not name:
            raise UsageError(f"xacro argument {pair!r} is not NAME=VALUE; write it so")
        out[name] = value
    return out
