"""``synergy-kin grasp``: close a hand on an object along a synergy direction, rate the grasp
(Ferrari–Canny ε, the synergy force-closure cost), write ``DIR/grasp.json`` and
``DIR/grasp.png``, and with ``--html FILE`` a meshcat page of the grasp."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING, Any

import numpy as np

from synergy_kin._text import counted
from synergy_kin.cli.console import note, warnings_to_stderr
from synergy_kin.cli.hands import add_hand_options, load, robot_source_of
from synergy_kin.cli.outputs import add_force_option, check_run_outputs
from synergy_kin.cli.values import floats, positive_float, positive_int
from synergy_kin.errors import GeometryError, UsageError

if TYPE_CHECKING:
    from synergy_kin.hands import Hand

__all__ = ["register"]

_SYNERGIES = "human | mapped:METHOD | FILE"


def _synergy_matrix(
    args: argparse.Namespace, hand: Hand, k: int
) -> tuple[np.ndarray, str, Any]:
    """S (nq, k) of ``hand`` for ``--synergies`` (at the start, for a mapped one), how it was
    chosen, and what the closure follows (S itself, or with ``--remap`` the map recomputed
    along it)."""
    from synergy_kin.synergies import SynergyBasis, default_synergies

    spec = args.synergies
    if spec is None:
        # the human hand moves with the basis itself; any other hand with it mapped
        spec = "human" if hand.name == args.human else "mapped:ellipsoid"
        if not args.quiet:
            note(f"synergies: {spec} (give --synergies {_SYNERGIES} to choose)")
    with warnings_to_stderr(args.quiet):
        basis = default_synergies()
        if spec.startswith("mapped:"):
            from synergy_kin.mapping import Mapper
            from synergy_kin.mapping.method import method_names

            method = spec.removeprefix("mapped:")
            if method not in method_names():
                raise UsageError(
                    f"--synergies {spec}: unknown method; use mapped:{'|'.join(method_names())}"
                )
            if k > basis.nz:
                raise UsageError(
                    f"--direction has {counted(k, 'value')}; the basis has {basis.nz} synergies: "
                    "give one value per synergy"
                )
            human = load(args.human, args, None, None, True, xacro=False)
            mapper = Mapper(human, hand, method, "pinv", basis, synergy_indices=list(range(k)))
            S = np.asarray(mapper.synergy_matrix())
            if not args.remap:
                return S, spec, S
            from synergy_kin.grasp.remapped import RemappedSynergies

            return S, f"{spec}, remapped along the closure", RemappedSynergies(mapper)
        if args.remap:
            raise UsageError(
                f"--remap recomputes a mapped synergy; --synergies {spec} is not one (use "
                "mapped:METHOD)"
            )
        if spec != "human":
            basis = SynergyBasis.load(spec)
        S = basis.for_hand(hand).S
    if k > S.shape[1]:
        raise UsageError(
            f"--direction has {counted(k, 'value')}; the synergy basis has {S.shape[1]} "
            "synergies: give one value per synergy"
        )
    return np.asarray(S[:, :k]), spec, np.asarray(S[:, :k])


def _object_pose(text: str | None) -> np.ndarray | None:
    """The 4 x 4 pose of ``--object-pose x,y,z,roll,pitch,yaw`` (None when not given)."""
    from synergy_kin.grasp.objects import pose_from_xyz_rpy

    if text is None:
        return None
    values = floats(text, "--object-pose")
    if values.size != 6:
        raise UsageError(
            f"--object-pose takes 6 numbers x,y,z [m],roll,pitch,yaw [rad], got {values.size}"
        )
    return pose_from_xyz_rpy(values)


def _cmd_grasp(args: argparse.Namespace) -> int:
    from synergy_kin.grasp.closing import close_hand
    from synergy_kin.grasp.closure_analysis import analyse_closure
    from synergy_kin.grasp.epsilon import ferrari_canny
    from synergy_kin.grasp.object_pose import default_object_pose
    from synergy_kin.grasp.objects import parse_object
    from synergy_kin.outputs.grasp import grasp_record, write_grasp_directory

    check_run_outputs(args.out, args.html, "grasp", args.force)  # before any work
    if args.edges < 3:
        raise UsageError(f"--edges {args.edges}: a friction cone needs at least 3 edges")
    if args.search is not None and args.object_pose is not None:
        raise UsageError("--search looks for the object's pose; give it or --object-pose, not both")
    source = robot_source_of(args)
    pose = _object_pose(args.object_pose)
    obj = parse_object(args.object, pose)  # a mesh is read here: before the hand
    direction = floats(args.direction, "--direction")
    hand = load(source, args, None, None, args.quiet)
    S, spec, along = _synergy_matrix(args, hand, direction.size)
    options = {"step": args.step, "tolerance": args.tolerance}
    if args.search is not None:
        from synergy_kin.grasp.pose_search import search_object_pose

        found = search_object_pose(hand, obj, along, direction, args.search, mu=args.mu,
                                   edges=args.edges, **options)  # fmt: skip
        obj, closure = found.object, found.closure
        if not args.quiet:
            at = obj.center
            note(
                f"searched {counted(found.tried, 'object pose')}: the best at ({at[0]:.3f}, "
                f"{at[1]:.3f}, {at[2]:.3f}) m, epsilon {found.epsilon:.4g} (at the default pose "
                f"{found.default_epsilon:.4g})"
            )
    else:
        if pose is None:
            obj, where = default_object_pose(hand, obj, S, direction, tolerance=args.tolerance)
            if not args.quiet:
                note(where)
        closure = close_hand(hand, obj, along, direction, **options)
    if not isinstance(along, np.ndarray):  # the grasp's synergies: those mapped where it is
        S = along.matrix(closure.q)
    quality = None
    if closure.contacts.n:
        c = closure.contacts
        quality = ferrari_canny(c.points, c.normals, obj.center, mu=args.mu, edges=args.edges,
                                length=obj.radius)  # fmt: skip
    analysis, why = None, ""
    try:
        analysis = analyse_closure(hand, closure, S)
    except GeometryError as exc:  # fewer than 3 contacts, or on one line
        why = str(exc)
    inputs: dict[str, Any] = {
        "robot": source, "object": args.object, "object_pose": args.object_pose or "default",
        "synergies": spec, "direction": direction.tolist(), "step_rad": args.step,
        "search": args.search,
        "tolerance_m": args.tolerance,
        "epsilon": {"metric": "L1", "mu": args.mu, "edges": args.edges, "length_m": obj.radius},
    }  # fmt: skip
    record = grasp_record(hand, closure, quality, analysis, inputs, analysis_note=why)
    out = write_grasp_directory(args.out, record, force=args.force, hand=hand, closure=closure)
    eps = 0.0 if quality is None else quality.epsilon
    cost = "-" if analysis is None else f"{analysis.cost:.4g}"
    print(
        f"{hand.name} on {obj.kind}: {counted(closure.contacts.n, 'contact')} on "
        f"{counted(sum(closure.touched), 'finger')}, "
        f"{'a grasp' if closure.formed else 'no grasp'}, "
        f"epsilon = {eps:.4g}, cost = {cost}; outputs in {out}/"
    )
    if args.html:
        from synergy_kin.viz.grasp_scene import export_grasp_html

        with warnings_to_stderr(args.quiet):
            page = export_grasp_html(
                hand, closure, args.html, mu=args.mu, epsilon=eps, force=args.force
            )
        print(f"view: {page}")
    return 0


def register(sub: Any) -> None:
    """Add ``grasp`` to the subcommands ``sub``."""
    p = sub.add_parser("grasp", help="close a hand on an object along a synergy; rate the grasp")
    p.add_argument("--robot", help="hand: built-in name, URDF, xacro or config (.toml)")
    p.add_argument("--config", help="hand config file (.toml), in place of --robot")
    p.add_argument(
        "--object",
        required=True,
        help="sphere:R | box:X,Y,Z | cylinder:R,L (axis z) | mesh:FILE (its convex hull) [m]",
    )
    p.add_argument(
        "--object-pose",
        metavar="X,Y,Z,ROLL,PITCH,YAW",
        help="the object in the hand's base frame [m, rad] (default: where the fingers close)",
    )
    p.add_argument(
        "--synergies",
        metavar="SPEC",
        help=f"{_SYNERGIES}: the human basis (the human hand), mapped onto the hand by a "
        "method (default mapped:ellipsoid), or a basis file for the hand",
    )
    p.add_argument(
        "--remap",
        action="store_true",
        help="with mapped: synergies, map them anew at every step of the closure (the paper's "
        "eq. 19 along the motion, the human hand closing too) instead of once at the start",
    )
    p.add_argument(
        "--human", default="paradigmatic", help="human-like hand of mapped: (default: paradigmatic)"
    )
    p.add_argument(
        "--direction", default="1", help="direction in synergy space, e.g. 1 or 1,0.3 (default 1)"
    )
    p.add_argument(
        "--search",
        type=positive_int,
        metavar="N",
        help="close on N object poses about the default one and keep the best grasp (force "
        "closure by epsilon, then fingers, then contacts); not with --object-pose",
    )
    p.add_argument("--step", type=positive_float, default=0.02, help="joint step [rad]")
    p.add_argument("--tolerance", type=positive_float, default=1e-3, help="contact [m]")
    p.add_argument("--mu", type=positive_float, default=0.5, help="friction of epsilon")
    p.add_argument("--edges", type=positive_int, default=8, help="friction cone edges (>= 3)")
    p.add_argument("--out", required=True, help="output directory (grasp.json, grasp.png)")
    p.add_argument(
        "--html",
        metavar="FILE",
        help="also write a self-contained meshcat HTML view of the grasp here (the hand, the "
        "object, the contacts and their friction cones at --mu)",
    )
    p.add_argument("--quiet", action="store_true", help="do not list the choices made")
    add_force_option(p)
    add_hand_options(p)
    p.set_defaults(func=_cmd_grasp)
