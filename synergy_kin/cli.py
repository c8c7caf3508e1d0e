"""Command-line interface: parses arguments and calls the library, nothing more.

Every error the library raises on purpose is printed as one line on stderr and exits with code 2.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

import numpy as np

from synergy_kin.builtin import BUILTIN_HANDS
from synergy_kin.config import load_hand
from synergy_kin.errors import SynergyKinError

__all__ = ["main", "build_parser"]


def _cmd_hands(args: argparse.Namespace) -> int:
    names = args.hands or list(BUILTIN_HANDS)
    for name in names:
        hand = load_hand(name)
        pos = hand.positions(hand.start)
        mimic = f", {len(hand.mimic_joint_names)} mimic" if hand.mimic_joint_names else ""
        print(
            f"{hand.name}: {hand.nq} DoF{mimic}, {hand.n_points} reference points at the start "
            "configuration [m]:"
        )
        for label, p in zip(hand.point_names, pos, strict=True):
            print(f"  {label:<16s} {p[0]: .4f} {p[1]: .4f} {p[2]: .4f}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``synergy-kin``."""
    parser = argparse.ArgumentParser(
        prog="synergy-kin",
        description="Map human-hand postural synergies onto robotic hands of any kinematics.",
    )
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser(
        "hands", help="list hands: DoF and reference points at the start configuration"
    )
    p.add_argument(
        "hands",
        nargs="*",
        help=f"built-in names or URDF/xacro/TOML paths (default: {', '.join(BUILTIN_HANDS)})",
    )
    p.set_defaults(func=_cmd_hands)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``synergy-kin``; returns the exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    np.set_printoptions(precision=4, suppress=True)
    try:
        return int(args.func(args))
    except SynergyKinError as exc:
        print(f"synergy-kin: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
