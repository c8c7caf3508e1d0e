"""The whole analysis: SynGrasp's optimal cost and force-closure verdicts, and typed errors."""

from __future__ import annotations

import numpy as np
import pytest
from grasp_case import SUBSETS, analyse, random_grasp, result, subset_columns

from synergy_kin import grasp as gr
from synergy_kin.errors import GeometryError, MappingError, SynergyError

# fixtures on the SynGrasp reference case: ref, case, params, santello, hand_grasp
pytest_plugins = ["grasp_fixtures"]


@pytest.mark.parametrize("i", SUBSETS)
def test_optimal_cost_and_force_closure_match_syngrasp(case, hand_grasp, santello, params, i):
    res = result(case, i)
    a = analyse(hand_grasp, santello, subset_columns(res), **params)
    opt = a.optimum
    assert opt.converged
    assert opt.cost == pytest.approx(res["cost"], rel=1e-6)
    assert opt.force_closure is bool(res["force_closure"]) is a.force_closure
    assert opt.force_closure == bool(np.all(opt.sigma < -params["k"]))
    # The optimum is unique (strictly convex cost): the forces agree with SynGrasp's too.
    lam_ref = np.asarray(res["lambda"])
    assert np.abs(opt.forces - lam_ref).max() < 1e-4 * np.abs(lam_ref).max()
    assert np.abs(a.G @ opt.forces).max() < 1e-9  # no external load: internal forces only


# --------------------------------------------------------------------------------- errors
def test_errors_are_one_line_and_typed(rng):
    pts, jac = random_grasp(rng)
    c = gr.hard_finger_contacts(pts)
    g = gr.grasp_matrix(c.points, c.center)
    s = rng.standard_normal((9, 2))
    collinear = np.outer(np.linspace(0, 1, 4), [1.0, 2.0, 3.0])
    cases = [
        (
            MappingError,
            lambda: gr.quasistatic_maps(gr.grasp_matrix(collinear, np.zeros(3)), jac, s),
        ),
        (MappingError, lambda: gr.quasistatic_maps(g, jac[:-1], s)),
        (SynergyError, lambda: gr.quasistatic_maps(g, jac, s[:-1])),
        (MappingError, lambda: gr.quasistatic_maps(g, jac, s, Ks=-1.0)),
        (MappingError, lambda: gr.quasistatic_maps(g, jac, s, Kq=np.ones((9, 9)))),
        (MappingError, lambda: gr.quasistatic_maps(g, jac, s, Kz=np.ones(3))),
        (GeometryError, lambda: gr.hard_finger_contacts(pts, center=pts[0])),
        (GeometryError, lambda: gr.hard_finger_contacts(pts[:, :2])),
        (GeometryError, lambda: gr.grasp_matrix(pts, [0.0, np.nan, 0.0])),
        (MappingError, lambda: gr.contact_jacobian(jac[:-1])),
        (MappingError, lambda: gr.contact_jacobian(jac, [0, 7])),
        (MappingError, lambda: gr.force_closure_cost([1.0], np.ones((12, 2)), c.normals)),
        (MappingError, lambda: gr.optimise_internal_forces(np.ones((12, 1)), c.normals, fmax=0.5)),
        (MappingError, lambda: gr.contact_forces([1.0], np.ones((12, 1)), w=np.ones(6))),
        (SynergyError, lambda: gr.analyse_grasp(jac, pts, None, None, s, [0, 2])),
    ]
    for exc, call in cases:
        with pytest.raises(exc) as info:
            call()
        msg = str(info.value)
        assert "\n" not in msg and len(msg) > 20, msg
