"""The README's Python examples run as written."""

from __future__ import annotations

import re

import numpy as np
from conftest import ROOT


def python_blocks() -> list[str]:
    text = (ROOT / "README.md").read_text()
    return re.findall(r"```python\n(.*?)```", text, flags=re.S)


def test_readme_starts_with_the_two_commands():
    text = (ROOT / "README.md").read_text()
    commands = re.findall(r"```(?:sh|bash)\n(.*?)```", text, flags=re.S)
    first = commands[0].split("\n")
    assert [ln for ln in first if ln.strip()] == ["make demo", "make test"]


def test_readme_python_examples_run(tmp_path, monkeypatch):
    blocks = python_blocks()
    assert blocks, "the README has no Python example"
    monkeypatch.chdir(tmp_path)
    for block in blocks:
        # run as a script: a block's work under `if __name__ == "__main__":` runs too
        exec(compile(block, "README.md", "exec"), {"__name__": "__main__"})


def shell_blocks() -> list[str]:
    text = (ROOT / "README.md").read_text()
    return re.findall(r"```sh\n(.*?)```", text, flags=re.S)


def _run_commands(block: str, cwd, python: str | None = None, env: dict | None = None) -> None:
    """Run each ``synergy-kin`` line of a README block as the command (with ``python``'s
    installation of synergy_kin: the test's own by default; ``env`` added to the environment)."""
    import os
    import shlex
    import subprocess
    import sys

    for line in block.splitlines():
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        argv = shlex.split(line)
        assert argv[0] == "synergy-kin", line
        if argv[1] == "view" and "--html" not in argv:
            continue  # a live server runs until stopped; tests/viz/ covers it
        if "--camera" in argv:
            continue  # no camera here; tests/cli/test_cli_camera.py replays one
        proc = subprocess.run(
            [python or sys.executable, "-m", "synergy_kin.cli", *argv[1:]],
            cwd=cwd,
            env={**os.environ, **(env or {})},
            capture_output=True,
            text=True,
            timeout=300,
        )
        assert proc.returncode == 0, f"{line}\n{proc.stderr}"


def test_readme_command_line_examples_run(tmp_path):
    blocks = shell_blocks()
    assert len(blocks) >= 3
    _run_commands(blocks[1], tmp_path)
    assert (tmp_path / "run" / "mapping.json").is_file()
    assert (tmp_path / "run2.html").is_file()
    assert (tmp_path / "quality" / "quality_report.md").is_file()


def test_readme_own_hand_commands_run_on_a_third_party_urdf(tmp_path):
    """The three commands of "Your own hand", on a URDF that is not the project's."""
    import shutil

    from synergy_kin.hands import example_robot_data_dir

    allegro = (
        example_robot_data_dir()
        / "example-robot-data"
        / "robots"
        / "allegro_hand_description"
        / "urdf"
        / "allegro_right_hand.urdf"
    )
    shutil.copy(allegro, tmp_path / "my_hand.urdf")
    block = next(b for b in shell_blocks() if "my_hand.urdf" in b)
    _run_commands(block, tmp_path)
    assert (tmp_path / "my_hand.toml").is_file()
    assert (tmp_path / "my_hand_run" / "trajectory.npz").is_file()
    assert (tmp_path / "my_hand.html").is_file()


def test_readme_synthetic_recording_has_the_dropped_frames_it_claims(tmp_path, monkeypatch):
    """The retarget example says its pinch has dropped frames, and prints the frames held."""
    monkeypatch.chdir(tmp_path)
    block = next(b for b in python_blocks() if "synthetic_recording(" in b)
    assert "dropped frames" in block and 'synthetic_recording("pinch", seconds=2.0)' in block
    scope: dict = {}
    exec(compile(block, "README.md", "exec"), scope)
    lost = np.isnan(scope["keypoints"].frames).all(axis=(1, 2))
    assert lost.sum() >= 1 and not lost[0]
    assert scope["traj"].held.sum() == lost.sum()  # each lost frame held its last target


def test_readme_retarget_commands_run(tmp_path, monkeypatch):
    """The retarget section: its Python example writes the recordings its commands read."""
    monkeypatch.chdir(tmp_path)
    block = next(b for b in python_blocks() if "sk.Retargeter" in b)
    exec(compile(block, "README.md", "exec"), {})
    _run_commands(next(b for b in shell_blocks() if "keypoints.npy" in b), tmp_path)
    for out in ("rt", "rt2", "rt3", "rt4"):
        assert (tmp_path / out / "trajectory.npz").is_file()
        assert (tmp_path / out / "retarget.json").is_file()
    assert (tmp_path / "rt.html").is_file()


def test_readme_video_commands_run_on_the_shared_video(tmp_path):
    """The video block, on the shared real video (as hand.mp4) with the shared model."""
    import json

    from video_cases import MODEL, VIDEO, need_video

    need_video()
    (tmp_path / "hand.mp4").symlink_to(VIDEO)
    block = next(b for b in shell_blocks() if "synergy-kin track" in b)
    _run_commands(block, tmp_path, env={"SYNERGY_KIN_HAND_MODEL": str(MODEL)})
    with np.load(tmp_path / "hand.npz") as rec:
        assert rec["keypoints"].shape == (621, 21, 3)
    assert (tmp_path / "hand_overlay.mp4").stat().st_size > 0
    for out in ("hand_rt", "hand_rt2"):
        summary = json.loads((tmp_path / out / "retarget.json").read_text())
        assert summary["frames"] == 621
    assert (tmp_path / "hand_rt2" / "keypoints.npz").is_file()
    assert (tmp_path / "hand_rt.html").is_file() and (tmp_path / "hand_rt2.mp4").is_file()


def test_readme_batch_example_and_commands_run(tmp_path, monkeypatch):
    """The dataset section: its Python example (the pool, a failed row) and its commands (a rerun
    that keeps every pair, a manifest, local Ray)."""
    from synergy_kin.datasets.summary import read_summary

    monkeypatch.chdir(tmp_path)
    block = next(b for b in python_blocks() if "retarget_many" in b)
    scope: dict = {"__name__": "__main__"}
    exec(compile(block, "README.md", "exec"), scope)
    rows = read_summary(tmp_path / "dataset_out" / "summary.csv")
    assert len(rows) == 14
    assert sorted(r["recording"] for r in rows if r["status"] == "failed") == ["in_mm", "in_mm"]
    _run_commands(next(b for b in shell_blocks() if "synergy-kin batch" in b), tmp_path)
    again = read_summary(tmp_path / "batch_out" / "summary.csv")
    assert len(again) == 12 and {r["status"] for r in again} == {"skipped"}  # the rerun's rows
    manifest = read_summary(tmp_path / "batch_manifest" / "summary.csv")
    assert [(r["recording"], r["robot"]) for r in manifest] == [
        ("pinch_tips", "allegro_right"), ("power", "modular")]  # fmt: skip
    assert len(read_summary(tmp_path / "batch_ray" / "summary.csv")) == 6
