"""``synergy-kin synergies learn`` and ``show``: synergy bases from postures, and printed."""

from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from synergy_kin._text import counted
from synergy_kin.cli.console import warnings_to_stderr
from synergy_kin.cli.hands import add_package_dir_option
from synergy_kin.cli.outputs import add_force_option
from synergy_kin.cli.values import positive_int
from synergy_kin.errors import UsageError

__all__ = ["register"]


def _ratios(values: np.ndarray, limit: int = 10) -> str:
    shown = " ".join(f"{v:.3f}" for v in values[:limit])
    return shown + (" ..." if len(values) > limit else "")


def _cmd_synergies_learn(args: argparse.Namespace) -> int:
    from synergy_kin.hands import load_hand
    from synergy_kin.io import prepare_output_file
    from synergy_kin.synergies import learn_synergies
    from synergy_kin.synergies.formats import basis_file_kind

    if (args.postures is None) == (args.keypoints is None):
        raise UsageError("give one input: a postures FILE or --keypoints FILE [FILE ...]")
    if args.keypoints is not None and args.hand != "paradigmatic":
        raise UsageError(
            "--keypoints fits the paradigmatic hand to the keypoints: drop --hand (learn a "
            "robot's basis from its own postures)"
        )
    if args.left and args.keypoints is None:
        raise UsageError("--left mirrors keypoints: give --keypoints")
    prepare_output_file(args.out, basis_file_kind(args.out), force=args.force)
    with warnings_to_stderr():
        hand = load_hand(args.hand, package_dirs=args.package_dir)
        if args.keypoints is None:
            basis = learn_synergies(args.postures, hand, args.components)
        else:
            basis = _learn_from_keypoints(args.keypoints, args.left, hand, args.components)
        basis.save(args.out, force=args.force)
    ratio = basis.explained_variance_ratio
    assert ratio is not None  # a learnt basis has one
    print(f"{basis.source}: {basis.nz} synergies of {hand.name} ({basis.nq} joints)")
    print(f"  explained variance ratio: {_ratios(ratio)}")
    print(f"  cumulative:               {_ratios(np.cumsum(ratio))}")
    print(f"wrote {args.out}")
    return 0


def _learn_from_keypoints(paths: list[str], left: bool, hand: Any, k: int | None) -> Any:
    from synergy_kin.human import postures_from_keypoints, read_keypoint_frames
    from synergy_kin.synergies import learn_synergies

    fitted = postures_from_keypoints([read_keypoint_frames(p) for p in paths], left=left)
    mm = 1e3 * fitted.residual
    print(
        f"fitted the paradigmatic hand to {counted(len(fitted.postures), 'frame')} of "
        f"{counted(len(paths), 'recording')} ({counted(fitted.frames_lost, 'lost frame')} left "
        "out); landmark error median "
        f"{np.median(mm):.1f} mm, p90 {np.percentile(mm, 90):.1f} mm"
    )
    basis = learn_synergies(fitted.postures, hand, k, joint_names=fitted.joint_names)
    names = ", ".join(Path(p).name for p in paths[:3]) + (", ..." if len(paths) > 3 else "")
    return replace(basis, source=f"PCA of the hand fitted to {names}")


def _cmd_synergies_show(args: argparse.Namespace) -> int:
    from synergy_kin.hands import load_hand
    from synergy_kin.synergies import SynergyBasis, default_synergies

    with warnings_to_stderr():
        if args.file is None:
            basis = default_synergies()
            if args.mean is not None:
                basis = basis.with_mean(args.mean)
        else:
            basis = SynergyBasis.load(args.file, mean=args.mean)
        if args.hand is not None:
            basis = basis.for_hand(load_hand(args.hand, package_dirs=args.package_dir))
    mean = "with" if basis.mean is not None else "without"
    synergies = counted(basis.nz, "synergy", "synergies")
    print(f"{basis.source}: {counted(basis.nq, 'joint')} x {synergies}, {mean} a mean posture")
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


def register(sub: Any) -> None:
    """Add ``synergies`` (with ``learn`` and ``show``) to the subcommands ``sub``."""
    p = sub.add_parser("synergies", help="synergy bases: learn one from postures, show one")
    syn = p.add_subparsers(dest="synergies_command", required=True)
    p = syn.add_parser(
        "learn",
        help="learn a synergy basis by PCA of postures",
        description="Learn a synergy basis by PCA of postures (one per row, in radians; a CSV "
        "with '#' comments and an optional header of joint names, or a .npy array), or of the "
        "paradigmatic hand's postures fitted to keypoint recordings (--keypoints).",
    )
    p.add_argument(
        "postures", nargs="?", help="postures file (.csv or .npy), one posture per row [rad]"
    )
    p.add_argument(
        "--keypoints",
        nargs="+",
        metavar="FILE",
        help="instead, keypoint recordings (as retarget reads them): the paradigmatic hand "
        "fitted to every tracked frame, its postures learnt from",
    )
    p.add_argument("--left", action="store_true", help="the keypoints are a left hand's")
    p.add_argument(
        "--hand", default="paradigmatic", help="hand the postures are of (default: paradigmatic)"
    )
    p.add_argument(
        "--out", required=True, help="output basis file (.npz, .csv, .mat or .npy by suffix)"
    )
    p.add_argument(
        "--components",
        type=positive_int,
        default=None,
        metavar="K",
        help="synergies to keep (default: every component of non-zero variance)",
    )
    add_force_option(p)
    add_package_dir_option(p)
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
        type=positive_int,
        default=3,
        metavar="N",
        help="synergies to print (default: 3)",
    )
    add_package_dir_option(p)
    p.set_defaults(func=_cmd_synergies_show)
