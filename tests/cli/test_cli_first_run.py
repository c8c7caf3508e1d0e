"""The synergy-kin executable on a first run (an empty numba cache) and under Ctrl-C."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from conftest import ROOT

from synergy_kin.cli import INTERRUPTED
from synergy_kin.cli.command import _interrupted

MAP = ["map", "--robot", "modular", "--zdot", "1,0.5", "--duration", "0.1"]
NOTICE = "synergy-kin: first run after an install"


def _cli(argv: list[str], env: dict[str, str], cwd) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "synergy_kin.cli", *argv], env=env, cwd=cwd,
        capture_output=True, text=True, timeout=900,
    )  # fmt: skip


def _cold(env: dict[str, str], groups: str = "MAPPING") -> bool:
    code = f"from synergy_kin import warmup; print(warmup.is_cold(warmup.{groups}))"
    out = subprocess.run([sys.executable, "-c", code], env=env, cwd=ROOT, capture_output=True,
                         text=True, timeout=300)  # fmt: skip
    return out.stdout.strip() != "False"


def _summary(run: subprocess.CompletedProcess[str]) -> str:
    return run.stdout.strip().splitlines()[-1]


def test_a_first_run_says_once_that_it_compiles_in_the_background_and_a_later_run_is_compiled(
    tmp_path,
):
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "numba"))
    for key in ("SYNERGY_KIN_COMPILE", "SYNERGY_KIN_PRECOMPILE"):
        env.pop(key, None)
    first = _cli([*MAP, "--out", "first"], env, tmp_path)
    assert first.returncode == 0, first.stderr
    notices = [line for line in first.stderr.splitlines() if line.startswith(NOTICE)]
    assert len(notices) == 1 and "background" in notices[0], first.stderr
    record = json.loads((tmp_path / "first" / "mapping.json").read_text())
    assert record["versions"]["kernels"].startswith("plain Python")
    assert "plain Python" in _summary(first), first.stdout  # why this run was slow
    # a command while the compilation runs: not said again (once per install), but its summary
    # line says that its kernels ran as plain Python
    second = _cli([*MAP, "--out", "second"], env, tmp_path)
    assert second.returncode == 0 and NOTICE not in second.stderr, second.stderr
    assert "plain Python" in _summary(second), second.stdout
    quiet = _cli([*MAP, "--out", "quiet", "--quiet"], env, tmp_path)  # still cold, or compiling
    assert quiet.returncode == 0 and quiet.stderr == "", quiet.stderr
    deadline = time.monotonic() + 900
    while _cold(env, "GROUPS"):  # the background compilation fills the cache, for every run
        assert time.monotonic() < deadline, "the background compilation never finished"
        time.sleep(2)
    warm = _cli([*MAP, "--out", "warm"], env, tmp_path)
    assert warm.returncode == 0 and NOTICE not in warm.stderr, warm.stderr
    record = json.loads((tmp_path / "warm" / "mapping.json").read_text())
    assert record["versions"]["kernels"] == "compiled (numba)"
    assert "plain Python" not in _summary(warm), warm.stdout
    # two maps (``make demo``) leave the cache full for a retargeting too
    from synergy_kin.human import synthetic_recording

    keypoints, _ = synthetic_recording("synergies", seconds=1.0)
    np.save(tmp_path / "kp.npy", keypoints.frames)
    argv = ["retarget", "--robot", "allegro_right", "--keypoints", str(tmp_path / "kp.npy"),
            "--fps", "30", "--out", "retarget"]  # fmt: skip
    retarget = _cli(argv, env, tmp_path)
    assert retarget.returncode == 0 and NOTICE not in retarget.stderr, retarget.stderr
    assert "plain Python" not in _summary(retarget), retarget.stdout
    record = json.loads((tmp_path / "retarget" / "retarget.json").read_text())
    assert record["versions"]["kernels"] == "compiled (numba)"
    # the same motion either way: the plain Python kernels compute what the machine code does
    with np.load(tmp_path / "first" / "trajectory.npz") as a, np.load(
        tmp_path / "warm" / "trajectory.npz"
    ) as b:
        # 1e-6 rad: the ellipsoid fit's own tolerance (tests/_kernels/test_jit.py)
        np.testing.assert_allclose(a["q_r"], b["q_r"], rtol=0, atol=1e-6)


def _interrupt(argv: list[str], cwd, seconds: float) -> subprocess.CompletedProcess[str]:
    """Start the command, let it run ``seconds``, then press Ctrl-C (SIGINT)."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "synergy_kin.cli", *argv], cwd=cwd, stdout=subprocess.PIPE,
        stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    time.sleep(seconds)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=120)
    return subprocess.CompletedProcess(proc.args, proc.returncode, out, err)


# while it loads the hands and while it runs (its kernels compiled or not); an interrupt before
# Python has imported synergy_kin.cli is the interpreter's own
MOMENTS = (3.0, 6.0)


@pytest.mark.parametrize("seconds", MOMENTS)
def test_ctrl_c_during_a_map_stops_with_one_line_and_writes_nothing(tmp_path, seconds):
    argv = ["map", "--robot", "allegro_right", "--zdot", "1,0.5", "--duration", "2000",
            "--quiet", "--out", "run"]  # fmt: skip
    done = _interrupt(argv, tmp_path, seconds)
    assert done.returncode == INTERRUPTED, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("synergy-kin: error: interrupted"), lines
    assert sorted(p.name for p in tmp_path.iterdir()) == []  # no output, no temporary left


@pytest.fixture(scope="module")
def long_recording(tmp_path_factory):
    from synergy_kin.human import synthetic_recording

    keypoints, _ = synthetic_recording("synergies", seconds=20.0)
    path = tmp_path_factory.mktemp("long") / "kp.npy"
    np.save(path, np.tile(keypoints.frames, (100, 1, 1)))  # 33 min at 30 fps
    return path


@pytest.mark.parametrize("seconds", MOMENTS)
def test_ctrl_c_during_a_retarget_stops_with_one_line_and_writes_nothing(
    tmp_path, long_recording, seconds
):
    argv = ["retarget", "--robot", "allegro_right", "--keypoints", str(long_recording),
            "--fps", "30", "--quiet", "--out", "run"]  # fmt: skip
    done = _interrupt(argv, tmp_path, seconds)
    assert done.returncode == INTERRUPTED, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("synergy-kin: error: interrupted"), lines
    assert sorted(p.name for p in tmp_path.iterdir()) == []


def test_an_interrupt_inside_compiled_code_is_recognised():
    """numba turns a KeyboardInterrupt raised inside its machine code into a SystemError."""
    try:
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt as inner:
            message = "CPUDispatcher(...) returned a result with an exception set"
            raise SystemError(message) from inner
    except SystemError as exc:
        assert _interrupted(exc)
    assert not _interrupted(SystemError("a genuine one"))
    assert not _interrupted(ValueError("x"))
