"""The atomic writer's rules, below the command line: what may be replaced, and the swap that
keeps an earlier output through a failure at any point."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from synergy_kin.errors import OutputError
from synergy_kin.io import (
    MARKER,
    FileKind,
    atomic_directory,
    prepare_output_dir,
    prepare_output_file,
    read_marker,
    write_atomic,
)
from synergy_kin.io.atomic import checked_commits

OURS = FileKind("test file", "a test file is recognised by its first line OURS", lambda p: (
    p.read_bytes().startswith(b"OURS")
))  # fmt: skip


def _write(out: Path, command: str = "map", **files: str) -> None:
    with atomic_directory(out, command) as tmp:
        for name, text in files.items():
            (tmp / name).write_text(text)


def test_the_marker_is_written_last_and_lists_the_files(tmp_path):
    out = tmp_path / "run"
    _write(out, "map", a="1", b="2")
    record = read_marker(out)
    assert record is not None and record["command"] == "map" and record["files"] == ["a", "b"]
    assert set(record) == {"command", "version", "time", "files"}
    assert sorted(os.listdir(out)) == [MARKER, "a", "b"]


def test_a_rerun_replaces_and_an_interrupted_block_keeps_the_earlier_output(tmp_path):
    out = tmp_path / "run"
    _write(out, a="1")
    _write(out, b="2")
    assert sorted(os.listdir(out)) == [MARKER, "b"]
    with pytest.raises(KeyboardInterrupt), atomic_directory(out, "map") as tmp:
        (tmp / "c").write_text("3")
        raise KeyboardInterrupt
    assert sorted(os.listdir(out)) == [MARKER, "b"] and (out / "b").read_text() == "2"
    assert os.listdir(tmp_path) == ["run"]


def test_a_failed_rename_puts_the_earlier_output_back(tmp_path, monkeypatch):
    out = tmp_path / "run"
    _write(out, a="1")
    real = os.rename
    calls = []

    def rename(src, dst):
        calls.append((Path(src).name, Path(dst).name))
        if len(calls) == 2:  # the new output going in
            raise OSError(5, "Input/output error")
        real(src, dst)

    monkeypatch.setattr(os, "rename", rename)
    with pytest.raises(OutputError, match="Input/output error"):
        _write(out, b="2")
    assert sorted(os.listdir(out)) == [MARKER, "a"] and (out / "a").read_text() == "1"
    assert os.listdir(tmp_path) == ["run"]
    assert calls[0][0] == "run" and calls[1][1] == "run" and calls[2][1] == "run"


def test_the_directory_is_checked_again_before_the_swap(tmp_path):
    out = tmp_path / "run"
    _write(out, a="1")
    with pytest.raises(OutputError, match="did not write"), atomic_directory(out, "map") as tmp:
        (tmp / "b").write_text("2")
        (out / "mine.txt").write_text("written meanwhile")  # the user, during the run
    assert sorted(os.listdir(out)) == [MARKER, "a", "mine.txt"]


@pytest.mark.parametrize(
    "marker",
    ["not json", json.dumps(["map"]), json.dumps({"command": "map"}),
     json.dumps({"command": 1, "files": []})],
)  # fmt: skip
def test_a_directory_with_an_invalid_marker_is_not_an_output(tmp_path, marker):
    out = tmp_path / "run"
    out.mkdir()
    (out / MARKER).write_text(marker)
    with pytest.raises(OutputError, match="not a synergy_kin output"):
        prepare_output_dir(out, "map", force=True)


def test_a_dangling_symlink_is_refused(tmp_path):
    (tmp_path / "link").symlink_to(tmp_path / "nowhere")
    for check in (lambda p: prepare_output_dir(p, "map"), lambda p: prepare_output_file(p, OURS)):
        with pytest.raises(OutputError, match="does not exist"):
            check(tmp_path / "link")
    assert not (tmp_path / "nowhere").exists()


def test_an_output_through_a_symlink_is_written_at_its_target(tmp_path):
    out = tmp_path / "runs" / "2026"
    _write(out, a="1")
    link = tmp_path / "latest"
    link.symlink_to(out)
    _write(link, b="2")
    assert link.is_symlink() and sorted(os.listdir(out)) == [MARKER, "b"]


def test_files_are_overwritten_when_recognised_or_forced(tmp_path):
    path = tmp_path / "f.txt"
    write_atomic(path, "OURS 1", OURS)
    write_atomic(path, "OURS 2", OURS)  # recognised: replaced
    path.write_text("the user's")
    with pytest.raises(OutputError, match="first line OURS"):
        write_atomic(path, "OURS 3", OURS)
    assert path.read_text() == "the user's"
    write_atomic(path, "OURS 4", OURS, force=True)
    assert path.read_text() == "OURS 4" and os.listdir(tmp_path) == ["f.txt"]
    with pytest.raises(OutputError, match="is a directory"):
        write_atomic(tmp_path, "OURS", OURS, force=True)


def test_a_refused_path_creates_nothing(tmp_path):
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "x").write_text("x")
    with pytest.raises(OutputError):
        prepare_output_dir(tmp_path / "mine", "map", force=True)
    prepare_output_dir(tmp_path / "new" / "deeper", "map")
    prepare_output_file(tmp_path / "pages" / "v.html", OURS)
    assert os.listdir(tmp_path) == ["mine"]


def test_a_commit_check_that_raises_stops_the_commit_and_keeps_the_earlier_output(tmp_path):
    """What the command line hands :func:`checked_commits` (an interruption swallowed on its
    way, raised there) stops a directory's swap and a file's rename; outside the block, and
    once a check passes, outputs are committed as before."""
    out, path = tmp_path / "run", tmp_path / "f.txt"
    _write(out, a="1")
    write_atomic(path, "OURS 1", OURS)
    calls: list[str] = []

    def interrupted() -> None:
        calls.append("stop")
        raise KeyboardInterrupt

    with checked_commits(interrupted):
        with pytest.raises(KeyboardInterrupt):
            _write(out, b="2")
        with pytest.raises(KeyboardInterrupt):
            write_atomic(path, "OURS 2", OURS)
        with checked_commits(lambda: calls.append("inner")), pytest.raises(KeyboardInterrupt):
            _write(out, c="3")  # the outer check holds in an inner block (it runs first)
    assert calls == ["stop", "stop", "stop"]
    assert sorted(os.listdir(out)) == [MARKER, "a"] and path.read_text() == "OURS 1"
    assert sorted(os.listdir(tmp_path)) == ["f.txt", "run"]  # no temporary left
    with checked_commits(lambda: calls.append("passes")):
        _write(out, d="4")
    _write(out, e="5")  # no check outside the block
    assert calls[3:] == ["passes"] and sorted(os.listdir(out)) == [MARKER, "e"]


def _refusal(check) -> str:
    with pytest.raises(OutputError) as info:
        check()
    message = str(info.value)
    assert "\n" not in message
    return message


def test_every_refusal_says_what_to_do_instead(tmp_path, monkeypatch):
    """Each refusal names what the user can do: --force where it lets the path be replaced;
    where it does not, it says so (not even with --force) and names another path, or removing
    or emptying what is there."""
    (tmp_path / "afile").write_text("the user's")
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "notes.txt").write_text("the user's")
    added = tmp_path / "added"
    _write(added, a="1")
    (added / "extra.txt").write_text("the user's")
    (tmp_path / "link").symlink_to(tmp_path / "nowhere")
    (tmp_path / "here").mkdir()
    monkeypatch.chdir(tmp_path / "here")
    no_force = {  # refusal: what it names instead (and that --force does not help)
        "a file as the output directory": (
            lambda: prepare_output_dir(tmp_path / "afile", "map", force=True),
            ["give a directory path", "or remove the file"],
        ),
        "a directory synergy_kin did not write": (
            lambda: prepare_output_dir(tmp_path / "mine", "map", force=True),
            ["give a new or empty directory", "or remove this one"],
        ),
        "the current directory": (
            lambda: prepare_output_dir(tmp_path / "here", "map", force=True),
            ["give a new directory (e.g. run1)"],
        ),
        "an output holding the user's files": (
            lambda: prepare_output_dir(added, "map", force=True),
            ["move them out or give a new directory"],
        ),
        "a directory where a file goes": (
            lambda: prepare_output_file(tmp_path / "mine", OURS, force=True),
            ["give a file path"],
        ),
    }
    for case, (check, fixes) in no_force.items():
        message = _refusal(check)
        assert "(not even with --force)" in message, (case, message)
        assert all(fix in message for fix in fixes), (case, message)
    message = _refusal(lambda: prepare_output_dir(tmp_path / "link", "map"))
    assert "give a real path, or remove the broken symlink" in message
    _write(tmp_path / "other", "retarget", a="1")
    message = _refusal(lambda: prepare_output_dir(tmp_path / "other", "map"))
    assert "give --force" in message and "or give a new directory" in message
    message = _refusal(lambda: prepare_output_file(tmp_path / "afile", OURS))
    assert "give another path, or --force" in message
