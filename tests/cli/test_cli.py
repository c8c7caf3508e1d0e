"""The command line as a user runs it: the main job (map), inspect, quality, the compile notice."""

from __future__ import annotations

import json
import sys

import numpy as np
import pytest
from cli_cases import GOOD_URDF, run


def test_map_writes_the_documented_outputs(capsys, tmp_path):
    out = tmp_path / "run"
    code, stdout, err = run(
        capsys,
        "map",
        "--robot",
        "modular",
        "--zdot",
        "1.0,0.5",
        "--duration",
        "0.2",
        "--dt",
        "0.01",
        "--out",
        out,
    )
    assert code == 0, err
    assert sorted(p.name for p in out.iterdir()) == [
        ".synergy_kin_output",
        "joints.png",
        "mapping.json",
        "trajectory.npz",
        "trajectory.png",
    ]
    record = json.loads((out / "mapping.json").read_text())
    assert record["method"] == "ellipsoid" and record["solver"] == "dls"
    S_r = np.array(record["S_r"])
    assert S_r.shape == (9, 2) and record["S_r_rows"][0] == "f1_j1"
    assert record["k_sc"] > 0 and "versions" in record and "pin" in record["versions"]
    assert record["virtual_object_robot"]["kind"] == "ellipsoid"
    with np.load(out / "trajectory.npz") as data:
        assert data["q_r"].shape == (21, 9) and data["t"][-1] == pytest.approx(0.2)
    assert str(out) in stdout
    assert [p.name for p in tmp_path.iterdir()] == ["run"]  # no temporary left behind
    marker = json.loads((out / ".synergy_kin_output").read_text())
    assert marker["command"] == "map" and marker["version"] == record["versions"]["synergy_kin"]
    assert marker["files"] == ["joints.png", "mapping.json", "trajectory.npz", "trajectory.png"]
    assert marker["time"].endswith("Z")


def test_map_single_synergy_and_time_series(capsys, tmp_path):
    code, _, err = run(
        capsys,
        "map",
        "--robot",
        "dlr_hit2",
        "--synergy",
        "2",
        "--rate",
        "0.5",
        "--method",
        "sphere",
        "--solver",
        "qp",
        "--duration",
        "0.1",
        "--out",
        tmp_path / "a",
    )
    assert code == 0, err
    series = tmp_path / "zdot.csv"
    np.savetxt(series, np.tile([0.5, 0.2, 0.1], (7, 1)), delimiter=",")
    code, _, err = run(
        capsys,
        "map",
        "--robot",
        "allegro_right",
        "--zdot",
        series,
        "--method",
        "fingertip",
        "--out",
        tmp_path / "b",
    )
    assert code == 0, err
    with np.load(tmp_path / "b" / "trajectory.npz") as data:
        assert data["q_r"].shape == (8, 16)


def test_inspect_and_write_config_round_trip(capsys, tmp_path):
    cfg = tmp_path / "hand.toml"
    code, stdout, err = run(capsys, "inspect", GOOD_URDF, "--write-config", cfg)
    assert code == 0, err
    assert "f1_tip" in stdout and "9 DoF" in stdout and "minimum enclosing sphere" in stdout
    assert "f1_j1" in stdout and "[-1.571,  1.571]" in stdout
    code, _, err = run(
        capsys, "map", "--config", cfg, "--out", tmp_path / "m", "--duration", "0.05"
    )
    assert code == 0, err


def test_inspect_prints_joint_types_axes_and_finger_names(capsys):
    code, stdout, err = run(capsys, "inspect", "allegro_right")
    assert code == 0, err
    assert "JointModel" not in stdout
    assert "joint_0.0" in stdout and "revolute about (0, 0, 1)" in stdout
    assert "link_15.0_tip (thumb):" in stdout and "link_3.0_tip (index):" in stdout
    assert "fingers: thumb link_15.0_tip, index link_3.0_tip" in stdout


def test_write_config_templates_pair_by_finger_and_drive_the_baselines(capsys, tmp_path):
    """A URDF without tables: the config's [joint_to_joint] and [point_pairs] are TOML entries
    paired by finger (the modular URDF alone: its frame estimated, f3 taken as its thumb)."""
    from synergy_kin.hands import read_config

    cfg = tmp_path / "hand.toml"
    code, stdout, err = run(capsys, "inspect", GOOD_URDF, "--write-config", cfg)
    assert code == 0, err
    text = cfg.read_text()
    assert '= "index_j2"' in text and '# "' not in text.split("[joint_to_joint]")[1]
    config = read_config(cfg)
    assert set(config.joint_to_joint) == {f"f{i}_j{k}" for i in (1, 2, 3) for k in (1, 2, 3)}
    assert sorted(config.joint_to_joint.values()) == sorted(
        f"{f}_j{k}" for f in ("thumb", "index", "middle") for k in (2, 3, 4)
    )
    tips = {config.point_pairs[t] for t in ("f1_tip", "f2_tip", "f3_tip")}
    assert tips == {"thumb_tip", "index_tip", "middle_tip"}
    by_joint = {v.split("_")[0] for k, v in config.joint_to_joint.items() if k.startswith("f3")}
    assert by_joint == {config.point_pairs["f3_tip"].removesuffix("_tip")}  # the same finger
    for method in ("joint_to_joint", "fingertip"):
        out = tmp_path / method
        code, _, err = run(capsys, "map", "--config", cfg, "--method", method,
                           "--duration", "0.05", "--out", out)  # fmt: skip
        assert code == 0, err
    record = json.loads((tmp_path / "fingertip" / "mapping.json").read_text())
    assert record["method_choices"]["point_pairs"] == config.point_pairs
    assert set(record["method_choices"]["point_pairs_from"].values()) == {"[point_pairs]"}


def test_the_fingertip_pairs_are_printed_and_recorded(capsys, tmp_path):
    argv = ["map", "--robot", "allegro_right", "--method", "fingertip", "--duration", "0.05",
            "--robot-points", "link_3.0_tip,link_7.0_tip,link_11.0_tip,link_15.0_tip"]  # fmt: skip
    code, _, err = run(capsys, *argv, "--out", tmp_path / "a")
    assert code == 0, err
    (note,) = [ln for ln in err.splitlines() if "fingertip pairs" in ln]
    assert "link_3.0_tip <- index_tip (same finger: index)" in note
    assert "link_15.0_tip <- thumb_tip (same finger: thumb)" in note
    record = json.loads((tmp_path / "a" / "mapping.json").read_text())
    assert record["method_choices"]["point_pairs"]["link_3.0_tip"] == "index_tip"
    code, _, err = run(capsys, *argv, "--out", tmp_path / "b", "--quiet")
    assert code == 0 and "fingertip pairs" not in err


def test_quality_command_writes_the_report(capsys, tmp_path):
    code, stdout, err = run(capsys, "quality", "--out", tmp_path / "q", "--no-fig4")
    assert code == 0, err
    text = (tmp_path / "q" / "quality_report.md").read_text()
    assert "Syn [1-3]" in text and "mu" in text


def test_a_compilation_is_announced_once_on_a_terminal_and_in_a_log(monkeypatch):
    import io

    from synergy_kin.cli import console as cli

    class Terminal(io.StringIO):
        def isatty(self) -> bool:
            return True

    for stream, quiet, lines in ((Terminal(), False, 1), (io.StringIO(), False, 1),
                                 (io.StringIO(), True, 0)):  # fmt: skip
        monkeypatch.setattr(sys, "stderr", stream)
        notice = cli.CompileNotice()
        notice.quiet = quiet
        for _ in range(3):  # numba reports every function it compiles
            notice.on_start("meb_few")
        assert stream.getvalue().count("\n") == lines
        assert lines == 0 or stream.getvalue().startswith("synergy-kin: compiling meb_few")
