"""``synergy-kin hands`` and ``synergy-kin inspect``: the hands, their trees, tips and configs."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING, Any

from synergy_kin._text import counted
from synergy_kin.cli.console import note, warnings_to_stderr
from synergy_kin.cli.outputs import add_force_option
from synergy_kin.cli.values import names, xacro_args
from synergy_kin.errors import UsageError
from synergy_kin.hands.builtin import BUILTIN_HANDS

if TYPE_CHECKING:
    from synergy_kin.hands import Hand

__all__ = ["register", "load", "add_hand_options", "add_package_dir_option", "robot_source_of"]


def add_package_dir_option(p: argparse.ArgumentParser) -> None:
    """``--package-dir``: where a URDF's ``package://`` meshes are (every command that loads a
    hand)."""
    p.add_argument(
        "--package-dir",
        action="append",
        metavar="DIR",
        help="a directory where package://NAME/... meshes resolve as DIR/NAME/... (repeatable)",
    )


def add_hand_options(p: argparse.ArgumentParser) -> None:
    """Options of every command that loads a hand from a description."""
    p.add_argument(
        "--xacro-arg",
        action="append",
        metavar="NAME=VALUE",
        help="xacro argument of the (robot) hand's .xacro source (repeatable)",
    )
    add_package_dir_option(p)


def robot_source_of(args: argparse.Namespace) -> str:
    """The robot hand of ``--robot`` or ``--config`` (exactly one of them)."""
    if args.config is not None and args.robot is not None:
        raise UsageError("give --robot NAME|PATH or --config FILE, not both")
    source = args.config if args.config is not None else args.robot
    if source is None:
        raise UsageError("no robot hand given; pass --robot NAME|PATH or --config FILE")
    return str(source)


def load(
    source: str,
    args: argparse.Namespace,
    points: list[str] | None,
    root_link: str | None,
    quiet: bool,
    xacro: bool = True,
    notes: bool = True,
) -> Hand:
    """The hand ``source`` with the command line's reference points, root link, package
    directories and (for the hand the xacro arguments are for, ``xacro``) xacro arguments; the
    choices made for a hand that is not built in (with ``notes``) and its warnings are printed
    on stderr unless ``quiet``."""
    from synergy_kin.hands import load_hand

    with warnings_to_stderr(quiet):
        hand = load_hand(
            source,
            reference_points=points,
            root_link=root_link,
            xacro_args=xacro_args(args.xacro_arg) if xacro else None,
            package_dirs=args.package_dir,
        )
    if notes and not quiet and source not in BUILTIN_HANDS:
        for line in hand.notes:
            note(f"{hand.name}: {line}")
    return hand


def _cmd_hands(args: argparse.Namespace) -> int:
    from synergy_kin.hands import load_hand

    for name in args.hands or list(BUILTIN_HANDS):
        with warnings_to_stderr():
            hand = load_hand(name, package_dirs=args.package_dir)
        pos = hand.positions(hand.start)
        mimic = f", {len(hand.mimic_joint_names)} mimic" if hand.mimic_joint_names else ""
        print(
            f"{hand.name}: {hand.nq} DoF{mimic}, {counted(hand.n_points, 'reference point')} at "
            "the start configuration [m]:"
        )
        for label, p in zip(hand.point_names, pos, strict=True):
            print(f"  {label:<16s} {p[0]: .4f} {p[1]: .4f} {p[2]: .4f}")
    return 0


def _cmd_inspect(args: argparse.Namespace) -> int:
    from synergy_kin.hands.fingers import name_fingers
    from synergy_kin.hands.inspect import HAND_CONFIG, describe_hand, write_config
    from synergy_kin.io import prepare_output_file

    if args.write_config:
        prepare_output_file(args.write_config, HAND_CONFIG, force=args.force)
    # the notes are part of the description printed below; the warnings are printed here
    points = names(args.points, "--points")
    hand = load(args.source, args, points, args.root_link, quiet=False, notes=False)
    fingers = name_fingers(hand)
    print(describe_hand(hand, fingers))
    if args.write_config:
        print(f"wrote {write_config(hand, args.write_config, force=args.force, fingers=fingers)}")
    return 0


def register(sub: Any) -> None:
    """Add ``hands`` and ``inspect`` to the subcommands ``sub``."""
    p = sub.add_parser("inspect", help="a hand's kinematic tree, tips, DoF and enclosing sphere")
    p.add_argument("source", help="built-in name, URDF, xacro or config (.toml)")
    p.add_argument("--root-link", help="cut the hand out of a bigger model at this link")
    p.add_argument("--points", help="reference frames, comma list (default: the tips)")
    p.add_argument("--write-config", metavar="FILE", help="write an editable hand config (.toml)")
    add_force_option(p)
    add_hand_options(p)
    p.set_defaults(func=_cmd_inspect)
    p = sub.add_parser(
        "hands", help="list hands: DoF and reference points at the start configuration"
    )
    p.add_argument(
        "hands",
        nargs="*",
        help=f"built-in names or URDF/xacro/TOML paths (default: {', '.join(BUILTIN_HANDS)})",
    )
    add_package_dir_option(p)
    p.set_defaults(func=_cmd_hands)
