"""Helpers shared by the tests of synergy_kin.objects: seeded generators, rotations, hand-like point
sets, the checks every ellipsoid fit must pass, malformed point inputs.

Imported by name (``from objects_cases import ...``). Not a conftest.py: a second one would shadow
the root conftest that tests import with ``from conftest import ...``. tests/conftest.py registers
this module for pytest's assertion rewriting, so that :func:`assert_valid_fit` reports its failures
like an assert written in the test.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from synergy_kin.objects import EllipsoidFit, ellipsoid_contains

HYPOTHESIS = settings(max_examples=60, deadline=None, derandomize=True)


def rng(seed: int) -> np.random.Generator:
    return np.random.default_rng(seed)


def random_rotation(gen: np.random.Generator) -> np.ndarray:
    q, r = np.linalg.qr(gen.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q


def rot_z(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rot_x(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


# Point sets shaped like a hand's fingertips: a few points, 0.02-0.2 m apart, away from the origin.
point_sets = st.integers(min_value=1, max_value=9).flatmap(
    lambda n: arrays(
        np.float64,
        (n, 3),
        elements=st.floats(-0.1, 0.1, allow_nan=False, allow_infinity=False, width=64),
    )
)


def assert_valid_fit(fit: EllipsoidFit, points: np.ndarray) -> None:
    assert np.all(np.isfinite(fit.center)) and np.all(np.isfinite(fit.axes))
    assert np.all(np.isfinite(fit.semi_axes)) and np.all(fit.semi_axes > 0)
    np.testing.assert_allclose(fit.axes.T @ fit.axes, np.eye(3), atol=1e-12)
    assert np.linalg.det(fit.axes) == pytest.approx(1.0, abs=1e-12)
    # exactly: the fit is enlarged until its own containment test passes to the last bit
    assert np.all(ellipsoid_contains(fit, points) <= 1.0)
    assert fit.weights.shape == (len(points),)
    assert np.all(fit.weights >= 0) and fit.weights.sum() == pytest.approx(1.0)


BAD_POINTS = [
    np.zeros((0, 3)),
    np.zeros(3),
    np.zeros((4, 2)),
    np.zeros((2, 3, 1)),
    [[0.0, 0.0, math.nan]],
    [[0.0, math.inf, 0.0], [0.0, 0.0, 0.0]],
    [["a", "b", "c"]],
    [[0.0, 0.0], [0.0, 0.0, 0.0]],
]
