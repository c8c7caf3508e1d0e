"""Virtual objects: the sphere and the ellipsoid fitted to a hand's reference points.

A virtual object's motion is described by a parameter velocity ``v = [ȯ, ω, ṡ]``: centre velocity
[m/s], angular velocity [rad/s] and strain rates [1/s]; each reference point moves as
``ṗ_i = A_i v`` (paper, eq. 9-11; the A matrices are in :mod:`synergy_kin.objects.matrix`). Each
fit carries A at the points it was fitted to and the mask of the strains those points can show
(degenerate sets: see :mod:`synergy_kin.objects.matrix`), built in the same compiled call.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from synergy_kin._kernels import layout
from synergy_kin._kernels import objects as kernels
from synergy_kin.errors import MappingError
from synergy_kin.objects._checks import as_points, positive_float
from synergy_kin.objects.ellipsoid import (
    DEGENERATE_RADIUS,
    MAX_ITERATIONS,
    RANK_TOL,
    THICKNESS_FRACTION,
    EllipsoidFit,
    previous_fit_arrays,
)
from synergy_kin.objects.sphere import support_hint

__all__ = [
    "OBJECT_KINDS",
    "VirtualObject",
    "fit_sphere",
    "fit_ellipsoid",
    "fit_virtual_object",
]

#: The kinds of virtual object.
OBJECT_KINDS: tuple[str, ...] = ("ellipsoid", "sphere")

#: MVEE tolerance of the virtual ellipsoid (see :func:`synergy_kin.objects.mvee`).
_MVEE_TOL = 1e-6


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

    @classmethod
    def _fresh(cls, **attrs: object) -> VirtualObject:
        """Build from a kernel's results without the frozen constructor's per-field setattr
        (a virtual object is made twice per step of a control loop)."""
        obj = object.__new__(cls)
        obj.__dict__.update(attrs)
        return obj

    @property
    def n_params(self) -> int:
        """Number of motion parameters: 7 for a sphere, 9 for an ellipsoid."""
        return layout.SPHERE_PARAMS if self.kind == "sphere" else layout.ELLIPSOID_PARAMS

    @cached_property
    def param_mask(self) -> np.ndarray:
        """Mask over all parameters: rigid motion always observable, strains per ``observable``."""
        return np.concatenate([np.ones(layout.STRAIN, dtype=bool), self.observable])


def fit_sphere(points: np.ndarray, previous: VirtualObject | None = None) -> VirtualObject:
    """The minimum enclosing sphere of ``points`` (n x 3 [m]) as a virtual object.

    ``previous`` (the sphere of the previous step along a motion) warm starts the exact solve.
    """
    return _fit_sphere(as_points(points), previous)


def _fit_sphere(pts: np.ndarray, previous: VirtualObject | None) -> VirtualObject:
    center, radius, support, A = kernels.fit_sphere_object(
        pts, _hint(previous, pts.shape[0]), layout.IDENTITY_AXES
    )
    return VirtualObject._fresh(
        kind="sphere",
        center=center,
        semi_axes=np.full(3, radius),
        axes=np.eye(3),
        radius=float(radius),
        observable=np.array([radius > 0.0]),
        fit=None,
        support=tuple(support.tolist()),
        matrix=A,
    )


def fit_ellipsoid(
    points: np.ndarray, previous: VirtualObject | None = None, tol: float = _MVEE_TOL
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
    return _fit_ellipsoid(as_points(points), previous, positive_float(tol, "tol"))


def _fit_ellipsoid(pts: np.ndarray, previous: VirtualObject | None, tol: float) -> VirtualObject:
    n = pts.shape[0]
    buf = np.empty(layout.fit_buffer_size(n))
    prev_fit = previous.fit if previous is not None else None
    rank, iterations, gap, converged, radius, support, A, observable = (
        kernels.fit_ellipsoid_object(
            pts, tol, RANK_TOL, THICKNESS_FRACTION, DEGENERATE_RADIUS, MAX_ITERATIONS,
            *previous_fit_arrays(prev_fit), _hint(previous, n), buf,
        )
    )  # fmt: skip
    fit = EllipsoidFit._fresh(buf, rank, iterations, gap, converged)
    return VirtualObject._fresh(
        kind="ellipsoid",
        center=fit.center,
        semi_axes=fit.semi_axes,
        axes=fit.axes,
        radius=float(radius),
        observable=observable,
        fit=fit,
        support=tuple(support.tolist()),
        matrix=A,
    )


def _hint(previous: VirtualObject | None, n: int) -> np.ndarray:
    """The sphere's warm start: the previous object's support, if it fits n points."""
    return support_hint(previous.support if previous is not None else None, n)


def fit_virtual_object(
    kind: str, points: np.ndarray, previous: VirtualObject | None = None, check: bool = True
) -> VirtualObject:
    """Fit a virtual object of ``kind`` (``"sphere"`` or ``"ellipsoid"``) to ``points``.

    ``check=False`` skips the validation of ``points``, for a control loop that holds a finite
    C-contiguous float (n, 3) array (a hand's kinematics returns one).
    """
    pts = as_points(points) if check else points
    if kind == "sphere":
        return _fit_sphere(pts, previous)
    if kind == "ellipsoid":
        return _fit_ellipsoid(pts, previous, _MVEE_TOL)
    raise MappingError(
        f"unknown virtual object {kind!r}; choose one of {', '.join(OBJECT_KINDS)}"
    )

