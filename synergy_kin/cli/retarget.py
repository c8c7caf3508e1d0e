"""``synergy-kin retarget``: drive a robot hand from a human hand (recorded keypoints or glove
angles, a video, a live camera), write the run's directory, optionally its browser view."""

from __future__ import annotations

import argparse
from pathlib import Path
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
from synergy_kin.cli.detection import (
    add_detection_options,
    add_source_options,
    ctrl_c_stops,
    detector,
    source,
)
from synergy_kin.cli.hands import add_hand_options, load, robot_source_of
from synergy_kin.cli.outputs import add_force_option, check_run_outputs
from synergy_kin.cli.settings_options import add_settings_options
from synergy_kin.cli.values import (
    floats,
    names,
    positive_float,
)
from synergy_kin.errors import UsageError
from synergy_kin.human.calibrations import CALIBRATIONS
from synergy_kin.solvers.solver import solver_names

if TYPE_CHECKING:
    from synergy_kin.human import Recording
    from synergy_kin.human.config import RetargetConfig

__all__ = ["register", "settings_of", "pinch_closed"]

# option -> RetargetConfig field, for the options given by value
_SETTINGS = {
    "route": "route", "solver": "solver", "damping": "damping", "qp_backend": "backend",
    "method": "method", "scale": "scale", "tip_weight": "tip_weight",
    "center_weight": "center_weight", "synergies": "synergies", "synergies_k": "synergies_k",
    "velocity_scale": "velocity_scale",
}  # fmt: skip


def _inputs(args: argparse.Namespace) -> str:
    given = [
        n for n in ("keypoints", "joint_angles", "video", "camera") if getattr(args, n) is not None
    ]
    if len(given) != 1:
        raise UsageError(
            "give one input: --keypoints FILE, --joint-angles FILE, --video FILE or --camera INDEX"
        )
    if given[0] in ("video", "camera") and args.left:
        raise UsageError(
            "a video's left hand is mirrored by the detector itself: give --hand left, not --left"
        )
    if given[0] not in ("video", "camera") and args.overlay is not None:
        raise UsageError("--overlay draws a video's or camera's images: give --video or --camera")
    return given[0]


def _recording(args: argparse.Namespace, joint_names: tuple[str, ...]) -> Recording:
    from synergy_kin.human import read_joint_angles, read_keypoints

    if args.keypoints is not None:
        return read_keypoints(args.keypoints, fps=args.fps)
    return read_joint_angles(args.joint_angles, joint_names, fps=args.fps)


def _calibration(text: str | None) -> str | int | None:
    """A named calibration, or frame number N (0-based) of the recording."""
    if text is None or text in CALIBRATIONS:
        return text
    try:
        i = int(text)
    except ValueError:
        raise UsageError(
            f"--calibration {text!r}: give {', '.join(CALIBRATIONS)} or a frame number"
        ) from None
    if i < 0:
        raise UsageError(f"--calibration {i}: give a frame number 0, 1, ...")
    return i


def _landmarks(text: str | None) -> list[int] | None:
    if text is None:
        return None
    values = floats(text, "--human-keypoints")
    if not np.all(values == np.round(values)):
        raise UsageError(
            f"--human-keypoints {text!r}: give landmark numbers 0-20, e.g. 4,8,12,16,20"
        )
    return [int(v) for v in values]


def _rotation(text: str | None) -> list[float] | None:
    if text is None:
        return None
    values = floats(text, "--rotation")
    if values.size != 9:
        raise UsageError(
            f"--rotation needs 9 numbers (a 3 x 3 rotation, row by row), got {values.size}"
        )
    return values.tolist()


def settings_of(args: argparse.Namespace) -> RetargetConfig:
    """The retargeting settings of the command line: ``--settings FILE`` (TOML), then every
    option given on the command line over it."""
    from synergy_kin.human.config import RetargetConfig

    base = RetargetConfig.from_toml(args.settings) if args.settings else RetargetConfig()
    changes: dict[str, Any] = {
        field: getattr(args, option)
        for option, field in _SETTINGS.items()
        if getattr(args, option) is not None
    }
    extra = {
        "human_keypoints": _landmarks(args.human_keypoints),
        "calibration": _calibration(args.calibration),
        "rotation": _rotation(args.rotation),
        "robot_q0": floats(args.robot_q0, "--robot-q0") if args.robot_q0 is not None else None,
    }
    changes.update({k: v for k, v in extra.items() if v is not None})
    for flag, field, value in (("left", "left", True), ("feed_forward", "feed_forward", True),
                               ("no_collisions", "collisions", False),
                               ("no_pinch", "pinch", False)):  # fmt: skip
        if getattr(args, flag):
            changes[field] = value
    return base.replace(**changes)


def _cmd_retarget(args: argparse.Namespace) -> int:
    kind = _inputs(args)
    check_run_outputs(args.out, args.html, "retarget", args.force)
    if args.overlay is not None:
        from synergy_kin.io.atomic import prepare_output_file
        from synergy_kin.outputs.overlay import OVERLAY_VIDEO

        if Path(args.overlay).suffix.lower() != ".mp4":
            raise UsageError(f"--overlay {args.overlay!r}: the overlay is an .mp4; name it so")
        prepare_output_file(args.overlay, OVERLAY_VIDEO, force=args.force)
    config = settings_of(args)
    robot_source = robot_source_of(args)
    images = None
    if kind in ("video", "camera"):  # a camera is opened and read here, before the robot
        with warnings_to_stderr(args.quiet):
            images = source(args)
    from synergy_kin.human.hand_fit import HandFit

    recording = None
    if kind in ("keypoints", "joint_angles"):
        recording = _recording(args, HandFit().hand.joint_names)
        if recording.kind == "angles":
            if args.route == "object":
                raise UsageError("joint angles take the synergies route; drop --route object")
            config = config.replace(route="synergies")
        cal = config.calibration
        if isinstance(cal, int) and cal >= len(recording):
            last = len(recording) - 1
            raise UsageError(f"--calibration {cal}: the recording has frames 0..{last}")
        if isinstance(cal, int) and not np.isfinite(recording.frames[cal]).all():
            raise UsageError(
                f"--calibration {cal}: that frame has NaN (the hand was lost); choose another"
            )
    robot = load(
        robot_source, args, names(args.robot_points, "--robot-points"), args.root_link, args.quiet
    )
    from synergy_kin.human import Retargeter

    with warnings_to_stderr(args.quiet):
        retargeter = Retargeter(robot, config=config)
    if not args.quiet:
        for line in retargeter.notes:
            note(line)
        pairs = ", ".join(f"{r} <- {h}" for r, (h, _) in retargeter.point_pairs.items())
        note(f"point pairs (robot <- human): {pairs}")
    inputs = {
        "robot": robot_source, "root_link": args.root_link, "keypoints": args.keypoints,
        "joint_angles": args.joint_angles, "video": args.video, "camera": args.camera,
        "fps": args.fps, "settings": args.settings,
    }  # fmt: skip
    from synergy_kin.warmup import RETARGETING

    poll = start_kernels(RETARGETING, args.quiet)  # the inputs hold: a first run compiles now
    extra: dict[str, bytes] = {}
    if recording is None:  # a video or a camera: detect first (a camera live, shown)
        tracked = _track(args, images, retargeter, poll)
        recording = tracked.as_recording()
        extra["keypoints.npz"] = tracked.npz_bytes()
    from synergy_kin.outputs.retarget import retarget_to_directory

    with warnings_to_stderr(args.quiet), Progress(
        f"retargeting onto {robot.name}", quiet=args.quiet, poll=poll
    ) as progress:
        out, traj, record = retarget_to_directory(
            retargeter, recording, args.out, inputs, progress, force=args.force, extra=extra
        )
    fid = record["fidelity"]
    pinch = fid.get("pinch", {})
    closed = "" if not pinch.get("frames") else f", {pinch_closed(pinch)}"
    print(
        f"{recording.source} -> {robot.name} ({retargeter.route}, {retargeter.solver.name}): "
        f"{counted(record['frames'], 'frame')}, {record['frames_held']} held, "
        f"{record['us_per_frame']['median']:.0f} us/frame median{kernels_clause()}; aperture r "
        f"{_shown(fid['aperture_r'])}, spread r {_shown(fid['spread_r'])}{closed}; outputs in "
        f"{out}/"
    )
    _binding_note(record, args.quiet)
    if args.html:
        from synergy_kin import viz

        with warnings_to_stderr(args.quiet):
            page = viz.export_retarget_html(traj, robot, args.html, force=args.force)
        print(f"view: {page}")
    return 0


def _track(args: argparse.Namespace, images: Any, retargeter: Any, poll: Any) -> Any:
    """Detect the hand in the images of ``--video`` or ``--camera`` into a tracked recording (a
    camera's frames retargeted and shown live as they come)."""
    from synergy_kin.human.sources.camera import Camera
    from synergy_kin.human.sources.record import record
    from synergy_kin.human.sources.video import DEFAULT_FPS, VideoFile
    from synergy_kin.outputs.overlay import OverlayWriter

    with warnings_to_stderr(args.quiet):
        fps = images.fps if isinstance(images, VideoFile) else DEFAULT_FPS
        live = _live_view(retargeter, args) if isinstance(images, Camera) else None
        on_frame = None
        if live is not None:
            last = [None]

            def on_frame(frame: Any) -> None:
                dt = None if last[0] is None else max(frame.t - last[0], 1e-3)
                last[0] = frame.t
                result = retargeter.step_result(frame.keypoints, dt)
                live.update(result.q_r, frame.keypoints, frame.t)
                if poll is not None:
                    poll()

        with detector(args) as finder:
            overlay = (
                OverlayWriter(args.overlay, fps, force=args.force)
                if args.overlay is not None
                else None
            )
            if isinstance(images, Camera) and not args.quiet:
                note(f"retargeting {images.name} live: press Ctrl-C to stop and write the run")
            try:
                with ctrl_c_stops(images), Progress("tracking", quiet=args.quiet) as progress:
                    tracked, _ = record(images, finder, overlay, progress, on_frame)
            finally:
                if live is not None:
                    live.close()
    if isinstance(images, Camera) and not args.quiet:
        note(f"{counted(len(tracked), 'frame')} recorded, {images.dropped} dropped to keep up")
    return tracked


def _live_view(retargeter: Any, args: argparse.Namespace) -> Any:
    """The meshcat live view of a camera run (None where the viewer cannot start)."""
    try:
        from synergy_kin.viz.live_retarget import LiveRetargetView
    except ImportError:
        note("no live view in this version; the run is written when it stops")
        return None
    view = LiveRetargetView(retargeter.robot)
    note(f"live view at {view.url}")
    return view


def _binding_note(record: dict[str, Any], quiet: bool) -> None:
    """One line when joints sat at their limits much of the run."""
    if quiet:
        return
    limits = record["limits"]
    pinned = limits["frames_with_3_pinned"]
    velocity = {j: v for j, v in limits["velocity"].items() if v > 0.2}
    if pinned > 0.2:
        note(
            f"{pinned:.0%} of frames had 3 or more joints at a position limit (retarget.json: "
            "limits): the human moved beyond what this robot reaches at this scale (--scale)"
        )
    if velocity:
        worst = max(velocity, key=velocity.__getitem__)
        note(
            f"the velocity limits bound {counted(len(velocity), 'joint')} in more than 20 % of "
            f"steps ({worst}: {velocity[worst]:.0%}); --velocity-scale raises or (0) drops them"
        )


def pinch_closed(pinch: dict[str, float]) -> str:
    """The pinch line of a run's summary, from ``retarget.json``'s ``fidelity.pinch`` (``frames``
    with a human pinch, ``closed`` the share of them the robot closed): counts and a percentage,
    ``"pinch closed in 25 of 27 frames (93 %)"``."""
    frames = int(pinch["frames"])
    closed = int(round(pinch["closed"] * frames))  # a mean of booleans: an exact count back
    # rounded, but never to 0 % or 100 % unless it is
    low, high = (1 if closed else 0), (99 if closed < frames else 100)
    percent = min(max(round(100.0 * closed / frames), low), high)
    return f"pinch closed in {closed} of {counted(frames, 'frame')} ({percent} %)"


def _shown(value: float, digits: int = 3) -> str:
    return "n/a" if not np.isfinite(value) else f"{value:.{digits}f}"


def register(sub: Any) -> None:
    """Add ``retarget`` to the subcommands ``sub``."""
    p = sub.add_parser(
        "retarget",
        help="drive a robot hand from a human hand (keypoints, glove angles, a video, a camera)",
    )
    p.add_argument("--robot", help="robot hand: built-in name, URDF, xacro or config (.toml)")
    p.add_argument("--config", help="robot hand config file (.toml), in place of --robot")
    p.add_argument("--root-link", help="cut the robot hand out of a bigger model at this link")
    p.add_argument("--robot-points", help="robot reference frames, comma list (default: tips)")
    inputs = p.add_mutually_exclusive_group()
    inputs.add_argument(
        "--keypoints", metavar="FILE", help="21 keypoints per frame [m] (.npy, .npz, .csv)"
    )
    inputs.add_argument(
        "--joint-angles",
        metavar="FILE",
        help="the paradigmatic hand's 20 joint angles per frame [rad]",
    )
    add_source_options(inputs)
    p.add_argument("--fps", type=positive_float, help="frame rate [1/s] when the file has no t")
    add_settings_options(p, solvers=solver_names())
    p.add_argument(
        "--out",
        required=True,
        help="output directory (trajectory.npz, retarget.json, trajectory.png; keypoints.npz "
        "for a video or camera)",
    )
    p.add_argument("--html", help="also write a self-contained meshcat HTML view here")
    p.add_argument("--overlay", metavar="FILE.mp4", help="a video's images with the hand drawn")
    add_detection_options(p)
    p.add_argument("--quiet", action="store_true", help="no notes, no progress bar")
    add_hand_options(p)
    add_force_option(p)
    p.set_defaults(func=_cmd_retarget)
