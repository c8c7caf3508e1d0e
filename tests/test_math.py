"""The shared numeric helpers: what counts as a rotation."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from synergy_kin._math import ROTATION_TOL, rotation


def test_an_exact_rotation_is_kept_bit_for_bit():
    R = pin.exp3(np.array([0.3, -1.2, 0.7]))
    out = rotation(R)
    assert out is not None and np.array_equal(out, R)


def test_a_rounded_rotation_is_accepted_as_the_nearest_one():
    R = pin.exp3(np.array([0.3, -1.2, 0.7]))
    rounded = np.round(R, 7)  # seven decimals: as a config file or a printout gives it
    out = rotation(rounded)
    assert out is not None
    np.testing.assert_allclose(out @ out.T, np.eye(3), atol=1e-15)
    np.testing.assert_allclose(out, R, atol=1e-7)  # the polar factor is the nearest rotation
    assert rotation(rounded.tolist()) is not None


@pytest.mark.parametrize(
    "matrix",
    [
        np.diag([1.0, 1.0, -1.0]),  # a reflection
        np.eye(3) * (1 + 10 * ROTATION_TOL),  # a scale
        np.eye(3) + np.triu(np.full((3, 3), 1e-3), 1),  # a shear
        np.full((3, 3), np.nan),
        np.eye(4),
        "identity",
    ],
)
def test_what_is_not_a_rotation(matrix):
    assert rotation(matrix) is None
