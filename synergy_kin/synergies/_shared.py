"""Helpers shared by the synergy modules: their warning, the hand argument, CSV and ``.npy`` cells.

Private. The public readers built on them are :mod:`synergy_kin.synergies.formats` (synergy
bases) and :mod:`synergy_kin.synergies.learn` (postures).
"""

from __future__ import annotations

import csv
import os
import warnings
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from synergy_kin._files import is_number
from synergy_kin._files import read_npy as read_numeric_npy
from synergy_kin.errors import SynergyError, SynergyWarning

if TYPE_CHECKING:
    from synergy_kin.hands import Hand

__all__ = ["warn", "hand_of", "is_number", "csv_rows", "numbers", "read_npy"]


def warn(message: str, stacklevel: int = 3) -> None:
    """Issue a :class:`SynergyWarning`.

    The default ``stacklevel`` attributes it to the caller of the public function that calls
    this helper; a public function that reaches it through one more private frame passes 4.
    """
    warnings.warn(message, SynergyWarning, stacklevel=stacklevel)


def hand_of(hand: Any) -> Hand:
    """A Hand from a Hand, a built-in name or a description path."""
    if isinstance(hand, (str, os.PathLike)):
        # lazily: synergy_kin.hands is a heavier stage, and a basis is usable without a hand
        from synergy_kin.hands import load_hand

        return load_hand(hand if isinstance(hand, str) else Path(hand))
    if not hasattr(hand, "joint_names"):
        raise SynergyError(f"{hand!r} is not a hand; give a Hand, a built-in name or a path")
    return hand


def csv_rows(path: Path) -> tuple[list[tuple[int, list[str]]], dict[str, tuple[int, str]]]:
    """Non-comment rows of a CSV file (with line numbers) and its ``# key: values`` comments.

    Only the ``explained_variance`` and ``explained_variance_ratio`` comments are kept; trailing
    empty cells are dropped, and so are blank lines.
    """
    try:
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as exc:
        raise SynergyError(f"cannot read {path.name}: {exc}; give a text CSV file") from None
    rows: list[tuple[int, list[str]]] = []
    meta: dict[str, tuple[int, str]] = {}
    for lineno, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if not stripped:
            continue
        if stripped.startswith("#"):
            key, sep, value = stripped[1:].partition(":")
            if sep and key.strip() in ("explained_variance", "explained_variance_ratio"):
                meta[key.strip()] = (lineno, value)
            continue
        cells = [c.strip() for c in next(csv.reader([line]))]
        while cells and cells[-1] == "":
            cells.pop()
        if cells:
            rows.append((lineno, cells))
    if not rows:
        raise SynergyError(f"{path.name} holds no numbers; give comma-separated rows")
    return rows, meta


def numbers(cells: list[str], path: Path, lineno: int) -> list[float]:
    """The cells of line ``lineno`` of ``path`` as floats; the first non-number is reported."""
    try:
        return [float(c) for c in cells]
    except ValueError:
        bad = next(c for c in cells if not is_number(c))
        raise SynergyError(
            f"{path.name} line {lineno}: {bad!r} is not a number; fix the file "
            "(comments start with '#')"
        ) from None


def read_npy(path: Path) -> np.ndarray:
    """The array of a ``.npy`` file (no pickles)."""
    return read_numeric_npy(path, SynergyError, "a numeric array file")
