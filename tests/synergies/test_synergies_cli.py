"""The synergy-kin synergies commands: learn and show, their warnings and errors."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.io

import synergy_kin as sk
from synergy_kin import cli
from synergy_kin.synergies import DEFAULT_SYNERGIES_PATH, SynergyBasis, default_synergies


@pytest.fixture(scope="module")
def hand() -> sk.Hand:
    return sk.load_hand("paradigmatic")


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


def test_cli_learn_from_keypoint_recordings(tmp_path, capsys):
    from synergy_kin.human import synthetic_recording

    paths = []
    for i, motion in enumerate(("synergies", "pinch")):
        kp, _ = synthetic_recording(motion, seconds=2.0, noise=0.0, seed=i)
        paths.append(tmp_path / f"{motion}.npy")
        np.save(paths[-1], kp.frames)
    out = tmp_path / "mine.npz"
    code = cli.main(["synergies", "learn", "--keypoints", *map(str, paths), "--out", str(out),
                     "--components", "5"])  # fmt: skip
    printed = capsys.readouterr()
    assert code == 0, printed.err
    assert "of 2 recordings" in printed.out and "landmark error median" in printed.out
    learnt = SynergyBasis.load(out)
    assert learnt.nz == 5 and learnt.mean is not None
    assert "PCA of the hand fitted to synergies.npy, pinch.npy" in printed.out
    # a basis the synergies route runs on
    rec = sk.human.read_keypoints(paths[1], fps=30)
    config = sk.RetargetConfig(route="synergies", synergies=str(out), synergies_k=5)
    traj = sk.Retargeter("allegro_right", config=config).run(rec)
    assert np.isfinite(traj.q_r).all()


@pytest.mark.parametrize(
    "argv",
    [
        ["synergies", "learn", "--out", "{tmp}/x.npz"],
        ["synergies", "learn", "{postures}", "--keypoints", "{kp}", "--out", "{tmp}/x.npz"],
        ["synergies", "learn", "--keypoints", "{kp}", "--hand", "modular", "--out", "{tmp}/x.npz"],
        ["synergies", "learn", "{postures}", "--left", "--out", "{tmp}/x.npz"],
        ["synergies", "learn", "--keypoints", "{tmp}/none.npy", "--out", "{tmp}/x.npz"],
        ["synergies", "learn", "--keypoints", "{mm}", "--out", "{tmp}/x.npz"],
    ],
)
def test_cli_learn_from_keypoints_errors_exit_2_with_one_line(tmp_path, capsys, argv):
    from synergy_kin.human import synthetic_recording

    kp, ang = synthetic_recording("pinch", seconds=1.0, seed=0)
    np.save(tmp_path / "kp.npy", kp.frames)
    np.save(tmp_path / "mm.npy", 1000 * kp.frames)
    np.save(tmp_path / "p.npy", ang.frames)
    argv = [a.format(tmp=tmp_path, kp=tmp_path / "kp.npy", mm=tmp_path / "mm.npy",
                     postures=tmp_path / "p.npy") for a in argv]  # fmt: skip
    assert cli.main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("synergy-kin: error: ") and err.count("\n") == 1, err
    assert not (tmp_path / "x.npz").exists()
