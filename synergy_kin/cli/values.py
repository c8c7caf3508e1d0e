"""Reading option values: comma lists of numbers or names, files of numbers, NAME=VALUE pairs."""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from synergy_kin.errors import UsageError

__all__ = ["positive_int", "floats", "names", "xacro_args"]


def positive_int(text: str) -> int:
    """argparse type: an integer >= 1."""
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"{text!r} is not a positive integer")
    return value


def floats(text: str, what: str) -> np.ndarray:
    """A comma list of numbers, or a file of them (CSV or whitespace, '#' comments)."""
    path = Path(text)
    try:
        if path.is_file():
            return np.loadtxt(
                path, delimiter="," if path.suffix == ".csv" else None, comments="#", ndmin=1
            )
        return np.array([float(v) for v in text.split(",") if v.strip()])
    except ValueError as exc:
        raise UsageError(
            f"{what} {text!r} is not a comma list of numbers or a file of them ({exc}); fix it"
        ) from None


def names(text: str | None) -> list[str] | None:
    """A comma list of names (None when not given)."""
    return [n.strip() for n in text.split(",") if n.strip()] if text else None


def xacro_args(pairs: Sequence[str] | None) -> dict[str, str]:
    """``--xacro-arg NAME=VALUE`` options as a dict."""
    out = {}
    for pair in pairs or ():
        name, sep, value = pair.partition("=")
        if not sep or not name:
            raise UsageError(f"xacro argument {pair!r} is not NAME=VALUE; write it so")
        out[name] = value
    return out
