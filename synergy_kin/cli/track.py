"""``synergy-kin track``: find a hand in a video (or a camera) with MediaPipe and write its
wrist-frame keypoints as a tracked recording (``.npz``), optionally the video with the hand drawn
on it. Detection only: ``synergy-kin retarget --keypoints REC.npz`` drives a robot from it."""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

from synergy_kin.cli.console import Progress, note, warnings_to_stderr
from synergy_kin.cli.outputs import add_force_option
from synergy_kin.cli.values import floats
from synergy_kin.errors import UsageError
from synergy_kin.human.detection import DEFAULT_MAX_HANDS, DEFAULT_MIN_SCORE, HANDS
from synergy_kin.human.smoothing import DEFAULT_BETA, DEFAULT_MIN_CUTOFF

if TYPE_CHECKING:
    from synergy_kin.human.smoothing import Smoothing

__all__ = ["register"]


def _score(text: str) -> float:
    """argparse type: a number from 0 to 1."""
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not 0.0 <= value <= 1.0:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number from 0 to 1")
    return value


def _index(text: str) -> int:
    """argparse type: an integer >= 0."""
    try:
        value = int(text)
    except ValueError:
        value = -1
    if value < 0:
        raise argparse.ArgumentTypeError(f"{text!r} is not a camera index (0, 1, ...)")
    return value


def _smoothing(args: argparse.Namespace) -> Smoothing | None:
    from synergy_kin.human.smoothing import Smoothing

    if args.no_smoothing:
        return None
    if args.smoothing is None:
        return Smoothing()
    values = floats(args.smoothing, "--smoothing")
    if values.size != 2 or values[0] <= 0 or values[1] < 0:
        raise UsageError(
            f"--smoothing {args.smoothing!r}: give MIN_CUTOFF,BETA, a cutoff > 0 [Hz] and a "
            "beta >= 0 [1/m] (e.g. 1,20), or --no-smoothing"
        )
    return Smoothing(min_cutoff=float(values[0]), beta=float(values[1]))


def _check_outputs(args: argparse.Namespace) -> None:
    from synergy_kin.human.sources.tracked import TRACKED_RECORDING
    from synergy_kin.io.atomic import prepare_output_file
    from synergy_kin.io.overlay import OVERLAY_VIDEO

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
    smoothing = _smoothing(args)

    import time

    from synergy_kin.human.detection import HandDetector
    from synergy_kin.human.sources.camera import Camera
    from synergy_kin.human.sources.tracked import collect
    from synergy_kin.human.sources.video import DEFAULT_FPS, VideoFile
    from synergy_kin.io.overlay import OverlayWriter

    with warnings_to_stderr(args.quiet):
        source: Any = VideoFile(args.video) if args.video is not None else Camera(args.camera)
        fps = source.fps if isinstance(source, VideoFile) else DEFAULT_FPS
        total = len(source) if isinstance(source, VideoFile) else 0
        with HandDetector(
            args.hand_model,
            hand=args.hand,
            selfie=args.selfie,
            min_score=args.min_score,
            smoothing=smoothing,
            max_hands=args.max_hands,
        ) as detector:
            overlay = (
                OverlayWriter(args.overlay, fps, force=args.force)
                if args.overlay is not None
                else None
            )
            frames, size = [], (0, 0)
            if isinstance(source, Camera) and not args.quiet:
                note(f"tracking {source.name}: press Ctrl-C to stop")
            start = time.perf_counter()
            try:
                with Progress("tracking", quiet=args.quiet) as progress:
                    for item, frame in detector.track(source):
                        frames.append(frame)
                        size = item.size
                        if overlay is not None:
                            overlay.write(item.image, frame)
                        progress(len(frames), max(total, len(frames)))
                wall = time.perf_counter() - start
                dropped = source.dropped if isinstance(source, Camera) else 0
                recording = collect(frames, source.name, size, dropped)
                written = [str(recording.save(args.out, force=args.force))]
                if overlay is not None:
                    written.append(str(overlay.close()))
            except BaseException:
                if overlay is not None:
                    overlay.discard()
                raise
    stats = detector.stats
    if isinstance(source, Camera) and source.interrupted and not args.quiet:
        note(f"stopped by Ctrl-C after {len(frames)} frames")
    extra = f", {dropped} dropped" if isinstance(source, Camera) else ""
    print(
        f"{source.name}: {len(recording)} frames{extra}, {recording.n_detected} with the "
        f"{args.hand} hand ({100.0 * recording.n_detected / len(recording):.1f} %), detection "
        f"{stats.fps:.1f} frames/s ({len(frames) / wall:.1f} in all); wrote {', '.join(written)}"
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
    source = p.add_mutually_exclusive_group()
    source.add_argument("--video", metavar="FILE", help="a video file (mp4, mov, avi, gif, ...)")
    source.add_argument(
        "--camera", type=_index, metavar="INDEX", help="a live camera (0: the first); Ctrl-C stops"
    )
    p.add_argument("--out", required=True, help="the tracked recording to write (.npz)")
    p.add_argument("--overlay", metavar="FILE.mp4", help="also write the video with the hand drawn")
    p.add_argument(
        "--hand-model",
        metavar="FILE",
        help="MediaPipe's hand_landmarker.task (default: $SYNERGY_KIN_HAND_MODEL, else "
        "~/.cache/synergy_kin/hand_landmarker.task)",
    )
    p.add_argument(
        "--hand", choices=HANDS, default="right", help="the hand to follow (default: right)"
    )
    p.add_argument(
        "--selfie", action="store_true", help="the images are mirrored (a selfie camera)"
    )
    smooth = p.add_mutually_exclusive_group()
    smooth.add_argument("--no-smoothing", action="store_true", help="raw keypoints")
    smooth.add_argument(
        "--smoothing",
        metavar="MIN_CUTOFF,BETA",
        help="One-Euro filter: cutoff at rest [Hz] and its rise with speed [1/m] (default: "
        f"{DEFAULT_MIN_CUTOFF:g},{DEFAULT_BETA:g})",
    )
    p.add_argument(
        "--min-score",
        type=_score,
        default=DEFAULT_MIN_SCORE,
        metavar="S",
        help="MediaPipe's detection and presence confidence below which a frame has no hand "
        f"(default: {DEFAULT_MIN_SCORE:g})",
    )
    p.add_argument(
        "--max-hands",
        type=int,
        choices=range(1, 5),
        default=DEFAULT_MAX_HANDS,
        metavar="N",
        help=f"hands MediaPipe looks for, 1-4 (default: {DEFAULT_MAX_HANDS}; 2 when both are in "
        "view, slower)",
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar, notes or warnings")
    add_force_option(p)
    p.set_defaults(func=_cmd_track)
