"""Shared by the tests that run ``synergy-kin`` command lines where the process around them is not
what they test: the command in this process, as the executable runs it."""

from __future__ import annotations

import contextlib
import io
import subprocess
from collections.abc import Mapping, Sequence
from pathlib import Path

import pytest

from synergy_kin.cli import main


def run_in_process(
    argv: Sequence[str], cwd: str | Path | None = None, env: Mapping[str, str] | None = None
) -> subprocess.CompletedProcess[str]:
    """``synergy_kin.cli.main(argv)`` (the executable's, without the name ``synergy-kin``) in
    ``cwd`` with ``env`` added to the environment, its exit code and output as a finished
    process's."""
    out, err = io.StringIO(), io.StringIO()
    with pytest.MonkeyPatch.context() as patch:
        if cwd is not None:
            patch.chdir(cwd)
        for key, value in (env or {}).items():
            patch.setenv(key, value)
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            code = main([str(a) for a in argv])
    return subprocess.CompletedProcess(list(argv), code, out.getvalue(), err.getvalue())
