"""Virtual objects: the sphere and the ellipsoid of the object-based mapping, and their A matrices.

A virtual object is fitted to a hand's reference points. Its motion is described by a parameter
velocity ``v = [ȯ, ω, ṡ]``: centre velocity [m/s], angular velocity [rad/s] and strain rates. Each
reference point then moves as ``ṗ_i = A_i v`` (paper, eq. 9-11):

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

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from numba import njit

from synergy_kin._kernels.linalg import cholesky_solve
from synergy_kin.errors import GeometryError, MappingError
from synergy_kin.objects.enclosing import (
    EllipsoidFit,
    enclosing_unchecked,
    sphere_unchecked,
)

__all__ = [
    "METHODS",
    "MIN_AXIS_RATIO",
    "VirtualObject",
    "fit_sphere",
    "fit_ellipsoid",
    "fit_virtual_object",
    "sphere_matrix",
    "ellipsoid_matrix",
    "object_matrix",
    "object_rates",
    "scale_matrix",
    "object_pinv",
]

#: The virtual-object methods.
METHODS: tuple[str, ...] = ("ellipsoid", "sphere")

#: A strain whose column of A (the points' spread along its axis) is shorter than this fraction of
#: the longest strain column is not observable: it is dropped from A's pseudo-inverse, where it
#: would otherwise amplify the points' velocities by about 1/ratio.
MIN_AXIS_RATIO = 1e-2

#: Relative singular-value cut-off of the pseudo-inverse of A over its observable columns.
PINV_RCOND = 1e-10


@dataclass(frozen=True)
class VirtualObject:
    """A virtual sphere or ellipsoid fitted to reference points.

    Attributes
    ----------
    kind
        ``"sphere"`` or ``"ellipsoid"``.
    center
        Centre ``o`` [m], shape (3,).
    semi_axes
        Ellipsoid semi-axis lengths [m], shape (3,); for a sphere ``(r, r, r)``.
    axes
        Unit axes ``ŝ_j`` as columns of a rotation (3, 3); identity for a sphere.
    radius
        Radius of the minimum enclosing sphere of the points [m] (gives ``k_sc``).
    observable
        Mask over the strain parameters (1 for a sphere, 3 for an ellipsoid): False for a strain
        that the points cannot show (dropped from A's pseudo-inverse).
    fit
        The ellipsoid fit (for warm starts along a motion), None for a sphere.
    support
        Indices of the points on the minimum enclosing sphere (its warm start).
    matrix
        A (eq. 11) at the points the object was fitted to, (3n, n_params).
    """

    kind: str
    center: np.ndarray
    semi_axes: np.ndarray
    axes: np.ndarray
    radius: float
    observable: np.ndarray
    fit: EllipsoidFit | None = field(default=None, repr=False)
    support: tuple[int, ...] = ()
    matrix: np.ndarray | None = field(default=None, repr=False)

    @property
    def n_params(self) -> int:
        """Number of motion parameters: 7 for a sphere, 9 for an ellipsoid."""
        return 7 if self.kind == "sphere" else 9

    @cached_property
    def param_mask(self) -> np.ndarray:
        """Mask over all parameters: rigid motion always observable, strains per ``observable``."""
        return np.concatenate([np.ones(6, dtype=bool), self.observable])

    def as_vector(self) -> np.ndarray:
        """``[centre (3), semi-axes (3), axes (9, row-major)]`` for recording [m]."""
        return np.concatenate([self.center, self.semi_axes, self.axes.reshape(-1)])


def _check_points(points: np.ndarray) -> np.ndarray:
    pts = np.asarray(points, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 3 or pts.shape[0] < 1:
        raise GeometryError(f"points have shape {pts.shape}, expected (n, 3) with n >= 1")
    if not np.all(np.isfinite(pts)):
        raise GeometryError("points contain NaN or inf; give finite positions [m]")
    return np.ascontiguousarray(pts)  # the kernels are compiled for contiguous arrays


def fit_sphere(points: np.ndarray, previous: VirtualObject | None = None) -> VirtualObject:
    """The minimum enclosing sphere of ``points`` (n x 3 [m]) as a virtual object.

    ``previous`` (the sphere of the previous step along a motion) warm starts the exact solve.
    """
    return _fit_sphere(_check_points(points), previous)


def _fit_sphere(pts: np.ndarray, previous: VirtualObject | None) -> VirtualObject:
    center, radius, support = sphere_unchecked(pts, _support(previous))
    return VirtualObject(
        kind="sphere",
        center=center,
        semi_axes=np.full(3, radius),
        axes=np.eye(3),
        radius=radius,
        observable=np.array([radius > 0.0]),
        support=support,
        matrix=_matrix(pts, center, _NO_AXES, False),
    )


def fit_ellipsoid(
    points: np.ndarray, previous: VirtualObject | None = None, tol: float = 1e-6
) -> VirtualObject:
    """The minimum-volume enclosing ellipsoid of ``points`` (n x 3 [m]) as a virtual object.

    Parameters
    ----------
    points
        Reference points [m].
    previous
        The ellipsoid of the previous step along a motion: warm start, and axis order and signs
        kept continuous with it.
    tol
        MVEE tolerance (see :func:`synergy_kin.objects.mvee`).
    """
    try:
        value = float(tol)
    except (TypeError, ValueError):
        value = math.nan
    if not (math.isfinite(value) and value > 0):
        raise GeometryError(f"tol must be a finite number > 0, got {tol!r}; fix it")
    return _fit_ellipsoid(_check_points(points), previous, value)


def _fit_ellipsoid(pts: np.ndarray, previous: VirtualObject | None, tol: float) -> VirtualObject:
    prev_fit = previous.fit if previous is not None else None
    fit, radius, support = enclosing_unchecked(pts, tol, prev_fit, _support(previous))
    A, observable = _ellipsoid_matrix_and_observable(pts, fit.center, fit.axes)
    return VirtualObject(
        kind="ellipsoid",
        center=fit.center,
        semi_axes=fit.semi_axes,
        axes=fit.axes,
        radius=radius,
        observable=observable,
        fit=fit,
        support=support,
        matrix=A,
    )


@njit(cache=True)
def _ellipsoid_matrix_and_observable(points, center, axes):
    """A of the ellipsoid, and the strains the points can show: their spread along each axis (the
    norm of the strain's column of A) above :data:`MIN_AXIS_RATIO` times the largest spread
    (none if all points coincide)."""
    A = _matrix(points, center, axes, True)
    spread = np.zeros(3)
    for j in range(3):
        for r in range(A.shape[0]):
            spread[j] += A[r, 6 + j] * A[r, 6 + j]
    top = spread.max()
    # squared spreads, so the ratio is squared too
    observable = spread > (MIN_AXIS_RATIO * MIN_AXIS_RATIO) * top if top > 0.0 else spread > 1.0
    return A, observable


def _support(previous: VirtualObject | None) -> tuple[int, ...] | None:
    return previous.support if previous is not None and previous.support else None


def fit_virtual_object(
    kind: str, points: np.ndarray, previous: VirtualObject | None = None, check: bool = True
) -> VirtualObject:
    """Fit a virtual object of ``kind`` (``"sphere"`` or ``"ellipsoid"``) to ``points``.

    ``check=False`` skips the validation of ``points``, for a control loop that holds a finite
    C-contiguous float (n, 3) array (a hand's kinematics returns one).
    """
    pts = _check_points(points) if check else points
    if kind == "sphere":
        return _fit_sphere(pts, previous)
    if kind == "ellipsoid":
        return _fit_ellipsoid(pts, previous, 1e-6)
    raise MappingError(f"unknown virtual object {kind!r}; choose one of {', '.join(METHODS)}")


@njit(cache=True)
def _matrix(
    points: np.ndarray, center: np.ndarray, axes: np.ndarray, ellipsoid: bool
) -> np.ndarray:
    """A (3n, 9) of the ellipsoid with unit ``axes`` (columns), or (3n, 7) of the sphere."""
    n = points.shape[0]
    A = np.zeros((3 * n, 9 if ellipsoid else 7))
    for i in range(n):
        x = points[i, 0] - center[0]
        y = points[i, 1] - center[1]
        z = points[i, 2] - center[2]
        r = 3 * i
        A[r, 0] = A[r + 1, 1] = A[r + 2, 2] = 1.0
        # -skew(p - o) = [[0, z, -y], [-z, 0, x], [y, -x, 0]]
        A[r, 4], A[r, 5] = z, -y
        A[r + 1, 3], A[r + 1, 5] = -z, x
        A[r + 2, 3], A[r + 2, 4] = y, -x
        if ellipsoid:
            for j in range(3):
                c = x * axes[0, j] + y * axes[1, j] + z * axes[2, j]
                for k in range(3):
                    A[r + k, 6 + j] = axes[k, j] * c
        else:
            A[r, 6], A[r + 1, 6], A[r + 2, 6] = x, y, z
    return A


def sphere_matrix(points: np.ndarray, center: np.ndarray) -> np.ndarray:
    """A of the virtual sphere: rows ``[I, -skew(p_i - o), (p_i - o)]``, shape (3n, 7)."""
    pts, c, _ = _matrix_args(points, center, _NO_AXES)
    return _matrix(pts, c, _NO_AXES, False)


def _matrix_args(
    points: np.ndarray, center: np.ndarray, axes: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Contiguous float arrays of the A matrices' inputs, shapes checked (the kernel reads by
    index and would not)."""
    pts = _check_points(points)
    c = np.ascontiguousarray(center, dtype=float)
    ax = np.ascontiguousarray(axes, dtype=float)
    if c.shape != (3,) or ax.shape != (3, 3):
        raise GeometryError(
            f"centre has shape {c.shape} and axes {ax.shape}; give a centre (3,) and unit axes "
            "as the columns of a (3, 3) array"
        )
    return pts, c, ax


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
    return _matrix(*_matrix_args(points, center, axes), True)


# Axes argument of the sphere's matrix, which has none (read-only like a fit's, one compilation).
_NO_AXES = np.eye(3)
_NO_AXES.flags.writeable = False


def object_matrix(obj: VirtualObject, points: np.ndarray) -> np.ndarray:
    """A of ``obj`` at ``points`` (the points it was fitted to, as in ``obj.matrix``, or moved
    ones)."""
    pts = _check_points(points)
    if obj.kind == "sphere":
        return _matrix(pts, obj.center, _NO_AXES, False)
    return _matrix(pts, obj.center, obj.axes, True)


def object_pinv(A: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Pseudo-inverse of A over its observable columns (``mask``); dropped rows are zero.

    Returns
    -------
    ndarray, shape (n_params, 3n)
        ``A^#`` such that ``A^# ṗ`` are the parameter rates, zero for unobservable parameters.
    """
    out = np.zeros((A.shape[1], A.shape[0]))
    out[mask] = np.linalg.pinv(A[:, mask], rcond=PINV_RCOND)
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
    out, ok = normal_rates(A, mask, pdot)
    if not ok:
        out = np.zeros(A.shape[1])
        out[mask] = np.linalg.pinv(A[:, mask], rcond=PINV_RCOND) @ pdot
    return out


@njit(cache=True)
def normal_rates(
    A: np.ndarray, mask: np.ndarray, pdot: np.ndarray
) -> tuple[np.ndarray, bool]:
    """Compiled :func:`object_rates` by Cholesky on the column-scaled normal equations; ok
    flag (False when they are not positive definite or the result is not finite)."""
    cols = np.nonzero(mask)[0]
    k = cols.shape[0]
    out = np.zeros(A.shape[1])
    # Unit column scaling: translation columns are unitless, rotation and strain ones lengths;
    # scaling keeps the normal equations' conditioning that of the geometry, not of the units.
    rows = A.shape[0]
    scale = np.zeros(k)
    As = np.empty((rows, k))
    for j in range(k):
        acc = 0.0
        for i in range(rows):
            acc += A[i, cols[j]] * A[i, cols[j]]
        if not acc > 0.0:  # a zero column: singular, the pseudo-inverse handles it
            return out, False
        scale[j] = 1.0 / math.sqrt(acc)
        for i in range(rows):
            As[i, j] = A[i, cols[j]] * scale[j]
    y, ok = cholesky_solve(As.T @ As, As.T @ pdot)
    if not ok:
        return out, False
    for j in range(k):
        out[cols[j]] = y[j] * scale[j]
    return out, bool(np.all(np.isfinite(out)))


def scale_matrix(k_sc: float, kind: str) -> np.ndarray:
    """K_c of eq. (14): translation scaled by ``k_sc``, rotation and strain unscaled."""
    n_strain = 1 if kind == "sphere" else 3
    return np.diag(np.concatenate([np.full(3, float(k_sc)), np.ones(3 + n_strain)]))
