"""The objects the hands close on in the closed-grasp tables: :func:`closing_object`.

The rule (one for every hand; nothing is fitted to a table value):

* The path. The hand moves from its start along its synergy 1 (``q(t) = clip(q0 + t d s_1)``),
  far enough that every moving joint reaches a limit. Along it the hand's contact tips (its
  reference points: the paradigmatic hand's thumb, index, middle and ring tips, the robots' tips
  of :data:`synergy_kin.paper.setups.ROBOT_CONTACTS`) have a minimum enclosing sphere of radius
  ``r(t)``.
* The posture. The human's reach is ``R = (r(0) + min r) / 2``: the tips' sphere halfway
  through the closure of their spread, so that the fingertips close onto the object from the
  start. A robot's reach is ``k_sc R``. The object is placed at the first posture ``q(t*)`` of
  the hand's path whose tip sphere radius is at most its reach (the smallest tip sphere's
  posture when none is).
* The object. The human's sphere is the tip sphere there (radius ``R``, its centre); the cube is
  the construction of :mod:`synergy_kin.paper.setups` on the tips at ``q(t*)`` (the thumb
  contact on one face, the others on the opposite face, axes from the thumb axis and the
  fingers' spread), its side ``a`` the thumb-to-fingers distance there. A robot's object is the
  human's scaled by ``k_sc`` (radius ``k_sc R``, side ``k_sc a``), centred and oriented by the
  same construction on the robot's tips at its own ``q(t*)``.
* Clearance. The tips' points lie on the tip sphere at ``q(t*)``, so the fingertips' own
  geometry (and at the start, often a thumb or fingertip) overlaps the object built there. The
  human's object is therefore shrunk about its centre in steps of :data:`SHRINK_STEP` of its size
  until no link at the start is within the contact tolerance of it; the robots' objects keep
  their size (``k_sc`` times the human's final one) and are instead moved out of the palm (the
  common hand frame's -z) in millimetre steps until they clear, as
  :func:`synergy_kin.grasp.object_pose.default_object_pose` does (also the human's fallback when
  no shrunk object clears).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from synergy_kin.errors import ConfigurationError
from synergy_kin.grasp.closing import ZERO_RTOL
from synergy_kin.grasp.object_pose import SEARCH_REACH, SEARCH_STEP
from synergy_kin.grasp.object_scene import ObjectScene
from synergy_kin.grasp.objects import GraspObject
from synergy_kin.grasp.synergy_field import SynergyField
from synergy_kin.hands import Hand
from synergy_kin.hands.state import HandState
from synergy_kin.objects import min_enclosing_sphere
from synergy_kin.paper.setups import cube_object

__all__ = ["ClosingPath", "closing_object", "closing_path", "field_path"]

#: Largest joint change [rad] between two samples of the path.
PATH_STEP = 0.02
#: The human's object shrinks by this fraction of its size per step, down to MIN_SCALE.
SHRINK_STEP = 0.02
MIN_SCALE = 0.3


@dataclass(frozen=True, eq=False)
class ClosingPath:
    """The contact tips' enclosing spheres along a hand's closing path.

    Attributes
    ----------
    q : ndarray, (m, nq)
        Sampled configurations [rad], from the start.
    centres : ndarray, (m, 3)
        Centres of the tips' minimum enclosing spheres [m, hand base frame].
    radii : ndarray, (m,)
        Their radii [m].
    """

    q: np.ndarray
    centres: np.ndarray
    radii: np.ndarray

    def first_within(self, radius: float) -> int:
        """The first sample whose tip sphere is at most ``radius`` (else the smallest)."""
        inside = np.flatnonzero(self.radii <= radius)
        return int(inside[0]) if inside.size else int(np.argmin(self.radii))


def closing_path(hand: Hand, q0: np.ndarray, qdot: np.ndarray) -> ClosingPath:
    """The tips' enclosing spheres along ``clip(q0 + t qdot)`` until every joint is at a limit.

    Parameters
    ----------
    hand : Hand
        Its reference points are the contact tips.
    q0 : ndarray, (nq,)
        Start [rad].
    qdot : ndarray, (nq,)
        Joint direction (the synergy times its sign).

    Returns
    -------
    ClosingPath
    """
    scale = float(np.abs(qdot).max())
    span = float(np.max(hand.upper - hand.lower))
    n = 1 if scale == 0.0 else int(np.ceil(span / PATH_STEP)) + 1
    ts = np.linspace(0.0, span / scale if scale else 0.0, n)
    return _path_of(hand, np.array([hand.clip(q0 + t * qdot) for t in ts]))


def field_path(
    hand: Hand,
    field: SynergyField,
    q0: np.ndarray,
    direction: np.ndarray,
    *,
    max_steps: int = 10_000,
) -> ClosingPath:
    """The tips' enclosing spheres along the free motion of ``field`` from ``q0`` (nothing to
    touch): Euler steps whose largest joint change is :data:`PATH_STEP`, each joint stopping at
    the limit it moves toward, until nothing moves. For synergies mapped anew at every step
    (:class:`~synergy_kin.grasp.remapped.RemappedSynergies`) the path bends with the map, and
    an object placed on it is where that motion closes.
    """
    field.reset()
    d = np.atleast_1d(np.asarray(direction, dtype=float))
    q = hand.clip(np.asarray(q0, dtype=float))
    qs = [q]
    for _ in range(max_steps):
        v = field.joint_rates(q, d)
        moves = np.abs(v) > ZERO_RTOL * np.abs(v).max(initial=0.0)
        moves &= ~((q >= hand.upper) & (v > 0)) & ~((q <= hand.lower) & (v < 0))
        if not moves.any():
            break
        v = np.where(moves, v, 0.0)
        amount = PATH_STEP / float(np.abs(v).max())
        q = hand.clip(q + amount * v)
        field.advance(amount, d)
        qs.append(q)
    field.reset()
    return _path_of(hand, np.array(qs))


def _path_of(hand: Hand, qs: np.ndarray) -> ClosingPath:
    state = HandState(hand, jacobians=False)
    spheres = []
    for q in qs:
        state.update(np.asarray(q, dtype=float))
        spheres.append(min_enclosing_sphere(state.points))
    centres = np.array([c for c, _ in spheres], dtype=float)
    radii = np.array([r for _, r in spheres], dtype=float)
    return ClosingPath(qs, centres, radii)


def closing_object(
    hand: Hand,
    kind: str,
    q0: np.ndarray,
    qdot: np.ndarray | ClosingPath,
    *,
    thumb: Sequence[bool],
    tolerance: float,
    size: float | None = None,
    reach: float | None = None,
) -> tuple[GraspObject, float]:
    """The sphere or cube ``hand`` closes on along ``qdot`` (the rule of the module docstring).

    Parameters
    ----------
    hand : Hand
        Reference points: the contact tips.
    kind : str
        ``"sphere"`` or ``"cube"``.
    q0 : ndarray, (nq,)
        The start [rad].
    qdot : ndarray, (nq,), or ClosingPath
        The joint direction of the closure (its path the straight line,
        :func:`closing_path`), or its path when it bends (:func:`field_path`).
    thumb : sequence of bool
        Which tips oppose the others (the cube's thumb face).
    tolerance : float
        Contact tolerance [m]: the clearance at the start.
    size : float, optional
        The sphere's radius or the cube's side [m] (a robot: ``k_sc`` times the human's); default
        the human's rule on this hand's own path.
    reach : float, optional
        The tip-sphere radius [m] of the posture where the object is placed (a robot: ``k_sc``
        times the human's); default ``(r(0) + min r) / 2`` of this hand's path.

    Returns
    -------
    (GraspObject, float)
        A ``sphere`` or a ``box`` (equal sides) in the hand's base frame, and the reach used.

    Raises
    ------
    ConfigurationError
        No pose within reach of the palm clears the hand at the start.
    """
    path = qdot if isinstance(qdot, ClosingPath) else closing_path(hand, q0, qdot)
    if reach is None:
        reach = 0.5 * float(path.radii[0] + path.radii.min())
    i = path.first_within(reach)
    if kind == "sphere":
        radius = reach if size is None else float(size)
        obj = GraspObject("sphere", (radius,), (np.eye(3), path.centres[i]))
    else:
        obj, _ = cube_object(hand.positions(path.q[i]), thumb, size)
    if size is None:
        obj = _shrink_to_clear(hand, obj, q0, tolerance)
    return _clear_start(hand, obj, q0, tolerance), float(reach)


def _scaled(obj: GraspObject, scale: float) -> GraspObject:
    """``obj`` scaled about its centre."""
    return GraspObject(obj.kind, tuple(scale * v for v in obj.size), obj.pose)


def _shrink_to_clear(hand: Hand, obj: GraspObject, q0: np.ndarray, tolerance: float) -> GraspObject:
    """The largest ``obj`` scaled by ``1 - j SHRINK_STEP`` (>= MIN_SCALE) that clears the hand at
    ``q0`` by ``tolerance``; ``obj`` itself when none does."""
    for scale in np.arange(1.0, MIN_SCALE - 1e-12, -SHRINK_STEP):
        shrunk = _scaled(obj, float(scale))
        # a scene holds one coal shape: a new scene per size
        trial = ObjectScene(hand, shrunk)
        trial.place(q0)
        if trial.distances(np.arange(len(trial.objects)), tolerance).min() > tolerance:
            return shrunk
    return obj


def _clear_start(hand: Hand, obj: GraspObject, q0: np.ndarray, tolerance: float) -> GraspObject:
    """``obj`` moved out of the palm until no link at ``q0`` is within ``tolerance`` of it."""
    scene = ObjectScene(hand, obj)
    scene.place(q0)
    everything = np.arange(len(scene.objects))
    out_of_palm = hand.hand_frame.T @ np.array([0.0, 0.0, -1.0])  # the palm faces -z (common)
    for s in np.arange(0.0, SEARCH_REACH, SEARCH_STEP):
        moved = obj.moved((obj.rotation, obj.center + s * out_of_palm))
        scene.move_object(moved)
        if scene.distances(everything, tolerance).min() > tolerance:
            return moved
    raise ConfigurationError(
        f"no pose of the {obj.kind} within {SEARCH_REACH} m of the palm clears {hand.name} at "
        "its start; give a smaller object"
    )
