"""Input checks shared by the enclosing fits and the virtual objects (one definition each)."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from synergy_kin.errors import GeometryError

__all__ = ["as_points", "positive_float"]


def as_points(points: ArrayLike) -> NDArray[np.float64]:
    """``points`` as a finite, contiguous float64 array of shape (n, 3), n >= 1, or raise."""
    try:
        arr = np.asarray(points, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise GeometryError(
            f"points cannot be read as a float array ({exc}); pass an (n, 3) array of xyz "
            "positions in metres"
        ) from None
    if arr.ndim != 2 or arr.shape[1] != 3 or arr.shape[0] < 1:
        raise GeometryError(
            f"points must have shape (n, 3) with n >= 1, got shape {arr.shape}; pass one xyz row "
            "per point"
        )
    if not np.isfinite(arr).all():
        raise GeometryError(
            "points contain NaN or infinite values; remove or repair the non-finite rows first"
        )
    return np.ascontiguousarray(arr)  # the kernels are compiled for contiguous arrays


def positive_float(value: float, name: str, upper: float = math.inf) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        x = math.nan
    if not (0.0 < x <= upper):
        bound = "" if math.isinf(upper) else f" and <= {upper:g}"
        raise GeometryError(f"{name} must be a finite number > 0{bound}, got {value!r}; fix it")
    return x
