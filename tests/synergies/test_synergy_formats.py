"""Synergy basis files: round trips of every format, SynGrasp files, atomic saves, bad files."""

from __future__ import annotations

import os
import warnings

import numpy as np
import pytest
import scipy.io
from conftest import SYNGRASP

import synergy_kin as sk
from synergy_kin.errors import OutputError, SynergyError, SynergyWarning
from synergy_kin.synergies import SynergyBasis, default_synergies


@pytest.fixture(scope="module")
def hand() -> sk.Hand:
    return sk.load_hand("paradigmatic")


def sample_basis(rng, hand, names=True) -> SynergyBasis:
    q = hand.lower + (hand.upper - hand.lower) * rng.uniform(0.2, 0.8, size=(30, hand.nq))
    basis = SynergyBasis.from_postures(q, hand.joint_names, 4)
    return basis if names else SynergyBasis(basis.S, basis.mean)


@pytest.mark.parametrize("suffix", [".csv", ".txt", ".npz", ".mat"])
@pytest.mark.parametrize("named", [True, False])
def test_round_trips(tmp_path, rng, hand, suffix, named):
    basis = sample_basis(rng, hand, named)
    path = basis.save(tmp_path / f"basis{suffix}")
    back = SynergyBasis.load(path)
    np.testing.assert_allclose(back.S, basis.S, rtol=0, atol=0)
    np.testing.assert_allclose(back.mean, basis.mean, rtol=0, atol=0)
    assert back.joint_names == basis.joint_names
    for attr in ("explained_variance", "explained_variance_ratio"):
        a, b = getattr(back, attr), getattr(basis, attr)
        assert (a is None) == (b is None)
        if b is not None:
            np.testing.assert_allclose(a, b, rtol=0, atol=0)
    assert back.for_hand(hand).joint_names == hand.joint_names
    assert os.listdir(tmp_path) == [f"basis{suffix}"]  # no temporary file left behind


def test_npy_holds_the_matrix_only(tmp_path, rng, hand):
    basis = sample_basis(rng, hand)
    with pytest.warns(SynergyWarning, match="matrix only"):
        basis.save(tmp_path / "S.npy")
    back = SynergyBasis.load(tmp_path / "S.npy", hand=hand)
    np.testing.assert_array_equal(back.S, basis.S)
    assert back.mean is None and back.joint_names == hand.joint_names


def test_npz_bytes_are_reproducible(tmp_path, rng, hand):
    basis = sample_basis(rng, hand)
    a = basis.save(tmp_path / "a.npz").read_bytes()
    b = basis.save(tmp_path / "b.npz", extra={"postures": np.zeros((2, 20))}).read_bytes()
    assert a == basis.save(tmp_path / "c.npz").read_bytes()
    assert a != b
    with np.load(tmp_path / "b.npz") as npz:
        assert npz["postures"].shape == (2, 20)


def test_save_is_atomic(tmp_path, rng, hand, monkeypatch):
    basis = sample_basis(rng, hand)
    target = tmp_path / "basis.npz"
    basis.save(target)  # an earlier save, which a later one may replace
    old = target.read_bytes()

    def fail(*args):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "replace", fail)
    with pytest.raises(OutputError, match="cannot write") as exc:
        basis.save(target)
    assert "\n" not in str(exc.value)
    assert target.read_bytes() == old and os.listdir(tmp_path) == ["basis.npz"]


def test_mat_with_syngrasp_wrist_row(tmp_path, rng, hand):
    basis = sample_basis(rng, hand, names=False)
    path = tmp_path / "syngrasp.mat"
    scipy.io.savemat(
        path, {"S": np.vstack([np.zeros((1, basis.nz)), basis.S]), "qm": np.r_[0.0, basis.mean]}
    )
    with pytest.warns(SynergyWarning, match="virtual wrist"):
        fitted = SynergyBasis.load(path, hand=hand)
    np.testing.assert_array_equal(fitted.S, basis.S)
    np.testing.assert_array_equal(fitted.mean, basis.mean)
    assert fitted.joint_names == hand.joint_names
    # qm with the wrist, S without it (as some SynGrasp scripts save them)
    scipy.io.savemat(path, {"S": basis.S, "qm": np.r_[0.0, basis.mean][:, None]})
    with pytest.warns(SynergyWarning, match="first entry of the mean"):
        fitted = SynergyBasis.load(path, hand=hand)
    np.testing.assert_array_equal(fitted.mean, basis.mean)
    # a SynGrasp hand struct with fields S and qm
    scipy.io.savemat(path, {"hand": {"S": basis.S, "qm": basis.mean, "n": 5}})
    np.testing.assert_array_equal(SynergyBasis.load(path).S, basis.S)


def test_santello_csvs_load_for_the_paradigmatic_hand(hand):
    path = SYNGRASP / "santello_synergies.csv"
    if not path.is_file():
        pytest.skip(f"SynGrasp reference data not found at {path}")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        basis = SynergyBasis.load(path, hand=hand, mean=SYNGRASP / "santello_mean_posture.csv")
    assert basis.S.shape == (20, 15) and basis.joint_names == hand.joint_names
    assert not basis.S[hand.joint_names.index("middle_j1")].any()  # not measured in the glove
    assert np.all(basis.mean >= hand.lower) and np.all(basis.mean <= hand.upper)
    assert basis.explained_variance is None
    raw = np.loadtxt(path, delimiter=",", comments="#")
    np.testing.assert_array_equal(basis.S, raw)
    assert basis.first(3).S.shape == (20, 3)


def test_csv_forms(tmp_path):
    (tmp_path / "plain.csv").write_text("# S\n1,2\n3,4\n\n5,6\n")
    (tmp_path / "mean.csv").write_text("# qm\n0.1\n0.2\n0.3\n")
    plain = SynergyBasis.load(tmp_path / "plain.csv", mean=tmp_path / "mean.csv")
    np.testing.assert_array_equal(plain.S, [[1, 2], [3, 4], [5, 6]])
    np.testing.assert_array_equal(plain.mean, [0.1, 0.2, 0.3])
    assert plain.joint_names is None
    (tmp_path / "named.csv").write_text("joint,a,mean,b\nx,1,0.5,2\ny,3,0.6,4\n")
    named = SynergyBasis.load(tmp_path / "named.csv")
    assert named.joint_names == ("x", "y")
    np.testing.assert_array_equal(named.S, [[1, 2], [3, 4]])
    np.testing.assert_array_equal(named.mean, [0.5, 0.6])
    (tmp_path / "header.csv").write_text("s1,mean\n1,0\n2,0\n")
    header = SynergyBasis.load(tmp_path / "header.csv")
    assert header.S.shape == (2, 1) and header.joint_names is None


def test_bad_files(tmp_path, hand):
    cases = []
    scipy.io.savemat(tmp_path / "noS.mat", {"synergies": np.eye(3)})
    cases.append((tmp_path / "noS.mat", "no variable 'S'"))
    (tmp_path / "broken.mat").write_bytes(b"MATLAB, or not")
    cases.append((tmp_path / "broken.mat", "cannot read broken.mat"))
    (tmp_path / "broken.npz").write_bytes(b"PK\x03\x04 not a zip")
    cases.append((tmp_path / "broken.npz", "cannot read broken.npz"))
    np.savez(tmp_path / "noS.npz", T=np.eye(2))
    cases.append((tmp_path / "noS.npz", "no array 'S'"))
    (tmp_path / "binary.csv").write_bytes(b"\xff\xfe\x00\x81")
    cases.append((tmp_path / "binary.csv", "cannot read binary.csv"))
    (tmp_path / "ragged.csv").write_text("1,2\n3\n")
    cases.append((tmp_path / "ragged.csv", "line 2 has 1 value, the first row 2"))
    (tmp_path / "word.csv").write_text("1,2\n3,x\n")
    cases.append((tmp_path / "word.csv", "line 2: 'x' is not a number"))
    (tmp_path / "empty.csv").write_text("# nothing\n")
    cases.append((tmp_path / "empty.csv", "holds no numbers"))
    (tmp_path / "basis.json").write_text("{}")
    cases.append((tmp_path / "basis.json", "suffix"))
    cases.append((tmp_path / "missing.csv", "not found"))
    for path, match in cases:
        with pytest.raises(SynergyError, match=match) as exc:
            SynergyBasis.load(path)
        assert "\n" not in str(exc.value), path
    (tmp_path / "s.csv").write_text("1,2\n3,4\n")
    with pytest.raises(SynergyError, match="mean posture .* shape"):
        SynergyBasis.load(tmp_path / "s.csv", mean=[1.0, 2.0, 3.0, 4.0])
    with pytest.raises(SynergyError, match="2 rows but hand paradigmatic has 20"):
        SynergyBasis.load(tmp_path / "s.csv", hand=hand)
    with pytest.raises(SynergyError, match="does not exist"):
        default_synergies().save(tmp_path / "no" / "dir.npz")
