"""Command-line interface."""

from synergy_kin.cli.app import build_parser, main

__all__ = ["main", "build_parser"]
