"""Virtual objects: the sphere and the ellipsoid fitted to a hand's reference points.

A virtual object's motion is described by a parameter velocity ``v = [ȯ, ω, ṡ]``: centre velocity
[m/s], angular velocity [rad/s] and strain rates [1/s]; each reference point moves as
``ṗ_i = A_i v`` (paper, eq. 9-11; the A matrices are in :mod:`synergy_kin.objects.matrix`). Each
fit carries A at the points it was fitted to and the mask of the strains those points can show
(degenerate sets: see :mod:`synergy_kin.objects.matrix`), built in the same compiled call.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from synergy_kin._kernels import layout
from synergy_kin._kernels import mvee as mvee_kernel
from synergy_kin._kernels import objects as kernels
from synergy_kin._kernels import sphere as sphere_kernel
from synergy_kin.errors import MappingError
from synergy_kin.objects._checks import as_points, positive_float
from synergy_kin.objects.ellipsoid import (
    DEGENERATE_RADIUS,
    MAX_ITERATIONS,
    RANK_TOL,
    THICKNESS_FRACTION,
    EllipsoidFit,
    previous_fit_buffer,
)

__all__ = [
    "VIRTUAL_OBJECT_KINDS",
    "VirtualObject",
    "VirtualShape",
    "fit_shape",
    "fit_sphere",
    "fit_ellipsoid",
    "fit_virtual_object",
]

#: The kinds of virtual object.
VIRTUAL_OBJECT_KINDS: tuple[str, ...] = ("ellipsoid", "sphere")

#: MVEE tolerance of the virtual ellipsoid (see :func:`synergy_kin.objects.mvee`).
_MVEE_TOL = 1e-6


class VirtualObject:
    """A virtual sphere or ellipsoid fitted to reference points.

    Made by :func:`fit_sphere`, :func:`fit_ellipsoid` or :func:`fit_virtual_object`, and not
    changed afterwards: its arrays are read-only (views of the fit's buffer,
    :mod:`synergy_kin._kernels.layout`).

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

    __slots__ = ("kind", "radius", "observable", "matrix", "_buf", "_support", "_fit_stats")

    def __init__(
        self,
        kind: str,
        buf: np.ndarray,
        radius: float,
        observable: np.ndarray,
        matrix: np.ndarray,
        support: np.ndarray,
        fit_stats: tuple[int, int, float, bool] | None,
    ) -> None:
        for arr in (buf, observable, matrix, support):
            # read-only also keeps one array type, so one compilation, for every kernel input
            arr.setflags(write=False)
        self.kind, self.radius, self.observable, self.matrix = kind, radius, observable, matrix
        self._buf, self._support, self._fit_stats = buf, support, fit_stats

    @property
    def center(self) -> np.ndarray:
        """Centre [m] (3,)."""
        return self._buf[layout.CENTER : layout.CENTER + 3]

    @property
    def semi_axes(self) -> np.ndarray:
        """Semi-axis lengths [m] (3,)."""
        return self._buf[layout.SEMI_AXES : layout.SEMI_AXES + 3]

    @property
    def axes(self) -> np.ndarray:
        """Unit axes as columns (3, 3)."""
        return self._buf[layout.AXES : layout.AXES + 9].reshape(3, 3)

    @property
    def support(self) -> tuple[int, ...]:
        """Indices of the points on the minimum enclosing sphere."""
        return tuple(self._support.tolist())

    @property
    def fit(self) -> EllipsoidFit | None:
        """The ellipsoid fit (rank, iterations, weights, ...), None for a sphere."""
        if self._fit_stats is None:
            return None
        return EllipsoidFit._fresh(self._buf, *self._fit_stats)

    @property
    def n_params(self) -> int:
        """Number of motion parameters: 7 for a sphere, 9 for an ellipsoid."""
        return layout.SPHERE_PARAMS if self.kind == "sphere" else layout.ELLIPSOID_PARAMS

    @property
    def param_mask(self) -> np.ndarray:
        """Mask over all parameters: rigid motion always observable, strains per ``observable``."""
        return np.concatenate([np.ones(layout.STRAIN, dtype=bool), self.observable])

    def __repr__(self) -> str:
        center = ", ".join(f"{c:.4g}" for c in self.center)
        semi = ", ".join(f"{s:.4g}" for s in self.semi_axes)
        return f"VirtualObject({self.kind}, center=({center}), semi_axes=({semi}))"


def fit_sphere(points: np.ndarray, previous: VirtualObject | None = None) -> VirtualObject:
    """The minimum enclosing sphere of ``points`` (n x 3 [m]) as a virtual object.

    ``previous`` (the sphere of the previous step along a motion) warm starts the exact solve.
    """
    return _fit_sphere(as_points(points), previous)


def _fit_sphere(pts: np.ndarray, previous: VirtualObject | None) -> VirtualObject:
    hint = previous._support if previous is not None else layout.NO_SUPPORT
    center, radius, support, _ = sphere_kernel.enclosing_ball(pts, hint)
    buf = np.empty(layout.WEIGHTS)
    buf[layout.CENTER : layout.CENTER + 3] = center
    buf[layout.SEMI_AXES : layout.SEMI_AXES + 3] = radius
    buf[layout.AXES : layout.AXES + 9] = layout.IDENTITY_AXES.reshape(-1)
    A = kernels.object_matrix(pts, center, layout.IDENTITY_AXES, False)
    observable = np.array([radius > 0.0])
    return VirtualObject("sphere", buf, float(radius), observable, A, support, None)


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


def _mvee_buffer(
    pts: np.ndarray, warm: tuple[np.ndarray, int] | None, tol: float
) -> tuple[np.ndarray, tuple[int, int, float, bool]]:
    """The MVEE fit buffer (:mod:`synergy_kin._kernels.layout`) of ``pts`` and its stats (rank,
    iterations, gap, converged), warm-started from a previous buffer and its rank."""
    buf = np.empty(layout.fit_buffer_size(pts.shape[0]))
    if warm is not None:
        prev, prev_rank, has_prev = warm[0], warm[1], True
    else:
        prev, prev_rank, has_prev = previous_fit_buffer(None)
    rank, iterations, gap, converged, solved = mvee_kernel.fit_direct(
        pts, tol, RANK_TOL, THICKNESS_FRACTION, prev, prev_rank, has_prev, buf
    )
    if not solved:  # no closed form: the iterative MVEE (compiled on first need)
        rank, iterations, gap, converged = mvee_kernel.fit(
            pts, tol, RANK_TOL, THICKNESS_FRACTION, DEGENERATE_RADIUS, MAX_ITERATIONS,
            prev, prev_rank, has_prev, buf,
        )  # fmt: skip
    return buf, (int(rank), int(iterations), float(gap), bool(converged))


def _fit_ellipsoid(pts: np.ndarray, previous: VirtualObject | None, tol: float) -> VirtualObject:
    warm = None
    if previous is not None and previous._fit_stats is not None:
        warm = (previous._buf, previous._fit_stats[0])
    buf, stats = _mvee_buffer(pts, warm, tol)
    A, observable = kernels.ellipsoid_matrix(pts, buf)
    hint = previous._support if previous is not None else layout.NO_SUPPORT
    _, radius, support, _ = sphere_kernel.enclosing_ball(pts, hint)
    return VirtualObject("ellipsoid", buf, float(radius), observable, A, support, stats)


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
        f"unknown virtual object {kind!r}; choose one of {', '.join(VIRTUAL_OBJECT_KINDS)}"
    )


class VirtualShape(NamedTuple):
    """A virtual object's centre [m], unit axes (columns) and semi-axes [m], without its A
    matrix or enclosing sphere (:func:`fit_shape`); ``warm`` starts the next fit."""

    center: np.ndarray
    axes: np.ndarray
    semi_axes: np.ndarray
    warm: Any


def fit_shape(kind: str, points: np.ndarray, warm: Any = None) -> VirtualShape:
    """The shape of the virtual object of ``kind`` of ``points`` (a finite C-contiguous float
    (n, 3) array [m]), warm-started from the last call's ``warm``: the lean fit of a tracking
    loop, which needs neither A nor the enclosing sphere (a sphere's semi-axes are its radius)."""
    if kind == "ellipsoid":
        buf, stats = _mvee_buffer(points, warm, _MVEE_TOL)
        axes = buf[layout.AXES : layout.AXES + 9].reshape(3, 3)
        semi = buf[layout.SEMI_AXES : layout.SEMI_AXES + 3]
        return VirtualShape(buf[layout.CENTER : layout.CENTER + 3], axes, semi, (buf, stats[0]))
    if kind == "sphere":
        hint = layout.NO_SUPPORT if warm is None else warm
        center, radius, support, _ = sphere_kernel.enclosing_ball(points, hint)
        return VirtualShape(center, layout.IDENTITY_AXES, np.full(3, radius), support)
    raise MappingError(
        f"unknown virtual object {kind!r}; choose one of {', '.join(VIRTUAL_OBJECT_KINDS)}"
    )
