"""No command deletes or overwrites what it did not write: the output paths of every command.

Each command that writes a directory (``map``, ``view --out``, ``retarget``, ``quality``) and each
file (``--html``, ``inspect --write-config``, ``synergies learn --out``) is run against a user's
files, the current directory and its parents, the home directory, a symlink to a user's
directory, an earlier output of the same and of another command, a read-only and an impossible
path. A refusal is one line, exit code 2, before any work, with the user's files intact.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest
from cli_cases import GOOD_URDF, error_lines, run

from synergy_kin.io import MARKER
from synergy_kin.synergies import DEFAULT_SYNERGIES_PATH


@pytest.fixture(scope="module")
def keypoints(tmp_path_factory) -> Path:
    from synergy_kin.human import synthetic_recording

    path = tmp_path_factory.mktemp("recording") / "kp.npy"
    np.save(path, synthetic_recording("pinch", seconds=0.2, dropped=0.0)[0].frames)
    return path


@pytest.fixture(scope="module")
def postures(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("postures") / "postures.npy"
    np.save(path, np.load(DEFAULT_SYNERGIES_PATH)["postures"])
    return path


@pytest.fixture
def no_server(monkeypatch):
    """``view`` without ``--html`` serves until stopped: a server that returns at once."""
    import synergy_kin.viz

    class Live:
        url = "http://127.0.0.1:0/static/"

        def serve_forever(self) -> None:
            pass

    monkeypatch.setattr(synergy_kin.viz, "show", lambda *a, **k: Live())


# The commands that write a directory: argv before --out DIR, and a file the run writes.
def _dir_commands(keypoints: Path) -> dict[str, tuple[list[str], str]]:
    kp = ["--keypoints", str(keypoints), "--fps", "30", "--quiet"]
    return {
        "map": (["map", "--robot", "modular", "--duration", "0.05", "--quiet"], "mapping.json"),
        "view": (["view", "--robot", "modular", "--duration", "0.05", "--quiet"], "mapping.json"),
        "retarget": (["retarget", "--robot", "modular", *kp], "retarget.json"),
        "quality": (["quality", "--no-fig4"], "quality_report.md"),
    }


# The same commands with an input that fails when the work starts: a refused output must be
# reported instead, so it was checked first.
BROKEN = {
    "map": ["map", "--robot", "no_such_hand.urdf"],
    "view": ["view", "--robot", "no_such_hand.urdf"],
    "retarget": ["retarget", "--robot", "modular", "--keypoints", "missing.npy", "--fps", "30"],
    "quality": ["quality", "--synergies", "missing.csv"],
}
COMMANDS = list(BROKEN)


def _users_dir(path: Path) -> dict[str, bytes]:
    """A directory of the user's: a file and a subfolder; returns what it holds."""
    (path / "sub").mkdir(parents=True)
    (path / "notes.txt").write_text("my notes")
    (path / "sub" / "data.csv").write_text("1,2,3")
    return _contents(path)


def _contents(path: Path) -> dict[str, bytes]:
    return {
        str(p.relative_to(path)): p.read_bytes() for p in sorted(path.rglob("*")) if p.is_file()
    }


def _earlier_output(path: Path, command: str) -> None:
    """What an earlier run of ``command`` leaves: its files and its marker, written last."""
    path.mkdir(parents=True)
    (path / "old.json").write_text("{}")
    record = {"command": command, "version": "0.1.0", "time": "2026-01-01T00:00:00Z",
              "files": ["old.json"]}  # fmt: skip
    (path / MARKER).write_text(json.dumps(record))


def _refused(capsys, argv: list, *fragments: str) -> str:
    code, stdout, err = run(capsys, *argv)
    assert code == 2, err
    lines = err.splitlines()
    assert len(lines) == 1 and lines == error_lines(err), err
    assert "Traceback" not in err
    for fragment in fragments:
        assert fragment in lines[0], (fragment, lines[0])
    return lines[0]


# ------------------------------------------------------------------------ output directories
@pytest.mark.parametrize("command", COMMANDS)
def test_a_users_directory_is_refused_before_any_work_and_kept(capsys, tmp_path, command):
    out = tmp_path / "mine"
    before = _users_dir(out)
    _refused(capsys, [*BROKEN[command], "--out", out], "not empty", "never replaced")
    _refused(capsys, [*BROKEN[command], "--out", out, "--force"], "not empty")
    assert _contents(out) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mine"]  # no temporary, no probe


@pytest.mark.parametrize("command", COMMANDS)
def test_the_current_directory_and_its_parents_are_refused(capsys, tmp_path, monkeypatch, command):
    cwd = tmp_path / "a" / "work"
    before = _users_dir(cwd)
    monkeypatch.chdir(cwd)
    for out, why in ((".", "the current directory"), ("..", "holds the current directory"),
                     (str(tmp_path), "holds the current directory"), (str(cwd), "current")):
        _refused(capsys, [*BROKEN[command], "--out", out, "--force"], why)  # fmt: skip
    assert _contents(cwd) == before


@pytest.mark.parametrize("command", ["map", "quality"])
def test_the_home_directory_and_the_root_are_refused(capsys, tmp_path, monkeypatch, command):
    home = tmp_path / "home"
    before = _users_dir(home)
    monkeypatch.setenv("HOME", str(home))
    _refused(capsys, [*BROKEN[command], "--out", home, "--force"], "the home directory")
    _refused(capsys, [*BROKEN[command], "--out", "/", "--force"], "the filesystem root")
    assert _contents(home) == before


@pytest.mark.parametrize("command", COMMANDS)
def test_a_symlink_to_a_users_directory_is_judged_by_its_target(capsys, tmp_path, command):
    target = tmp_path / "mine"
    before = _users_dir(target)
    link = tmp_path / "link"
    link.symlink_to(target)
    _refused(capsys, [*BROKEN[command], "--out", link, "--force"], "symlink", "not empty")
    assert link.is_symlink() and _contents(target) == before


@pytest.mark.parametrize("command", COMMANDS)
def test_an_earlier_output_of_the_same_command_is_replaced(
    capsys, tmp_path, keypoints, no_server, command
):
    argv, written = _dir_commands(keypoints)[command]
    out = tmp_path / "run"
    _earlier_output(out, command)
    code, _, err = run(capsys, *argv, "--out", out)
    assert code == 0, err
    marker = json.loads((out / MARKER).read_text())
    assert marker["command"] == command and written in marker["files"]
    assert sorted(p.name for p in out.iterdir()) == sorted([MARKER, *marker["files"]])
    assert not (out / "old.json").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]  # the old one deleted


@pytest.mark.parametrize("command", COMMANDS)
def test_an_earlier_output_of_another_command_needs_force(
    capsys, tmp_path, keypoints, no_server, command
):
    argv, written = _dir_commands(keypoints)[command]
    out = tmp_path / "run"
    other = "retarget" if command != "retarget" else "map"
    _earlier_output(out, other)
    before = _contents(out)
    _refused(capsys, [*argv, "--out", out], f"earlier '{other}' output", "--force")
    assert _contents(out) == before
    code, _, err = run(capsys, *argv, "--out", out, "--force")
    assert code == 0, err
    assert (out / written).is_file() and not (out / "old.json").exists()
    assert json.loads((out / MARKER).read_text())["command"] == command


def test_an_output_the_user_added_files_to_is_theirs(capsys, tmp_path):
    out = tmp_path / "run"
    _earlier_output(out, "map")
    (out / "my_analysis.py").write_text("print(1)")
    before = _contents(out)
    _refused(capsys, [*BROKEN["map"], "--out", out, "--force"], "did not write", "my_analysis.py")
    assert _contents(out) == before


def test_an_empty_directory_is_used(capsys, tmp_path):
    out = tmp_path / "empty"
    out.mkdir()
    code, _, err = run(capsys, "map", "--robot", "modular", "--duration", "0.05", "--out", out)
    assert code == 0, err
    assert (out / "mapping.json").is_file() and (out / MARKER).is_file()


@pytest.mark.parametrize("command", COMMANDS)
def test_unwritable_and_impossible_paths_are_one_line(capsys, tmp_path, command):
    paths = ["/proc/x", "/proc/x/y", str(GOOD_URDF / "under_a_file")]
    for out in paths:
        _refused(capsys, [*BROKEN[command], "--out", out], repr(out))


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into a read-only directory")
@pytest.mark.parametrize("command", COMMANDS)
def test_a_read_only_directory_is_one_line(capsys, tmp_path, command):
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o555)
    try:
        _refused(capsys, [*BROKEN[command], "--out", locked / "run"], "does not accept new files")
    finally:
        locked.chmod(0o755)


# The commands that write a file: argv writing FILE (refused before their input is read).
FILE_COMMANDS = {
    "html": lambda f, tmp: [*BROKEN["map"], "--out", tmp / "run", "--html", f],
    "inspect": lambda f, tmp: ["inspect", "no_such_hand.urdf", "--write-config", f],
    "learn": lambda f, tmp: ["synergies", "learn", "missing.csv", "--out", f],
}


def _unwritable_dirs(tmp_path: Path) -> list[Path]:
    """Directories this process cannot create files in: sysfs (root neither), and a read-only
    directory (which root writes into anyway)."""
    out = [Path("/sys")] if Path("/sys/kernel").is_dir() else []
    if os.geteuid() != 0:
        locked = tmp_path / "locked"
        locked.mkdir()
        locked.chmod(0o555)
        out.append(locked)
    if not out:
        pytest.skip("no directory here that this process cannot write")
    return out


def test_a_read_only_filesystem_is_one_line(capsys, tmp_path):
    for where in _unwritable_dirs(tmp_path):
        _refused(capsys, [*BROKEN["map"], "--out", where / "synergy_kin_run"], "does not accept")


@pytest.mark.parametrize("command", list(FILE_COMMANDS))
def test_an_output_file_in_a_read_only_or_impossible_place_is_one_line(capsys, tmp_path, command):
    argv = FILE_COMMANDS[command]
    suffix = {"html": ".html", "inspect": ".toml", "learn": ".npz"}[command]
    for where in _unwritable_dirs(tmp_path):
        _refused(capsys, argv(where / f"out{suffix}", tmp_path), "does not accept new files")
    for path in (f"/proc/x{suffix}", str(GOOD_URDF / f"x{suffix}")):
        _refused(capsys, argv(path, tmp_path), repr(path))
    assert not (tmp_path / "run").exists()


def test_a_failed_map_leaves_the_earlier_output_as_it_was(capsys, tmp_path, monkeypatch):
    out = tmp_path / "run"
    argv = ["map", "--robot", "modular", "--duration", "0.05", "--quiet", "--out", out]
    code, _, err = run(capsys, *argv)
    assert code == 0, err
    before = _contents(out)

    def disk_full(*args, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr("synergy_kin.outputs.mapping.plot_joints", disk_full)
    _refused(capsys, argv, "No space left on device")
    assert _contents(out) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]  # the temporary removed


def test_a_failed_retarget_leaves_the_earlier_output_as_it_was(
    capsys, tmp_path, keypoints, monkeypatch
):
    argv, _ = _dir_commands(keypoints)["retarget"]
    out = tmp_path / "run"
    code, _, err = run(capsys, *argv, "--out", out)
    assert code == 0, err
    before = _contents(out)

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr("synergy_kin.outputs.retarget.plot_retarget", interrupted)
    code, _, err = run(capsys, *argv, "--out", out)
    assert code == 130 and err.startswith("synergy-kin: error: interrupted"), err
    assert _contents(out) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]


def test_view_without_out_writes_nothing(capsys, tmp_path, monkeypatch, no_server):
    monkeypatch.chdir(tmp_path)
    code, stdout, err = run(capsys, "view", "--robot", "modular", "--duration", "0.05", "--quiet")
    assert code == 0, err
    assert "meshcat viewer at" in stdout and "outputs in" not in stdout
    assert list(tmp_path.iterdir()) == []


# ------------------------------------------------------------------------------ output files
def test_html_over_a_users_file_is_refused_before_any_work(capsys, tmp_path):
    page = tmp_path / "mine.html"
    page.write_text("<html><body>my page</body></html>")
    link = tmp_path / "link.html"
    link.symlink_to(page)
    for argv in (BROKEN["map"], BROKEN["view"], BROKEN["retarget"]):
        for html in (page, link):
            _refused(capsys, [*argv, "--out", tmp_path / "run", "--html", html], "HTML view",
                     "not one synergy_kin wrote", "--force")  # fmt: skip
    assert page.read_text() == "<html><body>my page</body></html>" and link.is_symlink()
    assert not (tmp_path / "run").exists()


def test_html_inside_the_output_directory_is_refused(capsys, tmp_path):
    out = tmp_path / "run"
    _refused(capsys, [*BROKEN["map"], "--out", out, "--html", out / "view.html"], "inside --out")
    assert list(tmp_path.iterdir()) == []


def test_html_replaces_an_earlier_view_and_a_users_file_only_with_force(capsys, tmp_path):
    from synergy_kin.viz.html_export import HTML_VIEW

    earlier = tmp_path / "earlier.html"
    earlier.write_text('<html><head><title>x</title> <meta name="generator" '
                       'content="synergy_kin 0.0.1"></head></html>')  # fmt: skip
    mine = tmp_path / "mine.html"
    mine.write_text("<html>mine</html>")
    argv = ["map", "--robot", "modular", "--duration", "0.05", "--quiet", "--out"]
    code, _, err = run(capsys, *argv, tmp_path / "a", "--html", earlier)
    assert code == 0, err
    assert HTML_VIEW.recognise(earlier) and "0.0.1" not in earlier.read_text()[:4096]
    code, _, err = run(capsys, *argv, tmp_path / "b", "--html", mine, "--force")
    assert code == 0, err
    assert HTML_VIEW.recognise(mine)


def _inspect(out: Path | str, *extra) -> list:
    return ["inspect", "modular", "--write-config", out, *extra]


def test_write_config_never_overwrites_a_users_file(capsys, tmp_path):
    mine = tmp_path / "hand.toml"
    mine.write_text('name = "mine"\n')
    _refused(capsys, ["inspect", "no_such_hand.urdf", "--write-config", mine], "hand config",
             "not one synergy_kin wrote")  # fmt: skip
    link = tmp_path / "link.toml"
    link.symlink_to(mine)
    _refused(capsys, _inspect(link), "symlink", "not one synergy_kin wrote")
    assert mine.read_text() == 'name = "mine"\n'
    for out in ("/proc/x.toml", str(GOOD_URDF / "x.toml")):
        _refused(capsys, _inspect(Path(out)), repr(out))
    code, _, err = run(capsys, *_inspect(mine, "--force"))
    assert code == 0, err
    assert mine.read_text().startswith("# Hand config written by synergy-kin inspect")


def test_write_config_replaces_its_own_config_unless_it_was_edited(capsys, tmp_path):
    cfg = tmp_path / "hand.toml"
    for _ in range(2):  # a rerun replaces the config it wrote
        code, _, err = run(capsys, *_inspect(cfg))
        assert code == 0, err
    written = cfg.read_text()
    cfg.write_text(written + "# my note\n")
    edited = cfg.read_text()
    _refused(capsys, _inspect(cfg), "edit", "--force")
    assert cfg.read_text() == edited
    code, _, err = run(capsys, *_inspect(cfg, "--force"))
    assert code == 0 and cfg.read_text() == written, err


@pytest.mark.parametrize("suffix", [".npz", ".csv", ".mat", ".npy"])
def test_learn_out_replaces_only_a_basis_it_wrote(capsys, tmp_path, postures, suffix):
    out = tmp_path / f"basis{suffix}"
    out.write_bytes(b"my own file")
    learn = ["synergies", "learn", postures, "--components", "3", "--out", out]
    _refused(capsys, ["synergies", "learn", tmp_path / "missing.csv", "--out", out],
             "synergy basis file", "not one synergy_kin wrote")  # fmt: skip
    assert out.read_bytes() == b"my own file"
    code, _, err = run(capsys, *learn, "--force")
    assert code == 0, err
    code, _, err = run(capsys, *learn[:3], "--components", "2", "--out", out)
    if suffix == ".npy":  # a bare array: nothing tells it is a basis synergy_kin wrote
        assert code == 2 and "no mark" in err
    else:
        assert code == 0, err
        from synergy_kin.synergies import SynergyBasis

        assert SynergyBasis.load(out).nz == 2
    for path in ("/proc/b" + suffix, str(GOOD_URDF / f"b{suffix}")):
        _refused(capsys, ["synergies", "learn", postures, "--out", path], repr(path))
