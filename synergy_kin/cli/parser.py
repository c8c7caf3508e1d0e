"""The argument parser of ``synergy-kin``: one subcommand per module of this package."""

from __future__ import annotations

import argparse
from typing import NoReturn

from synergy_kin._version import __version__
from synergy_kin.cli import batch, grasp, hands, map, quality, retarget, synergies, track
from synergy_kin.cli.console import PREFIX

__all__ = ["build_parser"]


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors (the usage is one --help away)."""

    def error(self, message: str) -> NoReturn:
        if message.endswith("expected one argument"):
            # argparse reads a value that starts with '-' (a negative number) as an option
            message += " (a value that starts with '-' is written --option=VALUE)"
        # one prefix for every error line, the parser's and the library's
        self.exit(2, f"{PREFIX} error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``synergy-kin``."""
    parser = _Parser(
        prog="synergy-kin",
        description="Map human-hand postural synergies onto robotic hands of any kinematics.",
    )
    parser.add_argument("--version", action="version", version=f"synergy-kin {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    map.register(sub)
    quality.register(sub)
    hands.register(sub)
    retarget.register(sub)
    batch.register(sub)
    synergies.register(sub)
    track.register(sub)
    grasp.register(sub)
    return parser
