"""Helpers shared by the tests of synergy_kin.cli: run the command line in-process, pick its error
lines. Imported by name (not a conftest.py, which would shadow the root one)."""

from __future__ import annotations

from conftest import ROOT

from synergy_kin.cli import main

GOOD_URDF = ROOT / "urdf" / "modular.urdf"


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def error_lines(err: str) -> list[str]:
    return [ln for ln in err.splitlines() if "error:" in ln]
