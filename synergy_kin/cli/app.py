"""Command-line interface: parses arguments and calls the library, nothing more.

Every error the library raises on purpose is printed as one line on stderr and exits with code 2.
"""

from __future__ import annotations

import argparse
import contextlib
import sys
import time
import warnings
from collections.abc import Iterator, Sequence
from pathlib import Path

import numpy as np
from numba.core import event as numba_event

from synergy_kin.errors import MappingError, SynergyKinError, SynergyKinWarning
from synergy_kin.hands.builtin import BUILTIN_HANDS
from synergy_kin.hands.config import load_hand
from synergy_kin.hands.hand import Hand
from synergy_kin.mapping import MAPPING_METHODS, Mapper
from synergy_kin.mapping.trajectory import Trajectory
from synergy_kin.solvers import QP_BACKENDS, SOLVERS
from synergy_kin.synergies import SynergyBasis, default_synergies, learn_synergies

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
    """Print the library's warnings as one ``synergy-kin: warning:`` line each."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", SynergyKinWarning)
        try:
            yield
        finally:
            for w in caught:
                if issubclass(w.category, SynergyKinWarning):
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


class _Progress:
    """A progress bar on stderr, shown only once a run has taken more than a second."""

    def __init__(self, label: str, delay: float = 1.0) -> None:
        self.label, self.delay, self.start, self.shown = label, delay, time.perf_counter(), False

    def __call__(self, step: int, total: int) -> None:
        if time.perf_counter() - self.start < self.delay:
            return
        if step < total and step % max(1, total // 100):
            return
        done = int(30 * step / total)
        sys.stderr.write(f"\r{self.label} [{'#' * done}{'.' * (30 - done)}] {step}/{total}")
        self.shown = True
        if step == total:
            sys.stderr.write("\n")
        sys.stderr.flush()


def _xacro_args(pairs: Sequence[str] | None) -> dict[str, str]:
    out = {}
    for pair in pairs or ():
        name, sep, value = pair.partition("=")
        if not sep or not name:
            raise MappingError(f"xacro argument {pair!r} is not NAME=VALUE; write it so")
        out[name] = value
    return out


def _floats(text: str, what: str) -> np.ndarray:
    """A comma list of numbers, or a file of them (CSV or whitespace, '#' comments)."""
    path = Path(text)
    try:
        if path.is_file():
            return np.loadtxt(
                path, delimiter="," if path.suffix == ".csv" else None, comments="#", ndmin=1
            )
        return np.array([float(v) for v in text.split(",") if v.strip()])
    except ValueError as exc:
        raise MappingError(
            f"{what} {text!r} is not a comma list of numbers or a file of them ({exc}); fix it"
        ) from None


def _names(text: str | None) -> list[str] | None:
    return [n.strip() for n in text.split(",") if n.strip()] if text else None


def _load(
    source: str, args: argparse.Namespace, points: str | None, root_link: str | None, quiet: bool
) -> Hand:
    with _warnings_to_stderr():
        hand = load_hand(
            source,
            reference_points=_names(points),
            root_link=root_link,
            xacro_args=_xacro_args(args.xacro_arg),
        )
    if not quiet and source not in BUILTIN_HANDS:
        for note in hand.notes:
            print(f"synergy-kin: {hand.name}: {note}", file=sys.stderr)
    return hand


def _mapper_from_args(args: argparse.Namespace) -> tuple[Mapper, np.ndarray, dict]:
    """Build the Mapper and the synergy input of ``map`` / ``view``."""
    with _warnings_to_stderr():
        basis = (
            SynergyBasis.load(args.synergies, mean=args.mean)
            if args.synergies
            else default_synergies()
        )
    robot_source = args.config or args.robot
    if robot_source is None:
        raise MappingError("no robot hand given; pass --robot NAME|PATH or --config FILE")
    human = _load(args.human, args, args.human_points, None, args.quiet)
    robot = _load(robot_source, args, args.robot_points, args.root_link, args.quiet)
    if args.synergy is not None and args.zdot is not None:
        raise MappingError("give --synergy K or --zdot v1,v2,..., not both")
    if args.zdot is not None and Path(args.zdot).is_file():  # a time series, one row per step
        series = np.loadtxt(
            args.zdot, delimiter="," if args.zdot.endswith(".csv") else None, comments="#", ndmin=2
        )
        indices, zdot = list(range(series.shape[1])), series
    elif args.zdot is not None:
        zdot = _floats(args.zdot, "--zdot")
        indices = list(range(zdot.size))
    else:
        k = 1 if args.synergy is None else args.synergy
        indices, zdot = [k - 1], np.array([args.rate])
    if max(indices) >= basis.nz or min(indices) < 0:
        raise MappingError(
            f"the synergy basis has {basis.nz} synergies; --synergy / --zdot ask "
            f"for synergy {max(indices) + 1}"
        )
    options = {}
    if args.damping is not None:
        options["damping"] = args.damping
    if args.solver == "qp":
        options["backend"] = args.qp_backend
    mapper = Mapper(
        human, robot, args.method, args.solver, basis,
        synergy_indices=indices,
        human_q0=_floats(args.human_q0, "--human-q0") if args.human_q0 else None,
        robot_q0=_floats(args.robot_q0, "--robot-q0") if args.robot_q0 else None,
        k_sc=args.k_sc,
        **options,
    )  # fmt: skip
    inputs = {
        "human": args.human, "robot": robot_source, "root_link": args.root_link,
        "method": args.method, "solver": args.solver, "solver_options": options,
        "synergies": args.synergies or "default", "synergy_indices": indices,
        "zdot": np.asarray(zdot).tolist(), "duration": args.duration, "dt": args.dt,
        "k_sc": args.k_sc if args.k_sc is not None else "r_robot / r_human at every step",
    }  # fmt: skip
    return mapper, zdot, inputs


def _run_mapping(args: argparse.Namespace, view: bool) -> tuple[Mapper, Trajectory]:
    """Build the mapping, check every output path and (for a view) the meshes, run, write."""
    from synergy_kin.io.atomic import prepare_output_dir, prepare_output_file
    from synergy_kin.io.mapping_json import map_to_directory

    prepare_output_dir(args.out)
    if args.html:
        prepare_output_file(args.html, "HTML output")
    mapper, zdot, inputs = _mapper_from_args(args)
    if view or args.html:  # a view needs the meshes: fail before anything is written
        for hand in (mapper.human, mapper.robot):
            hand.geometry_model("visual")
    duration = args.duration if args.duration is not None else (None if np.ndim(zdot) == 2 else 1.0)
    out, traj = map_to_directory(
        mapper,
        zdot,
        duration,
        args.dt,
        args.out,
        inputs,
        progress=_Progress(f"mapping onto {mapper.robot.name}"),
    )
    print(
        f"{mapper.human.name} -> {mapper.robot.name} ({args.method}, {args.solver}): "
        f"k_sc = {traj.k_sc[0]:.4f}, {len(traj)} samples; outputs in {out}/"
    )
    if args.html:
        from synergy_kin import viz

        print(f"view: {viz.export_html(traj, mapper.human, mapper.robot, args.html)}")
    return mapper, traj


def _cmd_map(args: argparse.Namespace) -> int:
    _run_mapping(args, view=False)
    return 0


def _cmd_view(args: argparse.Namespace) -> int:
    mapper, traj = _run_mapping(args, view=True)
    if args.html:
        return 0
    from synergy_kin import viz

    live = viz.show(traj, mapper.human, mapper.robot, open_browser=args.open)
    print(f"meshcat viewer at {live.url} (Ctrl-C to stop)", flush=True)
    live.serve_forever()
    return 0


def _cmd_quality(args: argparse.Namespace) -> int:
    from synergy_kin.paper import write_quality_report

    with _warnings_to_stderr():
        basis = SynergyBasis.load(args.synergies, mean=args.mean) if args.synergies else None
    out = write_quality_report(
        args.out, synergies=basis, synergy_name=args.synergies, solver=args.solver,
        rigid_body=not args.no_fig4,
        progress=lambda msg: print(f"synergy-kin: {msg}", file=sys.stderr),
    )  # fmt: skip
    print(f"quality report: {Path(out) / 'quality_report.md'}")
    return 0


def _cmd_inspect(args: argparse.Namespace) -> int:
    from synergy_kin.hands.inspect import describe_hand, write_config

    hand = _load(args.source, args, args.points, args.root_link, quiet=True)
    print(describe_hand(hand))
    if args.write_config:
        print(f"wrote {write_config(hand, args.write_config)}")
    return 0


def _add_hand_options(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--xacro-arg",
        action="append",
        metavar="NAME=VALUE",
        help="xacro argument for xacro sources (repeatable)",
    )


def _add_map_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--robot", help="robot hand: built-in name, URDF, xacro or config (.toml)")
    p.add_argument("--config", help="robot hand config file (.toml), in place of --robot")
    p.add_argument(
        "--human", default="paradigmatic", help="human-like hand (default: paradigmatic)"
    )
    p.add_argument("--method", choices=MAPPING_METHODS, default="ellipsoid")
    p.add_argument("--solver", choices=SOLVERS, default="dls")
    p.add_argument("--qp-backend", choices=QP_BACKENDS, default=QP_BACKENDS[0])
    p.add_argument("--damping", type=float, help="DLS/QP damping [m] (default 1e-3)")
    p.add_argument(
        "--synergy",
        type=_positive_int,
        metavar="K",
        help="move along synergy K alone (1-based; default 1) at --rate",
    )
    p.add_argument("--rate", type=float, default=1.0, help="rate of --synergy K [1/s]")
    p.add_argument(
        "--zdot",
        metavar="V1,V2,...|FILE",
        help="rates of synergies 1..m [1/s], or a file with one row per step",
    )
    p.add_argument("--duration", type=float, default=None, help="[s] (default 1)")
    p.add_argument("--dt", type=float, default=0.01, help="step [s] (default 0.01)")
    p.add_argument(
        "--k-sc",
        type=float,
        default=None,
        help="fixed scaling factor (default: r_robot / r_human, every step)",
    )
    p.add_argument("--synergies", help="synergy basis file (.npz, .csv, .mat, .npy)")
    p.add_argument("--mean", help="mean posture file for --synergies")
    p.add_argument("--human-q0", help="human start, comma list or file (default: basis mean)")
    p.add_argument("--robot-q0", help="robot start, comma list or file (default: the hand's)")
    p.add_argument("--human-points", help="human reference frames, comma list (default: tips)")
    p.add_argument("--robot-points", help="robot reference frames, comma list (default: tips)")
    p.add_argument("--root-link", help="cut the robot hand out of a bigger model at this link")
    p.add_argument("--quiet", action="store_true", help="do not list the choices made")
    _add_hand_options(p)


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors (the usage is one --help away)."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``synergy-kin``."""
    parser = _Parser(
        prog="synergy-kin",
        description="Map human-hand postural synergies onto robotic hands of any kinematics.",
    )
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser("map", help="map synergies onto a robot hand along a motion (main job)")
    _add_map_options(p)
    p.add_argument(
        "--out",
        required=True,
        help="output directory (mapping.json, trajectory.npz, trajectory.png, joints.png)",
    )
    p.add_argument("--html", help="also write a self-contained meshcat HTML view here")
    p.set_defaults(func=_cmd_map)

    p = sub.add_parser("view", help="map, then show the motion in the browser (meshcat)")
    _add_map_options(p)
    p.add_argument("--out", default="synergy_kin_view", help="directory for the plots and data")
    p.add_argument("--html", help="write a self-contained HTML file instead of serving live")
    p.add_argument("--open", action="store_true", help="open the live view in a browser")
    p.set_defaults(func=_cmd_view)

    p = sub.add_parser("quality", help="grasp quality of the mapped synergies: Tables I-II, Fig. 4")
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--synergies", help="synergy basis file (default: the embedded default)")
    p.add_argument("--mean", help="mean posture file for --synergies")
    p.add_argument("--solver", choices=SOLVERS, default="pinv", help="J_r^# (default: pinv)")
    p.add_argument("--no-fig4", action="store_true", help="skip the rigid-body experiment")
    p.set_defaults(func=_cmd_quality)

    p = sub.add_parser("inspect", help="a hand's kinematic tree, tips, DoF and enclosing sphere")
    p.add_argument("source", help="built-in name, URDF, xacro or config (.toml)")
    p.add_argument("--root-link", help="cut the hand out of a bigger model at this link")
    p.add_argument("--points", help="reference frames, comma list (default: the tips)")
    p.add_argument("--write-config", metavar="FILE", help="write an editable hand config (.toml)")
    _add_hand_options(p)
    p.set_defaults(func=_cmd_inspect)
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


class _CompileNotice(numba_event.Listener):
    """Tells a terminal once that numba is compiling: the first run after an install is otherwise
    a silent minute (later runs load the cached machine code and never compile)."""

    def __init__(self) -> None:
        self.registered = self.said = False

    def on_start(self, event: numba_event.Event) -> None:
        if not self.said and sys.stderr.isatty():
            self.said = True
            print(
                "synergy-kin: compiling the per-step kernels (first run after an install or "
                "update, about a minute; later runs load them from numba's cache)",
                file=sys.stderr,
                flush=True,
            )

    def on_end(self, event: numba_event.Event) -> None:
        pass


_NOTICE = _CompileNotice()


def _announce_compilation() -> None:
    if not _NOTICE.registered:
        _NOTICE.registered = True
        numba_event.register("numba:compile", _NOTICE)


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``synergy-kin``; returns the exit code."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, or a usage error already printed on one line
        return int(exc.code or 0)
    np.set_printoptions(precision=4, suppress=True)
    _announce_compilation()
    try:
        return int(args.func(args))
    except SynergyKinError as exc:
        print(f"synergy-kin: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # output piped into head & co.: stop quietly
        sys.stderr.close()
        return 0


if __name__ == "__main__":
    sys.exit(main())
