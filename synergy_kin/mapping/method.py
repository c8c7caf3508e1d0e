"""The mapping-method interface, and the registry of methods by name.

A mapping method turns a motion of the human hand into what the robot hand must do at one instant:
either a velocity of the robot's reference points (``target = "points"``; the
:class:`synergy_kin.Mapper`'s solver turns it into joint velocities), or a joint velocity
directly (``target = "joints"``). It declares what it needs from the state (which virtual object
the Mapper fits, how many reference points) and gives its linear map, from which ``S_r`` of eq. 19
follows. A new method is one file: a :class:`MappingMethod` subclass decorated with
:func:`register_method`; the Mapper does not change.
"""

from __future__ import annotations

import importlib
from abc import ABC, abstractmethod
from typing import TYPE_CHECKING, Any, ClassVar, Literal, TypeVar

import numpy as np

from synergy_kin.errors import MappingError

if TYPE_CHECKING:
    from synergy_kin.hands import Hand
    from synergy_kin.mapping.state import MappingState

__all__ = ["BUILTIN_METHODS", "MappingMethod", "register_method", "method_class", "method_names"]


class MappingMethod(ABC):
    """Interface of a mapping method.

    Parameters
    ----------
    human, robot
        The hands.
    rotation
        Rotation (3 x 3) of directions from the human's base frame into the robot's (through both
        hands' ``hand_frame``; identity without frame alignment).
    **options
        The method's own options (names in :attr:`options`).

    Attributes
    ----------
    name
        The registered name.
    object_kind
        The virtual object the state carries (``"ellipsoid"`` or ``"sphere"``); methods that do not
        use one still get the ellipsoid, recorded for comparison.
    target
        ``"points"``: :meth:`robot_target` is a velocity of the robot's reference points [m/s],
        solved for joint velocities by the Mapper's solver; ``"joints"``: a robot joint velocity
        [rad/s], used as it is (kept within the limits when the solver enforces them).
    min_points
        Reference points each hand needs.
    options
        Keyword options of the constructor; the Mapper routes these names to the method and every
        other option to the solver.
    """

    name: ClassVar[str] = "method"
    object_kind: ClassVar[str] = "ellipsoid"
    target: ClassVar[Literal["points", "joints"]] = "points"
    min_points: ClassVar[int] = 2
    options: ClassVar[tuple[str, ...]] = ()

    def __init__(self, human: Hand, robot: Hand, rotation: np.ndarray, **options: Any) -> None:
        if options:
            raise MappingError(
                f"method {self.name} takes no options {', '.join(sorted(options))}; drop them"
            )
        self.human, self.robot, self.rotation = human, robot, rotation

    @abstractmethod
    def velocity_map(self, state: MappingState) -> np.ndarray:
        """The linear map from the human joint velocity to :meth:`robot_target` at ``state``:
        (3 n_r, nq_h) for a point target, (nq_r, nq_h) for a joint target."""

    def robot_target(self, state: MappingState, qdot_h: np.ndarray) -> np.ndarray:
        """What the robot must do for the human joint velocity ``qdot_h`` [rad/s] at ``state``
        (see :attr:`target`). Overridden where a vector path is cheaper than the matrix."""
        return self.velocity_map(state) @ qdot_h

    def choices(self) -> dict[str, Any]:
        """What the method chose for the user (JSON-ready; ``mapping.json`` records it as
        ``method_choices``): empty unless a method chooses something."""
        return {}

    def notes(self) -> list[str]:
        """The same choices, a line each for people (the command line prints them on stderr)."""
        return []

    def object_velocity_map(self, state: MappingState) -> np.ndarray:
        """The robot object's commanded parameter rates per unit human joint velocity, for the
        methods that impose an object motion."""
        raise MappingError(
            f"object velocities are defined for the virtual-object methods, not {self.name}"
        )


_REGISTRY: dict[str, type[MappingMethod]] = {}
#: The built-in methods and the modules that register them, imported on first use: every process
#: knows them (a worker too) without importing them all.
BUILTIN_METHODS: dict[str, str] = {
    "ellipsoid": "synergy_kin.mapping.object_mapping",
    "sphere": "synergy_kin.mapping.object_mapping",
    "joint_to_joint": "synergy_kin.mapping.joint_to_joint",
    "fingertip": "synergy_kin.mapping.fingertip",
}
M = TypeVar("M", bound=type[MappingMethod])


def register_method(cls: M) -> M:
    """Class decorator: make ``cls`` available to :class:`synergy_kin.Mapper` (and the command
    line's ``--method``) by its ``name``."""
    if not (isinstance(cls, type) and issubclass(cls, MappingMethod)):
        raise MappingError(f"{cls!r} is not a MappingMethod subclass; derive it from one")
    _REGISTRY[cls.name] = cls
    return cls


def method_names() -> tuple[str, ...]:
    """The method names: the built-in ones, then those registered, in registration order."""
    return tuple(dict.fromkeys([*BUILTIN_METHODS, *_REGISTRY]))


def method_class(method: str | type[MappingMethod]) -> type[MappingMethod]:
    """The method class registered as ``method`` (or ``method`` itself, a subclass)."""
    if isinstance(method, type) and issubclass(method, MappingMethod):
        return method
    if isinstance(method, str) and method not in _REGISTRY and method in BUILTIN_METHODS:
        importlib.import_module(BUILTIN_METHODS[method])
    cls = _REGISTRY.get(method) if isinstance(method, str) else None
    if cls is None:
        raise MappingError(f"unknown method {method!r}; choose one of {', '.join(method_names())}")
    return cls
