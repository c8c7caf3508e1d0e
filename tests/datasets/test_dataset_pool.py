"""The local pool, as a user runs it: ``synergy-kin batch`` in its own process, interrupted the
ways a run is interrupted — a worker killed, SIGTERM, Ctrl-C (SIGINT to the whole process group),
the run killed outright — then run again. Each time: every pair that finished is complete, no
pair is half-written, and the rerun completes the set with the same ``q_r`` as an uninterrupted
run, bit for bit.

The runs that are not interrupted (the uninterrupted reference, the reruns) are the same command
in this process (``synergy_kin.cli.main``): their pools spawn their workers alike, and a
process of their own would only add its start-up."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from command_line import run_in_process

from synergy_kin.datasets.summary import COLUMNS, read_summary
from synergy_kin.human import synthetic_recording
from synergy_kin.io.atomic import MARKER, read_marker

N_RECORDINGS = 8
FRAMES = 240
ROBOT = "allegro_right"  # collisions and the pinch on: a pair lasts long enough to be cut


@pytest.fixture(scope="module")
def data(tmp_path_factory):
    d = tmp_path_factory.mktemp("dataset")
    motions = ("synergies", "pinch", "power", "fingers")
    for i in range(N_RECORDINGS):
        kp, _ = synthetic_recording(motions[i % 4], seconds=FRAMES / 30, fps=30, seed=i)
        np.save(d / f"rec{i}.npy", kp.frames)
    return d


def _argv(data: Path, out: Path) -> list[str]:
    return ["batch", str(data), "--robot", ROBOT, "--fps", "30", "--out", str(out),
            "--workers", "2"]  # fmt: skip


def _run(data: Path, out: Path) -> subprocess.CompletedProcess[str]:
    """A run to its end (in this process)."""
    return run_in_process(_argv(data, out))


def _start(data: Path, out: Path) -> subprocess.Popen[str]:
    """A run in its own process, as the executable (to be interrupted)."""
    command = [sys.executable, "-c", "import sys; from synergy_kin.cli import entry; "
               "sys.exit(entry())", *_argv(data, out)]  # fmt: skip
    return subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)  # fmt: skip


def _finished(out: Path) -> list[Path]:
    return sorted(p.parent for p in out.glob(f"*/{ROBOT}/{MARKER}"))


def _wait_for_pairs(out: Path, proc: subprocess.Popen[str], n: int = 1) -> None:
    deadline = time.monotonic() + 300
    while len(_finished(out)) < n:
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline, "no pair finished"
        time.sleep(0.02)


def _workers(pid: int) -> list[int]:
    """The pool's worker processes (spawned children) of the run ``pid``."""
    children = Path(f"/proc/{pid}/task/{pid}/children").read_text().split()
    found = []
    for child in children:
        try:
            cmdline = Path(f"/proc/{child}/cmdline").read_bytes()
        except OSError:
            continue
        if b"spawn_main" in cmdline:
            found.append(int(child))
    return found


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().split(")")[-1].split()[0]
    except OSError:
        return False
    return state != "Z"


def _q(out: Path) -> dict[str, np.ndarray]:
    found = {}
    for pair in _finished(out):
        with np.load(pair / "trajectory.npz") as npz:
            found[pair.parent.name] = npz["q_r"]
    return found


def _check_no_half_written(out: Path) -> None:
    """Every pair directory is complete (marker, files); no temporary directory is left."""
    for rec in out.iterdir():
        if not rec.is_dir():
            continue
        for entry in rec.iterdir():
            assert not entry.name.startswith("."), f"left behind: {entry}"
            marker = read_marker(entry)
            assert marker is not None, f"{entry} has no marker"
            assert all((entry / f).is_file() for f in marker["files"])


@pytest.fixture(scope="module")
def finished_run(data, tmp_path_factory) -> Path:
    """The output of an uninterrupted run (not to be changed: a test copies it)."""
    out = tmp_path_factory.mktemp("reference") / "out"
    done = _run(data, out)
    assert done.returncode == 0, done.stderr
    rows = read_summary(out / "summary.csv")
    assert [r["status"] for r in rows] == ["ok"] * N_RECORDINGS
    assert list(rows[0]) == list(COLUMNS)
    assert len({r["worker"] for r in rows}) == 2  # both workers ran pairs
    return out


@pytest.fixture(scope="module")
def reference(finished_run) -> dict[str, np.ndarray]:
    return _q(finished_run)


def _rerun_completes(data: Path, out: Path, reference: dict[str, np.ndarray], kept: int) -> None:
    again = _run(data, out)
    assert again.returncode == 0, again.stderr
    rows = read_summary(out / "summary.csv")
    assert sum(r["status"] == "skipped" for r in rows) == kept
    assert sum(r["status"] == "ok" for r in rows) == N_RECORDINGS - kept
    q = _q(out)
    assert sorted(q) == sorted(reference)
    for name in reference:
        np.testing.assert_array_equal(q[name], reference[name], err_msg=name)
    _check_no_half_written(out)


def test_a_rerun_of_a_finished_run_skips_every_pair(data, finished_run, reference, tmp_path):
    out = tmp_path / "out"
    shutil.copytree(finished_run, out)  # the finished run, in a folder of this test's
    mtimes = {p: (p / "trajectory.npz").stat().st_mtime_ns for p in _finished(out)}
    _rerun_completes(data, out, reference, kept=N_RECORDINGS)
    assert {p: (p / "trajectory.npz").stat().st_mtime_ns for p in _finished(out)} == mtimes


def test_a_killed_worker_fails_its_pair_alone_and_the_rerun_completes_the_set(
    data, reference, tmp_path
):
    out = tmp_path / "out"
    proc = _start(data, out)
    _wait_for_pairs(out, proc)
    workers = _workers(proc.pid)
    assert len(workers) == 2
    os.kill(workers[0], signal.SIGKILL)
    _, err = proc.communicate(timeout=600)
    rows = read_summary(out / "summary.csv")
    failed = [r for r in rows if r["status"] == "failed"]
    assert len(rows) == N_RECORDINGS  # the run went on with a new worker
    assert len(failed) <= 1  # the pair it held, if it held one
    assert proc.returncode == (1 if failed else 0), err
    for row in failed:
        assert "worker process died" in row["error"] and "signal 9" in row["error"]
        assert not (out / row["recording"] / ROBOT).exists()
    assert len(_finished(out)) == N_RECORDINGS - len(failed)
    _check_no_half_written(out)
    _rerun_completes(data, out, reference, kept=N_RECORDINGS - len(failed))


@pytest.mark.parametrize(("how", "code"), [("SIGTERM", 143), ("SIGINT", 130)])
def test_an_interrupted_run_keeps_every_finished_pair(data, reference, tmp_path, how, code):
    out = tmp_path / "out"
    proc = _start(data, out)
    _wait_for_pairs(out, proc)
    workers = _workers(proc.pid)
    if how == "SIGTERM":
        proc.send_signal(signal.SIGTERM)  # the run alone
    else:
        os.killpg(proc.pid, signal.SIGINT)  # Ctrl-C: the terminal signals the whole group
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == code, err
    assert "interrupted" in err and "Traceback" not in err
    deadline = time.monotonic() + 30
    while any(_alive(w) for w in workers):  # the workers are stopped with the run
        assert time.monotonic() < deadline, "a worker outlived the run"
        time.sleep(0.05)
    rows = read_summary(out / "summary.csv")
    finished = _finished(out)
    assert 1 <= len(finished) < N_RECORDINGS
    assert sorted(r["recording"] for r in rows if r["status"] == "ok") == sorted(
        p.parent.name for p in finished
    )
    _check_no_half_written(out)
    _rerun_completes(data, out, reference, kept=len(finished))


def test_a_run_killed_outright_leaves_its_workers_to_finish_their_pair(data, reference, tmp_path):
    out = tmp_path / "out"
    proc = _start(data, out)
    _wait_for_pairs(out, proc)
    workers = _workers(proc.pid)
    proc.kill()
    proc.communicate(timeout=60)
    deadline = time.monotonic() + 120
    while any(_alive(w) for w in workers):  # each ends its pair, finds the run gone, exits
        assert time.monotonic() < deadline, "an orphaned worker did not exit"
        time.sleep(0.05)
    assert not (out / "summary.csv").exists()
    finished = len(_finished(out))
    _check_no_half_written(out)
    _rerun_completes(data, out, reference, kept=finished)
