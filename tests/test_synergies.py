"""Synergy bases: PCA, the file formats, fitting to a hand, selections, errors and the CLI."""

from __future__ import annotations

import os
import warnings

import numpy as np
import pytest
import scipy.io
from conftest import SYNGRASP
from scipy.linalg import subspace_angles

import synergy_kin as sk
from synergy_kin import cli
from synergy_kin.errors import OutputError, SynergyError
from synergy_kin.synergies import (
    DEFAULT_SYNERGIES_PATH,
    SynergyBasis,
    SynergyWarning,
    default_synergies,
    learn_synergies,
    read_postures,
)


@pytest.fixture(scope="module")
def hand() -> sk.Hand:
    return sk.load_hand("paradigmatic")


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
    target.write_bytes(b"old")

    def fail(*args):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "replace", fail)
    with pytest.raises(OutputError, match="cannot write") as exc:
        basis.save(target)
    assert "\n" not in str(exc.value)
    assert target.read_bytes() == b"old" and os.listdir(tmp_path) == ["basis.npz"]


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


def test_a_nonzero_extra_row_is_not_a_wrist(rng, hand):
    basis = sample_basis(rng, hand, names=False)
    extra = SynergyBasis(np.vstack([np.ones((1, basis.nz)), basis.S]))
    with pytest.raises(SynergyError, match="21 rows but hand paradigmatic has 20 joints"):
        extra.for_hand(hand)
    with pytest.raises(SynergyError, match="transposed"):
        SynergyBasis(basis.S.T).for_hand(hand)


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


def test_for_hand_reorders_named_rows(rng, hand):
    basis = sample_basis(rng, hand)
    perm = rng.permutation(hand.nq)
    shuffled = SynergyBasis(
        basis.S[perm], basis.mean[perm], tuple(np.array(hand.joint_names)[perm])
    )
    fitted = shuffled.for_hand(hand)
    np.testing.assert_array_equal(fitted.S, basis.S)
    np.testing.assert_array_equal(fitted.mean, basis.mean)
    names = list(hand.joint_names)
    names[3] = "thumb_wrist"
    renamed = SynergyBasis(basis.S, basis.mean, tuple(names))
    with pytest.raises(SynergyError, match="lacks hand joints thumb_j4") as exc:
        renamed.for_hand(hand)
    assert "thumb_wrist" in str(exc.value) and "\n" not in str(exc.value)
    with pytest.raises(SynergyError, match="rows"):
        SynergyBasis(basis.S[:5]).for_hand("paradigmatic")


def test_subset_and_first(rng, hand):
    basis = sample_basis(rng, hand)
    sub = basis.subset([2, 0])
    np.testing.assert_array_equal(sub.S, basis.S[:, [2, 0]])
    np.testing.assert_array_equal(sub.explained_variance, basis.explained_variance[[2, 0]])
    assert sub.mean is basis.mean or np.array_equal(sub.mean, basis.mean)
    first = basis.first(2)
    assert first.nz == 2 and first.nq == hand.nq
    np.testing.assert_array_equal(
        first.explained_variance_ratio, basis.explained_variance_ratio[:2]
    )
    q = first.posture([0.1, -0.2])
    np.testing.assert_allclose(q, basis.mean + basis.S[:, :2] @ [0.1, -0.2])
    for bad, match in (([4], "out of range"), ([0, 0], "repeat"), ([], "no synergies")):
        with pytest.raises(SynergyError, match=match):
            basis.subset(bad)
    for k in (0, 5, 1.5):
        with pytest.raises(SynergyError, match="first"):
            basis.first(k)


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


def test_read_postures(tmp_path, hand, rng):
    q = rng.uniform(0, 1, size=(5, 3))
    np.savetxt(tmp_path / "p.csv", q, delimiter=",", header="a,b,c", comments="# postures\n")
    back, names = read_postures(tmp_path / "p.csv")
    np.testing.assert_allclose(back, q, rtol=1e-15)
    assert names == ("a", "b", "c")
    np.save(tmp_path / "p.npy", q)
    back, names = read_postures(tmp_path / "p.npy")
    assert names is None and np.array_equal(back, q)


def test_learn_synergies_matches_names_and_warns_outside_limits(tmp_path, hand, rng):
    q = hand.lower + (hand.upper - hand.lower) * rng.uniform(0.1, 0.9, size=(25, hand.nq))
    perm = rng.permutation(hand.nq)
    header = ",".join(np.array(hand.joint_names)[perm])
    np.savetxt(tmp_path / "p.csv", q[:, perm], delimiter=",", header=header, comments="")
    learnt = learn_synergies(tmp_path / "p.csv", hand, 3)
    direct = SynergyBasis.from_postures(q, hand.joint_names, 3)
    np.testing.assert_allclose(learnt.S, direct.S, atol=1e-10)
    np.testing.assert_allclose(learnt.mean, direct.mean, atol=1e-12)
    assert learnt.source == "PCA of p.csv"
    with pytest.warns(SynergyWarning, match="outside the joint limits"):
        learn_synergies(np.degrees(q), hand)


@pytest.mark.parametrize(
    ("make", "match"),
    [
        (lambda: SynergyBasis(np.array([[1.0, np.nan], [0.0, 1.0]])), "NaN or inf"),
        (lambda: SynergyBasis(np.zeros((2, 2, 2))), "2-D"),
        (lambda: SynergyBasis(np.array([[1.0, 0.0], [0.0, 0.0]])), "all zeros"),
        (lambda: SynergyBasis(np.eye(3), mean=[0.0, 1.0]), r"mean posture .* shape \(2,\)"),
        (lambda: SynergyBasis(np.eye(2), joint_names=("a", "a")), "duplicate"),
        (lambda: SynergyBasis(np.eye(2), joint_names=("a",)), "names 1 joints"),
        (lambda: SynergyBasis.from_postures([[0.0, np.inf], [1.0, 2.0]]), "NaN or inf"),
        (lambda: SynergyBasis.from_postures(np.eye(4)[:3], n_components=3), "fewer postures"),
        (lambda: SynergyBasis.from_postures(np.ones((5, 3))), "all postures are the same"),
        (lambda: SynergyBasis.from_postures(np.ones(5)), "2-D"),
        (lambda: SynergyBasis.from_postures(np.eye(5), n_components=6), "for 5 joints"),
    ],
)
def test_bad_bases(make, match):
    with pytest.raises(SynergyError, match=match) as exc:
        make()
    assert "\n" not in str(exc.value)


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
    cases.append((tmp_path / "ragged.csv", "line 2 has 1 values"))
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


# ---------------------------------------------------------------------------------- CLI
def test_cli_learn_and_show(tmp_path, hand, capsys):
    corpus = np.load(DEFAULT_SYNERGIES_PATH)["postures"]
    path = tmp_path / "postures.csv"
    np.savetxt(path, corpus, delimiter=",", header=",".join(hand.joint_names), comments="")
    out = tmp_path / "basis.npz"
    code = cli.main(["synergies", "learn", str(path), "--hand", "paradigmatic", "--out", str(out)])
    printed = capsys.readouterr()
    assert code == 0, printed.err
    assert f"wrote {out}" in printed.out and "explained variance ratio" in printed.out
    learnt = SynergyBasis.load(out)
    np.testing.assert_allclose(learnt.S[:, :5], default_synergies().S[:, :5], atol=1e-9)
    code = cli.main(["synergies", "learn", str(path), "--out", str(out), "--components", "4"])
    assert code == 0 and SynergyBasis.load(out).nz == 4
    capsys.readouterr()

    assert cli.main(["synergies", "show"]) == 0
    shown = capsys.readouterr().out
    assert "20 joints x 20 synergies" in shown and "explained variance ratio" in shown
    lines = [ln.split() for ln in shown.splitlines()]
    table = {ln[0]: ln[1:] for ln in lines if ln and ln[0] in hand.joint_names}
    assert list(table) == list(hand.joint_names) and len(table["thumb_j1"]) == 4  # mean + s1-s3
    assert float(table["index_j3"][1]) == pytest.approx(default_synergies().S[6, 0], abs=1e-4)

    assert cli.main(["synergies", "show", str(out), "--count", "2"]) == 0
    shown = capsys.readouterr().out
    assert "basis.npz: 20 joints x 4 synergies" in shown and "little_j4" in shown


def test_cli_show_syngrasp_mat_warns_on_one_line(tmp_path, capsys):
    basis = default_synergies()
    scipy.io.savemat(tmp_path / "s.mat", {"S": np.vstack([np.zeros((1, 20)), basis.S])})
    assert cli.main(["synergies", "show", str(tmp_path / "s.mat"), "--hand", "paradigmatic"]) == 0
    printed = capsys.readouterr()
    assert printed.err.startswith("synergy-kin: warning: ") and "virtual wrist" in printed.err
    assert len(printed.err.strip().splitlines()) == 1
    assert "20 joints x 20 synergies, without a mean posture" in printed.out


@pytest.mark.parametrize(
    "argv",
    [
        ["synergies", "learn", "missing.csv", "--out", "x.npz"],
        ["synergies", "show", "missing.npz"],
        ["synergies", "learn", "{postures}", "--out", "{tmp}/x.npz", "--components", "40"],
        ["synergies", "learn", "{postures}", "--out", "{tmp}/x.json"],
        ["synergies", "learn", "{postures}", "--hand", "modular", "--out", "{tmp}/x.npz"],
    ],
)
def test_cli_errors_exit_2_with_one_line(tmp_path, hand, capsys, argv):
    postures = tmp_path / "p.csv"
    q = hand.lower + (hand.upper - hand.lower) * np.linspace(0.1, 0.9, 30)[:, None] ** [[1, 2] * 10]
    np.savetxt(postures, q, delimiter=",", header=",".join(hand.joint_names), comments="")
    argv = [a.format(postures=postures, tmp=tmp_path) for a in argv]
    assert cli.main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("synergy-kin: error: ") and err.count("\n") == 1, err
    assert not (tmp_path / "x.npz").exists()
