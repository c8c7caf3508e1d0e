"""What the command line prints besides results: its version, and no progress bar in a log."""

from __future__ import annotations

import subprocess
import sys

import synergy_kin as sk
from synergy_kin.cli import main


def test_version(capsys):
    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"synergy-kin {sk.__version__}"


def test_a_piped_map_log_has_no_progress_bar(tmp_path):
    """Long enough for a bar to show on a terminal (over a second), piped: no bar, no \\r."""
    proc = subprocess.run(
        [sys.executable, "-m", "synergy_kin.cli", "map", "--robot", "allegro_right",
         "--zdot", "1,0.5", "--duration", "4", "--dt", "0.002", "--out", str(tmp_path / "run")],
        capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    assert "\r" not in proc.stderr and "\r" not in proc.stdout
    assert "mapping onto" not in proc.stderr  # the bar's label
