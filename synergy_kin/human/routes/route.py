"""The route interface: how a retargeting turns a frame of the human hand into human points, and
the registry of routes by name.

A route is what lies between the person's hand and the human virtual object: from a frame (the
input kind it was built for, keypoints or joint angles, decided once) it gives the human points
the object is fitted to, in the human's common frame (or None for a lost frame); for a
calibration it gives the points of a named posture or of a given frame; it says the human's size
against the model's, the thumb-index aperture a pinch follows, what it records per frame, and
the landmarks a view of the run shows. A new route is one file: a :class:`Route` subclass
decorated with :func:`register_route`; the :class:`~synergy_kin.Retargeter` does not change.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import ClassVar, TypeVar

import numpy as np

from synergy_kin.errors import MappingError
from synergy_kin.hands.hand import Hand
from synergy_kin.human.alignment import warn_if_left
from synergy_kin.human.human_model import HumanModel
from synergy_kin.human.routes.registry import add_route
from synergy_kin.solvers.solver import Solver

__all__ = ["INPUTS", "Route", "RouteContext", "register_route"]

#: The input kinds of a frame: 21 keypoints (21, 3) [m] or the paradigmatic hand's joint
#: angles [rad].
INPUTS: tuple[str, ...] = ("keypoints", "angles")


@dataclass(frozen=True)
class RouteContext:
    """What a route may use.

    Attributes
    ----------
    human
        The person's hand (:class:`~synergy_kin.human.human_model.HumanModel`).
    robot
        The robot hand.
    solver
        The retargeting's solver.
    S, mean
        The synergy basis of the paradigmatic hand (nq_h, K_all) and its mean posture [rad].
    synergies_k
        The synergies kept by a route that uses them.
    method
        The virtual object (``"ellipsoid"`` or ``"sphere"``).
    feed_forward
        Whether a route with a rate map adds it.
    robot_start
        The robot's configuration at the calibration unless fitted [rad].
    """

    human: HumanModel
    robot: Hand
    solver: Solver
    S: np.ndarray
    mean: np.ndarray
    synergies_k: int
    method: str
    feed_forward: bool
    robot_start: np.ndarray


class Route(ABC):
    """A route from a human hand's frames to the human points (see the module docstring).

    Parameters
    ----------
    context
        What the route may use.
    kind
        The input kind of its frames (one of :attr:`inputs`).

    Attributes
    ----------
    name
        The registered name.
    inputs
        The input kinds it takes.
    scale
        The human points' size against the keypoints' (a view scales the human object by it).
    """

    name: ClassVar[str] = "route"
    inputs: ClassVar[tuple[str, ...]] = ("keypoints",)

    def __init__(self, context: RouteContext, kind: str) -> None:
        if kind not in self.inputs:
            raise MappingError(
                f"the {self.name} route takes {' or '.join(self.inputs)}, not {kind}; "
                f"{self.refusal(kind)}"
            )
        self.context, self.kind, self.human = context, kind, context.human

    @classmethod
    def refusal(cls, kind: str) -> str:
        """What to do with an input kind this route does not take."""
        return "give another input"

    def check_run(self, frames: np.ndarray) -> None:
        """Warn of what looks wrong in a recording of checked frames (keypoints given as a right
        hand that look like a left one's, as a mirrored recording does)."""
        if self.kind == "keypoints" and not self.human.left:
            warn_if_left(frames, self.human.rotation)

    def reset(self) -> None:  # noqa: B027 (a route without state resets nothing)
        """Forget what the route learnt of the frames (a fit's warm start, the person's size)."""

    @abstractmethod
    def points(self, frame: np.ndarray) -> np.ndarray | None:
        """The human points (n, 3) [m, common frame] of a checked frame, None for a lost one."""

    @abstractmethod
    def posture_points(self, q: np.ndarray, frame: np.ndarray) -> np.ndarray:
        """The human points of the paradigmatic hand at posture ``q`` [rad] (a named
        calibration), ``frame`` being the frame the calibration happens at."""

    @abstractmethod
    def keypoint_frame_points(self, keypoints: np.ndarray) -> np.ndarray:
        """The human points of a given keypoint frame (21, 3) on its own (a calibration)."""

    def angle_frame_points(self, angles: np.ndarray) -> np.ndarray:
        """The human points of a given joint-angle frame on its own (a calibration)."""
        raise MappingError(f"the {self.name} route calibrates on keypoints (21, 3), not angles")

    @abstractmethod
    def person_scale(self, frame: np.ndarray) -> float:
        """The size of the human points' hand against the paradigmatic hand's (fixed at the first
        frame that asks)."""

    @abstractmethod
    def aperture(self, frame: np.ndarray, points: np.ndarray) -> float:
        """The human's thumb-index tip distance now [m] (NaN: unknown)."""

    def feed_forward(self, q_r: np.ndarray, dt: float) -> np.ndarray:
        """The robot configuration [rad] moved ahead of the tracking (default: as it is)."""
        return q_r

    @property
    def scale(self) -> float:
        return 1.0

    def fields(self, n: int) -> dict[str, np.ndarray]:
        """The arrays a run of ``n`` frames records for this route (NaN until stored)."""
        return {}

    def store(self, fields: dict[str, np.ndarray], i: int) -> None:  # noqa: B027
        """Frame ``i``'s values into :meth:`fields`' arrays (after a frame that was not lost)."""

    def records(self, fields: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        """Those of :meth:`fields`' arrays that a run's trajectory keeps (default: all; the
        others serve :meth:`landmarks` only)."""
        return fields

    @abstractmethod
    def landmarks(self, frames: np.ndarray, fields: dict[str, np.ndarray]) -> np.ndarray:
        """The human hand a view of the run shows: landmarks (T, 21, 3) [m, keypoint frame]."""


R = TypeVar("R", bound=type[Route])


def register_route(cls: R) -> R:
    """Class decorator: make ``cls`` available to the Retargeter (and ``--route``) by name."""
    if not (isinstance(cls, type) and issubclass(cls, Route)):
        raise MappingError(f"{cls!r} is not a Route subclass; derive it from one")
    add_route(cls.name, cls)
    return cls
