"""Command-line interface: parses arguments and calls the library, nothing more.

Every error the library raises on purpose is printed as one line on stderr and exits with code 2.
"""

from __future__ import annotations

import argparse
import contextlib
import sys
import warnings
from collections.abc import Iterator, Sequence

import numpy as np

from synergy_kin.builtin import BUILTIN_HANDS
from synergy_kin.config import load_hand
from synergy_kin.errors import SynergyKinError
from synergy_kin.synergies import SynergyBasis, SynergyWarning, default_synergies, learn_synergies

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


@contextlib.contextmanager
def _warnings_to_stderr() -> Iterator[None]:
    """Print the library's SynergyWarnings as one ``synergy-kin: warning:`` line each."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", SynergyWarning)
        try:
            yield
        finally:
            for w in caught:
                if issubclass(w.category, SynergyWarning):
                    print(f"synergy-kin: warning: {w.message}", file=sys.stderr)
                else:
                    warnings.showwarning(w.message, w.category, w.filename, w.lineno)


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"{text!r} is not a positive integer")
    return value


def _ratios(values: np.ndarray, limit: int = 10) -> str:
    shown = " ".join(f"{v:.3f}" for v in values[:limit])
    return shown + (" ..." if len(values) > limit else "")


def _cmd_synergies_learn(args: argparse.Namespace) -> int:
    with _warnings_to_stderr():
        hand = load_hand(args.hand)
        basis = learn_synergies(args.postures, hand, args.components)
        basis.save(args.out)
    ratio = basis.explained_variance_ratio
    print(f"{basis.source}: {basis.nz} synergies of {hand.name} ({basis.nq} joints)")
    print(f"  explained variance ratio: {_ratios(ratio)}")
    print(f"  cumulative:               {_ratios(np.cumsum(ratio))}")
    print(f"wrote {args.out}")
    return 0


def _cmd_synergies_show(args: argparse.Namespace) -> int:
    with _warnings_to_stderr():
        if args.file is None:
            basis = default_synergies()
            if args.mean is not None:
                basis = basis.with_mean(args.mean)
        else:
            basis = SynergyBasis.load(args.file, mean=args.mean)
        if args.hand is not None:
            basis = basis.for_hand(args.hand)
    mean = "with" if basis.mean is not None else "without"
    print(f"{basis.source}: {basis.nq} joints x {basis.nz} synergies, {mean} a mean posture")
    ratio = basis.explained_variance_ratio
    if ratio is None:
        print("  explained variance: not given")
    else:
        print(f"  explained variance ratio: {_ratios(ratio)}")
        print(f"  cumulative:               {_ratios(np.cumsum(ratio))}")
    k = min(args.count, basis.nz)
    names = basis.joint_names or tuple(f"row {i + 1}" for i in range(basis.nq))
    width = max(len("joint"), *(len(n) for n in names))
    cols = (["mean"] if basis.mean is not None else []) + [f"s{j + 1}" for j in range(k)]
    print(f"  {'joint':<{width}s}" + "".join(f"{c:>9s}" for c in cols))
    for i, name in enumerate(names):
        values = ([basis.mean[i]] if basis.mean is not None else []) + list(basis.S[i, :k])
        print(f"  {name:<{width}s}" + "".join(f"{v:9.4f}" for v in values))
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

    p = sub.add_parser("synergies", help="synergy bases: learn one from postures, show one")
    syn = p.add_subparsers(dest="synergies_command", required=True)
    p = syn.add_parser(
        "learn",
        help="learn a synergy basis by PCA of postures",
        description="Learn a synergy basis by PCA of postures (one per row, in radians; a CSV "
        "with '#' comments and an optional header of joint names, or a .npy array).",
    )
    p.add_argument("postures", help="postures file (.csv or .npy), one posture per row [rad]")
    p.add_argument(
        "--hand", default="paradigmatic", help="hand the postures are of (default: paradigmatic)"
    )
    p.add_argument(
        "--out", required=True, help="output basis file (.npz, .csv, .mat or .npy by suffix)"
    )
    p.add_argument(
        "--components",
        type=_positive_int,
        default=None,
        metavar="K",
        help="synergies to keep (default: every component of non-zero variance)",
    )
    p.set_defaults(func=_cmd_synergies_learn)
    p = syn.add_parser(
        "show",
        help="print a synergy basis: shape, explained variance, the first synergies per joint",
    )
    p.add_argument(
        "file", nargs="?", default=None, help="basis file (default: the embedded default basis)"
    )
    p.add_argument("--hand", default=None, help="order and name the rows for this hand")
    p.add_argument("--mean", default=None, help="mean posture file (.csv or .npy)")
    p.add_argument(
        "--count",
        type=_positive_int,
        default=3,
        metavar="N",
        help="synergies to print (default: 3)",
    )
    p.set_defaults(func=_cmd_synergies_show)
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
