"""The README's examples run as written, and it stays a README of the essentials.

Its ```python blocks are executed as scripts and the ``synergy-kin`` lines of its ```sh blocks run
as commands (a live server or a camera excepted; in this process, through the executable's
``synergy_kin.cli.main``: ``tests/test_wheel.py`` runs them as an installed wheel's processes);
each ```sh block is run by one test below, which checks what it writes. ``tests/test_docs.py``
does the same for ``docs/``.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import numpy as np
from command_line import run_in_process
from conftest import ROOT

README = ROOT / "README.md"
#: The README's length limit (issue 28): the details and results go to docs/.
MAX_LINES = 300


def fenced_blocks(path: Path = README) -> list[tuple[str, str]]:
    """Every fenced block of a Markdown file as (language, text), in order."""
    return re.findall(r"^```(\w*)\n(.*?)^```", path.read_text(), flags=re.S | re.M)


def python_blocks(path: Path = README) -> list[str]:
    return [text for lang, text in fenced_blocks(path) if lang == "python"]


def shell_blocks(path: Path = README) -> list[str]:
    return [text for lang, text in fenced_blocks(path) if lang == "sh"]


def command_lines(block: str) -> list[str]:
    """A shell block's commands, comments and blank lines dropped."""
    lines = (line.split("#", 1)[0].strip() for line in block.splitlines())
    return [line for line in lines if line]


def _run_commands(block: str, cwd, python: str | None = None, env: dict | None = None) -> list:
    """Run each ``synergy-kin`` line of a README block as the command, in ``cwd`` with ``env``
    added to the environment; returns each run as a ``subprocess.CompletedProcess`` (its exit
    code, stdout and stderr).

    Without ``python`` the commands run in this process (``synergy_kin.cli.main``, what the
    executable calls: what they do is tested here, not the process around them); with it, as
    processes of that interpreter's installation of synergy_kin (``tests/test_wheel.py``)."""
    import shlex
    import subprocess

    done = []
    for line in command_lines(block):
        argv = shlex.split(line)
        assert argv[0] == "synergy-kin", line
        if argv[1] == "view" and "--html" not in argv:
            continue  # a live server runs until stopped; tests/viz/ covers it
        if "--camera" in argv:
            continue  # no camera here; tests/cli/test_cli_camera.py replays one
        if python is None:
            proc = run_in_process(argv[1:], cwd, env)
        else:
            proc = subprocess.run(
                [python, "-m", "synergy_kin.cli", *argv[1:]],
                cwd=cwd,
                env={**os.environ, **(env or {})},
                capture_output=True,
                text=True,
                timeout=300,
            )
        assert proc.returncode == 0, f"{line}\n{proc.stderr}"
        done.append(proc)
    return done


def shell_block(*words: str) -> str:
    """The one ```sh block that holds every word."""
    (block,) = [b for b in shell_blocks() if all(w in b for w in words)]
    return block


def python_block(*words: str) -> str:
    """The one ```python block that holds every word."""
    (block,) = [b for b in python_blocks() if all(w in b for w in words)]
    return block


#: How each test below picks its ```sh block (the first block is the two set-up commands).
SHELL_BLOCKS = {
    "map": ("synergy-kin map --robot modular", "--out run2"),
    "hands": ("synergy-kin hands",),
    "own hand": ("my_hand.urdf",),
    "video": ("synergy-kin track",),
    "keypoints": ("keypoints.npy",),
    "batch": ("synergy-kin batch",),
    "synergies": ("synergy-kin synergies learn",),
    "quality": ("synergy-kin quality", "synergy-kin grasp"),
    "view": ("synergy-kin view --robot dlr_hit2",),
}


#: The ```python blocks that a test below runs with its own checks (the others: the first test).
PYTHON_BLOCKS = {
    "retarget": ("sk.Retargeter",),
    "batch": ("retarget_many",),
    "synergies": ("from_postures",),
}


def test_readme_starts_with_the_two_commands():
    commands = [text for lang, text in fenced_blocks() if lang in ("sh", "bash")]
    first = commands[0].split("\n")
    assert [ln for ln in first if ln.strip()] == ["make demo", "make test"]


def test_readme_is_short_and_keeps_its_results_in_docs():
    text = README.read_text()
    assert len(text.splitlines()) <= MAX_LINES
    assert "µs" not in text  # per-run timings are results: docs/benchmarks.md, docs/retargeting.md
    assert not re.search(r"^\|.*\|$", text, flags=re.M), "a table: results go to docs/"
    assert {lang for lang, _ in fenced_blocks()} == {"sh", "python"}


def test_every_readme_shell_block_is_run_by_a_test():
    blocks = shell_blocks()[1:]
    picked = [shell_block(*words) for words in SHELL_BLOCKS.values()]
    assert sorted(picked) == sorted(blocks)


def test_readme_names_the_shared_data_only_where_tests_use_it():
    """A user's clone has no ../shared: the README's examples use the user's own files or files
    the project makes; only the development notes name the shared data the tests use."""
    before, development = README.read_text().split("\n## Development\n")
    assert "../shared" not in before and "../shared" in development


def test_readme_python_examples_run(tmp_path, monkeypatch):
    """Every ```python block runs: here those that no test below runs with checks of its own."""
    checked = [python_block(*words) for words in PYTHON_BLOCKS.values()]
    blocks = [b for b in python_blocks() if b not in checked]
    assert blocks, "the README has no Python example"
    monkeypatch.chdir(tmp_path)
    for block in blocks:
        # run as a script: a block's work under `if __name__ == "__main__":` runs too
        exec(compile(block, "README.md", "exec"), {"__name__": "__main__"})


def test_readme_map_commands_run(tmp_path):
    _run_commands(shell_block(*SHELL_BLOCKS["map"]), tmp_path)
    assert (tmp_path / "run" / "mapping.json").is_file()
    assert (tmp_path / "run" / "trajectory.npz").is_file()
    assert (tmp_path / "run2.html").is_file()


def test_readme_hands_command_lists_the_builtin_hands(tmp_path):
    (proc,) = _run_commands(shell_block(*SHELL_BLOCKS["hands"]), tmp_path)
    for name in ("paradigmatic", "modular", "dlr_hit2", "allegro_right", "allegro_left"):
        assert re.search(rf"^{name}: \d+ DoF", proc.stdout, flags=re.M), name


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
    _run_commands(shell_block(*SHELL_BLOCKS["own hand"]), tmp_path)
    assert (tmp_path / "my_hand.toml").is_file()
    assert (tmp_path / "my_hand_run" / "trajectory.npz").is_file()
    assert (tmp_path / "my_hand.html").is_file()


def test_readme_synthetic_recording_has_the_dropped_frames_it_claims(tmp_path, monkeypatch):
    """The retarget example says its pinch has dropped frames, and prints the frames held."""
    monkeypatch.chdir(tmp_path)
    block = python_block(*PYTHON_BLOCKS["retarget"])
    assert "dropped frames" in block and 'synthetic_recording("pinch", seconds=2.0)' in block
    scope: dict = {}
    exec(compile(block, "README.md", "exec"), scope)
    lost = np.isnan(scope["keypoints"].frames).all(axis=(1, 2))
    assert lost.sum() >= 1 and not lost[0]
    assert scope["traj"].held.sum() == lost.sum()  # each lost frame held its last target


def test_readme_retarget_commands_run(tmp_path, monkeypatch):
    """The retarget section: its Python example writes the recordings its commands read."""
    monkeypatch.chdir(tmp_path)
    exec(compile(python_block(*PYTHON_BLOCKS["retarget"]), "README.md", "exec"), {})
    _run_commands(shell_block(*SHELL_BLOCKS["keypoints"]), tmp_path)
    for out in ("rt", "rt2", "rt3", "rt4"):
        assert (tmp_path / out / "trajectory.npz").is_file()
        assert (tmp_path / out / "retarget.json").is_file()
    assert (tmp_path / "rt.html").is_file()


def test_readme_video_commands_run_on_the_shared_video(tmp_path):
    """The video block, on the shared real video (as the user's my_hand.mp4) with the shared
    model; skipped where they are not (a user's clone)."""
    import json

    from video_cases import MODEL, VIDEO, need_video

    need_video()
    (tmp_path / "my_hand.mp4").symlink_to(VIDEO)
    block = shell_block(*SHELL_BLOCKS["video"])
    _run_commands(block, tmp_path, env={"SYNERGY_KIN_HAND_MODEL": str(MODEL)})
    with np.load(tmp_path / "rec.npz") as rec:
        assert rec["keypoints"].shape == (621, 21, 3)
    assert (tmp_path / "rec_overlay.mp4").stat().st_size > 0
    for out in ("rec_rt", "rec_rt2"):
        summary = json.loads((tmp_path / out / "retarget.json").read_text())
        assert summary["frames"] == 621
    assert (tmp_path / "rec_rt2" / "keypoints.npz").is_file()
    assert (tmp_path / "rec_rt.html").is_file() and (tmp_path / "rec_rt2.mp4").is_file()


def test_readme_batch_example_and_commands_run(tmp_path, monkeypatch):
    """The dataset section: its Python example (the pool, a failed row) and its commands (a rerun
    that keeps every pair, a manifest, local Ray)."""
    from synergy_kin.datasets.summary import read_summary

    monkeypatch.chdir(tmp_path)
    scope: dict = {"__name__": "__main__"}
    exec(compile(python_block(*PYTHON_BLOCKS["batch"]), "README.md", "exec"), scope)
    rows = read_summary(tmp_path / "dataset_out" / "summary.csv")
    assert len(rows) == 14
    assert sorted(r["recording"] for r in rows if r["status"] == "failed") == ["in_mm", "in_mm"]
    _run_commands(shell_block(*SHELL_BLOCKS["batch"]), tmp_path)
    again = read_summary(tmp_path / "batch_out" / "summary.csv")
    assert len(again) == 12 and {r["status"] for r in again} == {"skipped"}  # the rerun's rows
    manifest = read_summary(tmp_path / "batch_manifest" / "summary.csv")
    assert [(r["recording"], r["robot"]) for r in manifest] == [
        ("pinch_tips", "allegro_right"), ("power", "modular")]  # fmt: skip
    assert len(read_summary(tmp_path / "batch_ray" / "summary.csv")) == 6


def test_readme_synergies_example_and_commands_run(tmp_path, monkeypatch):
    """The synergies section: a basis learnt in Python and one on the command line, the first
    used by a mapping."""
    import json

    import synergy_kin as sk

    monkeypatch.chdir(tmp_path)
    exec(compile(python_block(*PYTHON_BLOCKS["synergies"]), "README.md", "exec"), {})
    procs = _run_commands(shell_block(*SHELL_BLOCKS["synergies"]), tmp_path)
    assert "20 joints x 20 synergies" in procs[0].stdout  # `synergies show`: the default basis
    learnt = sk.SynergyBasis.load(tmp_path / "learnt.csv", hand="paradigmatic")
    mine = sk.SynergyBasis.load(tmp_path / "mine.npz", hand="paradigmatic")
    assert (learnt.nz, mine.nz) == (3, 5)
    mapping = json.loads((tmp_path / "run_mine" / "mapping.json").read_text())
    assert mapping["inputs"]["synergies"] == "mine.npz"


def test_readme_quality_and_grasp_commands_run(tmp_path):
    import json

    _run_commands(shell_block(*SHELL_BLOCKS["quality"]), tmp_path)
    assert (tmp_path / "quality" / "quality_report.md").is_file()
    grasp = json.loads((tmp_path / "grasp_run" / "grasp.json").read_text())
    assert grasp["contacts"]["n"] >= 3 and (tmp_path / "grasp_run.html").is_file()


def test_readme_view_writes_its_page(tmp_path):
    _run_commands(shell_block(*SHELL_BLOCKS["view"]), tmp_path)
    page = (tmp_path / "dlr_hit2.html").read_text()
    assert '<meta name="generator" content="synergy_kin' in page
