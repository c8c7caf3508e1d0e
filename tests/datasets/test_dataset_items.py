"""A dataset's pairs: where recordings are found and how they are named, what a file holds, the
manifest's rows and their settings, the plan's checks before anything runs."""

from __future__ import annotations

import json

import numpy as np
import pytest

from synergy_kin.datasets.items import find_recordings
from synergy_kin.datasets.manifest import cell_parsers, read_manifest
from synergy_kin.datasets.plan import plan_batch
from synergy_kin.datasets.reading import recording_kind
from synergy_kin.datasets.root import ROOT_MARKER
from synergy_kin.errors import ConfigurationError, OutputError, UsageError
from synergy_kin.human.config import RetargetConfig

KP = np.zeros((4, 21, 3))
ANG = np.zeros((4, 20))


def _tree(root):
    (root / "s1").mkdir(parents=True)
    (root / "s2" / ".hidden").mkdir(parents=True)
    np.save(root / "s1" / "a.npy", KP)
    np.save(root / "s1" / "b.npy", ANG)
    np.save(root / "s2" / "a.npy", KP)
    np.save(root / "s2" / ".hidden" / "c.npy", KP)
    np.save(root / "s2" / ".d.npy", KP)
    (root / "notes.md").write_text("not a recording")
    return root


def test_a_folder_is_searched_recursively_and_names_keep_the_subfolders(tmp_path):
    root = _tree(tmp_path / "data")
    found = find_recordings([root])
    assert [name for _, name in found] == ["s1/a", "s1/b", "s2/a"]
    assert all(p.is_absolute() for p, _ in found)


def test_a_glob_names_from_its_fixed_part_and_a_file_by_its_stem(tmp_path):
    root = _tree(tmp_path / "data")
    assert [n for _, n in find_recordings([str(root / "*" / "a.npy")])] == ["s1/a", "s2/a"]
    assert [n for _, n in find_recordings([str(root / "**" / "*.npy")])] == [
        "s1/a", "s1/b", "s2/a"]  # fmt: skip
    assert [n for _, n in find_recordings([root / "s2" / "a.npy"])] == ["a"]


def test_the_output_folder_inside_the_data_is_left_out(tmp_path):
    root = _tree(tmp_path / "data")
    (root / "out" / "s1" / "modular").mkdir(parents=True)
    np.save(root / "out" / "x.npy", KP)
    names = [n for _, n in find_recordings([root], exclude=[root / "out"])]
    assert names == ["s1/a", "s1/b", "s2/a"]


def test_missing_inputs_and_empty_matches_are_usage_errors(tmp_path):
    with pytest.raises(UsageError, match="not found"):
        find_recordings([tmp_path / "nope.npy"])
    with pytest.raises(UsageError, match="no recording matches"):
        find_recordings([str(tmp_path / "*.npy")])
    (tmp_path / "empty").mkdir()
    with pytest.raises(UsageError, match="no recording in folder"):
        find_recordings([tmp_path / "empty"])


def test_two_recordings_of_one_name_are_refused_before_anything_runs(tmp_path):
    np.save(tmp_path / "a.npy", KP)
    np.savetxt(tmp_path / "a.csv", KP.reshape(4, -1), delimiter=",")
    with pytest.raises(UsageError, match="both named 'a'"):
        plan_batch([tmp_path], ["modular"], tmp_path / "out")
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize(
    ("name", "write", "kind"),
    [
        ("k.npy", lambda p: np.save(p, KP), "keypoints"),
        ("k63.npy", lambda p: np.save(p, KP.reshape(4, 63)), "keypoints"),
        ("a.npy", lambda p: np.save(p, ANG), "angles"),
        ("k.npz", lambda p: np.savez(p, keypoints=KP, t=np.arange(4.0)), "keypoints"),
        ("a.npz", lambda p: np.savez(p, angles=ANG), "angles"),
        ("k.csv", lambda p: np.savetxt(p, KP.reshape(4, 63), delimiter=","), "keypoints"),
        ("kt.csv", lambda p: np.savetxt(p, np.zeros((4, 64)), delimiter=","), "keypoints"),
        ("a.csv", lambda p: np.savetxt(p, ANG, delimiter=",", header="x," * 19 + "x",
                                       comments=""), "angles"),  # fmt: skip
        ("v.mp4", lambda p: p.write_bytes(b""), "video"),
    ],
)
def test_what_a_file_holds_is_told_from_the_file(tmp_path, name, write, kind):
    path = tmp_path / name
    write(path)
    assert recording_kind(path) == kind


@pytest.mark.parametrize(
    ("name", "write", "message"),
    [
        ("w.npy", lambda p: np.save(p, np.zeros((4, 7))), r"shape \(4, 7\): neither"),
        ("c.npy", lambda p: p.write_bytes(b"\x93NUMPY garbage"), "cannot read c.npy"),
        ("z.npz", lambda p: p.write_bytes(b"PK not a zip"), "cannot read z.npz"),
        ("o.npz", lambda p: np.savez(p, other=KP), "no array keypoints, angles or q"),
        ("w.csv", lambda p: np.savetxt(p, np.zeros((3, 5)), delimiter=","), "5 values per row"),
        ("x.json", lambda p: p.write_text("{}"), "cannot read a recording from a .json"),
    ],
)
def test_a_file_that_holds_neither_says_why_in_one_line(tmp_path, name, write, message):
    path = tmp_path / name
    write(path)
    with pytest.raises(ConfigurationError, match=message) as info:
        recording_kind(path)
    assert "\n" not in str(info.value)


def test_every_settings_field_has_a_manifest_cell_parser():
    parsers = cell_parsers()
    assert set(parsers) == {f for f in RetargetConfig().as_dict()}
    assert parsers["human_keypoints"]("4,8,12") == (4, 8, 12)
    assert parsers["calibration"]("3") == 3 and parsers["calibration"]("open") == "open"
    assert parsers["pinch"]("false") is False and parsers["tip_weight"]("0.5") == 0.5


def test_a_csv_manifest_row_lays_its_settings_over_the_batch_s(tmp_path):
    np.save(tmp_path / "a.npy", KP)
    np.save(tmp_path / "b.npy", KP)
    (tmp_path / "row.toml").write_text('solver = "dls"\ntip_weight = 0.2\n')
    (tmp_path / "m.csv").write_text(
        "# a comment line\n"
        "recording,fps,hand,robot,settings,tip_weight,human_keypoints,pinch\n"
        "a.npy,25,left,modular,row.toml,0.7,\"4,8,12\",false\n"
        "b.npy,,,,,,,\n"
    )
    batch = RetargetConfig(solver="qp", tip_weight=0.9, center_weight=0.5)
    plan = plan_batch(None, ["allegro_right"], tmp_path / "out", manifest=tmp_path / "m.csv",
                      config=batch, fps=30.0)  # fmt: skip
    a, b = plan.items
    assert (a.name, a.robot, a.fps, a.hand) == ("a", "modular", 25.0, "left")
    # the row's columns over its file over the batch's
    assert (a.config.solver, a.config.tip_weight, a.config.center_weight) == ("dls", 0.7, 0.5)
    assert a.config.human_keypoints == (4, 8, 12) and a.config.pinch is False
    assert (b.robot, b.fps, b.hand, b.config) == ("allegro_right", 30.0, "right", batch)
    assert not (tmp_path / "out").exists()  # planning writes nothing


def test_a_json_lines_manifest_takes_values_as_they_are(tmp_path):
    np.save(tmp_path / "a.npy", KP)
    rows = [{"recording": "a.npy", "name": "subject/a", "kind": "keypoints",
             "calibration": 2, "robot": "modular"}]  # fmt: skip
    (tmp_path / "m.jsonl").write_text("\n".join(json.dumps(r) for r in rows) + "\n\n")
    (row,) = read_manifest(tmp_path / "m.jsonl")
    assert (row.name, row.kind, row.options) == ("subject/a", "keypoints", {"calibration": 2})
    plan = plan_batch(None, None, tmp_path / "out", manifest=tmp_path / "m.jsonl")
    assert plan.items[0].out_dir("OUT").as_posix() == "OUT/subject/a/modular"


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("recording,colour\na.npy,red\n", "unknown columns colour"),
        ("fps\n30\n", "no recording column"),
        ("recording,tip_weight\na.npy,heavy\n", "tip_weight 'heavy' cannot be read"),
        ("recording,tip_weight\na.npy,3\n", r"row 1: tip_weight must be a number in \[0, 1\]"),
        ("recording,route\na.npy,telepathy\n", "unknown route"),
        ("recording,hand\na.npy,middle\n", "hand 'middle'"),
        ("recording,robot\na.npy,robby\n", "neither a built-in hand"),
        ("recording\n", "lists no recording"),
    ],
)
def test_a_bad_manifest_is_a_usage_error_naming_its_row(tmp_path, text, message):
    np.save(tmp_path / "a.npy", KP)
    (tmp_path / "m.csv").write_text(text)
    with pytest.raises(UsageError, match=message) as info:
        plan_batch(None, ["modular"], tmp_path / "out", manifest=tmp_path / "m.csv")
    assert "\n" not in str(info.value)


def test_the_output_folder_must_be_new_empty_or_a_batch_s(tmp_path):
    np.save(tmp_path / "a.npy", KP)
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "thesis.tex").write_text("mine")
    with pytest.raises(OutputError, match="not empty and is not a batch's"):
        plan_batch([tmp_path / "a.npy"], ["modular"], mine)
    (tmp_path / "empty").mkdir()
    plan_batch([tmp_path / "a.npy"], ["modular"], tmp_path / "empty")
    (mine / ROOT_MARKER).write_text("{}")
    plan_batch([tmp_path / "a.npy"], ["modular"], mine)  # a batch's: pairs are checked one by one
    assert (mine / "thesis.tex").read_text() == "mine"


def test_unknown_robots_and_solvers_stop_the_run_before_it_starts(tmp_path):
    np.save(tmp_path / "a.npy", KP)
    with pytest.raises(UsageError, match="neither a built-in hand"):
        plan_batch([tmp_path / "a.npy"], ["robby"], tmp_path / "out")
    with pytest.raises(UsageError, match="unknown solver 'magic'"):
        plan_batch([tmp_path / "a.npy"], ["modular"], tmp_path / "out",
                   config=RetargetConfig(solver="magic"))  # fmt: skip
    with pytest.raises(UsageError, match="cannot import 'no_such_module_x'"):
        plan_batch([tmp_path / "a.npy"], ["modular"], tmp_path / "out",
                   imports=["no_such_module_x"])  # fmt: skip
    with pytest.raises(UsageError, match="no robot hand given"):
        plan_batch([tmp_path / "a.npy"], None, tmp_path / "out")
    assert not (tmp_path / "out").exists()


def test_a_text_file_named_npy_in_a_dataset_is_said_to_be_text(tmp_path):
    """A dataset's recording named .npy that numpy did not write: what it is, and no
    allow_pickle advice (numpy's own text)."""
    path = tmp_path / "rec.npy"
    path.write_text("1,2,3\n4,5,6\n")
    with pytest.raises(ConfigurationError) as info:
        recording_kind(path)
    message = str(info.value)
    assert "looks like text" in message and "allow_pickle" not in message
    assert "\n" not in message
