"""Quasistatic maps: SynGrasp's P, and the grasp's equilibria for general stiffness."""

from __future__ import annotations

import numpy as np
import pytest
from grasp_case import (
    KQ_SI,
    KS_SI,
    KZ_SI,
    SUBSETS,
    gamma,
    random_grasp,
    random_spd,
    ref_matrix,
    rel_err,
    result,
    subset_columns,
)

from synergy_kin import grasp as gr

# fixtures on the SynGrasp reference case: ref, case, params, santello, hand_grasp
pytest_plugins = ["grasp_fixtures"]


@pytest.mark.parametrize("i", SUBSETS)
def test_contact_force_map_matches_syngrasp(case, hand_grasp, santello, i):
    res = result(case, i)
    cols = subset_columns(res)
    p_ref = ref_matrix(res, "P")
    pos, jac = hand_grasp
    c = gr.hard_finger_contacts(pos)
    g = gr.grasp_matrix(c.points, c.center)
    maps = gr.quasistatic_maps(g, jac, santello[:, cols], KS_SI, KQ_SI, KZ_SI)
    assert rel_err(maps.P, p_ref) < 1e-9

    # The same maps fed with SynGrasp's own mm-valued G and J and unit stiffnesses.
    maps_mm = gr.quasistatic_maps(np.asarray(case["G"]), np.asarray(case["J"]), santello[:, cols])
    assert rel_err(maps_mm.P, p_ref) < 1e-9
    # Unit stiffnesses in metres are a different (much stiffer-jointed) hand: P differs.
    assert rel_err(gr.quasistatic_maps(g, jac, santello[:, cols]).P, p_ref) > 1e-2

    sv = np.linalg.svd(maps.P, compute_uv=False)
    rank = ref_matrix(res, "E").shape[1]
    assert np.allclose(sv[:rank], np.atleast_1d(res["svd_P"])[:rank], rtol=1e-9, atol=0)


def test_quasistatic_equilibria_with_general_stiffness(rng):
    """The maps satisfy the grasp's equilibria for any SPD Ks, Kq, Kz (catches misplaced Ks)."""
    pts, jac = random_grasp(rng, n=4, nq=9)
    c = gr.hard_finger_contacts(pts)
    g = gr.grasp_matrix(c.points, c.center)
    s = rng.standard_normal((9, 3))
    ks, kq, kz = random_spd(rng, 12, 1e3), random_spd(rng, 9, 1e-2), random_spd(rng, 3, 1e-2)
    m = gr.quasistatic_maps(g, jac, s, ks, kq, kz)
    # contact forces from contact deformation: dlambda = Ks (J dq - G^T du). The right side cancels
    # terms of |Ks| (|J| |Q| + |G^T| |V|) ~ 500 down to |P| ~ 0.1, so both sides agree to the
    # rounding of those products (inner dimensions 9, 6 and 12: gamma_27), not to a fraction of |P|;
    # a misplaced or missing Ks is off by |P| itself
    terms = np.abs(ks) @ (np.abs(jac) @ np.abs(m.Q) + np.abs(g.T) @ np.abs(m.V))
    assert np.all(np.abs(m.P - ks @ (jac @ m.Q - g.T @ m.V)) <= gamma(27) * terms)
    assert np.allclose(g @ m.P, 0, atol=1e-12 * np.abs(m.P).max() * 10)  # object in equilibrium
    assert np.allclose(m.T, jac.T @ m.P)  # torques balance the contact forces
    assert np.allclose(m.T, kq @ (s @ m.Y - m.Q))  # joint compliance: tau = Kq (S z - q)
    assert np.allclose(s.T @ m.T, kz @ (np.eye(3) - m.Y))  # synergy compliance
    assert np.allclose(m.Q, m.X @ s @ m.Y) and np.allclose(m.V, m.Vq @ m.X @ s @ m.Y)
    with pytest.raises(ValueError, match="read-only"):
        m.P[0, 0] = 1.0


def test_geometric_terms_enter_like_syngrasp(rng):
    pts, jac = random_grasp(rng)
    c = gr.hard_finger_contacts(pts)
    g = gr.grasp_matrix(c.points, c.center)
    s = rng.standard_normal((9, 2))
    kjq, kju, ksz = 1e-3 * random_spd(rng, 9, 1.0), 1e-3 * rng.normal(size=(9, 6)), 1e-3 * np.eye(2)
    m0 = gr.quasistatic_maps(g, jac, s, 1e3, 1e-2, 1e-2)
    m = gr.quasistatic_maps(g, jac, s, 1e3, 1e-2, 1e-2, Kjq=kjq, Kju=kju, Ksz=ksz)
    assert np.allclose(m.Uq, m0.Uq + kjq + kju @ m0.Vq)
    assert np.allclose(m.Z, s.T @ m.Uq @ m.X @ s + ksz)
