"""``synergy-kin retarget`` as a user runs it: recordings in, the run's directory out.

The recordings are the paradigmatic hand moving (``synergy_kin.human.synthetic_recording``), saved
as the files a user would pass, with lost frames (NaN) put at known places. Every run goes
through the real entry point (``main([...])``, in-process), like the other CLI tests.
"""

from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from cli_cases import GOOD_URDF, error_lines, run

import synergy_kin
from synergy_kin.hands import load_hand
from synergy_kin.hands.ranges import open_configuration
from synergy_kin.human import synthetic_recording
from synergy_kin.human.hand_fit import HandFit
from synergy_kin.synergies import default_synergies

FPS = 30.0
T = 36  # 1.2 s at 30 fps
LOST = (5, 17, 18)  # frames where the tracker lost the hand (never the first: it calibrates)
OUTPUTS = [".synergy_kin_output", "retarget.json", "trajectory.npz", "trajectory.png"]


def _rotation() -> np.ndarray:
    a, b = 0.7, 0.3
    rz = np.array([[math.cos(a), -math.sin(a), 0.0], [math.sin(a), math.cos(a), 0.0], [0, 0, 1]])
    rx = np.array([[1, 0, 0.0], [0, math.cos(b), -math.sin(b)], [0, math.sin(b), math.cos(b)]])
    return rz @ rx


@dataclass(frozen=True)
class Data:
    dir: Path
    keypoints: np.ndarray  # (T, 21, 3) with NaN frames at LOST
    angles: np.ndarray  # (T, 20) with NaN frames at LOST
    t: np.ndarray
    joint_names: tuple[str, ...]  # the paradigmatic hand's
    rotation: np.ndarray

    def __getitem__(self, name: str) -> Path:
        return self.dir / name


@pytest.fixture(scope="module")
def data(tmp_path_factory) -> Data:
    d = tmp_path_factory.mktemp("recordings")
    kp_rec, ang_rec = synthetic_recording(
        "synergies", seconds=T / FPS, fps=FPS, dropped=0.0, seed=7
    )
    kp, ang, t = kp_rec.frames.copy(), ang_rec.frames.copy(), kp_rec.t
    assert kp.shape == (T, 21, 3) and ang.shape == (T, 20) and np.isfinite(kp).all()
    kp[list(LOST)] = np.nan
    ang[list(LOST)] = np.nan
    names = tuple(HandFit().hand.joint_names)
    R = _rotation()

    np.save(d / "kp.npy", kp)
    np.save(d / "ang.npy", ang)
    np.savez(d / "kp.npz", keypoints=kp)
    # a CSV with a leading t column (offset: the times must come from the file, not from fps)
    np.savetxt(d / "kp_t.csv", np.column_stack([t + 0.25, kp.reshape(T, -1)]), delimiter=",")
    # joint angles by name, columns shuffled, with a t column
    perm = np.random.default_rng(3).permutation(len(names))
    header = ",".join(["t", *(names[i] for i in perm)])
    np.savetxt(
        d / "ang.csv", np.column_stack([t, ang[:, perm]]), delimiter=",", header=header, comments=""
    )
    bad = [*names]
    bad[3] = "thumb_j9"
    np.savetxt(d / "ang_badcol.csv", ang, delimiter=",", header=",".join(bad), comments="")
    # a left hand: the mirror image (x -> -x) of the right one
    left = kp.copy()
    left[..., 0] *= -1.0
    np.save(d / "left.npy", left)
    # another frame: p' = R^T p, which --rotation R brings back to the keypoint frame
    np.save(d / "rotated.npy", kp @ R)
    # NaN in one landmark the object route does not track (2: thumb MCP), no full NaN frame
    partial = kp_rec.frames.copy()
    partial[[10, 11], 2] = np.nan
    np.save(d / "partial.npy", partial)
    np.save(d / "short.npy", kp_rec.frames[:3])  # 3 frames: too short for a jerk (NaN)
    np.save(d / "still.npy", np.repeat(kp_rec.frames[:1], 30, axis=0))  # a hand that never moves

    # bad inputs
    np.save(d / "object.npy", np.array([{"frames": 1}], dtype=object), allow_pickle=True)
    np.save(d / "twenty.npy", kp_rec.frames[:, :20])  # (T, 20, 3)
    np.save(d / "mm.npy", kp_rec.frames * 1000.0)
    np.save(d / "cm.npy", kp_rec.frames * 100.0)
    (d / "text.npy").write_text("0.1,0.2,0.3\n")  # a CSV given a NumPy name
    (d / "text.npz").write_text("0.1,0.2,0.3\n")
    (d / "kp.json").write_text(json.dumps(kp_rec.frames.tolist()))
    (d / "kp.pkl").write_bytes(b"\x80\x04N.")  # pickle of None
    return Data(d, kp, ang, t, names, R)


def _lost_mask() -> np.ndarray:
    mask = np.zeros(T, dtype=bool)
    mask[list(LOST)] = True
    return mask


def retarget(capsys, *argv) -> tuple[str, str]:
    """Run ``synergy-kin retarget ARGV`` and require success; returns (stdout, stderr)."""
    code, out, err = run(capsys, "retarget", *argv)
    assert code == 0, err
    assert "Traceback" not in err
    return out, err


def arrays(out: Path) -> dict[str, np.ndarray]:
    with np.load(out / "trajectory.npz", allow_pickle=False) as npz:
        return {k: npz[k] for k in npz.files}


def _no_nan_constant(token: str):
    raise AssertionError(f"retarget.json holds {token}: not strict JSON")


def record(out: Path) -> dict:
    """retarget.json, parsed as strict JSON (NaN/Infinity tokens refused)."""
    return json.loads((out / "retarget.json").read_text(), parse_constant=_no_nan_constant)


def assert_valid_q_r(q_r: np.ndarray, robot_name: str, n: int = T) -> None:
    robot = load_hand(robot_name)
    assert q_r.shape == (n, robot.nq)
    assert np.isfinite(q_r).all()
    assert np.all(q_r >= robot.lower - 1e-9) and np.all(q_r <= robot.upper + 1e-9)


# ------------------------------------------------------------------------------ the main routes


def test_object_route_from_keypoints_writes_the_documented_outputs(capsys, tmp_path, data):
    out = tmp_path / "run"
    stdout, _ = retarget(
        capsys, "--robot", "modular", "--keypoints", data["kp.npy"], "--fps", "30", "--out", out
    )
    assert sorted(p.name for p in out.iterdir()) == OUTPUTS
    assert [p.name for p in tmp_path.iterdir()] == ["run"]  # no temporary left behind
    assert (out / "trajectory.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"

    a = arrays(out)
    robot = load_hand("modular")
    np.testing.assert_allclose(a["t"], np.arange(T) / FPS)
    assert_valid_q_r(a["q_r"], "modular")
    assert tuple(a["robot_joints"]) == tuple(robot.joint_names)
    np.testing.assert_array_equal(a["keypoints"], data.keypoints)  # as given, NaN included
    np.testing.assert_array_equal(a["held"], _lost_mask())
    assert "q_h" not in a and "z" not in a and "angles" not in a

    rec = record(out)
    assert rec["inputs"]["robot"] == "modular" and rec["inputs"]["fps"] == FPS
    assert (
        rec["inputs"]["keypoints"] == str(data["kp.npy"]) and rec["inputs"]["joint_angles"] is None
    )
    assert rec["settings"]["route"] == rec["route"] == "object"
    assert rec["solver"] == "qp" and rec["method"] == "ellipsoid"
    assert rec["calibration"] == "reference"
    assert rec["versions"]["synergy_kin"] == synergy_kin.__version__
    assert rec["versions"]["numpy"] == np.__version__
    assert rec["frames"] == T and rec["frames_held"] == len(LOST)
    us = rec["us_per_frame"]
    assert 0 < us["median"] <= us["p90"]
    assert rec["within_limits"] is True
    assert rec["robot"]["name"] == "modular" and rec["robot"]["joints"] == list(robot.joint_names)
    np.testing.assert_allclose(rec["robot"]["start"], robot.start)
    # the calibration posture: the robot's fitted to the human's, within its limits
    q0 = np.array(rec["robot"]["q0"])
    assert np.all(q0 >= robot.lower) and np.all(q0 <= robot.upper)
    assert rec["robot"]["scale"] > 0 and set(rec["robot"]["point_pairs"]) == set(robot.point_names)
    assert rec["input"] == {"kind": "keypoints", "source": "kp.npy"}
    for key in ("aperture_r", "spread_r"):
        assert -1.0 <= rec["fidelity"][key] <= 1.0
    assert rec["fidelity"]["robot_thumb"] in robot.point_names
    assert "synergies_k" not in rec and "reconstruction_error_rad" not in rec

    assert f"{T} frames, {len(LOST)} held" in stdout and str(out) in stdout
    assert "modular" in stdout and "object" in stdout


def _check_synergy_arrays(a: dict[str, np.ndarray], k: int, angles: bool = False) -> None:
    held = _lost_mask()
    np.testing.assert_array_equal(a["held"], held)
    assert a["q_h"].shape == (T, 20) and a["z"].shape == (T, k)
    assert np.isnan(a["q_h"][held]).all() and np.isfinite(a["q_h"][~held]).all()
    assert np.isnan(a["z"][held]).all() and np.isfinite(a["z"][~held]).all()
    model = HandFit().hand
    basis = default_synergies().for_hand(model)
    S_k = basis.S[:, :k]
    mean = np.clip(basis.mean, model.lower, model.upper)
    if angles:
        # z is the projection of the posture on the first k synergies: the residual of
        # q_h - mean - S_k z is orthogonal to every one of them
        residual = a["q_h"][~held] - mean - a["z"][~held] @ S_k.T
        np.testing.assert_allclose(residual @ S_k, 0.0, atol=1e-8)
    else:
        # z is fitted to the keypoints inside the joint limits (to daqp's primal feasibility
        # tolerance, 1e-6 by default)
        q = mean + a["z"][~held] @ S_k.T
        assert np.all(q >= model.lower - 2e-6) and np.all(q <= model.upper + 2e-6)


def test_synergies_route_from_keypoints(capsys, tmp_path, data):
    out = tmp_path / "syn"
    stdout, _ = retarget(
        capsys, "--robot", "modular", "--keypoints", data["kp.npy"], "--fps", "30",
        "--route", "synergies", "--out", out,
    )  # fmt: skip
    assert sorted(p.name for p in out.iterdir()) == OUTPUTS
    a = arrays(out)
    assert_valid_q_r(a["q_r"], "modular")
    np.testing.assert_array_equal(a["keypoints"], data.keypoints)
    _check_synergy_arrays(a, 5)
    rec = record(out)
    assert rec["route"] == "synergies" and rec["synergies_k"] == 5
    assert rec["frames"] == T and rec["frames_held"] == len(LOST)
    err = rec["reconstruction_error_rad"]
    assert 0 <= err["median"] <= err["max"] < 1.0
    assert "synergies" in stdout


def test_joint_angles_take_the_synergies_route_on_allegro(capsys, tmp_path, data):
    out = tmp_path / "angles"
    retarget(
        capsys, "--robot", "allegro_right", "--joint-angles", data["ang.npy"], "--fps", "30",
        "--out", out,
    )  # fmt: skip
    assert sorted(p.name for p in out.iterdir()) == OUTPUTS
    a = arrays(out)
    assert_valid_q_r(a["q_r"], "allegro_right")
    assert tuple(a["robot_joints"]) == tuple(load_hand("allegro_right").joint_names)
    np.testing.assert_array_equal(a["angles"], data.angles)
    assert "keypoints" not in a
    _check_synergy_arrays(a, 5, angles=True)
    held = _lost_mask()
    np.testing.assert_array_equal(a["q_h"][~held], data.angles[~held])  # no fit for angles
    rec = record(out)
    assert rec["route"] == "synergies" and rec["settings"]["route"] == "synergies"
    assert rec["input"]["kind"] == "angles" and rec["frames_held"] == len(LOST)
    assert rec["inputs"]["joint_angles"] == str(data["ang.npy"])
    assert rec["robot"]["name"] == "allegro_right" and len(rec["robot"]["joints"]) == 16


def test_csv_inputs_read_by_column_and_time_column(capsys, tmp_path, data):
    """Angles in a CSV with shuffled, named columns drive the robot exactly as the .npy does;
    keypoints in a CSV with a t column take their times from it (no --fps needed)."""
    retarget(capsys, "--robot", "modular", "--joint-angles", data["ang.npy"], "--fps", "30",
             "--out", tmp_path / "npy")  # fmt: skip
    retarget(capsys, "--robot", "modular", "--joint-angles", data["ang.csv"],
             "--out", tmp_path / "csv")  # fmt: skip
    a_npy, a_csv = arrays(tmp_path / "npy"), arrays(tmp_path / "csv")
    np.testing.assert_allclose(a_csv["angles"], data.angles, atol=1e-12)
    np.testing.assert_allclose(a_csv["q_r"], a_npy["q_r"], atol=1e-9)

    retarget(capsys, "--robot", "modular", "--keypoints", data["kp_t.csv"], "--out", tmp_path / "k")
    retarget(capsys, "--robot", "modular", "--keypoints", data["kp.npz"], "--fps", "30",
             "--out", tmp_path / "z")  # fmt: skip
    a_kcsv, a_npz = arrays(tmp_path / "k"), arrays(tmp_path / "z")
    np.testing.assert_allclose(a_kcsv["t"], data.t + 0.25)
    np.testing.assert_allclose(a_kcsv["q_r"], a_npz["q_r"], atol=1e-9)
    assert record(tmp_path / "k")["frames_held"] == len(LOST)


def test_fps_and_a_t_column_must_agree(capsys, tmp_path, data):
    """A t column and an --fps that disagree are refused (one of them is wrong); agreeing, the
    file's times are used; retarget.json records the rate used and where it came from."""
    out = tmp_path / "run"
    code, stdout, err = run(capsys, "retarget", "--robot", "modular", "--keypoints",
                            data["kp_t.csv"], "--fps", "25", "--out", out)  # fmt: skip
    assert code == 2 and stdout == "" and len(err.splitlines()) == 1, err
    assert "30 frames/s" in err and "fps 25" in err and "drop fps (--fps)" in err
    assert not out.exists()
    retarget(capsys, "--robot", "modular", "--keypoints", data["kp_t.csv"], "--fps", "30",
             "--out", out)  # fmt: skip
    assert record(out)["frame_rate"] == {"fps": 30.0, "from": "the t column of kp_t.csv"}
    np.testing.assert_allclose(arrays(out)["t"], data.t + 0.25)
    retarget(capsys, "--robot", "modular", "--keypoints", data["kp.npy"], "--fps", "30",
             "--out", tmp_path / "b")  # fmt: skip
    assert record(tmp_path / "b")["frame_rate"] == {"fps": 30.0, "from": "fps"}


def test_nan_only_in_untracked_landmarks_is_held_by_the_synergies_route_only(
    capsys, tmp_path, data
):
    """The object route needs only the tracked tips; the synergies route fits all 21 points."""
    retarget(capsys, "--robot", "modular", "--keypoints", data["partial.npy"], "--fps", "30",
             "--out", tmp_path / "o")  # fmt: skip
    retarget(capsys, "--robot", "modular", "--keypoints", data["partial.npy"], "--fps", "30",
             "--route", "synergies", "--out", tmp_path / "s")  # fmt: skip
    assert record(tmp_path / "o")["frames_held"] == 0
    assert record(tmp_path / "s")["frames_held"] == 2
    np.testing.assert_array_equal(np.flatnonzero(arrays(tmp_path / "s")["held"]), [10, 11])


def test_nan_measures_are_written_as_null(capsys, tmp_path, data):
    """Three frames have no third difference: the jerk is NaN, written as JSON null."""
    out = tmp_path / "short"
    stdout, _ = retarget(
        capsys, "--robot", "modular", "--keypoints", data["short.npy"], "--fps", "30", "--out", out
    )
    text = (out / "retarget.json").read_text()
    assert "NaN" not in text and "Infinity" not in text
    rec = record(out)
    assert rec["frames"] == 3 and rec["fidelity"]["jerk"] is None
    assert "3 frames, 0 held" in stdout


def test_a_hand_that_never_moves_has_no_correlation(capsys, tmp_path, data):
    out = tmp_path / "still"
    stdout, _ = retarget(
        capsys, "--robot", "modular", "--keypoints", data["still.npy"], "--fps", "30", "--out", out
    )
    fid = record(out)["fidelity"]
    assert fid["aperture_r"] is None and fid["spread_r"] is None
    assert "aperture r n/a" in stdout and "spread r n/a" in stdout


# ---------------------------------------------------------------------------- outputs, options


def test_html_view(capsys, tmp_path, data):
    html = tmp_path / "pages" / "rt.html"
    stdout, _ = retarget(
        capsys, "--robot", "modular", "--keypoints", data["kp.npy"], "--fps", "30",
        "--out", tmp_path / "run", "--html", html,
    )  # fmt: skip
    assert html.is_file()
    text = html.read_text()
    assert text.lstrip().startswith("<!DOCTYPE html>") and "</html>" in text
    assert "modular" in text
    assert f"view: {html}" in stdout
    assert sorted(p.name for p in (tmp_path / "run").iterdir()) == OUTPUTS
    assert [p.name for p in html.parent.iterdir()] == ["rt.html"]  # no temporary file left


def test_quiet_drops_the_notes_of_a_urdf_hand(capsys, tmp_path, data):
    """A URDF path is loaded like the built-in hand; its notes go to stderr, not with --quiet."""
    argv = ["--robot", GOOD_URDF, "--keypoints", data["kp.npy"], "--fps", "30"]
    _, err = retarget(capsys, *argv, "--out", tmp_path / "loud")
    assert "synergy-kin: modular:" in err
    _, err = retarget(capsys, *argv, "--out", tmp_path / "quiet", "--quiet")
    assert err == ""
    a = arrays(tmp_path / "quiet")
    assert_valid_q_r(a["q_r"], "modular")
    assert record(tmp_path / "quiet")["inputs"]["robot"] == str(GOOD_URDF)


def test_quiet_prints_only_the_summary(capsys, tmp_path, data):
    """As ``map``: --quiet drops the notes and the progress bar; the one summary line stays."""
    stdout, err = retarget(
        capsys, "--robot", "modular", "--keypoints", data["kp.npy"], "--fps", "30",
        "--out", tmp_path / "q", "--quiet",
    )  # fmt: skip
    assert (tmp_path / "q" / "retarget.json").is_file()
    assert len(stdout.splitlines()) == 1 and "outputs in" in stdout and err == ""


def test_config_file_in_place_of_robot(capsys, tmp_path, data):
    cfg = tmp_path / "hand.toml"
    code, _, err = run(capsys, "inspect", "modular", "--write-config", cfg)
    assert code == 0, err
    out = tmp_path / "cfg"
    retarget(capsys, "--config", cfg, "--keypoints", data["kp.npy"], "--fps", "30", "--out", out)
    assert_valid_q_r(arrays(out)["q_r"], "modular")
    assert record(out)["inputs"]["robot"] == str(cfg)


@pytest.mark.parametrize("calibration", ["first", "open", "7"])
def test_calibrations(capsys, tmp_path, data, calibration):
    out = tmp_path / "cal"
    retarget(capsys, "--robot", "modular", "--keypoints", data["kp.npy"], "--fps", "30",
             "--calibration", calibration, "--no-pinch", "--no-collisions",
             "--out", out)  # fmt: skip
    rec, a = record(out), arrays(out)
    robot = load_hand("modular")
    assert_valid_q_r(a["q_r"], "modular")
    assert str(rec["settings"]["calibration"]) == calibration
    if calibration == "open":
        np.testing.assert_allclose(rec["robot"]["q0"], open_configuration(robot.lower, robot.upper))
    assert rec["calibration"] == {"first": "first", "open": "open", "7": "given frame"}[calibration]
    if calibration == "first":  # the robot starts at the calibration posture, the targets there
        np.testing.assert_allclose(a["q_r"][0], rec["robot"]["q0"], atol=1e-6)


def test_human_keypoints_option(capsys, tmp_path, data):
    from synergy_kin.human.landmarks import LANDMARKS

    base = ["--robot", "modular", "--keypoints", data["kp.npy"], "--fps", "30"]
    retarget(capsys, *base, "--out", tmp_path / "default")
    # the default: the tips of the robot's fingers, finger by finger
    pairs = record(tmp_path / "default")["robot"]["point_pairs"]
    paired = ",".join(str(LANDMARKS.index(h)) for h, _ in pairs.values())
    hows = [how for _, how in pairs.values()]
    assert all(how == "[point_pairs]" or how.startswith("same finger") for how in hows)
    retarget(capsys, *base, "--human-keypoints", paired, "--out", tmp_path / "tips")
    retarget(capsys, *base, "--human-keypoints", "0,4,8", "--out", tmp_path / "three")
    default, tips, three = (arrays(tmp_path / n) for n in ("default", "tips", "three"))
    np.testing.assert_array_equal(tips["q_r"], default["q_r"])
    np.testing.assert_array_equal(tips["center_h"], default["center_h"])
    # the human object is fitted to other points: it is elsewhere
    ok = ~_lost_mask()
    assert np.isfinite(three["center_h"][ok]).all()
    assert not np.allclose(three["center_h"][ok], default["center_h"][ok], atol=1e-3)
    assert_valid_q_r(three["q_r"], "modular")
    assert not np.allclose(three["q_r"], default["q_r"])
    assert record(tmp_path / "three")["settings"]["human_keypoints"] == [0, 4, 8]


def test_left_hand_is_mirrored(capsys, tmp_path, data):
    base = ["--robot", "modular", "--fps", "30"]
    retarget(capsys, *base, "--keypoints", data["kp.npy"], "--out", tmp_path / "right")
    retarget(capsys, *base, "--keypoints", data["left.npy"], "--left", "--out", tmp_path / "left")
    retarget(capsys, *base, "--keypoints", data["left.npy"], "--out", tmp_path / "unmirrored")
    right, left, raw = (arrays(tmp_path / n) for n in ("right", "left", "unmirrored"))
    np.testing.assert_allclose(left["q_r"], right["q_r"], atol=1e-9)
    assert not np.allclose(raw["q_r"], right["q_r"], atol=1e-3)  # --left does something
    assert record(tmp_path / "left")["settings"]["left"] is True


def test_rotation_brings_keypoints_into_the_keypoint_frame(capsys, tmp_path, data):
    base = ["--robot", "modular", "--fps", "30"]
    text = ",".join(f"{v:.17g}" for v in data.rotation.ravel())
    retarget(capsys, *base, "--keypoints", data["kp.npy"], "--out", tmp_path / "plain")
    retarget(capsys, *base, "--keypoints", data["rotated.npy"], f"--rotation={text}",
             "--out", tmp_path / "rot")  # fmt: skip
    retarget(capsys, *base, "--keypoints", data["rotated.npy"], "--out", tmp_path / "raw")
    plain, rot, raw = (arrays(tmp_path / n) for n in ("plain", "rot", "raw"))
    np.testing.assert_allclose(rot["q_r"], plain["q_r"], atol=1e-9)
    assert not np.allclose(raw["q_r"], plain["q_r"], atol=1e-3)
    np.testing.assert_allclose(record(tmp_path / "rot")["settings"]["rotation"],
                               data.rotation.ravel(), rtol=0, atol=0)  # fmt: skip


def test_synergies_k(capsys, tmp_path, data):
    out = tmp_path / "k3"
    retarget(capsys, "--robot", "modular", "--keypoints", data["kp.npy"], "--fps", "30",
             "--route", "synergies", "--synergies-k", "3", "--out", out)  # fmt: skip
    a = arrays(out)
    _check_synergy_arrays(a, 3)
    rec = record(out)
    assert rec["synergies_k"] == 3 and rec["settings"]["synergies_k"] == 3


def test_dls_solver(capsys, tmp_path, data):
    out = tmp_path / "dls"
    stdout, _ = retarget(capsys, "--robot", "allegro_right", "--keypoints", data["kp.npy"],
                         "--fps", "30", "--solver", "dls", "--out", out)  # fmt: skip
    rec, a = record(out), arrays(out)
    assert rec["solver"] == "dls" and rec["settings"]["solver"] == "dls"
    assert "dls" in stdout
    # dls ignores the joint limits (README): retarget.json must say whether they held
    robot = load_hand("allegro_right")
    q_r = a["q_r"]
    assert q_r.shape == (T, robot.nq) and np.isfinite(q_r).all()
    inside = bool(np.all((q_r >= robot.lower - 1e-9) & (q_r <= robot.upper + 1e-9)))
    assert rec["within_limits"] is inside


@pytest.mark.parametrize("as_file", [False, True])
def test_robot_q0(capsys, tmp_path, data, as_file):
    robot = load_hand("modular")
    q0 = robot.lower + 0.4 * (robot.upper - robot.lower)
    assert (
        not np.allclose(q0, robot.start) and q0[0] < 0
    )  # "=": argparse takes -0.3,... for an option
    text = ",".join(f"{v:.17g}" for v in q0)
    if as_file:
        (tmp_path / "q0.csv").write_text(text + "\n")
        text = str(tmp_path / "q0.csv")
    out = tmp_path / "q0"
    retarget(capsys, "--robot", "modular", "--keypoints", data["kp.npy"], "--fps", "30",
             f"--robot-q0={text}", "--calibration", "first", "--no-pinch", "--no-collisions",
             "--out", out)  # fmt: skip
    np.testing.assert_allclose(record(out)["robot"]["q0"], q0)
    q_r = arrays(out)["q_r"]
    assert_valid_q_r(q_r, "modular")
    np.testing.assert_allclose(q_r[0], q0, atol=1e-6)


def test_a_failed_run_keeps_the_previous_output(capsys, tmp_path, data):
    out = tmp_path / "run"
    retarget(capsys, "--robot", "modular", "--keypoints", data["kp.npy"], "--fps", "30",
             "--out", out)  # fmt: skip
    before = (out / "retarget.json").read_bytes()
    code, _, err = run(capsys, "retarget", "--robot", "modular", "--keypoints",
                       data["mm.npy"], "--fps", "30", "--out", out)  # fmt: skip
    assert code == 2 and len(error_lines(err)) == 1
    assert (out / "retarget.json").read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]


def test_output_path_that_is_a_file(capsys, tmp_path, data):
    taken = tmp_path / "taken"
    taken.write_text("a file")
    code, stdout, err = run(capsys, "retarget", "--robot", "modular", "--keypoints",
                            data["kp.npy"], "--fps", "30", "--out", taken)  # fmt: skip
    assert code == 2 and stdout == ""
    lines = err.splitlines()
    assert len(lines) == 1 and "is a file" in lines[0]
    assert taken.read_text() == "a file"


# ----------------------------------------------------------------------------------- bad inputs

KP = ["--keypoints", "{kp.npy}", "--fps", "30"]
BAD = {  # name: (argv after `retarget --robot modular`, fragments of the one-line message)
    "missing file": (["--keypoints", "{missing.npy}", "--fps", "30"], ["missing.npy", "not found"]),
    "wrong suffix": (["--keypoints", "{kp.json}", "--fps", "30"], ["kp.json", ".json"]),
    "pickle suffix": (["--keypoints", "{kp.pkl}", "--fps", "30"], ["kp.pkl", "pickled"]),
    "pickled npy": (["--keypoints", "{object.npy}", "--fps", "30"],
                    ["object.npy", "cannot read", "Python objects", "never unpickled"]),
    "text as npy": (["--keypoints", "{text.npy}", "--fps", "30"],
                    ["text.npy", "not a NumPy .npy", "looks like text: '0.1,0.2,0.3'", ".csv"]),
    "text as npz": (["--keypoints", "{text.npz}", "--fps", "30"],
                    ["text.npz", "not a NumPy .npz", "looks like text", ".csv"]),
    "centimetres": (["--keypoints", "{cm.npy}", "--fps", "30"], ["centimetres", "divide by 100"]),
    "shape T,20,3": (["--keypoints", "{twenty.npy}", "--fps", "30"], [f"({T}, 20, 3)", "21"]),
    "millimetres": (["--keypoints", "{mm.npy}", "--fps", "30"], ["millimetres", "by 1000"]),
    "angles as keypoints": (["--keypoints", "{ang.npy}", "--fps", "30"], [f"({T}, 20)"]),
    "keypoints as angles": (["--joint-angles", "{kp.npy}", "--fps", "30"], [f"({T}, 21, 3)"]),
    "both inputs": ([*KP, "--joint-angles", "{ang.npy}"], ["--keypoints", "--joint-angles"]),
    "no input": (["--fps", "30"], ["--keypoints", "--joint-angles"]),
    "no fps": (["--keypoints", "{kp.npy}"], ["fps"]),
    "fps 0": (["--keypoints", "{kp.npy}", "--fps", "0"], ["--fps", "'0'"]),
    "fps -1": (["--keypoints", "{kp.npy}", "--fps", "-1"], ["--fps", "'-1'"]),
    "fps nan": (["--keypoints", "{kp.npy}", "--fps", "nan"], ["--fps", "'nan'"]),
    "route bogus": ([*KP, "--route", "bogus"], ["--route", "bogus"]),
    "landmark twice": ([*KP, "--human-keypoints", "4,4"], ["[4, 4]", "repeat"]),
    "landmark 99": ([*KP, "--human-keypoints", "4,99"], ["[4, 99]", "0-20"]),
    "no landmarks": ([*KP, "--human-keypoints", ""], ["--human-keypoints"]),
    "one landmark": ([*KP, "--human-keypoints", "8"], ["[8]", "two or more"]),
    "landmark 4.5": ([*KP, "--human-keypoints", "4.5,8"], ["--human-keypoints", "4.5,8"]),
    "rotation 8 numbers": ([*KP, "--rotation", "1,0,0,0,1,0,0,0"], ["--rotation", "9", "8"]),
    "rotation scaled": ([*KP, "--rotation", "2,0,0,0,1,0,0,0,1"], ["rotation matrix"]),
    "rotation mirror": ([*KP, "--rotation=-1,0,0,0,1,0,0,0,1"], ["rotation matrix", "det"]),
    "rotation nan": ([*KP, "--rotation", "1,0,0,0,1,0,0,0,nan"], ["--rotation", "NaN"]),
    "synergies-k 0": ([*KP, "--route", "synergies", "--synergies-k", "0"], ["--synergies-k", "0"]),
    "synergies-k 99": ([*KP, "--route", "synergies", "--synergies-k", "99"], ["synergies_k", "99"]),
    "unknown robot": ([*KP, "--robot", "shadow"], ["shadow", "not a built-in name"]),
    "angles on object route": (
        ["--joint-angles", "{ang.npy}", "--fps", "30", "--route", "object"],
        ["synergies route", "--route object"],
    ),
    "unknown angle column": (["--joint-angles", "{ang_badcol.csv}"], ["thumb_j9", "thumb_j4"]),
    "calibration bogus": ([*KP, "--calibration", "bogus"], ["--calibration", "bogus"]),
    "calibration past end": ([*KP, "--calibration", str(T)], ["--calibration", f"0..{T - 1}"]),
    "calibration lost": ([*KP, "--calibration", str(LOST[0])], ["--calibration", "NaN"]),
    "robot-q0 length": ([*KP, "--robot-q0", "0.1,0.2"], ["(9,)"]),
    "robot-q0 limits": ([*KP, "--robot-q0", ",".join(["3"] * 9)], ["outside"]),
    "unknown solver": ([*KP, "--solver", "lsq"], ["--solver", "lsq"]),
}


@pytest.mark.parametrize("case", list(BAD))
def test_bad_input_gives_one_line_exit_2_and_leaves_nothing(capsys, tmp_path, data, case):
    extra, fragments = BAD[case]
    work = tmp_path / "work"
    work.mkdir()
    argv = ["retarget", "--robot", "modular"]
    argv += [_fill(a, data) for a in extra]
    argv += ["--out", work / "out", "--html", work / "view.html"]
    code, stdout, err = run(capsys, *argv)
    assert code == 2, err
    assert "Traceback" not in err and stdout == ""
    lines = err.splitlines()
    assert len(lines) == 1 and lines == error_lines(err), err
    for fragment in fragments:
        assert fragment in lines[0], (fragment, lines[0])
    assert "allow_pickle" not in lines[0]  # numpy's advice: this project never unpickles
    assert list(work.iterdir()) == []  # no output directory, HTML file or temporary


def _fill(template: str, data: Data) -> str:
    """An argument template with its ``{file}`` placeholders replaced by the recordings' paths."""
    return re.sub(r"\{([^{}]+)\}", lambda m: str(data[m.group(1)]), template)


def test_refused_run_creates_no_parent_directories(capsys, tmp_path, data):
    code, _, err = run(
        capsys, "retarget", "--robot", "modular", "--keypoints", data["missing.npy"],
        "--fps", "30", "--out", tmp_path / "new" / "run", "--html", tmp_path / "pages" / "v.html",
    )  # fmt: skip
    assert code == 2 and len(error_lines(err)) == 1
    assert list(tmp_path.iterdir()) == []


def test_the_summary_says_the_pinch_in_frames_and_a_percentage(capsys, tmp_path):
    """"pinch closed in 25 of 27 frames (93 %)": counts of retarget.json's pinch, not its share
    written as if it were a count ("0.93 of 27 frames")."""
    kp, _ = synthetic_recording("pinch", seconds=1.0, fps=FPS, dropped=0.0, seed=3)
    frames = kp.frames.copy()
    # the synthetic pinch stops 4-5 cm short: its second half brought to 1 cm, index tip (8)
    # toward thumb tip (4), so that some frames are pinches
    gap = frames[15:, 8] - frames[15:, 4]
    frames[15:, 8] = frames[15:, 4] + 0.01 * gap / np.linalg.norm(gap, axis=1, keepdims=True)
    np.save(tmp_path / "pinch.npy", frames)
    out = tmp_path / "run"
    code, stdout, err = run(capsys, "retarget", "--robot", "modular", "--keypoints",
                            tmp_path / "pinch.npy", "--fps", "30", "--out", out)  # fmt: skip
    assert code == 0, err
    pinch = json.loads((out / "retarget.json").read_text())["fidelity"]["pinch"]
    frames = int(pinch["frames"])
    assert frames > 1
    closed = round(pinch["closed"] * frames)
    assert abs(closed - pinch["closed"] * frames) < 1e-9  # a share of whole frames
    assert f"pinch closed in {closed} of {frames} frames (" in stdout, stdout
    assert re.search(rf"pinch closed in {closed} of {frames} frames \(\d+ %\)", stdout)


@pytest.mark.parametrize(
    ("closed", "frames", "said"),
    [(25, 27, "25 of 27 frames (93 %)"), (0, 5, "0 of 5 frames (0 %)"),
     (1, 1, "1 of 1 frame (100 %)"), (249, 250, "249 of 250 frames (99 %)"),
     (1, 250, "1 of 250 frames (1 %)")],
)  # fmt: skip
def test_the_pinch_share_is_never_rounded_to_all_or_none(closed, frames, said):
    from synergy_kin.cli.retarget import pinch_closed

    assert pinch_closed({"frames": float(frames), "closed": closed / frames}) == (
        f"pinch closed in {said}"
    )
