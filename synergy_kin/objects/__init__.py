"""Virtual objects: the enclosing sphere and ellipsoid of a hand's reference points, their A
matrices (eq. 11) and the object rates ``A^# ṗ``."""

from typing import TYPE_CHECKING

from synergy_kin._lazy import lazy_attributes

if TYPE_CHECKING:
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
    from synergy_kin.objects.sphere import (
        min_enclosing_sphere,
        min_enclosing_sphere_warm,
    )
    from synergy_kin.objects.virtual_object import (
        VIRTUAL_OBJECT_KINDS,
        VirtualObject,
        VirtualShape,
        fit_ellipsoid,
        fit_shape,
        fit_sphere,
        fit_virtual_object,
    )

__getattr__, __dir__ = lazy_attributes(
    __name__,
    {
        "DEGENERATE_RADIUS": "synergy_kin.objects.ellipsoid",
        "MAX_ITERATIONS": "synergy_kin.objects.ellipsoid",
        "RANK_TOL": "synergy_kin.objects.ellipsoid",
        "THICKNESS_FRACTION": "synergy_kin.objects.ellipsoid",
        "EllipsoidFit": "synergy_kin.objects.ellipsoid",
        "affine_hull": "synergy_kin.objects.ellipsoid",
        "ellipsoid_contains": "synergy_kin.objects.ellipsoid",
        "mvee": "synergy_kin.objects.ellipsoid",
        "MIN_AXIS_RATIO": "synergy_kin.objects.matrix",
        "ellipsoid_matrix": "synergy_kin.objects.matrix",
        "object_matrix": "synergy_kin.objects.matrix",
        "object_pinv": "synergy_kin.objects.matrix",
        "object_rates": "synergy_kin.objects.matrix",
        "scale_matrix": "synergy_kin.objects.matrix",
        "sphere_matrix": "synergy_kin.objects.matrix",
        "min_enclosing_sphere": "synergy_kin.objects.sphere",
        "min_enclosing_sphere_warm": "synergy_kin.objects.sphere",
        "VIRTUAL_OBJECT_KINDS": "synergy_kin.objects.virtual_object",
        "VirtualShape": "synergy_kin.objects.virtual_object",
        "VirtualObject": "synergy_kin.objects.virtual_object",
        "fit_ellipsoid": "synergy_kin.objects.virtual_object",
        "fit_shape": "synergy_kin.objects.virtual_object",
        "fit_sphere": "synergy_kin.objects.virtual_object",
        "fit_virtual_object": "synergy_kin.objects.virtual_object",
    },
)

__all__ = [
    "RANK_TOL",
    "THICKNESS_FRACTION",
    "DEGENERATE_RADIUS",
    "MAX_ITERATIONS",
    "MIN_AXIS_RATIO",
    "VIRTUAL_OBJECT_KINDS",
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
    "VirtualShape",
    "fit_shape",
    "sphere_matrix",
    "ellipsoid_matrix",
    "object_matrix",
    "object_pinv",
    "object_rates",
    "scale_matrix",
]
