"""Small helpers shared by the file readers of several stages (one definition each)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

__all__ = ["is_number", "read_npy"]


def is_number(cell: str) -> bool:
    """Whether a text cell reads as a float."""
    try:
        float(cell)
    except ValueError:
        return False
    return True


def read_npy(path: Path, error: type[Exception], give: str) -> np.ndarray:
    """The array of a ``.npy`` file, never unpickled; a file numpy cannot read raises ``error``
    naming it and what to ``give`` instead."""
    try:
        return np.load(path, allow_pickle=False)
    except (OSError, ValueError) as exc:
        raise error(f"cannot read {path.name} as .npy ({exc}); give {give}") from None
