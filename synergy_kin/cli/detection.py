"""The hand-detection options of ``track`` and ``retarget`` (a video or a camera through
MediaPipe), the detector and source they make, and Ctrl-C as the stop of a live camera."""

from __future__ import annotations

import argparse
import contextlib
import math
import signal
import threading
from collections.abc import Iterator
from dataclasses import dataclass
from types import FrameType
from typing import TYPE_CHECKING, Any

from synergy_kin.cli.values import floats
from synergy_kin.errors import UsageError
from synergy_kin.human.detection import DEFAULT_MAX_HANDS, DEFAULT_MIN_SCORE, HANDS
from synergy_kin.human.smoothing import DEFAULT_BETA, DEFAULT_MIN_CUTOFF

if TYPE_CHECKING:
    from synergy_kin.human.detection import HandDetector
    from synergy_kin.human.smoothing import Smoothing

__all__ = [
    "add_source_options",
    "add_detection_options",
    "detector",
    "source",
    "CtrlC",
    "ctrl_c_stops",
]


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


def smoothing(args: argparse.Namespace) -> Smoothing | None:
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


def add_source_options(p: Any) -> None:
    """``--video FILE`` and ``--camera INDEX`` (into the group ``p``)."""
    p.add_argument("--video", metavar="FILE", help="a video file (mp4, mov, avi, gif, ...)")
    p.add_argument(
        "--camera", type=_index, metavar="INDEX", help="a live camera (0: the first); Ctrl-C stops"
    )


def add_detection_options(p: argparse.ArgumentParser) -> None:
    """The detector's options: the model, the hand followed, smoothing, confidence."""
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


def detector(args: argparse.Namespace) -> HandDetector:
    """The hand detector of the command line's options."""
    from synergy_kin.human.detection import HandDetector

    return HandDetector(
        args.hand_model,
        hand=args.hand,
        selfie=args.selfie,
        min_score=args.min_score,
        smoothing=smoothing(args),
        max_hands=args.max_hands,
    )


def source(args: argparse.Namespace) -> Any:
    """The video file or camera of ``--video`` / ``--camera``; a camera is opened and read
    once here (:meth:`~synergy_kin.human.sources.camera.Camera.check`), so that a missing one
    is said before anything slower starts."""
    from synergy_kin.human.sources.camera import Camera
    from synergy_kin.human.sources.video import VideoFile

    if args.video is not None:
        return VideoFile(args.video)
    camera = Camera(args.camera)
    camera.check()
    return camera


@dataclass
class CtrlC:
    """Whether Ctrl-C stopped a live camera (:func:`ctrl_c_stops`)."""

    interrupted: bool = False


@contextlib.contextmanager
def ctrl_c_stops(images: Any) -> Iterator[CtrlC]:
    """Inside, Ctrl-C ends a camera's iteration after the current image (what was tracked so
    far is then written, as a finished run); a second Ctrl-C goes to the handler before (the
    command's: interrupted, nothing written). A video file, or a thread other than the main
    one (where signals cannot be caught), is left as it is."""
    from synergy_kin.human.sources.camera import Camera

    state = CtrlC()
    previous = signal.getsignal(signal.SIGINT)
    if (
        not isinstance(images, Camera)
        or threading.current_thread() is not threading.main_thread()
        or previous is None  # installed outside Python: nothing to put back
    ):
        yield state
        return

    def on_sigint(signum: int, frame: FrameType | None) -> None:
        if state.interrupted:  # a second Ctrl-C: interrupt as before
            if callable(previous):
                previous(signum, frame)
            elif previous != signal.SIG_IGN:
                raise KeyboardInterrupt
            return
        state.interrupted = True
        images.stop()

    signal.signal(signal.SIGINT, on_sigint)
    try:
        yield state
    finally:
        signal.signal(signal.SIGINT, previous)
