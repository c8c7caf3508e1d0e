"""Virtual objects: the enclosing sphere and ellipsoid of a hand's reference points, their A
matrices (eq. 11) and the object rates ``A^# ṗ``."""

from synergy_kin.objects.ellipsoid import (
    DEGENERATE_RADIUS,
    MAX_ITERATIONS,
    RANK_TOL,
    THICKNESS_FRACTION,
    EllipsoidFit,
    affine_hull,
    ellipsoid_contains,
    mvee,
)
from synergy_kin.objects.matrix import (
    MIN_AXIS_RATIO,
    ellipsoid_matrix,
    object_matrix,
    object_pinv,
    object_rates,
    scale_matrix,
    sphere_matrix,
)
from synergy_kin.objects.sphere import min_enclosing_sphere, min_enclosing_sphere_warm
from synergy_kin.objects.virtual_object import (
    OBJECT_KINDS,
    ObjectShape,
    VirtualObject,
    fit_ellipsoid,
    fit_shape,
    fit_sphere,
    fit_virtual_object,
)

__all__ = [
    "RANK_TOL",
    "THICKNESS_FRACTION",
    "DEGENERATE_RADIUS",
    "MAX_ITERATIONS",
    "MIN_AXIS_RATIO",
    "OBJECT_KINDS",
    "EllipsoidFit",
    "VirtualObject",
    "affine_hull",
    "ellipsoid_contains",
    "mvee",
    "min_enclosing_sphere",
    "min_enclosing_sphere_warm",
    "fit_sphere",
    "fit_ellipsoid",
    "fit_virtual_object",
    "ObjectShape",
    "fit_shape",
    "sphere_matrix",
    "ellipsoid_matrix",
    "object_matrix",
    "object_pinv",
    "object_rates",
    "scale_matrix",
]
