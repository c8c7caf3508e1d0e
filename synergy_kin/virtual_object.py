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
an ellipsoid whose missing axes are only a thickness (see :func:`synergy_kin.geometry.mvee`). The
strain along such an axis is not observable from the points: its column of A is *dropped* — the
pseudo-inverse of A is taken over the observable columns only, and the rate of a dropped
parameter is zero. The test is the points' spread along each axis (the norm of the strain's column
of A) against :data:`MIN_AXIS_RATIO` times the largest spread, so a nearly flat set drops its
thickness strain too; the sphere's radial strain is dropped when all points coincide.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.linalg.lapack import dposv as _posv

from synergy_kin.errors import GeometryError, MappingError
from synergy_kin.geometry import EllipsoidFit, min_enclosing_sphere_warm, mvee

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
    """

    kind: str
    center: np.ndarray
    semi_axes: np.ndarray
    axes: np.ndarray
    radius: float
    observable: np.ndarray
    fit: EllipsoidFit | None = field(default=None, repr=False)
    support: tuple[int, ...] = ()

    @property
    def n_params(self) -> int:
        """Number of motion parameters: 7 for a sphere, 9 for an ellipsoid."""
        return 7 if self.kind == "sphere" else 9

    @property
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
    return pts


def fit_sphere(points: np.ndarray, previous: VirtualObject | None = None) -> VirtualObject:
    """The minimum enclosing sphere of ``points`` (n x 3 [m]) as a virtual object.

    ``previous`` (the sphere of the previous step along a motion) warm starts the exact solve.
    """
    pts = _check_points(points)
    center, radius, support = min_enclosing_sphere_warm(pts, _support(previous))
    return VirtualObject(
        kind="sphere",
        center=np.asarray(center, dtype=float),
        semi_axes=np.full(3, radius),
        axes=np.eye(3),
        radius=float(radius),
        observable=np.array([radius > 0.0]),
        support=support,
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
        MVEE tolerance (see :func:`synergy_kin.geometry.mvee`).
    """
    pts = _check_points(points)
    prev_fit = previous.fit if previous is not None else None
    fit = mvee(pts, tol=tol, previous=prev_fit)
    _, radius, support = min_enclosing_sphere_warm(pts, _support(previous))
    semi = np.asarray(fit.semi_axes, dtype=float)
    axes = np.asarray(fit.axes, dtype=float)
    # A strain is observable when the points spread along its axis: the norm of its column of A.
    spread = np.linalg.norm((pts - fit.center) @ axes, axis=0)
    observable = (
        spread > MIN_AXIS_RATIO * float(np.max(spread))
        if np.max(spread) > 0
        else (np.zeros(3, dtype=bool))
    )
    return VirtualObject(
        kind="ellipsoid",
        center=np.asarray(fit.center, dtype=float),
        semi_axes=semi,
        axes=axes,
        radius=float(radius),
        observable=observable,
        fit=fit,
        support=support,
    )


def _support(previous: VirtualObject | None) -> tuple[int, ...] | None:
    return previous.support if previous is not None and previous.support else None


def fit_virtual_object(
    kind: str, points: np.ndarray, previous: VirtualObject | None = None
) -> VirtualObject:
    """Fit a virtual object of ``kind`` (``"sphere"`` or ``"ellipsoid"``) to ``points``."""
    if kind == "sphere":
        return fit_sphere(points, previous)
    if kind == "ellipsoid":
        return fit_ellipsoid(points, previous)
    raise MappingError(f"unknown virtual object {kind!r}; choose one of {', '.join(METHODS)}")


def _rigid_block(rel: np.ndarray, n_params: int) -> np.ndarray:
    """(n, 3, n_params) with the ``[I, -skew(p - o)]`` columns filled, strain columns zero."""
    n = rel.shape[0]
    A = np.zeros((n, 3, n_params))
    A[:, 0, 0] = A[:, 1, 1] = A[:, 2, 2] = 1.0
    x, y, z = rel[:, 0], rel[:, 1], rel[:, 2]
    # -skew(r) = [[0, z, -y], [-z, 0, x], [y, -x, 0]]
    A[:, 0, 4], A[:, 0, 5] = z, -y
    A[:, 1, 3], A[:, 1, 5] = -z, x
    A[:, 2, 3], A[:, 2, 4] = y, -x
    return A


def sphere_matrix(points: np.ndarray, center: np.ndarray) -> np.ndarray:
    """A of the virtual sphere: rows ``[I, -skew(p_i - o), (p_i - o)]``, shape (3n, 7)."""
    rel = np.asarray(points, dtype=float) - np.asarray(center, dtype=float)
    A = _rigid_block(rel, 7)
    A[:, :, 6] = rel
    return A.reshape(-1, 7)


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
    rel = np.asarray(points, dtype=float) - np.asarray(center, dtype=float)
    axes = np.asarray(axes, dtype=float)
    A = _rigid_block(rel, 9)
    A[:, :, 6:9] = axes[None, :, :] * (rel @ axes)[:, None, :]
    return A.reshape(-1, 9)


def object_matrix(obj: VirtualObject, points: np.ndarray) -> np.ndarray:
    """A of ``obj`` at ``points`` (the points it was fitted to, or moved ones)."""
    if obj.kind == "sphere":
        return sphere_matrix(points, obj.center)
    return ellipsoid_matrix(points, obj.center, obj.axes)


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
    Am = A[:, mask] if not mask.all() else A
    # Unit column scaling: translation columns are unitless, rotation and strain ones lengths;
    # scaling keeps the normal equations' conditioning that of the geometry, not of the units.
    scale = 1.0 / np.sqrt(np.einsum("ij,ij->j", Am, Am))
    As = Am * scale
    c, x, info = _posv(As.T @ As, As.T @ pdot, lower=0, overwrite_a=1, overwrite_b=1)
    if info == 0 and np.all(np.isfinite(x)):
        x = x * scale
    else:
        x = np.linalg.pinv(Am, rcond=PINV_RCOND) @ pdot
    out = np.zeros(A.shape[1])
    out[mask] = x
    return out


def scale_matrix(k_sc: float, kind: str) -> np.ndarray:
    """K_c of eq. (14): translation scaled by ``k_sc``, rotation and strain unscaled."""
    n_strain = 1 if kind == "sphere" else 3
    return np.diag(np.concatenate([np.full(3, float(k_sc)), np.ones(3 + n_strain)]))
