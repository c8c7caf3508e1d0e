"""``synergy-kin retarget``: drive a robot hand from a recorded human hand (keypoints or glove
angles), write the run's directory, optionally its browser view."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING, Any

import numpy as np

from synergy_kin.cli.console import Progress, start_kernels, warnings_to_stderr
from synergy_kin.cli.hands import add_hand_options, load, robot_source_of
from synergy_kin.cli.outputs import add_force_option, check_run_outputs
from synergy_kin.cli.values import floats, names, nonnegative_float, positive_float, positive_int
from synergy_kin.errors import UsageError
from synergy_kin.human.routes import CALIBRATIONS, ROUTES
from synergy_kin.solvers.qp import QP_BACKENDS
from synergy_kin.solvers.solver import solver_names

if TYPE_CHECKING:
    from synergy_kin.human import Recording

__all__ = ["register"]


def _recording(args: argparse.Namespace, joint_names: tuple[str, ...]) -> Recording:
    from synergy_kin.human import read_joint_angles, read_keypoints

    if (args.keypoints is None) == (args.joint_angles is None):
        raise UsageError("give one input: --keypoints FILE or --joint-angles FILE")
    if args.keypoints is not None:
        return read_keypoints(args.keypoints, fps=args.fps)
    return read_joint_angles(args.joint_angles, joint_names, fps=args.fps)


def _calibration(text: str, recording: Recording) -> str | np.ndarray:
    """A named calibration, or frame number N (0-based) of the recording."""
    if text in CALIBRATIONS:
        return text
    try:
        i = int(text)
    except ValueError:
        raise UsageError(
            f"--calibration {text!r}: give {', '.join(CALIBRATIONS)} or a frame number"
        ) from None
    if not 0 <= i < len(recording):
        raise UsageError(f"--calibration {i}: the recording has frames 0..{len(recording) - 1}")
    frame = recording.frames[i]
    if not np.isfinite(frame).all():
        raise UsageError(
            f"--calibration {i}: that frame has NaN (the hand was lost); choose another"
        )
    return frame


def _landmarks(text: str) -> list[int]:
    values = floats(text, "--human-keypoints")
    if not np.all(values == np.round(values)):
        raise UsageError(
            f"--human-keypoints {text!r}: give landmark numbers 0-20, e.g. 4,8,12,16,20"
        )
    return [int(v) for v in values]


def _rotation(text: str | None) -> np.ndarray | None:
    if text is None:
        return None
    values = floats(text, "--rotation")
    if values.size != 9:
        raise UsageError(
            f"--rotation needs 9 numbers (a 3 x 3 rotation, row by row), got {values.size}"
        )
    return values.reshape(3, 3)


def _cmd_retarget(args: argparse.Namespace) -> int:
    from synergy_kin.human import Retargeter
    from synergy_kin.io.retarget_output import retarget_to_directory
    from synergy_kin.warmup import RETARGETING

    check_run_outputs(args.out, args.html, "retarget", args.force)
    robot_source = robot_source_of(args)
    from synergy_kin.human.hand_fit import HandFit

    recording = _recording(args, HandFit().hand.joint_names)
    route = args.route or ("synergies" if recording.kind == "angles" else "object")
    if recording.kind == "angles" and route == "object":
        raise UsageError("joint angles take the synergies route; drop --route object")
    robot = load(
        robot_source, args, names(args.robot_points, "--robot-points"), args.root_link, args.quiet
    )
    options: dict[str, Any] = {}
    if args.damping is not None:
        options["damping"] = args.damping
    if args.qp_backend is not None:
        options["backend"] = args.qp_backend
    synergies = None
    if args.synergies:
        from synergy_kin.synergies import SynergyBasis

        with warnings_to_stderr():
            synergies = SynergyBasis.load(args.synergies)
    keypoints = _landmarks(args.human_keypoints)
    robot_q0 = floats(args.robot_q0, "--robot-q0") if args.robot_q0 is not None else None
    with warnings_to_stderr():
        retargeter = Retargeter(
            robot, route, args.solver, method=args.method, human_keypoints=keypoints,
            calibration=_calibration(args.calibration, recording), synergies=synergies,
            synergies_k=args.synergies_k, feed_forward=args.feed_forward,
            center_weight=args.center_weight, rotation=_rotation(args.rotation), left=args.left,
            robot_q0=robot_q0, **options,
        )  # fmt: skip
    inputs = {
        "robot": robot_source, "root_link": args.root_link,
        "keypoints": args.keypoints, "joint_angles": args.joint_angles, "fps": args.fps,
        "route": route, "method": args.method, "solver": args.solver, "solver_options": options,
        "human_keypoints": keypoints, "calibration": args.calibration,
        "synergies": args.synergies or "default", "synergies_k": args.synergies_k,
        "feed_forward": args.feed_forward, "center_weight": args.center_weight,
        "rotation": args.rotation, "left": args.left,
    }  # fmt: skip
    poll = start_kernels(RETARGETING, args.quiet)  # the inputs hold: a first run compiles now
    with Progress(f"retargeting onto {robot.name}", quiet=args.quiet, poll=poll) as progress:
        out, traj, record = retarget_to_directory(
            retargeter, recording, args.out, inputs, progress, force=args.force
        )
    fid = record["fidelity"]
    print(
        f"{recording.source} -> {robot.name} ({route}, {retargeter.solver.name}): "
        f"{record['frames']} frames, {record['frames_held']} held, "
        f"{record['us_per_frame']['median']:.0f} us/frame median; aperture r "
        f"{_shown(fid['aperture_r'])}, spread r {_shown(fid['spread_r'])}; outputs in {out}/"
    )
    if args.html:
        from synergy_kin import viz

        with warnings_to_stderr():
            page = viz.export_retarget_html(traj, robot, args.html, force=args.force)
        print(f"view: {page}")
    return 0


def _shown(value: float) -> str:
    return "n/a" if not np.isfinite(value) else f"{value:.3f}"


def register(sub: Any) -> None:
    """Add ``retarget`` to the subcommands ``sub``."""
    p = sub.add_parser(
        "retarget", help="drive a robot hand from a recorded human hand (keypoints or glove angles)"
    )
    p.add_argument("--robot", help="robot hand: built-in name, URDF, xacro or config (.toml)")
    p.add_argument("--config", help="robot hand config file (.toml), in place of --robot")
    p.add_argument("--root-link", help="cut the robot hand out of a bigger model at this link")
    p.add_argument("--robot-points", help="robot reference frames, comma list (default: tips)")
    p.add_argument(
        "--keypoints", metavar="FILE", help="21 keypoints per frame [m] (.npy, .npz, .csv)"
    )
    p.add_argument(
        "--joint-angles",
        metavar="FILE",
        help="the paradigmatic hand's 20 joint angles per frame [rad]",
    )
    p.add_argument(
        "--fps",
        type=positive_float,
        help="frame rate [1/s]; a file's t column sets the times instead (both: they must agree)",
    )
    p.add_argument(
        "--route", choices=ROUTES, default=None, help="(default: object; synergies for angles)"
    )
    p.add_argument("--method", choices=("ellipsoid", "sphere"), default="ellipsoid")
    p.add_argument("--solver", choices=solver_names(), default="qp", help="(default: qp)")
    p.add_argument(
        "--qp-backend",
        default=None,
        metavar="NAME",
        help=f"QP backend: {', '.join(QP_BACKENDS)} or another qpsolvers backend installed",
    )
    p.add_argument("--damping", type=nonnegative_float, help="DLS/QP damping [m]")
    p.add_argument(
        "--human-keypoints",
        default="4,8,12,16,20",
        metavar="I,J,...",
        help="landmarks whose virtual object is tracked (default: the five tips)",
    )
    p.add_argument(
        "--calibration",
        default="reference",
        metavar="NAME|FRAME",
        help=f"when the objects coincide: {', '.join(CALIBRATIONS)} or a frame number "
        "(default: reference, the synergies' mean posture)",
    )
    p.add_argument("--synergies", help="synergy basis file (default: the built-in basis)")
    p.add_argument("--synergies-k", type=positive_int, default=5, help="synergies kept (default 5)")
    p.add_argument(
        "--feed-forward",
        action="store_true",
        help="synergies route: a step along the paper's rate map S_r before each correction",
    )
    p.add_argument(
        "--center-weight",
        type=positive_float,
        default=0.3,
        help="weight of the object centre against its shape (default 0.3)",
    )
    p.add_argument(
        "--rotation",
        metavar="R11,...,R33",
        help="rotation from the keypoints' frame to the keypoint frame, row by row",
    )
    p.add_argument("--left", action="store_true", help="the keypoints are of a left hand")
    p.add_argument("--robot-q0", help="robot configuration at the calibration, comma list or file")
    p.add_argument(
        "--out",
        required=True,
        help="output directory (trajectory.npz, retarget.json, trajectory.png)",
    )
    p.add_argument("--html", help="also write a self-contained meshcat HTML view here")
    p.add_argument("--quiet", action="store_true", help="no notes, no progress bar")
    add_force_option(p)
    add_hand_options(p)
    p.set_defaults(func=_cmd_retarget)
