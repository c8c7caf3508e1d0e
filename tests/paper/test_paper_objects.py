"""The grasped sphere and cube: their surface targets' derivatives."""

from __future__ import annotations

import numpy as np

from synergy_kin.paper import GraspObject


def test_object_target_derivatives_match_finite_differences():
    rng = np.random.default_rng(5)
    axes = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    axes[:, 2] *= np.sign(np.linalg.det(axes))
    cube = GraspObject("cube", [0.01, -0.02, 0.03], 0.05, axes, face_margin=0.1)
    sphere = GraspObject("sphere", [0.01, -0.02, 0.03], 0.03, np.eye(3))
    pts = cube.center + 0.02 * rng.normal(size=(4, 3))
    faces = [0, 1, 2, 5]
    h = 1e-7
    for obj, fc in ((cube, faces), (sphere, None)):
        tgt, d_pt, d_c, d_w = obj.targets(pts, fc)
        for k in range(3):
            e = np.zeros(3)
            e[k] = h
            assert np.allclose((obj.targets(pts + e, fc)[0] - tgt) / h, d_pt[:, :, k], atol=1e-4)
            moved = obj.moved(e)
            assert np.allclose((moved.targets(pts, fc)[0] - tgt) / h, d_c[:, :, k], atol=1e-4)
            turned = obj.moved(np.zeros(3), e)
            assert np.allclose((turned.targets(pts, fc)[0] - tgt) / h, d_w[:, :, k], atol=1e-4)
