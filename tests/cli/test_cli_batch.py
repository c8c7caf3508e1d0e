"""``synergy-kin batch`` as a user runs it (in-process ``main``, as the other CLI tests): many
recordings onto many robots, the summary and the exit codes, usage errors before anything starts,
the settings of ``retarget``, a user's solver in the workers."""

from __future__ import annotations

import argparse
import json
import sys

import numpy as np
import pytest
from cli_cases import error_lines, run

import synergy_kin as sk
from synergy_kin.cli.parser import build_parser
from synergy_kin.datasets.summary import COLUMNS, read_summary
from synergy_kin.human import Retargeter, read_keypoints, synthetic_recording
from synergy_kin.human.config import RetargetConfig

FPS = 30


@pytest.fixture(scope="module")
def data(tmp_path_factory):
    d = tmp_path_factory.mktemp("dataset")
    (d / "subject1").mkdir()
    for i, motion in enumerate(("synergies", "pinch")):
        kp, ang = synthetic_recording(motion, seconds=1.2, fps=FPS, seed=i)
        np.save(d / "subject1" / f"{motion}.npy", kp.frames)
        np.save(d / f"{motion}_angles.npy", ang.frames)
    np.save(d / "subject1" / "mm.npy", 1000 * kp.frames)  # millimetres: fails alone
    return d


def _subparser(name: str) -> argparse.ArgumentParser:
    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    return sub.choices[name]


def test_batch_takes_every_settings_option_of_retarget_as_retarget_does():
    from synergy_kin.cli.retarget import _SETTINGS

    retarget, batch = _subparser("retarget"), _subparser("batch")
    settings = {*_SETTINGS, "settings", "human_keypoints", "calibration", "rotation", "robot_q0",
                "left", "feed_forward", "no_collisions", "no_pinch"}  # fmt: skip
    ours = {a.dest: a for a in batch._actions}
    for action in retarget._actions:
        if action.dest not in settings:
            continue
        mine = ours[action.dest]
        assert mine.option_strings == action.option_strings, action.dest
        assert (type(mine), mine.type, mine.default) == (
            type(action), action.type, action.default), action.dest  # fmt: skip
        # a batch's --import may register a solver: the name is checked after the imports
        if action.dest != "solver":
            assert mine.choices == action.choices and mine.help == action.help, action.dest


def test_many_recordings_onto_many_robots_with_a_summary_and_exit_code_1(data, tmp_path, capsys):
    out = tmp_path / "out"
    code, stdout, err = run(capsys, "batch", data, "--robot", "modular", "--robot",
                            "allegro_right", "--fps", FPS, "--out", out, "--workers", "2",
                            "--tip-weight", "0.5")  # fmt: skip
    assert code == 1, err  # a pair failed
    rows = read_summary(out / "summary.csv")
    assert list(rows[0]) == list(COLUMNS)
    assert [(r["recording"], r["robot"], r["status"]) for r in rows] == [
        (rec, robot, "failed" if rec == "subject1/mm" else "ok")
        for rec in ("pinch_angles", "subject1/mm", "subject1/pinch", "subject1/synergies",
                    "synergies_angles")
        for robot in ("modular", "allegro_right")
    ]  # fmt: skip
    failed = [r for r in rows if r["status"] == "failed"]
    assert all("millimetres" in r["error"] for r in failed)
    assert "10 pairs: 8 done, 2 failed, 0 skipped" in stdout
    assert "frames/s" in stdout and str(out / "summary.csv") in stdout
    assert "10/10 pairs" in err  # a line every few pairs in a log (no terminal here)
    assert sum("failed: subject1/mm" in ln for ln in err.splitlines()) == 2
    ok = next(r for r in rows if r["recording"] == "subject1/pinch" and r["robot"] == "modular")
    pair = out / "subject1" / "pinch" / "modular"
    assert sorted(p.name for p in pair.iterdir()) == [
        ".synergy_kin_output", "retarget.json", "trajectory.npz"]  # fmt: skip
    record = json.loads((pair / "retarget.json").read_text())
    assert record["settings"]["tip_weight"] == 0.5
    assert int(ok["frames"]) == record["frames"] == 36
    assert float(ok["aperture_r"]) == pytest.approx(record["fidelity"]["aperture_r"], abs=1e-6)
    rec = read_keypoints(data / "subject1" / "pinch.npy", FPS)
    fresh = Retargeter("modular", config=RetargetConfig(tip_weight=0.5)).run(rec)
    with np.load(pair / "trajectory.npz") as npz:
        np.testing.assert_array_equal(npz["q_r"], fresh.q_r)
    angles = json.loads((out / "pinch_angles" / "modular" / "retarget.json").read_text())
    assert angles["route"] == "synergies"

    code, stdout, _ = run(capsys, "batch", data, "--robot", "modular", "--robot",
                          "allegro_right", "--fps", FPS, "--out", out, "--workers", "2",
                          "--tip-weight", "0.5", "--quiet")  # fmt: skip
    assert code == 1 and "8 skipped" in stdout  # the failed ones again, the rest kept
    # named from a glob's fixed part: the same pair as the folder's
    code, stdout, err = run(capsys, "batch", str(data / "*" / "pinch.npy"), "--robot",
                            "modular", "--fps", FPS, "--out", out, "--workers", "1",
                            "--tip-weight", "0.5", "--quiet")  # fmt: skip
    assert (code, err) == (0, "") and "1 pairs: 0 done, 0 failed, 1 skipped" in stdout


def test_plots_a_manifest_and_settings_from_a_file(data, tmp_path, capsys):
    (tmp_path / "s.toml").write_text(RetargetConfig(pad=0.2, pinch=False).to_toml())
    manifest = tmp_path / "m.csv"
    manifest.write_text(
        "recording,robot,name,fps,center_weight\n"
        f"{data / 'subject1' / 'pinch.npy'},modular,p1,30,0.6\n"
        f"{data / 'synergies_angles.npy'},,s1,30,\n"
    )
    out = tmp_path / "out"
    code, stdout, err = run(capsys, "batch", "--manifest", manifest, "--robot", "allegro_right",
                            "--settings", tmp_path / "s.toml", "--plots", "--out", out,
                            "--workers", "1")  # fmt: skip
    assert code == 0, err
    assert [(r["recording"], r["robot"]) for r in read_summary(out / "summary.csv")] == [
        ("p1", "modular"), ("s1", "allegro_right")]  # fmt: skip
    p1 = json.loads((out / "p1" / "modular" / "retarget.json").read_text())["settings"]
    s1 = json.loads((out / "s1" / "allegro_right" / "retarget.json").read_text())["settings"]
    assert (p1["pad"], p1["pinch"], p1["center_weight"]) == (0.2, False, 0.6)
    assert (s1["pad"], s1["center_weight"], s1["route"]) == (0.2, 0.3, "synergies")
    assert (out / "p1" / "modular" / "trajectory.png").is_file()


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        ([], "give recordings"),
        (["DATA", "--robot", "robby"], "neither a built-in hand"),
        (["DATA"], "no robot hand given"),
        (["DATA", "--robot", "modular", "--solver", "magic"], "unknown solver 'magic'"),
        (["DATA", "--robot", "modular", "--tip-weight", "2"], "tip_weight must be a number"),
        (["--robot", "modular", "--ray", "DATA"], "--ray took"),
        (["DATA", "--robot", "modular", "--workers", "0"], "not a positive integer"),
        (["DATA", "--robot", "modular", "--import", "no_such_module_y"], "cannot import"),
        (["DATA", "--robot", "modular", "--manifest", "DATA/none.csv"], "cannot read manifest"),
    ],
)
def test_a_usage_error_is_one_line_and_exit_2_before_anything_starts(
    data, tmp_path, capsys, argv, message
):
    argv = [str(data) if a == "DATA" else a.replace("DATA", str(data)) for a in argv]
    code, stdout, err = run(capsys, "batch", *argv, "--out", tmp_path / "out")
    assert code == 2
    lines = error_lines(err)
    assert len(lines) == 1 and message in lines[0], err
    assert "Traceback" not in err and not (tmp_path / "out").exists()


def test_an_output_folder_of_someone_else_s_is_refused(data, tmp_path, capsys):
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "data.txt").write_text("mine")
    code, _, err = run(capsys, "batch", data, "--robot", "modular", "--fps", FPS, "--out", mine)
    assert code == 2 and "is not a batch's" in error_lines(err)[0]
    assert sorted(p.name for p in mine.iterdir()) == ["data.txt"]


def test_without_ray_installed_ray_is_a_one_line_error_naming_the_extra(
    data, tmp_path, capsys, monkeypatch
):
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray fails as if not installed
    code, _, err = run(capsys, "batch", data, "--robot", "modular", "--out", tmp_path / "o",
                       "--ray")  # fmt: skip
    (line,) = error_lines(err)
    assert code == 2 and "pip install 'synergy-kin[ray]'" in line
    assert not (tmp_path / "o").exists()


USER_SOLVER = '''
from synergy_kin.solvers import register_solver
from synergy_kin.solvers.qp import QpSolver


@register_solver
class CopiedQp(QpSolver):
    """The QP solver under another name: a user's solver whose results are the QP's."""

    name = "{name}"
'''


def test_a_user_solver_reaches_every_worker(data, tmp_path, capsys, monkeypatch):
    """Named by --import (the workers import it), or registered in the calling process only
    (its class is handed to the workers)."""
    monkeypatch.syspath_prepend(str(tmp_path))  # a spawned worker gets this process's path
    (tmp_path / "user_solver_cli.py").write_text(USER_SOLVER.format(name="copied_qp_cli"))
    recording = data / "subject1" / "synergies.npy"
    code, _, err = run(capsys, "batch", recording, "--robot", "modular", "--fps", FPS,
                       "--out", tmp_path / "a", "--solver", "copied_qp_cli",
                       "--import", "user_solver_cli", "--workers", "1")  # fmt: skip
    assert code == 0, err
    qp = Retargeter("modular").run(read_keypoints(recording, FPS)).q_r
    with np.load(tmp_path / "a" / "synergies" / "modular" / "trajectory.npz") as npz:
        np.testing.assert_array_equal(npz["q_r"], qp)

    (tmp_path / "user_solver_api.py").write_text(USER_SOLVER.format(name="copied_qp_api"))
    import user_solver_api  # noqa: F401 - registers copied_qp_api here only

    summary = sk.retarget_many(recording, "modular", tmp_path / "b", fps=FPS, workers=1,
                               config=RetargetConfig(solver="copied_qp_api"))  # fmt: skip
    assert summary.count("ok") == 1, summary.rows
    with np.load(tmp_path / "b" / "synergies" / "modular" / "trajectory.npz") as npz:
        np.testing.assert_array_equal(npz["q_r"], qp)
    sys.modules.pop("user_solver_api", None)


# ------------------------------------------------------------- what an interruption leaves
def _interrupt_after(monkeypatch, k: int) -> None:
    """Ctrl-C in the run's process as its k-th pair's row arrives (one worker: it is idle then,
    so exactly k pairs ended)."""
    from synergy_kin.cli import batch

    real = batch._Report.__call__

    def call(self, row, done, total):
        real(self, row, done, total)
        if done == k:
            raise KeyboardInterrupt

    monkeypatch.setattr(batch._Report, "__call__", call)


def _complete(out) -> list[str]:
    return sorted(str(p.parent.relative_to(out)) for p in out.glob("**/.synergy_kin_output"))


def _interrupted_line(err: str) -> str:
    (line,) = [ln for ln in err.splitlines() if ln.startswith("synergy-kin: interrupted")]
    return line


def test_an_interrupted_batch_counts_the_pairs_a_rerun_skips_not_the_failed_ones(
    data, tmp_path, capsys, monkeypatch
):
    """The pairs that ended are not all kept: a failed one is redone. The count said is the
    pairs complete on disk, which is what the rerun skips."""
    out = tmp_path / "out"
    argv = ["batch", data, "--robot", "modular", "--fps", FPS, "--out", out, "--workers", "1"]
    with monkeypatch.context() as m:
        _interrupt_after(m, 3)  # pinch_angles ok, subject1/mm failed, subject1/pinch ok
        code, stdout, err = run(capsys, *argv)
    assert code == 130, err
    assert _interrupted_line(err) == (
        "synergy-kin: interrupted (Ctrl-C): 2 of 5 pairs are complete and kept (a rerun skips "
        "them), 1 failed, 2 not done; summary.csv written: run the same command again to do "
        "the rest"
    )
    assert "5 pairs: 2 done, 1 failed, 0 skipped, 2 not run (interrupted)" in stdout
    rows = read_summary(out / "summary.csv")
    assert [(r["recording"], r["status"]) for r in rows] == [
        ("pinch_angles", "ok"), ("subject1/mm", "failed"), ("subject1/pinch", "ok")]  # fmt: skip
    assert _complete(out) == ["pinch_angles/modular", "subject1/pinch/modular"]
    code, stdout, _ = run(capsys, *argv, "--quiet")
    assert code == 1 and "5 pairs: 2 done, 1 failed, 2 skipped" in stdout


def test_an_interrupted_batch_counts_the_complete_pairs_it_did_not_reach(
    data, tmp_path, capsys, monkeypatch
):
    """Pairs an earlier run completed that this one did not reach are kept too: listed as
    skipped, and counted."""
    out = tmp_path / "out"
    argv = ["batch", data, "--robot", "modular", "--fps", FPS, "--out", out, "--workers", "1"]
    assert run(capsys, *argv, "--quiet")[0] == 1  # subject1/mm fails
    import shutil

    shutil.rmtree(out / "pinch_angles" / "modular")  # the first pair: redone
    with monkeypatch.context() as m:
        _interrupt_after(m, 1)
        code, _, err = run(capsys, *argv)
    assert code == 130, err
    assert _interrupted_line(err).startswith(
        "synergy-kin: interrupted (Ctrl-C): 4 of 5 pairs are complete and kept (a rerun skips "
        "them), 1 not done; summary.csv written"
    )
    rows = read_summary(out / "summary.csv")
    assert [(r["recording"], r["status"]) for r in rows] == [
        ("pinch_angles", "ok"), ("subject1/pinch", "skipped"), ("subject1/synergies", "skipped"),
        ("synergies_angles", "skipped")]  # fmt: skip
    code, stdout, _ = run(capsys, *argv, "--quiet")
    assert code == 1 and "5 pairs: 0 done, 1 failed, 4 skipped" in stdout


@pytest.mark.parametrize("cuts", [1, 2])
def test_a_batch_interrupted_as_it_writes_its_summary_says_every_pair_is_complete(
    data, tmp_path, capsys, monkeypatch, cuts
):
    """Ctrl-C as the last pair ended, while summary.csv is written: every pair is kept, and the
    message says so (not "nothing was written"); the summary is written once more, unless a
    second Ctrl-C comes then too."""
    from synergy_kin.datasets import run as dataset_run

    out = tmp_path / "out"
    recordings = [data / "subject1" / "pinch.npy", data / "subject1" / "synergies.npy"]
    argv = ["batch", *recordings, "--robot", "modular", "--fps", FPS, "--out", out,
            "--workers", "1"]  # fmt: skip
    real = dataset_run.write_summary
    calls = []

    def write_summary(path, rows):
        calls.append(len(rows))
        if len(calls) <= cuts:
            raise KeyboardInterrupt
        return real(path, rows)

    with monkeypatch.context() as m:
        m.setattr(dataset_run, "write_summary", write_summary)
        code, _, err = run(capsys, *argv)
    assert code == 130 and calls == [2, 2], err
    line = _interrupted_line(err)
    assert "nothing was written" not in line
    if cuts == 1:
        assert line.endswith("interrupted (Ctrl-C): all 2 pairs are complete; summary.csv written")
        assert [r["status"] for r in read_summary(out / "summary.csv")] == ["ok", "ok"]
    else:
        assert line == (
            "synergy-kin: interrupted (Ctrl-C): all 2 pairs are complete; summary.csv was not "
            "written: run the same command again to write it (every pair is skipped)"
        )
        assert not (out / "summary.csv").exists()
    assert _complete(out) == ["pinch/modular", "synergies/modular"]
    code, stdout, _ = run(capsys, *argv, "--quiet")
    assert code == 0 and "2 pairs: 0 done, 0 failed, 2 skipped" in stdout
    assert (out / "summary.csv").is_file()


# ------------------------------------------------------------------------------- warnings
def test_a_robot_hand_s_warning_is_one_line_once_and_in_one_row_of_the_summary(
    data, tmp_path, capsys
):
    """Meshes not found: a warning when the hand loads (in the run's process and in each
    worker), said once as one line (no Python warning with its file and line), and in the notes
    of the first row of that robot only."""
    from conftest import ROOT

    urdf = tmp_path / "meshy.urdf"
    urdf.write_text((ROOT / "urdf" / "modular.urdf").read_text().replace(
        '<sphere radius="0.008"/>', '<mesh filename="meshes/f.stl"/>', 1))  # fmt: skip
    with pytest.warns(sk.HandWarning) as caught:
        sk.load_hand(urdf)
    (warning,) = [str(w.message) for w in caught]
    out = tmp_path / "out"
    code, _, err = run(capsys, "batch", data / "subject1", "--robot", urdf, "--robot", "modular",
                       "--fps", FPS, "--out", out, "--workers", "2")  # fmt: skip
    assert code == 1, err  # subject1/mm fails
    assert err.count(warning) == 1 and f"synergy-kin: warning: {warning}" in err.splitlines()
    assert "HandWarning" not in err and ".py:" not in err
    rows = read_summary(out / "summary.csv")
    with_it = [(r["recording"], r["robot"]) for r in rows if warning in r["notes"]]
    assert with_it == [("mm", "meshy")]  # the first row of meshy (a failed pair's, here)
    assert all(r["notes"] == "" for r in rows if r["robot"] == "modular")
    code, _, err = run(capsys, "batch", data / "subject1", "--robot", urdf, "--fps", FPS,
                       "--out", out, "--workers", "1", "--quiet")  # fmt: skip
    assert code == 1 and warning not in err  # quiet: no hand warning
