"""Bad input to the objects (synergy_kin.objects._checks): malformed points and options, and the
shape checks in front of the compiled kernels; each a one-line error."""

from __future__ import annotations

import math

import numpy as np
import pytest
from objects_cases import BAD_POINTS

import synergy_kin as sk
from synergy_kin.errors import GeometryError
from synergy_kin.objects import affine_hull, ellipsoid_contains, min_enclosing_sphere, mvee
from synergy_kin.solvers import DlsSolver, QpSolver


@pytest.mark.parametrize("bad", BAD_POINTS)
@pytest.mark.parametrize(
    "func",
    [
        min_enclosing_sphere,
        mvee,
        affine_hull,
        lambda p: ellipsoid_contains(mvee(np.eye(3)), p),
    ],
)
def test_bad_points_raise_geometry_error(bad, func) -> None:
    with pytest.raises(GeometryError) as info:
        func(bad)
    message = str(info.value)
    assert "\n" not in message and ";" in message
    assert isinstance(info.value, ValueError)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"tol": 0.0},
        {"tol": -1e-6},
        {"tol": math.nan},
        {"tol": "small"},
        {"thickness_fraction": 0.0},
        {"thickness_fraction": 1.5},
        {"previous": "fit"},
    ],
)
def test_bad_options_raise_geometry_error(kwargs) -> None:
    with pytest.raises(GeometryError):
        mvee(np.eye(3), **kwargs)
    with pytest.raises(GeometryError):
        affine_hull(np.eye(3), rank_tol=0.0)


def test_compiled_kernels_get_checked_shapes(rng):
    """The kernels read arrays by index without bounds checks: the public functions in front of
    them must turn mismatched shapes into one-line errors (not a crash)."""
    from synergy_kin.objects import (
        EllipsoidFit,
        ellipsoid_matrix,
        mvee,
        object_rates,
        sphere_matrix,
    )
    from synergy_kin.solvers import JointLimits, smallest_singular_value

    wide = JointLimits([-1.0, -1.0, -1.0], [1.0, 1.0, 1.0], [5.0, 5.0, 5.0])  # lists are fine

    pts = 0.05 * rng.normal(size=(4, 3))
    A = ellipsoid_matrix(pts, pts.mean(axis=0), np.eye(3))
    cases = [
        (sk.MappingError, lambda: object_rates(A, np.ones(7, dtype=bool), np.zeros(12))),
        (sk.MappingError, lambda: object_rates(A, np.ones(9, dtype=bool), np.zeros(9))),
        (sk.GeometryError, lambda: ellipsoid_matrix(pts, np.zeros(2), np.eye(3))),
        (sk.GeometryError, lambda: ellipsoid_matrix(pts, np.zeros(3), np.eye(2))),
        (sk.GeometryError, lambda: sphere_matrix(pts[:, :2], np.zeros(3))),
        (sk.SolverError, lambda: DlsSolver().problem(rng.normal(size=(12, 16)), np.zeros(9))),
        (sk.SolverError, lambda: smallest_singular_value(np.zeros(3))),
        (sk.SolverError, lambda: JointLimits(np.zeros(3), np.ones(3), np.ones(2))),
        (sk.SolverError, lambda: wide.step_bounds(np.zeros(2), 0.01)),
        (sk.SolverError, lambda: QpSolver().problem(np.eye(3), np.zeros(2))),
    ]
    bad_prev = EllipsoidFit(np.zeros(3), np.ones(2), np.eye(2), 3, 0, np.ones(4) / 4, 0.0, True)
    cases.append((sk.GeometryError, lambda: mvee(pts, previous=bad_prev)))
    for error, call in cases:
        with pytest.raises(error) as info:
            call()
        assert "\n" not in str(info.value)
