"""SynergyBasis.from_postures: PCA recovers planted bases, its sign convention, bad postures."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import subspace_angles

from synergy_kin.errors import SynergyError
from synergy_kin.synergies import SynergyBasis


def test_pca_recovers_a_planted_basis_by_variance(rng):
    basis, _ = np.linalg.qr(rng.normal(size=(20, 3)))
    stds = np.array([3.0, 1.5, 0.5])
    z = rng.normal(size=(80, 3))
    z = (z - z.mean(axis=0)) @ np.linalg.inv(np.linalg.cholesky(np.cov(z.T)).T) * stds
    mean = rng.uniform(-0.3, 0.8, size=20)
    q = mean + z @ basis.T  # noiseless: rank 3, sample std exactly `stds` along `basis`
    learnt = SynergyBasis.from_postures(q)
    assert learnt.nz == 3 and learnt.nq == 20  # only the non-zero-variance components
    assert np.max(subspace_angles(learnt.S, basis)) < 1e-8
    for j in range(3):  # ordered by variance: component j is planted direction j
        assert abs(learnt.S[:, j] @ basis[:, j]) == pytest.approx(1.0, abs=1e-10)
    np.testing.assert_allclose(learnt.explained_variance, stds**2, rtol=1e-10)
    np.testing.assert_allclose(learnt.explained_variance_ratio, stds**2 / np.sum(stds**2))
    np.testing.assert_allclose(learnt.mean, mean, atol=1e-12)
    np.testing.assert_allclose(learnt.S.T @ learnt.S, np.eye(3), atol=1e-12)
    # sign convention: synergy 1 sums positive, the others have a positive largest entry
    assert learnt.S[:, 0].sum() > 0
    for j in (1, 2):
        col = learnt.S[:, j]
        assert col[np.argmax(np.abs(col))] > 0
    # the sign does not depend on the data's orientation: mirrored postures give the same basis
    mirrored = SynergyBasis.from_postures(2 * mean - q)
    np.testing.assert_allclose(mirrored.S, learnt.S, atol=1e-10)
    # asking for fewer components keeps the leading ones; the ratio is of the total variance
    two = SynergyBasis.from_postures(q, n_components=2)
    np.testing.assert_allclose(two.S, learnt.S[:, :2], atol=1e-10)
    assert two.explained_variance_ratio.sum() < 1.0


def test_pca_with_noise_keeps_all_components(rng):
    q = rng.normal(size=(40, 6))
    learnt = SynergyBasis.from_postures(q, joint_names=[f"j{i}" for i in range(6)])
    assert learnt.nz == 6 and learnt.joint_names == ("j0", "j1", "j2", "j3", "j4", "j5")
    assert np.all(np.diff(learnt.explained_variance) <= 0)
    assert learnt.explained_variance_ratio.sum() == pytest.approx(1.0)
    np.testing.assert_allclose(learnt.explained_variance, np.linalg.eigvalsh(np.cov(q.T))[::-1])


@pytest.mark.parametrize(
    ("make", "match"),
    [
        (lambda: SynergyBasis.from_postures([[0.0, np.inf], [1.0, 2.0]]), "NaN or inf"),
        (lambda: SynergyBasis.from_postures(np.eye(4)[:3], n_components=3), "fewer postures"),
        (lambda: SynergyBasis.from_postures(np.ones((5, 3))), "all postures are the same"),
        (lambda: SynergyBasis.from_postures(np.ones(5)), "2-D"),
        (lambda: SynergyBasis.from_postures(np.eye(5), n_components=6), "for 5 joints"),
    ],
)
def test_bad_postures(make, match):
    with pytest.raises(SynergyError, match=match) as exc:
        make()
    assert "\n" not in str(exc.value)
