"""The grasp matrix and its right inverse: SynGrasp parity and identities."""

from __future__ import annotations

import numpy as np
from grasp_case import random_grasp, random_spd

from synergy_kin import grasp as gr
from synergy_kin._math import skew

# fixtures on the SynGrasp reference case: ref, case, params, santello, hand_grasp
pytest_plugins = ["grasp_fixtures"]


def test_grasp_matrix_moment_is_cross_product(rng):
    pts = rng.normal(size=(3, 3))
    o = rng.normal(size=3)
    f = rng.normal(size=(3, 3))
    wrench = gr.grasp_matrix(pts, o) @ f.reshape(-1)
    assert np.allclose(wrench[:3], f.sum(axis=0))
    assert np.allclose(wrench[3:], np.cross(pts - o, f).sum(axis=0))
    v = rng.normal(size=3)
    assert np.allclose(skew(v) @ f[0], np.cross(v, f[0]))


def test_grasp_inverse_is_right_inverse(rng, case):
    g_ref = np.asarray(case["G"])
    pts, _ = random_grasp(rng)
    g_rand = gr.grasp_matrix(pts, pts.mean(axis=0))
    for g in (g_ref, g_rand):
        ks = random_spd(rng, g.shape[1], 1e3)
        for gp in (gr.grasp_pinv(g), gr.grasp_pinv(g, ks)):
            assert np.abs(g @ gp - np.eye(6)).max() < 1e-9
        assert np.allclose(gr.grasp_pinv(g), np.linalg.pinv(g))
