"""Command-line interface ``synergy-kin``: parses arguments and calls the library, nothing more.

Every error the library raises on purpose is printed as one line on stderr and exits with code 2.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence

import numpy as np

from synergy_kin.cli.console import announce_compilation
from synergy_kin.cli.parser import build_parser
from synergy_kin.errors import SynergyKinError

__all__ = ["main", "build_parser"]


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``synergy-kin``; returns the exit code."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, or a usage error already printed on one line
        return int(exc.code or 0)
    np.set_printoptions(precision=4, suppress=True)
    announce_compilation()
    try:
        return int(args.func(args))
    except SynergyKinError as exc:
        print(f"synergy-kin: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # output piped into head & co.: stop quietly
        sys.stderr.close()
        return 0
