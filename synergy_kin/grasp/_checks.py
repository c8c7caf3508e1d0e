"""Input checks and small helpers shared by the grasp modules (one definition each).

Every check raises a one-line, typed error (:mod:`synergy_kin.errors`) that says how to fix the
input; the frozen result dataclasses use :func:`freeze` to make their arrays read-only.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from synergy_kin.errors import GeometryError, MappingError

__all__ = [
    "FloatArray",
    "readonly",
    "freeze",
    "as_array",
    "as_matrix",
    "as_points",
    "as_center",
    "positive",
    "unit_rows",
    "unit_normals",
    "friction_args",
    "check_grasp_rank",
]

FloatArray = NDArray[np.float64]


def readonly(arr: ArrayLike) -> FloatArray:
    """A read-only float64 copy of ``arr``."""
    out = np.array(arr, dtype=np.float64)
    out.flags.writeable = False
    return out


def freeze(obj: object, names: Sequence[str]) -> None:
    """Replace the named attributes of a frozen dataclass by read-only copies."""
    for name in names:
        object.__setattr__(obj, name, readonly(getattr(obj, name)))


def as_array(value: ArrayLike, name: str, error: type[Exception] = MappingError) -> FloatArray:
    """``value`` as a finite float64 array, else ``error`` naming ``name``."""
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise error(f"{name} cannot be read as a float array ({exc}); pass numbers") from None
    if not np.isfinite(arr).all():
        raise error(f"{name} contains NaN or infinite values; pass finite numbers")
    return arr


def as_matrix(
    value: ArrayLike, name: str, rows: int | None = None, cols: int | None = None
) -> FloatArray:
    arr = as_array(value, name)
    """``value`` as a 2-D array, optionally with ``rows`` rows and ``cols`` columns."""
    if arr.ndim != 2 or (rows is not None and arr.shape[0] != rows):
        want = f"({rows if rows is not None else 'm'}, {cols if cols is not None else 'n'})"
        raise MappingError(f"{name} must be a matrix of shape {want}, got shape {arr.shape}")
    if cols is not None and arr.shape[1] != cols:
        raise MappingError(f"{name} must have {cols} columns, got shape {arr.shape}")
    return arr


def as_points(points: ArrayLike, name: str) -> FloatArray:
    """``points`` as an (n, 3) array with n >= 1 (a GeometryError otherwise)."""
    arr = as_array(points, name, GeometryError)
    if arr.ndim != 2 or arr.shape[1] != 3 or arr.shape[0] < 1:
        raise GeometryError(
            f"{name} must have shape (n, 3) with n >= 1, got shape {arr.shape}; pass one xyz row "
            "per contact"
        )
    return arr


def as_center(center: ArrayLike) -> FloatArray:
    """The object centre as a (3,) array (a GeometryError otherwise)."""
    ctr = as_array(center, "object centre", GeometryError).reshape(-1)
    if ctr.shape != (3,):
        raise GeometryError(
            f"object centre must have 3 coordinates, got shape {np.shape(center)}; pass x, y, z"
        )
    return ctr


def positive(value: float, name: str) -> float:
    """``value`` as a finite float > 0 (a MappingError otherwise)."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        x = math.nan
    if not (x > 0.0 and math.isfinite(x)):
        raise MappingError(f"{name} must be a finite number > 0, got {value!r}; fix it")
    return x


def unit_rows(vectors: FloatArray, name: str) -> FloatArray:
    """The rows of ``vectors`` normalised; zero rows are a GeometryError."""
    lengths = np.linalg.norm(vectors, axis=1)
    scale = max(float(lengths.max(initial=0.0)), 1.0)
    bad = np.flatnonzero(lengths <= 1e-12 * scale)
    if bad.size:
        raise GeometryError(
            f"{name} {bad.tolist()} have zero length; give non-zero normals (or move the object "
            "centre off the contact points)"
        )
    return vectors / lengths[:, None]


def unit_normals(normals: ArrayLike) -> FloatArray:
    """Contact normals, shape (n, 3), normalised row by row."""
    return unit_rows(as_points(normals, "contact normals"), "contact normals")


def friction_args(
    mu: float, fmin: float, fmax: float, k: float
) -> tuple[float, float, float, float]:
    """Checked ``(mu, fmin, fmax, k)``: all finite and > 0, and ``fmax > fmin``."""
    mu = positive(mu, "friction coefficient mu")
    fmin = positive(fmin, "minimum normal force fmin")
    fmax = positive(fmax, "maximum force fmax")
    k = positive(k, "penalty margin k")
    if fmax <= fmin:
        raise MappingError(f"fmax = {fmax:g} must exceed fmin = {fmin:g}; raise fmax")
    return mu, fmin, fmax, k


def check_grasp_rank(gkg: FloatArray) -> None:
    """Raise a MappingError unless ``G Ks G^T`` (6 x 6) has full rank."""
    s = np.linalg.svd(gkg, compute_uv=False)
    rank = int(np.sum(s > 1e-12 * s[0])) if s[0] > 0 else 0
    if rank < 6:
        raise MappingError(
            f"the grasp matrix G has rank {rank} < 6, so the contacts cannot balance every "
            "wrench; use at least three non-collinear contacts"
        )
