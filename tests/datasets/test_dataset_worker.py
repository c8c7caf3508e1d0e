"""One worker, in this process: each pair read, retargeted and written as ``retarget`` writes it;
the robots and retargeters it keeps change nothing of the results; a bad recording is a failed row
with its reason; a complete earlier output is skipped, anything less is redone; a solver a user
registered reaches the worker."""

from __future__ import annotations

import json
import shutil
import sys
from dataclasses import replace

import numpy as np
import pytest

from synergy_kin.datasets.complete import REQUIRED_FILES, completed_record
from synergy_kin.datasets.items import Item
from synergy_kin.datasets.setup import WorkerSetup
from synergy_kin.datasets.summary import summary_csv
from synergy_kin.datasets.worker import Stopped, Worker, effective_config
from synergy_kin.human import Retargeter, read_joint_angles, read_keypoints, synthetic_recording
from synergy_kin.human.config import RetargetConfig
from synergy_kin.human.hand_fit import HandFit
from synergy_kin.io.atomic import MARKER

FPS = 30.0


@pytest.fixture(scope="module")
def data(tmp_path_factory):
    d = tmp_path_factory.mktemp("recordings")
    for i, motion in enumerate(("synergies", "pinch", "power")):
        kp, ang = synthetic_recording(motion, seconds=1.5, fps=FPS, seed=i)
        np.save(d / f"{motion}.npy", kp.frames)
        np.save(d / f"{motion}_angles.npy", ang.frames)
    left = synthetic_recording("synergies", seconds=1.5, fps=FPS, seed=5)[0].frames.copy()
    left[..., 0] *= -1  # a left hand: the mirror image of a right one
    np.save(d / "left.npy", left)
    np.save(d / "mm.npy", 1000 * synthetic_recording("pinch", seconds=0.5, fps=FPS)[0].frames)
    np.save(d / "lost.npy", np.full((10, 21, 3), np.nan))
    np.save(d / "wrong.npy", np.zeros((10, 21, 2)))
    (d / "corrupt.npz").write_bytes(b"PK\x03\x04 cut short")
    np.savez(d / "timed.npz", keypoints=np.load(d / "pinch.npy"), t=np.arange(45) / 25.0)
    return d


def _item(data, name, robot="modular", config=None, **kw):
    path = data / name
    return Item(path, path.stem, robot, robot, config or RetargetConfig(), fps=kw.pop("fps", FPS),
                **kw)  # fmt: skip


def _q(out, item):
    with np.load(item.out_dir(out) / "trajectory.npz") as npz:
        return npz["q_r"]


def test_pairs_come_out_as_a_fresh_retargeter_makes_them_whatever_ran_before(data, tmp_path):
    worker = Worker(WorkerSetup(out=tmp_path))
    items = [_item(data, n, r) for r in ("modular", "allegro_right")
             for n in ("synergies.npy", "pinch.npy", "power_angles.npy")]  # fmt: skip
    rows = [worker.process(i) for i in items]
    assert [r.status for r in rows] == ["ok"] * 6, [r.error for r in rows]
    joints = HandFit().hand.joint_names
    for item, row in zip(items, rows, strict=True):
        angles = item.recording.name.endswith("_angles.npy")
        rec = (read_joint_angles(item.recording, joints, FPS) if angles
               else read_keypoints(item.recording, FPS))  # fmt: skip
        fresh = Retargeter(item.robot, config=effective_config(item, rec.kind)).run(rec)
        np.testing.assert_array_equal(_q(tmp_path, item), fresh.q_r)  # bit for bit
        assert row.frames == len(rec) and row.held == int(fresh.held.sum())
        assert row.route == ("synergies" if angles else "object")
        record = json.loads((item.out_dir(tmp_path) / "retarget.json").read_text())
        assert row.aperture_r == record["fidelity"]["aperture_r"]
        assert row.us_per_frame == record["us_per_frame"]["median"]
        listed = json.loads((item.out_dir(tmp_path) / MARKER).read_text())["files"]
        assert listed == ["retarget.json", "trajectory.npz"]  # no PNG unless asked
    assert len(worker._robots) == 2  # each robot loaded once
    assert worker.retargeter("modular", RetargetConfig()) is worker.retargeter(
        "modular", RetargetConfig()
    )


def test_the_plot_is_drawn_only_when_asked(data, tmp_path):
    row = Worker(WorkerSetup(out=tmp_path, plots=True)).process(_item(data, "pinch.npy"))
    assert row.status == "ok"
    assert (tmp_path / "pinch" / "modular" / "trajectory.png").stat().st_size > 1000


def test_a_left_hand_and_a_file_s_own_times(data, tmp_path):
    worker = Worker(WorkerSetup(out=tmp_path))
    left = _item(data, "left.npy", hand="left")
    assert worker.process(left).status == "ok"
    rec = read_keypoints(left.recording, FPS)
    fresh = Retargeter("modular", config=RetargetConfig(left=True)).run(rec)
    np.testing.assert_array_equal(_q(tmp_path, left), fresh.q_r)
    timed = _item(data, "timed.npz", fps=None)
    assert worker.process(timed).status == "ok"
    record = json.loads((timed.out_dir(tmp_path) / "retarget.json").read_text())
    assert record["frame_rate"]["fps"] == pytest.approx(25.0)


@pytest.mark.parametrize(
    ("name", "reason"),
    [
        ("mm.npy", "look like millimetres"),
        ("lost.npy", "every frame is NaN"),
        ("wrong.npy", "neither keypoints"),
        ("corrupt.npz", "cannot read corrupt.npz"),
        ("missing.npy", "not found"),
    ],
)
def test_a_bad_recording_is_a_failed_row_with_its_one_line_reason(data, tmp_path, name, reason):
    worker = Worker(WorkerSetup(out=tmp_path))
    row = worker.process(_item(data, name))
    assert row.status == "failed" and reason in row.error and "\n" not in row.error
    assert not (tmp_path / name.split(".")[0]).exists()  # nothing written for it
    assert worker.process(_item(data, "pinch.npy")).status == "ok"  # the worker goes on


def test_a_file_without_times_and_no_fps_fails_alone(data, tmp_path):
    row = Worker(WorkerSetup(out=tmp_path)).process(_item(data, "pinch.npy", fps=None))
    assert row.status == "failed" and "give the frame rate" in row.error


def test_a_complete_output_is_skipped_and_anything_less_redone(data, tmp_path):
    worker = Worker(WorkerSetup(out=tmp_path))
    item = _item(data, "pinch.npy")
    first = worker.process(item)
    q = _q(tmp_path, item)
    again = worker.process(item)
    assert again.status == "skipped"
    assert (again.frames, again.held, again.aperture_r, again.spread_r, again.us_per_frame) == (
        first.frames, first.held, first.aperture_r, first.spread_r, first.us_per_frame)  # fmt: skip
    out = item.out_dir(tmp_path)
    # other settings, another fps, plots asked for: redone
    assert worker.process(replace(item, config=RetargetConfig(tip_weight=0.5))).status == "ok"
    assert worker.process(item).status == "ok"  # back to the first settings: redone again
    np.testing.assert_array_equal(_q(tmp_path, item), q)
    assert Worker(WorkerSetup(out=tmp_path, plots=True)).process(item).status == "ok"
    assert worker.process(item).status == "skipped"  # a PNG more does not matter
    # a changed recording: redone
    changed = tmp_path / "changed"
    changed.mkdir()
    shutil.copy(item.recording, changed / "pinch.npy")
    moved = replace(item, recording=changed / "pinch.npy")
    assert worker.process(moved).status == "skipped"  # the same bytes elsewhere: kept
    frames = np.load(changed / "pinch.npy")
    np.save(changed / "pinch.npy", frames[:-3])
    assert worker.process(moved).status == "ok"
    assert worker.process(moved).frames == len(frames) - 3
    # a listed file gone, a corrupt record: redone
    (out / "trajectory.npz").unlink()
    assert worker.process(moved).status == "ok"
    (out / "retarget.json").write_text("{not json")
    assert worker.process(moved).status == "ok"


def test_completeness_needs_the_marker_the_files_and_the_same_settings(data, tmp_path):
    worker = Worker(WorkerSetup(out=tmp_path))
    item = _item(data, "power.npy")
    assert worker.process(item).status == "ok"
    out = item.out_dir(tmp_path)
    settings = effective_config(item, "keypoints").as_dict()
    fingerprint = worker.fingerprint(item, "keypoints")
    assert completed_record(out, settings, fingerprint) is not None
    assert completed_record(out, {**settings, "pad": 0.1}, fingerprint) is None
    assert completed_record(out, settings, {**fingerprint, "fps": 60.0}) is None
    assert completed_record(out, settings, fingerprint, [*REQUIRED_FILES, "trajectory.png"]) is None
    marker = json.loads((out / MARKER).read_text())
    (out / MARKER).write_text(json.dumps({**marker, "command": "map"}))
    assert completed_record(out, settings, fingerprint) is None
    (out / MARKER).unlink()  # a write cut before its marker
    assert completed_record(out, settings, fingerprint) is None


def test_an_earlier_output_that_is_not_a_retarget_s_is_never_replaced(data, tmp_path):
    item = _item(data, "pinch.npy")
    out = item.out_dir(tmp_path)
    out.mkdir(parents=True)
    (out / "mine.txt").write_text("mine")
    row = Worker(WorkerSetup(out=tmp_path)).process(item)
    assert row.status == "failed" and "never replaced" in row.error
    assert (out / "mine.txt").read_text() == "mine"


def test_a_worker_told_to_stop_ends_its_pair_unwritten_and_can_go_on(data, tmp_path):
    """What the pool does to stop a busy worker: asked along the pair's frames, it ends it with
    Stopped before anything is written; asked no more, the same worker runs the pair whole."""
    told = [True]
    worker = Worker(WorkerSetup(out=tmp_path), stopped=lambda: told[0])
    item = _item(data, "pinch.npy")
    with pytest.raises(Stopped):
        worker.process(item)
    assert list(tmp_path.iterdir()) == []  # no output, no temporary
    told[0] = False
    assert worker.process(item).status == "ok"
    assert (item.out_dir(tmp_path) / MARKER).is_file()


def test_a_robot_s_warnings_are_its_rows_robot_notes_and_once_in_the_summary(data, tmp_path):
    """Meshes not found: said when the worker loads the hand, in every row of that robot as its
    robot_notes (not the pair's notes), and in the summary's first row of the robot only."""
    from conftest import ROOT

    urdf = tmp_path / "meshy.urdf"
    urdf.write_text((ROOT / "urdf" / "modular.urdf").read_text().replace(
        '<sphere radius="0.008"/>', '<mesh filename="meshes/f.stl"/>', 1))  # fmt: skip
    worker = Worker(WorkerSetup(out=tmp_path / "out"))
    items = [replace(_item(data, n), robot=str(urdf), robot_name="meshy")
             for n in ("mm.npy", "pinch.npy", "synergies.npy")]  # fmt: skip
    items.append(_item(data, "pinch.npy"))
    rows = [worker.process(i) for i in items]
    assert [r.status for r in rows] == ["failed", "ok", "ok", "ok"]
    (warning,) = rows[0].robot_notes
    assert "meshy" in warning
    assert [r.robot_notes for r in rows] == [(warning,)] * 3 + [()]
    assert all(warning not in r.notes for r in rows)
    assert summary_csv(rows).count(warning) == 1


USER_SOLVER = '''
from synergy_kin.solvers import register_solver
from synergy_kin.solvers.qp import QpSolver


@register_solver
class CopiedQp(QpSolver):
    """The QP solver under another name: a user's solver whose results are the QP's."""

    name = "{name}"
'''


def test_a_solver_registered_in_a_module_the_worker_imports(data, tmp_path, monkeypatch):
    (tmp_path / "user_solver_a.py").write_text(USER_SOLVER.format(name="copied_qp_a"))
    monkeypatch.syspath_prepend(str(tmp_path))
    worker = Worker(WorkerSetup(out=tmp_path / "out", imports=("user_solver_a",)))
    item = _item(data, "synergies.npy", config=RetargetConfig(solver="copied_qp_a"))
    assert worker.process(item).status == "ok"
    qp = Retargeter("modular").run(read_keypoints(item.recording, FPS))
    np.testing.assert_array_equal(_q(tmp_path / "out", item), qp.q_r)
    record = json.loads((item.out_dir(tmp_path / "out") / "retarget.json").read_text())
    assert record["settings"]["solver"] == "copied_qp_a"
    sys.modules.pop("user_solver_a", None)
