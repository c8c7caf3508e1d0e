"""Internal forces range(P) and rigid-body motions null(P): SynGrasp parity and identities."""

from __future__ import annotations

import numpy as np
import pytest
from grasp_case import (
    SUBSETS,
    analyse,
    range_basis_wrench_bound,
    ref_matrix,
    result,
    subset_columns,
)

from synergy_kin import grasp as gr

# fixtures on the SynGrasp reference case: ref, case, params, santello, hand_grasp
pytest_plugins = ["grasp_fixtures"]


@pytest.mark.parametrize("i", SUBSETS)
def test_internal_force_space_matches_syngrasp(case, hand_grasp, santello, i):
    res = result(case, i)
    a = analyse(hand_grasp, santello, subset_columns(res))
    e_ref = ref_matrix(res, "E")
    assert a.E.shape == e_ref.shape  # rank 6 for 7 synergies: range(P) lies in null(G)
    assert np.abs(a.E @ a.E.T - e_ref @ e_ref.T).max() < 1e-9
    cosines = np.linalg.svd(a.E.T @ e_ref, compute_uv=False)  # principal angles ~ 0
    assert np.allclose(cosines, 1.0, atol=1e-9)


@pytest.mark.parametrize("i", SUBSETS)
def test_internal_forces_exert_no_wrench(hand_grasp, santello, case, i):
    a = analyse(hand_grasp, santello, subset_columns(result(case, i)))
    # E is computed from P, so it exerts no wrench only to ||G P|| / sigma_r(P) plus the SVD's and
    # the products' rounding (~1e-12 here, decades below the ~1 of a basis outside null(G))
    assert np.abs(a.G @ a.E).max() <= range_basis_wrench_bound(a.G, a.maps.P, a.E)
    assert np.abs(a.E.T @ a.E - np.eye(a.E.shape[1])).max() < 1e-12
    assert np.abs(a.G @ a.maps.P).max() < 1e-12 * np.abs(a.maps.P).max() * 1e3


def test_rigid_body_motions(hand_grasp, santello, case):
    for i in SUBSETS:
        a = analyse(hand_grasp, santello, subset_columns(result(case, i)))
        rb = a.rigid_body
        nz = len(a.synergies)
        assert rb.dz.shape == (nz, nz - a.E.shape[1])  # 7 synergies: one force-free direction
        if rb.dz.shape[1] == 0:
            continue
        assert np.abs(rb.dz.T @ rb.dz - np.eye(rb.dz.shape[1])).max() < 1e-12
        assert np.abs(a.maps.P @ rb.dz).max() < 1e-12
        assert np.abs(rb.object_motion).max() > 1e-6  # the object does move
        # hand and object move together: no contact deformation
        contact = a.J @ rb.joint_motion
        assert np.abs(contact - a.G.T @ rb.object_motion).max() < 1e-9 * np.abs(contact).max()
        assert np.allclose(rb.synergy_motion, a.maps.Y @ rb.dz)


def test_internal_force_basis_rank_tolerance(rng):
    u = np.linalg.qr(rng.standard_normal((12, 3)))[0]
    p = np.column_stack([u[:, 0], 0.1 * u[:, 1], 1e-14 * u[:, 2], 2 * u[:, 0]])
    assert gr.internal_force_basis(p).shape == (12, 2)
    assert gr.internal_force_basis(p, rtol=1e-15).shape == (12, 3)
    assert gr.internal_force_basis(p, max_rank=1).shape == (12, 1)
    assert gr.internal_force_basis(np.zeros((12, 2))).shape == (12, 0)
