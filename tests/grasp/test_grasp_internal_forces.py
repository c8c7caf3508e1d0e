"""The optimum over the internal forces: start independence, derivatives, a closed-form grasp."""

from __future__ import annotations

import numpy as np
import pytest
from grasp_case import ref_matrix, ref_normals, result

from synergy_kin import grasp as gr
from synergy_kin.grasp.internal_forces import _cost_derivatives

# fixtures on the SynGrasp reference case: ref, case, params, santello, hand_grasp
pytest_plugins = ["grasp_fixtures"]


@pytest.mark.parametrize("i", [0, 3, 4])
def test_optimum_does_not_depend_on_start(case, params, rng, i):
    res = result(case, i)
    e_ref = ref_matrix(res, "E")
    nrm = ref_normals(case)
    for y0 in [np.zeros(e_ref.shape[1]), 40.0 * rng.standard_normal(e_ref.shape[1])]:
        opt = gr.optimise_internal_forces(e_ref, nrm, y0=y0, **params)
        assert opt.converged
        assert opt.cost == pytest.approx(res["cost"], rel=1e-6)


@pytest.mark.parametrize("i", [1, 4])
def test_cost_derivatives_match_finite_differences(case, params, rng, i):
    res = result(case, i)
    e_ref = ref_matrix(res, "E")
    nrm = ref_normals(case)
    n, h = nrm.shape[0], e_ref.shape[1]
    args = (e_ref.reshape(n, 3, h), np.zeros((n, 3)), nrm, tuple(params.values()))
    for _ in range(5):
        y = np.atleast_1d(res["yopt"]) + 2.0 * rng.standard_normal(h)
        c, g, hs = _cost_derivatives(y, *args, order=2)
        step = 1e-6
        for j in range(h):
            dy = np.zeros(h)
            dy[j] = step
            cp, gp, _ = _cost_derivatives(y + dy, *args, order=1)
            cm, gm, _ = _cost_derivatives(y - dy, *args, order=1)
            assert (cp - cm) / (2 * step) == pytest.approx(g[j], rel=1e-5, abs=1e-9 * abs(c))
            assert np.allclose((gp - gm) / (2 * step), hs[:, j], rtol=1e-5, atol=1e-8 * abs(c))


def test_symmetric_three_finger_grasp_is_force_closure():
    """Three contacts 120 degrees apart on a 3 cm circle, all internal forces controllable."""
    ang = np.deg2rad([90.0, 210.0, 330.0])
    pts = 0.03 * np.column_stack([np.cos(ang), np.sin(ang), np.zeros(3)])
    c = gr.hard_finger_contacts(pts)
    g = gr.grasp_matrix(c.points, c.center)
    e = np.linalg.svd(g)[2][6:].T  # null(G): the 3 internal forces
    opt = gr.optimise_internal_forces(e, c.normals)
    assert opt.force_closure and opt.converged and opt.cost < 1.0
    normal = np.einsum("ij,ij->i", opt.forces.reshape(3, 3), c.normals)
    assert np.allclose(normal, normal[0]) and normal[0] > 1.0  # symmetric squeeze
    # With a load it must also balance the wrench: G lambda = -w.
    w = np.array([0.0, 0.0, -2.0, 0.0, 0.0, 0.0])
    opt_w = gr.optimise_internal_forces(e, c.normals, w=w, G_pinv=gr.grasp_pinv(g))
    assert np.allclose(g @ opt_w.forces, -w)
    # Force bounds 0.015 N apart: every constraint can hold (sigma < 0), but not with margin k.
    tight = gr.optimise_internal_forces(e, c.normals, fmin=1.0, fmax=1.015, k=0.01)
    assert np.all(tight.sigma < 0) and not tight.force_closure
    assert np.allclose(tight.sigma[:, :2], -0.0075, atol=1e-6)
    # A basis with no internal forces leaves nothing to optimise.
    opt_0 = gr.optimise_internal_forces(np.zeros((9, 0)), c.normals)
    assert opt_0.y.shape == (0,) and not opt_0.force_closure
