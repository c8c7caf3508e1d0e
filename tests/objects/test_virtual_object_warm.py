"""A virtual object warm started from an object of other points is the cold one."""

from __future__ import annotations

import numpy as np
import pytest

from synergy_kin.objects import fit_virtual_object


@pytest.mark.parametrize("kind", ["ellipsoid", "sphere"])
@pytest.mark.parametrize(("n_before", "n_now"), [(20, 10), (12, 5), (5, 12), (6, 3)])
def test_a_previous_object_of_other_points_is_no_harm(kind, n_before, n_now):
    rng = np.random.default_rng(n_before * 100 + n_now)
    before = fit_virtual_object(kind, 0.05 * rng.normal(size=(n_before, 3)))
    points = 0.05 * rng.normal(size=(n_now, 3))
    warm = fit_virtual_object(kind, points, previous=before)
    cold = fit_virtual_object(kind, points)
    assert warm.radius == cold.radius and warm.support == cold.support
    assert all(i < n_now for i in warm.support)
    np.testing.assert_allclose(warm.center, cold.center, atol=1e-12)
    # the axes follow the previous fit's order (continuity), so compare them as sets
    np.testing.assert_allclose(np.sort(warm.semi_axes), np.sort(cold.semi_axes), rtol=1e-6)
