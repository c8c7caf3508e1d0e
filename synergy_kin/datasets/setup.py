"""What every worker of a dataset run is given once, before its first pair.

Registered solvers in a worker process
---------------------------------------
A worker is a fresh process (a spawned one, or a Ray worker): it knows the built-in solvers by
name (the registry imports them on first use), not those a user registered in the process that
started the run. So the run hands each worker

- ``imports``: modules it imports first (``--import MODULE``, ``imports=[...]``), in which a user's
  ``@register_solver`` classes are registered as they are imported; and
- ``solvers``: the classes of every solver the pairs' settings name that is not built in, found in
  the registry of the starting process and registered again in the worker (pickled by reference:
  the worker imports the class's module; a class of a script's ``__main__`` reaches a pool worker,
  which runs the script's top level again, and a Ray worker, which Ray ships it to by value).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from synergy_kin.human.detection import DEFAULT_MAX_HANDS, DEFAULT_MIN_SCORE
from synergy_kin.human.smoothing import DEFAULT_BETA, DEFAULT_MIN_CUTOFF

if TYPE_CHECKING:
    from synergy_kin.solvers import Solver

__all__ = ["Detection", "WorkerSetup"]


@dataclass(frozen=True)
class Detection:
    """How a video's hand is detected (as ``retarget --video``'s options).

    Attributes
    ----------
    model
        MediaPipe's ``hand_landmarker.task`` (None: ``$SYNERGY_KIN_HAND_MODEL``, else the user's
        cache).
    selfie
        The images are mirrored.
    min_score
        MediaPipe's detection and presence confidence, 0-1.
    smoothing
        The One-Euro filter's (min cutoff [Hz], beta [1/m]); None: raw keypoints.
    max_hands
        Hands MediaPipe looks for, 1-4.
    """

    model: str | None = None
    selfie: bool = False
    min_score: float = DEFAULT_MIN_SCORE
    smoothing: tuple[float, float] | None = (DEFAULT_MIN_CUTOFF, DEFAULT_BETA)
    max_hands: int = DEFAULT_MAX_HANDS

    def as_dict(self) -> dict[str, object]:
        """The settings that decide a video's keypoints (the model by file name), for a pair's
        fingerprint."""
        return {
            "model": None if self.model is None else Path(self.model).name,
            "selfie": self.selfie,
            "min_score": self.min_score,
            "smoothing": None if self.smoothing is None else list(self.smoothing),
            "max_hands": self.max_hands,
        }


@dataclass(frozen=True)
class WorkerSetup:
    """What every worker is given once (see the module docstring).

    Attributes
    ----------
    out
        The batch's output folder (each pair's directory is under it).
    plots
        Draw each pair's ``trajectory.png``.
    detection
        How videos are detected.
    imports
        Modules each worker imports before its first pair.
    solvers
        Solver classes each worker registers before its first pair.
    package_dirs
        Where the robot hands' ``package://`` meshes resolve.
    """

    out: Path
    plots: bool = False
    detection: Detection = Detection()
    imports: tuple[str, ...] = ()
    solvers: tuple[type[Solver], ...] = ()
    package_dirs: tuple[str, ...] = ()
