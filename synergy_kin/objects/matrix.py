"""The A matrices of the virtual objects (eq. 11) and the object rates ``A^# ṗ``.

Each reference point moves as ``ṗ_i = A_i v`` for the object's parameter velocity
``v = [ȯ, ω, ṡ]`` (paper, eq. 9-11; the layout of v is :mod:`synergy_kin._kernels.layout`'s):

- sphere (7 parameters, the T-RO 2013 variant and SynGrasp's ``mapping_A``):
  ``A_i = [I, -skew(p_i - o), (p_i - o)]``, the last column a radial strain rate [1/s];
- ellipsoid (9 parameters): ``A_i = [I, -skew(p_i - o), ((p_i - o)·ŝ_j) ŝ_j for j = 1..3]``, the
  strain rates of the three semi-axes [1/s] (eq. 9 of the paper writes ``ṡ_j``; as in eq. 11 the
  point moves by the relative change of its axis coordinate, so ``ṡ_j`` is per unit length).

Degenerate point sets. Points in a plane (three fingertips, always), on a line, or coincident, give
an ellipsoid whose missing axes are only a thickness (see :func:`synergy_kin.objects.mvee`). The
strain along such an axis is not observable from the points: its column of A is *dropped* — the
pseudo-inverse of A is taken over the observable columns only, and the rate of a dropped
parameter is zero. The test is the points' spread along each axis (the norm of the strain's column
of A) against :data:`MIN_AXIS_RATIO` times the largest spread, so a nearly flat set drops its
thickness strain too; the sphere's radial strain is dropped when all points coincide.
"""

from __future__ import annotations

import numpy as np

from synergy_kin._kernels import layout
from synergy_kin._kernels import objects as kernels
from synergy_kin._kernels.objects import MIN_AXIS_RATIO
from synergy_kin._math import pinv
from synergy_kin.errors import GeometryError, MappingError
from synergy_kin.objects._checks import as_points
from synergy_kin.objects.virtual_object import VirtualObject

__all__ = [
    "MIN_AXIS_RATIO",
    "sphere_matrix",
    "ellipsoid_matrix",
    "object_matrix",
    "object_pinv",
    "object_rates",
    "scale_matrix",
]


def _matrix_args(
    points: np.ndarray, center: np.ndarray, axes: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Contiguous float arrays of the A matrices' inputs, shapes checked (the kernel reads by
    index and would not)."""
    pts = as_points(points)
    c = np.ascontiguousarray(center, dtype=float)
    ax = np.ascontiguousarray(axes, dtype=float)
    if c.shape != (3,) or ax.shape != (3, 3):
        raise GeometryError(
            f"centre has shape {c.shape} and axes {ax.shape}; give a centre (3,) and unit axes "
            "as the columns of a (3, 3) array"
        )
    return pts, c, ax


def sphere_matrix(points: np.ndarray, center: np.ndarray) -> np.ndarray:
    """A of the virtual sphere: rows ``[I, -skew(p_i - o), (p_i - o)]``, shape (3n, 7)."""
    pts, c, _ = _matrix_args(points, center, layout.IDENTITY_AXES)
    return kernels.object_matrix(pts, c, layout.IDENTITY_AXES, False)


def ellipsoid_matrix(points: np.ndarray, center: np.ndarray, axes: np.ndarray) -> np.ndarray:
    """A of the virtual ellipsoid (eq. 11): rows ``[I, -skew(p_i - o), ((p_i-o)·ŝ_j) ŝ_j]``.

    Parameters
    ----------
    points
        Reference points (n, 3) [m].
    center
        Ellipsoid centre [m].
    axes
        Unit semi-axes as columns (3, 3).

    Returns
    -------
    ndarray, shape (3n, 9)
    """
    return kernels.object_matrix(*_matrix_args(points, center, axes), True)


def object_matrix(obj: VirtualObject, points: np.ndarray) -> np.ndarray:
    """A of ``obj`` at ``points`` (the points it was fitted to, as in ``obj.matrix``, or moved
    ones)."""
    pts = as_points(points)
    if obj.kind == "sphere":
        return kernels.object_matrix(pts, obj.center, layout.IDENTITY_AXES, False)
    return kernels.object_matrix(pts, obj.center, obj.axes, True)


def object_pinv(A: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Pseudo-inverse of A over its observable columns (``mask``); dropped rows are zero.

    Returns
    -------
    ndarray, shape (n_params, 3n)
        ``A^#`` such that ``A^# ṗ`` are the parameter rates, zero for unobservable parameters.
    """
    out = np.zeros((A.shape[1], A.shape[0]))
    out[mask] = pinv(A[:, mask])
    return out


def object_rates(A: np.ndarray, mask: np.ndarray, pdot: np.ndarray) -> np.ndarray:
    """``A^# ṗ`` over the observable columns: the object's parameter rates for point velocities.

    The same as ``object_pinv(A, mask) @ pdot``, computed from the normal equations of the
    observable columns (a Cholesky solve) when they have full rank, which is the usual case and
    much cheaper than a pseudo-inverse; otherwise through the pseudo-inverse.
    """
    A = np.ascontiguousarray(A, dtype=float)
    mask = np.asarray(mask, dtype=bool)
    pdot = np.ascontiguousarray(pdot, dtype=float)
    if A.ndim != 2 or mask.shape != (A.shape[1],) or pdot.shape != (A.shape[0],):
        raise MappingError(
            f"object_rates needs A (3n, p), a mask of p and 3n point velocities; got A "
            f"{A.shape}, mask {mask.shape}, pdot {pdot.shape}"
        )
    out, ok = kernels.normal_rates(A, mask, pdot)
    if not ok:
        out = np.zeros(A.shape[1])
        out[mask] = pinv(A[:, mask]) @ pdot
    return out


def scale_matrix(k_sc: float, kind: str) -> np.ndarray:
    """K_c of eq. (14): translation scaled by ``k_sc``, rotation and strain unscaled."""
    n_strain = 1 if kind == "sphere" else 3
    return np.diag(np.concatenate([np.full(3, float(k_sc)), np.ones(3 + n_strain)]))
