"""``synergy-kin grasp``: grasp.json of a closure, and the bad inputs (one line, exit 2, no
output directory)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from cli_cases import error_lines, run

from synergy_kin.hands.collision import GJK_TOLERANCE

COAL_PRECISION = 1e3 * GJK_TOLERANCE  # as tests/grasp/test_closing.py


def test_a_sphere_in_the_paradigmatic_hand(capsys, tmp_path):
    out = tmp_path / "grasp"
    code, stdout, err = run(capsys, "grasp", "--robot", "paradigmatic", "--object", "sphere:0.02",
                            "--out", out)  # fmt: skip
    assert code == 0, err
    assert "object centred at" in err and "synergies: human" in err  # the choices, on stderr
    assert f"outputs in {out}/" in stdout
    record = json.loads((out / "grasp.json").read_text())
    assert len(record["q"]) == len(record["joints"]) == 20
    obj = record["object"]
    assert obj["kind"] == "sphere" and obj["size_m"] == [0.02]
    assert np.allclose(np.array(obj["pose"])[:3, 3], obj["center_m"])
    contacts = record["contacts"]
    points, normals = np.array(contacts["points"]), np.array(contacts["normals"])
    assert points.shape == normals.shape == (contacts["n"], 3) and contacts["n"] >= 3
    rel = points - obj["center_m"]
    dist = np.linalg.norm(rel, axis=1)
    np.testing.assert_array_less(np.abs(dist - 0.02), COAL_PRECISION)
    np.testing.assert_array_less(np.linalg.norm(normals + rel / dist[:, None], axis=1), 1e-6)
    assert len(contacts["links"]) == contacts["n"]
    assert record["epsilon"] >= 0.0 and isinstance(record["force_closure"], bool)
    assert record["cost"] is not None and record["internal_forces"] >= 1
    assert record["formed"] is True
    _check_png(out / "grasp.png")


def _check_png(path):
    """A PNG file of a drawn figure: its signature, a size beyond a blank page's, and pixels of
    more than the background (the hand, the object and the contacts are drawn)."""
    from PIL import Image

    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert path.stat().st_size > 20_000
    with Image.open(path) as image:
        assert image.format == "PNG" and min(image.size) >= 400
        rgb = np.asarray(image.convert("RGB"), dtype=int)
    reddish = (rgb[..., 0] > 150) & (rgb[..., 1] < 90) & (rgb[..., 2] < 90)  # the contacts
    assert reddish.sum() > 50


def test_a_robot_hand_closes_along_mapped_synergies(capsys, tmp_path):
    out = tmp_path / "grasp"
    code, _, err = run(capsys, "grasp", "--robot", "allegro_right", "--object",
                       "box:0.04,0.04,0.04", "--direction", "1,0.3", "--out", out)  # fmt: skip
    assert code == 0, err
    assert "synergies: mapped:ellipsoid" in err
    record = json.loads((out / "grasp.json").read_text())
    assert record["inputs"]["direction"] == [1.0, 0.3]
    assert len(record["q"]) == 16
    assert (out / "grasp.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"  # drawn, contacts or not
    if record["cost"] is None:  # fewer than 3 contacts: said why
        assert "contact" in record["analysis_note"]


def test_remap_closes_along_the_synergies_mapped_at_every_step(capsys, tmp_path):
    out = tmp_path / "grasp"
    code, _, err = run(capsys, "grasp", "--robot", "allegro_right", "--object", "sphere:0.03",
                       "--synergies", "mapped:ellipsoid", "--remap", "--out", out)  # fmt: skip
    assert code == 0, err
    record = json.loads((out / "grasp.json").read_text())
    assert record["inputs"]["synergies"] == "mapped:ellipsoid, remapped along the closure"
    assert len(record["q"]) == 16 and record["contacts"]["n"] >= 1


def test_search_keeps_the_best_of_several_poses(capsys, tmp_path):
    out = tmp_path / "grasp"
    code, _, err = run(capsys, "grasp", "--robot", "modular", "--object", "sphere:0.03",
                       "--search", "6", "--out", out)  # fmt: skip
    assert code == 0, err
    assert "object poses: the best at" in err
    record = json.loads((out / "grasp.json").read_text())
    assert record["inputs"]["search"] == 6 and len(record["q"]) == len(record["joints"])
    assert record["contacts"]["n"] >= 1


def test_the_summary_counts_in_the_singular_and_the_plural(capsys, tmp_path):
    """A small sphere beside one finger of the modular hand: that finger alone touches it
    ("2 contacts on 1 finger", not "1 fingers")."""
    out = tmp_path / "grasp"
    code, stdout, err = run(capsys, "grasp", "--robot", "modular", "--object", "sphere:0.008",
                            "--object-pose", "0.04,0.005,-0.045,0,0,0", "--out", out)  # fmt: skip
    assert code == 0, err
    record = json.loads((out / "grasp.json").read_text())
    fingers, n = sum(record["touched"].values()), record["contacts"]["n"]
    assert fingers == 1 and n >= 1
    assert f": {n} contact{'s' if n != 1 else ''} on 1 finger, no grasp" in stdout


BAD = {
    "negative size": (["--object", "sphere:-0.03"], "sphere:R"),
    "unknown kind": (["--object", "cone:0.03"], "sphere:R"),
    "missing mesh": (["--object", "mesh:{tmp}/none.stl"], "not found"),
    "pose of 2 numbers": (["--object", "sphere:0.03", "--object-pose", "1,2"], "6 numbers"),
    "direction not numbers": (["--object", "sphere:0.03", "--direction", "1,x"], "not a number"),
    "unknown method": (["--object", "sphere:0.03", "--synergies", "mapped:no"], "unknown method"),
    "too many synergies": (
        ["--object", "sphere:0.03", "--direction", ",".join(["1"] * 30)],
        "--direction has 30",
    ),
    "object inside": (
        ["--object", "sphere:0.05", "--object-pose", "0,0.05,-0.01,0,0,0"],
        "starts inside the hand",
    ),
    "two edges": (["--object", "sphere:0.03", "--edges", "2"], "3 edges"),
    "remap of no mapping": (["--object", "sphere:0.03", "--remap"], "--remap recomputes"),
    "search and a pose": (
        ["--object", "sphere:0.03", "--search", "4", "--object-pose", "0,0,0.1,0,0,0"],
        "not both",
    ),
    "search of none": (["--object", "sphere:0.03", "--search", "0"], "--search"),
    "no hand": (["--object", "sphere:0.03"], "no robot hand"),
}


@pytest.mark.parametrize("case", list(BAD))
def test_bad_input_gives_one_line_and_exit_2(capsys, tmp_path, case):
    extra, fragment = BAD[case]
    hand = [] if case == "no hand" else ["--robot", "paradigmatic"]
    argv = ["grasp", *hand, *[a.format(tmp=tmp_path) for a in extra], "--out", tmp_path / "out"]
    code, _, err = run(capsys, *argv)
    assert code == 2
    lines = error_lines(err)
    assert len(lines) == 1 and fragment in lines[0], err
    assert "Traceback" not in err
    assert not (tmp_path / "out").exists()
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []


def test_an_output_directory_that_is_not_ours_is_refused_first(capsys, tmp_path):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "notes.txt").write_text("keep")
    code, _, err = run(capsys, "grasp", "--robot", "paradigmatic", "--object", "sphere:0.03",
                       "--out", out)  # fmt: skip
    assert code == 2 and len(error_lines(err)) == 1
    assert (out / "notes.txt").read_text() == "keep"


def test_a_basis_file_gives_the_same_grasp_as_the_basis(capsys, tmp_path):
    from synergy_kin.synergies import default_synergies

    path = default_synergies().save(tmp_path / "basis.npz")
    records = []
    for spec in ("human", str(path)):
        out = tmp_path / f"out_{len(records)}"
        code, _, err = run(capsys, "grasp", "--robot", "paradigmatic", "--object", "sphere:0.02",
                           "--synergies", spec, "--quiet", "--out", out)  # fmt: skip
        assert code == 0, err
        assert err == ""  # --quiet: no notes
        records.append(json.loads((out / "grasp.json").read_text()))
    assert records[0]["q"] == records[1]["q"]
    assert records[0]["contacts"] == records[1]["contacts"]


def test_html_writes_a_view_of_the_grasp(capsys, tmp_path):
    out, page = tmp_path / "grasp", tmp_path / "grasp.html"
    code, stdout, err = run(capsys, "grasp", "--robot", "paradigmatic", "--object", "sphere:0.02",
                            "--quiet", "--out", out, "--html", page)  # fmt: skip
    assert code == 0, err
    assert f"view: {page}" in stdout
    record = json.loads((out / "grasp.json").read_text())
    text = page.read_text(encoding="utf-8")
    assert "<title>synergy_kin: paradigmatic grasps a sphere</title>" in text
    assert f"{record['contacts']['n']} contacts" in text and "mu = 0.5" in text
    assert (out / "grasp.png").is_file()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["grasp", "grasp.html"]


BAD_HTML = {
    "a directory": ("{tmp}", "is a directory"),
    "under a file": ("{tmp}/plain/view.html", "is a file"),
    "inside --out": ("{tmp}/out/view.html", "inside --out"),
    "the user's file": ("{tmp}/mine.html", "not one synergy_kin wrote"),
    "unwritable": ("/proc/view.html", "choose a writable path"),  # even for root
}


@pytest.mark.parametrize("case", list(BAD_HTML))
def test_a_bad_html_path_is_refused_before_any_work(capsys, tmp_path, case):
    (tmp_path / "plain").write_text("a file, not a directory")
    (tmp_path / "mine.html").write_text("<html>the user's page</html>")
    before = sorted(p.name for p in tmp_path.iterdir())
    html, fragment = BAD_HTML[case]
    html = html.format(tmp=tmp_path)
    code, stdout, err = run(capsys, "grasp", "--robot", "paradigmatic", "--object", "sphere:0.02",
                            "--out", tmp_path / "out", "--html", html)  # fmt: skip
    assert code == 2 and stdout == ""
    lines = error_lines(err)
    assert len(lines) == 1 and fragment in lines[0], err
    assert "Traceback" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == before  # nothing written
    assert (tmp_path / "mine.html").read_text() == "<html>the user's page</html>"


def test_a_read_only_html_directory_is_refused(capsys, tmp_path):
    import os

    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o500)
    try:
        if os.access(locked, os.W_OK):  # root writes anywhere
            pytest.skip("running as a user who can write a read-only directory")
        code, _, err = run(capsys, "grasp", "--robot", "paradigmatic", "--object", "sphere:0.02",
                           "--out", tmp_path / "out", "--html", locked / "view.html")  # fmt: skip
        assert code == 2 and len(error_lines(err)) == 1, err
        assert list(locked.iterdir()) == [] and not (tmp_path / "out").exists()
    finally:
        locked.chmod(0o700)
