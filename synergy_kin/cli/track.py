"""``synergy-kin track``: find a hand in a video (or a camera) with MediaPipe and write its
wrist-frame keypoints as a tracked recording (``.npz``), optionally the video with the hand drawn
on it. Detection only: ``synergy-kin retarget --keypoints REC.npz`` drives a robot from it."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from synergy_kin._text import counted
from synergy_kin.cli.console import Progress, note, warnings_to_stderr
from synergy_kin.cli.detection import (
    add_detection_options,
    add_source_options,
    ctrl_c_stops,
    detector,
    smoothing,
    source,
)
from synergy_kin.cli.outputs import add_force_option
from synergy_kin.errors import UsageError

__all__ = ["register"]


def _check_outputs(args: argparse.Namespace) -> None:
    from synergy_kin.human.sources.tracked import TRACKED_RECORDING
    from synergy_kin.io.atomic import prepare_output_file
    from synergy_kin.outputs.overlay import OVERLAY_VIDEO

    if Path(args.out).suffix.lower() != ".npz":
        raise UsageError(f"--out {args.out!r}: a tracked recording is written as .npz; name it so")
    prepare_output_file(args.out, TRACKED_RECORDING, force=args.force)
    if args.overlay is not None:
        if Path(args.overlay).suffix.lower() != ".mp4":
            raise UsageError(f"--overlay {args.overlay!r}: the overlay is an .mp4; name it so")
        prepare_output_file(args.overlay, OVERLAY_VIDEO, force=args.force)


def _cmd_track(args: argparse.Namespace) -> int:
    if (args.video is None) == (args.camera is None):
        raise UsageError("give one input: --video FILE or --camera INDEX")
    _check_outputs(args)
    smoothing(args)  # a malformed --smoothing is refused before the model loads

    from synergy_kin.human.sources.camera import Camera
    from synergy_kin.human.sources.record import record
    from synergy_kin.human.sources.video import DEFAULT_FPS, VideoFile
    from synergy_kin.outputs.overlay import OverlayWriter

    with warnings_to_stderr(args.quiet):
        images = source(args)
        fps = images.fps if isinstance(images, VideoFile) else DEFAULT_FPS
        with detector(args) as finder:
            overlay = (
                OverlayWriter(args.overlay, fps, force=args.force)
                if args.overlay is not None
                else None
            )
            if isinstance(images, Camera) and not args.quiet:
                note(f"tracking {images.name}: press Ctrl-C to stop")
            with ctrl_c_stops(images) as ctrl_c, Progress(
                "tracking", quiet=args.quiet
            ) as progress:
                recording, wall = record(images, finder, overlay, progress)
            written = [str(recording.save(args.out, force=args.force))]
            if overlay is not None:
                written.append(str(overlay.path))
    stats = finder.stats
    if ctrl_c.interrupted and not args.quiet:
        note(f"stopped by Ctrl-C after {counted(len(recording), 'frame')}")
    extra = f", {recording.dropped} dropped" if isinstance(images, Camera) else ""
    print(
        f"{images.name}: {counted(len(recording), 'frame')}{extra}, {recording.n_detected} with "
        f"the {args.hand} hand ({100.0 * recording.n_detected / len(recording):.1f} %), detection "
        f"{stats.fps:.1f} frames/s ({len(recording) / wall:.1f} in all); wrote "
        f"{', '.join(written)}"
    )
    return 0


def register(sub: Any) -> None:
    """Add ``track`` to the subcommands ``sub``."""
    p = sub.add_parser(
        "track",
        help="find a hand in a video or camera (MediaPipe) and write its wrist-frame keypoints",
        description="Find a hand in a video file or a camera with MediaPipe's hand landmarker "
        "and write its 21 keypoints per frame in the wrist frame [m] as a tracked recording "
        "(.npz: t, keypoints, image_landmarks, handedness, score, detected), which "
        "'synergy-kin retarget --keypoints' reads. Needs the video extra: "
        "pip install 'synergy-kin[video]'.",
    )
    add_source_options(p.add_mutually_exclusive_group())
    p.add_argument("--out", required=True, help="the tracked recording to write (.npz)")
    p.add_argument("--overlay", metavar="FILE.mp4", help="also write the video with the hand drawn")
    add_detection_options(p)
    p.add_argument("--quiet", action="store_true", help="no progress bar, notes or warnings")
    add_force_option(p)
    p.set_defaults(func=_cmd_track)
