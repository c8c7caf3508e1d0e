"""``synergy-kin map`` (the main job) and ``synergy-kin view``: map synergies along a motion,
write the run's directory, show it in the browser."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING, Any

import numpy as np

from synergy_kin._text import counted
from synergy_kin.cli.console import (
    Progress,
    kernels_clause,
    note,
    start_kernels,
    warnings_to_stderr,
)
from synergy_kin.cli.hands import add_hand_options, load, robot_source_of
from synergy_kin.cli.outputs import add_force_option, check_run_outputs
from synergy_kin.cli.values import (
    finite_float,
    float_rows,
    floats,
    names,
    nonnegative_float,
    positive_float,
    positive_int,
)
from synergy_kin.errors import UsageError
from synergy_kin.mapping.method import method_names
from synergy_kin.solvers.qp import QP_BACKENDS
from synergy_kin.solvers.solver import solver_names

if TYPE_CHECKING:
    from synergy_kin.mapping import Mapper, Trajectory

__all__ = ["register"]


def _mapper_from_args(args: argparse.Namespace) -> tuple[Mapper, np.ndarray, dict[str, Any]]:
    """Build the Mapper and the synergy input of ``map`` / ``view``."""
    from synergy_kin.mapping import Mapper
    from synergy_kin.synergies import SynergyBasis, default_synergies

    with warnings_to_stderr():
        basis = (
            SynergyBasis.load(args.synergies, mean=args.mean)
            if args.synergies
            else default_synergies()
        )
    robot_source = robot_source_of(args)
    if args.synergy is not None and args.zdot is not None:
        raise UsageError("give --synergy K or --zdot v1,v2,..., not both")
    human_q0 = floats(args.human_q0, "--human-q0") if args.human_q0 is not None else None
    robot_q0 = floats(args.robot_q0, "--robot-q0") if args.robot_q0 is not None else None
    human_points = names(args.human_points, "--human-points")
    robot_points = names(args.robot_points, "--robot-points")
    human = load(args.human, args, human_points, None, args.quiet, xacro=False)
    robot = load(robot_source, args, robot_points, args.root_link, args.quiet)
    series = float_rows(args.zdot, "--zdot") if args.zdot is not None else None
    if series is not None:  # a time series, one row per step
        indices, zdot = list(range(series.shape[1])), series
    elif args.zdot is not None:
        zdot = floats(args.zdot, "--zdot")
        indices = list(range(zdot.size))
    else:
        k = 1 if args.synergy is None else args.synergy
        indices, zdot = [k - 1], np.array([args.rate])
    if max(indices) >= basis.nz or min(indices) < 0:
        raise UsageError(
            f"the synergy basis has {counted(basis.nz, 'synergy', 'synergies')}; --synergy / "
            f"--zdot ask for synergy {max(indices) + 1}"
        )
    method_options: dict[str, Any] = {}
    if args.pad is not None:
        if args.method != "ellipsoid":
            raise UsageError(f"--pad is an option of the ellipsoid method, not {args.method}")
        method_options["pad"] = args.pad
    options: dict[str, Any] = {}
    if args.damping is not None:
        options["damping"] = args.damping
    if args.qp_backend is not None:
        options["backend"] = args.qp_backend
    mapper = Mapper(
        human, robot, args.method, args.solver, basis,
        synergy_indices=indices, human_q0=human_q0, robot_q0=robot_q0, k_sc=args.k_sc,
        align_frames=not args.no_align_frames,
        **method_options, **options,
    )  # fmt: skip
    if not args.quiet:
        for line in mapper.method.notes():  # e.g. which points the fingertip baseline paired
            note(line)
    inputs = {
        "human": args.human, "robot": robot_source, "root_link": args.root_link,
        "method": args.method, "method_options": method_options, "solver": args.solver,
        "solver_options": options,
        "synergies": args.synergies or "default", "synergy_indices": indices,
        "zdot": np.asarray(zdot).tolist(), "duration": args.duration, "dt": args.dt,
        "k_sc": args.k_sc if args.k_sc is not None else "r_robot / r_human at every step",
        "align_frames": not args.no_align_frames,
    }  # fmt: skip
    return mapper, zdot, inputs


def _run_mapping(args: argparse.Namespace, view: bool) -> tuple[Mapper, Trajectory]:
    """Check every output path, build the mapping, run, write (a view without ``--out`` writes
    no directory)."""
    from synergy_kin.outputs.mapping import map_to_directory

    check_run_outputs(args.out, args.html, args.command, args.force)
    mapper, zdot, inputs = _mapper_from_args(args)
    from synergy_kin.warmup import MAPPING

    poll = start_kernels(MAPPING, args.quiet)  # the inputs hold: a first run compiles now
    duration = args.duration if args.duration is not None else (None if np.ndim(zdot) == 2 else 1.0)
    with Progress(f"mapping onto {mapper.robot.name}", quiet=args.quiet, poll=poll) as progress:
        if args.out is None:
            mapper.reset()
            traj = mapper.run(zdot, duration, args.dt, progress=progress)
        else:
            out, traj = map_to_directory(
                mapper, zdot, duration, args.dt, args.out, inputs, progress=progress,
                command=args.command, force=args.force,
            )  # fmt: skip
    where = "" if args.out is None else f"; outputs in {out}/"
    print(
        f"{mapper.human.name} -> {mapper.robot.name} ({args.method}, {args.solver}): "
        f"k_sc = {traj.k_sc[0]:.4f}, {counted(len(traj), 'sample')}{kernels_clause()}{where}"
    )
    if args.html:
        from synergy_kin import viz

        with warnings_to_stderr():
            page = viz.export_html(traj, mapper.human, mapper.robot, args.html, force=args.force)
        print(f"view: {page}")
    return mapper, traj


def _cmd_map(args: argparse.Namespace) -> int:
    _run_mapping(args, view=False)
    return 0


def _cmd_view(args: argparse.Namespace) -> int:
    mapper, traj = _run_mapping(args, view=True)
    if args.html:
        return 0
    from synergy_kin import viz

    with warnings_to_stderr():
        live = viz.show(traj, mapper.human, mapper.robot, open_browser=args.open)
    print(f"meshcat viewer at {live.url} (Ctrl-C to stop)", flush=True)
    live.serve_forever()
    return 0


def _add_map_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--robot", help="robot hand: built-in name, URDF, xacro or config (.toml)")
    p.add_argument("--config", help="robot hand config file (.toml), in place of --robot")
    p.add_argument(
        "--human", default="paradigmatic", help="human-like hand (default: paradigmatic)"
    )
    # the registries as they are when the parser is built: a method or solver registered by the
    # user's code before is offered too
    p.add_argument("--method", choices=method_names(), default="ellipsoid")
    p.add_argument("--solver", choices=solver_names(), default="dls")
    p.add_argument(
        "--qp-backend",
        default=None,
        metavar="NAME",
        help=f"QP backend: {', '.join(QP_BACKENDS)} or another qpsolvers backend installed "
        "(default: daqp)",
    )
    p.add_argument("--damping", type=nonnegative_float, help="DLS/QP damping [m] (default 1e-3)")
    p.add_argument(
        "--pad",
        type=nonnegative_float,
        metavar="FRACTION",
        help="ellipsoid: pass each strain on as the rate of its semi-axis padded by this "
        "fraction of the largest (retargeting's 0.3; default 0, the paper)",
    )
    p.add_argument(
        "--synergy",
        type=positive_int,
        metavar="K",
        help="move along synergy K alone (1-based; default 1) at --rate",
    )
    p.add_argument("--rate", type=finite_float, default=1.0, help="rate of --synergy K [1/s]")
    p.add_argument(
        "--zdot",
        metavar="V1,V2,...|FILE",
        help="rates of synergies 1..m [1/s], or a file with one row per step",
    )
    p.add_argument("--duration", type=positive_float, default=None, help="[s] (default 1)")
    p.add_argument("--dt", type=positive_float, default=0.01, help="step [s] (default 0.01)")
    p.add_argument(
        "--k-sc",
        type=positive_float,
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
    p.add_argument(
        "--no-align-frames",
        action="store_true",
        help="impose the human object's motion in the robot's base frame as it is (SynGrasp), "
        "not through the hands' common frames",
    )
    p.add_argument(
        "--quiet", action="store_true", help="do not list the choices made, no progress bar"
    )
    add_force_option(p)
    add_hand_options(p)


def register(sub: Any) -> None:
    """Add ``map`` and ``view`` to the subcommands ``sub``."""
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
    p.add_argument(
        "--out", default=None, help="also write the run's directory here (default: none)"
    )
    p.add_argument("--html", help="write a self-contained HTML file instead of serving live")
    p.add_argument("--open", action="store_true", help="open the live view in a browser")
    p.set_defaults(func=_cmd_view)
