"""Contact forces, constraints and the SGVcost cost: SynGrasp parity, penalty and convexity."""

from __future__ import annotations

import numpy as np
import pytest
from grasp_case import SUBSETS, ref_matrix, ref_normals, result

from synergy_kin import grasp as gr

# fixtures on the SynGrasp reference case: ref, case, params, santello, hand_grasp
pytest_plugins = ["grasp_fixtures"]


@pytest.mark.parametrize("i", SUBSETS)
def test_cost_at_syngrasp_points_matches(case, params, i):
    res = result(case, i)
    e_ref = ref_matrix(res, "E")
    nrm = ref_normals(case)
    y = np.atleast_1d(res["yopt"])
    assert gr.force_closure_cost(y, e_ref, nrm, **params) == pytest.approx(res["cost"], rel=1e-9)
    lam = gr.contact_forces(y, e_ref)
    assert np.abs(lam - np.asarray(res["lambda"])).max() < 1e-9
    sigma = gr.contact_constraints(
        lam, nrm, mu=params["mu"], fmin=params["fmin"], fmax=params["fmax"]
    )
    assert np.abs(sigma - np.asarray(res["sigma"])).max() < 1e-9
    probes = np.asarray(res["y_probe"], dtype=float).reshape(e_ref.shape[1], -1).T
    for y_p, cost_p in zip(probes, res["cost_at_probe"], strict=True):
        assert gr.force_closure_cost(y_p, e_ref, nrm, **params) == pytest.approx(cost_p, rel=1e-9)


def test_penalty_is_sgvcost_function():
    k = 0.01
    a, b, c = 3 / (2 * k**4), 4 / k**3, 3 / k**2
    s = np.array([-5.0, -0.5, -0.010001, -0.01, 0.0, 0.3, 2.0])
    expected = [1 / (2 * x**2) if x < -k else a * x**2 + b * x + c for x in s]
    assert np.allclose(gr.penalty(s, k), expected, rtol=1e-14)
    # C2 at the margin: value, slope and curvature of both branches agree at s = -k
    h = 1e-7
    lo, mid, hi = gr.penalty(np.array([-k - h, -k, -k + h]), k)
    assert mid == pytest.approx(1 / (2 * k**2), rel=1e-12)
    assert (hi - lo) / (2 * h) == pytest.approx(1 / k**3, rel=1e-6)
    assert (hi - 2 * mid + lo) / h**2 == pytest.approx(3 / k**4, rel=1e-3)


@pytest.mark.parametrize("i", [0, 2, 3, 4])
def test_cost_is_convex_along_random_lines(case, params, rng, i):
    res = result(case, i)
    e_ref = ref_matrix(res, "E")
    nrm = ref_normals(case)
    y_opt = np.atleast_1d(res["yopt"])

    def f(y):
        return gr.force_closure_cost(y, e_ref, nrm, **params)

    for _ in range(200):
        spread = rng.choice([0.3, 3.0, 30.0])
        y1 = y_opt + spread * rng.standard_normal(y_opt.shape)
        y2 = y_opt + spread * rng.standard_normal(y_opt.shape)
        mid = f(0.5 * (y1 + y2))
        assert mid <= 0.5 * (f(y1) + f(y2)) * (1 + 1e-12)
