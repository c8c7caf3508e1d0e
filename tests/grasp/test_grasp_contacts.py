"""Hard-finger contacts and the contact Jacobian: SynGrasp parity."""

from __future__ import annotations

import numpy as np
from conftest import mm
from grasp_case import ref_normals

from synergy_kin import grasp as gr

# fixtures on the SynGrasp reference case: ref, case, params, santello, hand_grasp
pytest_plugins = ["grasp_fixtures"]


def test_contacts_and_grasp_matrix_match_syngrasp(case, hand_grasp):
    pos, _ = hand_grasp
    contacts_mm = np.asarray(case["contacts"]).T
    assert np.abs(pos - mm(contacts_mm)).max() < 1e-12

    c = gr.hard_finger_contacts(pos)  # SGmakeObject defaults
    assert np.abs(c.center - mm(case["object_center"])).max() < 1e-12
    assert np.abs(c.normals - ref_normals(case)).max() < 1e-9

    g_ref = np.asarray(case["G"])
    g_mm = gr.grasp_matrix(contacts_mm, np.asarray(case["object_center"]))
    assert np.abs(g_mm - g_ref).max() < 1e-9  # same sign of the skew block as SynGrasp
    g_si = gr.grasp_matrix(c.points, c.center)
    assert np.array_equal(g_si[:3], g_ref[:3])
    assert np.abs(g_si[3:] - mm(g_ref[3:])).max() < 1e-12  # moment rows scale with length


def test_contact_jacobian_matches_syngrasp(case, hand_grasp):
    _, jac = hand_grasp
    j_ref = mm(case["J"])
    assert jac.shape == j_ref.shape == (12, 20)
    assert np.abs(jac - j_ref).max() < 1e-12
