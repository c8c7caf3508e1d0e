"""The virtual objects' A matrix and rates (synergy_kin.objects.matrix, virtual_object): the rates
are the pseudo-inverse's, the fits carry their own A, observable strains."""

from __future__ import annotations

import numpy as np

import synergy_kin as sk
from synergy_kin.objects import object_matrix, object_pinv


def test_object_rates_are_the_pseudo_inverse_rates(rng):
    from synergy_kin.objects import fit_ellipsoid, object_rates

    for n in (3, 4, 5):
        pts = 0.05 * rng.normal(size=(n, 3))
        obj = fit_ellipsoid(pts)
        A = object_matrix(obj, pts)
        pdot = rng.normal(scale=0.01, size=3 * n)
        expected = object_pinv(A, obj.param_mask) @ pdot
        np.testing.assert_allclose(object_rates(A, obj.param_mask, pdot), expected, atol=1e-10)
        np.testing.assert_array_equal(obj.matrix, A)  # the fit's own A, at its points
        sphere = sk.objects.fit_sphere(pts)
        np.testing.assert_array_equal(sphere.matrix, object_matrix(sphere, pts))
        # a strain is observable when the points spread along its axis (the norm of its column)
        spread = np.linalg.norm(A[:, 6:], axis=0)
        np.testing.assert_array_equal(obj.observable, spread > 1e-2 * spread.max())
    # two coincident points: the normal equations are singular, the pseudo-inverse takes over
    pts = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.05, 0.0, 0.0]])
    mask = np.ones(9, dtype=bool)
    A = object_matrix(fit_ellipsoid(pts), pts)
    pdot = rng.normal(scale=0.01, size=9)
    rates = object_rates(A, mask, pdot)
    assert np.all(np.isfinite(rates))
    np.testing.assert_allclose(rates, np.linalg.pinv(A, rcond=1e-10) @ pdot, atol=1e-10)
