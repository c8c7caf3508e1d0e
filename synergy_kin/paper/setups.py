"""The grasp set-ups of section IV: the paradigmatic hand and a robot hand holding a sphere or cube.

:func:`grasp_setup` builds one :class:`GraspSetup` (a :class:`HandGrasp` per hand) as follows.

Grasp set-ups (all reproducible, no randomness). Units are SI throughout (m, rad, N).

* Hands and contacts: the paradigmatic hand touches the object with the thumb, index, middle and
  ring tips (:data:`HUMAN_CONTACTS`); the modular hand with its three tips, the DLR/HIT II hand with
  thumb, index, middle and ring tips (:data:`ROBOT_CONTACTS`). The contacts are the mapping's
  reference points on both hands.
* Start configurations: the human starts at the synergy basis's mean posture (clipped to the
  joint limits), the robot at its configured start (``Hand.start``).
* Scale: ``k_sc = r_r / r_h``, the ratio of the minimum enclosing spheres of the two hands'
  contact points at their start configurations (the paper's virtual-object scaling factor). It
  sizes the robot's object and is the fixed ``k_sc`` of the mapping (Tables; Fig. 4 uses 1).
* Sphere: each hand's sphere starts as the minimum enclosing sphere of its contact points at its
  start configuration (the robot's radius is then ``k_sc`` times the human's, by the definition of
  ``k_sc``). Each object is the same construction on that hand's own contacts, so it sits in
  front of the palm where the fingertips are.
* Cube: the digit opposing the others (the thumb; on the robot, the contacts paired with the human
  thumb by the fingertip baseline's point pairs) touches one face, the other contacts the opposite
  face. Axes: ``d`` from the thumb to the mean of the other contacts, ``u`` along the spread of the
  other contacts (first to last, orthogonalised), ``v = d x u``. The human side length is the
  thumb-to-fingers distance ``|mean(F) - T|``, the robot's ``k_sc`` times the human's. The finger
  face passes through the mean of the finger contacts, the thumb face one side length away, and
  the cube is centred on the contacts' extent across the faces. The robot's cube is oriented by
  its own thumb axis; :attr:`GraspSetup.axis_angle` is the angle between the two cubes' thumb axes
  in the common hand frame (``Hand.hand_frame``), a check of the hands' frames.
* Placement (:func:`place_points_on_object`): from the start configuration and that initial
  object, Gauss-Newton steps solved by the library's DLS solver drive every contact onto its
  surface target (sphere: radial projection; cube: its assigned face, kept
  :attr:`QualityParameters.face_margin` of the half side inside the edges), joints clipped to
  their limits, until ``max |p* - p| <= ik_tol``. The object's pose (position; for the cube also
  orientation; never its size) is solved for together with the joints
  (:attr:`QualityParameters.move_object`): the grasp of that object nearest to the start. This
  keeps the DLR/HIT II hand, whose start is a thumb-index pinch, away from straight (singular)
  fingers. The residual is recorded.
* Normals: from the object's geometry, pointing into the object (sphere: towards the centre; cube:
  minus the outward normal of the contact's face).

Grasp parameters: :class:`~synergy_kin.paper.QualityParameters` (SynGrasp's, not tuned).

The set-ups are kinematic: contacts are points, and the hands' links are not checked for collision
with the object.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from synergy_kin.errors import GeometryError, MappingError
from synergy_kin.grasp.objects import GraspObject
from synergy_kin.grasp.surface import inward_normals, signed_distance
from synergy_kin.hands import Hand, load_hand
from synergy_kin.mapping import Fingertip
from synergy_kin.objects import min_enclosing_sphere
from synergy_kin.paper.basis import resolve_synergies
from synergy_kin.paper.parameters import QualityParameters
from synergy_kin.paper.placement import place_points_on_object

__all__ = [
    "HUMAN_HAND",
    "HUMAN_CONTACTS",
    "ROBOT_CONTACTS",
    "TABLE_OBJECTS",
    "HandGrasp",
    "GraspSetup",
    "cube_object",
    "grasp_setup",
]

#: The objects of the tables: a sphere (Table I) and a cube (Table II, a box of equal sides).
TABLE_OBJECTS: tuple[str, ...] = ("sphere", "cube")

FloatArray = NDArray[np.float64]

#: The human(-like) hand of the comparison.
HUMAN_HAND = "paradigmatic"
#: Human contacts (and reference points): thumb, index, middle and ring tips; the first opposes.
HUMAN_CONTACTS: tuple[str, ...] = ("thumb_tip", "index_tip", "middle_tip", "ring_tip")
#: Robot contacts (and reference points) of the built-in robots of the paper.
ROBOT_CONTACTS: dict[str, tuple[str, ...]] = {
    "modular": ("f1_tip", "f2_tip", "f3_tip"),
    "dlr_hit2": ("thumb_tip", "index_tip", "middle_tip", "ring_tip"),
}


def _unit(v: FloatArray, what: str) -> FloatArray:
    n = float(np.linalg.norm(v))
    if not n > 1e-12:
        raise GeometryError(f"{what} has zero length; the contacts are degenerate")
    return v / n


def _sphere_object(points: FloatArray, radius: float | None = None) -> GraspObject:
    centre, r = min_enclosing_sphere(points)
    return GraspObject("sphere", (float(r if radius is None else radius),), (np.eye(3), centre))


def cube_object(
    points: FloatArray, thumb: Sequence[bool], side: float | None
) -> tuple[GraspObject, tuple[int, ...]]:
    """The cube recipe of the module docstring on one hand's contacts: a box of equal sides, its
    local x the thumb-to-fingers axis (face 0 the fingers', face 1 the thumb's)."""
    thumb_mask = np.asarray(thumb, dtype=bool)
    if thumb_mask.all() or not thumb_mask.any():
        raise GeometryError(
            "a cube grasp needs opposing contacts: at least one thumb contact and one other"
        )
    t = points[thumb_mask].mean(axis=0)
    fingers = points[~thumb_mask]
    f = fingers.mean(axis=0)
    d = _unit(f - t, "thumb-to-fingers axis")
    spread = fingers[-1] - fingers[0] if len(fingers) > 1 else np.cross(d, [0.0, 0.0, 1.0])
    if np.linalg.norm(spread - (spread @ d) * d) < 1e-9:
        spread = np.cross(d, [1.0, 0.0, 0.0])
    u = _unit(spread - (spread @ d) * d, "finger spread axis")
    v = np.cross(d, u)
    axes = np.column_stack([d, u, v])
    s = float(np.linalg.norm(f - t)) if side is None else float(side)
    loc = (points - f) @ axes
    lateral = 0.5 * (loc[:, 1:].min(axis=0) + loc[:, 1:].max(axis=0))
    centre = f + axes @ np.array([-0.5 * s, lateral[0], lateral[1]])
    faces = tuple(1 if is_thumb else 0 for is_thumb in thumb_mask)
    return GraspObject("box", (s, s, s), (axes, centre)), faces


@dataclass(frozen=True, eq=False)
class HandGrasp:
    """One hand grasping its object. Arrays are read-only.

    Attributes
    ----------
    hand : str
        Hand name.
    points : tuple of str
        Contact frames (the hand's reference points), in contact order.
    joint_names : tuple of str
    q_start : ndarray, (nq,)
        Configuration before placement [rad].
    q : ndarray, (nq,)
        Grasp configuration [rad].
    contacts : ndarray, (n, 3)
        Contact points at ``q`` [m], hand base frame.
    normals : ndarray, (n, 3)
        Inward unit contact normals.
    faces : tuple of int
        Cube face of each contact (-1 on a sphere).
    object : GraspObject
    residual : float
        Placement residual ``max |p* - p|`` [m].
    surface_distance : float
        ``max |signed distance|`` of the contacts to the object surface [m].
    iterations : int
        Placement solver steps.
    limit_margin : float
        Smallest distance of ``q`` to a joint limit [rad] (>= 0: within the limits).
    """

    hand: str
    points: tuple[str, ...]
    joint_names: tuple[str, ...]
    q_start: FloatArray
    q: FloatArray
    contacts: FloatArray
    normals: FloatArray
    faces: tuple[int, ...]
    object: GraspObject
    residual: float
    surface_distance: float
    iterations: int
    limit_margin: float

    def __post_init__(self) -> None:
        for name in ("q_start", "q", "contacts", "normals"):
            arr = np.array(getattr(self, name), dtype=float)
            arr.flags.writeable = False
            object.__setattr__(self, name, arr)

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready description (configurations in the hand's joint order)."""
        return {
            "hand": self.hand,
            "contacts": list(self.points),
            "joint_names": list(self.joint_names),
            "q_start_rad": self.q_start.tolist(),
            "q_grasp_rad": self.q.tolist(),
            "contact_points_m": self.contacts.tolist(),
            "inward_normals": self.normals.tolist(),
            "faces": list(self.faces),
            "object": self.object.as_dict(),
            "placement_residual_m": self.residual,
            "surface_distance_m": self.surface_distance,
            "placement_iterations": self.iterations,
            "joint_limit_margin_rad": self.limit_margin,
        }


@dataclass(frozen=True, eq=False)
class GraspSetup:
    """The paradigmatic hand and a robot hand grasping the same kind of object.

    Attributes
    ----------
    kind : str
        ``"sphere"`` or ``"cube"``.
    human, robot : HandGrasp
    k_sc : float
        ``r_r / r_h`` of the contacts' minimum enclosing spheres at the start configurations;
        the robot object is the human one scaled by it, and the mapping uses it.
    k_sc_grasp : float
        The same ratio at the grasp configurations (for reference).
    pairs : tuple of int
        Human contact index of each robot contact (the fingertip baseline's pairing).
    axis_angle : float
        Cube: angle [deg] between the human and robot thumb axes in the common hand frame;
        NaN for a sphere.
    synergy_name : str
        Label of the synergy basis whose mean posture started the human hand.
    human_hand, robot_hand : Hand
        The hands, their reference points set to the contacts.
    """

    kind: str
    human: HandGrasp
    robot: HandGrasp
    k_sc: float
    k_sc_grasp: float
    pairs: tuple[int, ...]
    axis_angle: float
    synergy_name: str
    human_hand: Hand = field(repr=False)
    robot_hand: Hand = field(repr=False)

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready description."""
        return {
            "object": self.kind,
            "k_sc": self.k_sc,
            "k_sc_at_grasp": self.k_sc_grasp,
            "robot_to_human_contact_pairs": [
                [self.robot.points[i], self.human.points[j]] for i, j in enumerate(self.pairs)
            ],
            "thumb_axis_angle_deg": None if math.isnan(self.axis_angle) else self.axis_angle,
            "synergies": self.synergy_name,
            "human": self.human.as_dict(),
            "robot": self.robot.as_dict(),
        }


def _load(hand: str | Hand, points: Sequence[str]) -> Hand:
    if isinstance(hand, Hand):
        return hand.with_reference_points(list(points))
    return load_hand(hand, reference_points=list(points))


def _hand_grasp(
    hand: Hand,
    q_start: FloatArray,
    obj: GraspObject,
    faces: tuple[int, ...],
    params: QualityParameters,
) -> HandGrasp:
    cube_faces = faces if obj.kind == "box" else None
    placed = place_points_on_object(
        hand,
        q_start,
        obj,
        cube_faces,
        solver=params.ik_solver,
        margin=params.face_margin,
        tol=params.ik_tol,
        max_iter=params.ik_max_iter,
        move_object=params.move_object,
        length_scale=params.length_scale,
    )
    q, obj = placed.q, placed.object
    residual, iterations = placed.residual, placed.iterations
    p = hand.positions(q)
    margin = float(np.min(np.minimum(q - hand.lower, hand.upper - q)))
    return HandGrasp(
        hand=hand.name,
        points=hand.point_names,
        joint_names=hand.joint_names,
        q_start=q_start,
        q=q,
        contacts=p,
        normals=inward_normals(obj, p, cube_faces),
        faces=faces,
        object=obj,
        residual=residual,
        surface_distance=float(np.abs(signed_distance(obj, p)).max()),
        iterations=iterations,
        limit_margin=margin,
    )


def _pairs(human: Hand, robot: Hand) -> tuple[int, ...]:
    """The fingertip baseline's pairing (robot contact -> human contact index)."""
    return tuple(int(i) for i in Fingertip(human, robot, np.eye(3)).point_pairs)


def grasp_setup(
    robot: str | Hand,
    kind: str,
    *,
    synergies: Any = None,
    synergy_name: str | None = None,
    params: QualityParameters | None = None,
    human: str | Hand = HUMAN_HAND,
    human_contacts: Sequence[str] = HUMAN_CONTACTS,
    robot_contacts: Sequence[str] | None = None,
    human_q0: ArrayLike | None = None,
    robot_q0: ArrayLike | None = None,
) -> GraspSetup:
    """Build the grasp of a sphere or a cube by the paradigmatic hand and a robot hand.

    See the module docstring for the construction.

    Parameters
    ----------
    robot : str or Hand
        Robot hand (built-in name or Hand; a Hand's reference points are replaced).
    kind : str
        ``"sphere"`` or ``"cube"``.
    synergies
        Synergy basis (see :func:`resolve_synergies`); its mean posture starts the human hand.
    synergy_name : str, optional
        Label of the basis.
    params : QualityParameters, optional
        Placement options (``ik_*``, ``face_margin``).
    human : str or Hand
        The human hand (default the paradigmatic hand).
    human_contacts : sequence of str
        Human contact frames; the first is the thumb (opposing digit).
    robot_contacts : sequence of str, optional
        Robot contact frames; default :data:`ROBOT_CONTACTS`, else the robot's reference points.
    human_q0, robot_q0 : array_like, optional
        Start configurations [rad]; default the basis mean posture (else the human's start) and
        the robot's start.

    Returns
    -------
    GraspSetup
    """
    if kind not in TABLE_OBJECTS:
        raise MappingError(f"unknown object {kind!r}; choose one of {', '.join(TABLE_OBJECTS)}")
    params = params or QualityParameters()
    h = _load(human, human_contacts)
    if robot_contacts is None:
        name = robot.name if isinstance(robot, Hand) else str(robot)
        robot_contacts = ROBOT_CONTACTS.get(name) or (
            robot.point_names if isinstance(robot, Hand) else load_hand(name).point_names
        )
    r = _load(robot, robot_contacts)
    S, mean, label = resolve_synergies(synergies, h, synergy_name)
    if human_q0 is None:
        human_q0 = mean if mean is not None else h.start
    qh0 = h.clip(h.as_configuration(np.asarray(human_q0, dtype=float), what="human start"))
    qr0 = r.start if robot_q0 is None else np.asarray(robot_q0, dtype=float)
    qr0 = r.clip(r.as_configuration(qr0, what="robot start"))
    ph0, pr0 = h.positions(qh0), r.positions(qr0)
    r_h = min_enclosing_sphere(ph0)[1]
    r_r = min_enclosing_sphere(pr0)[1]
    k_sc = r_r / r_h
    pairs = _pairs(h, r)
    human_thumb = [i == 0 for i in range(h.n_points)]
    robot_thumb = [human_thumb[j] for j in pairs]

    if kind == "sphere":
        obj_h = _sphere_object(ph0)
        obj_r = _sphere_object(pr0, k_sc * obj_h.size[0])
        faces_h = tuple(-1 for _ in range(h.n_points))
        faces_r = tuple(-1 for _ in range(r.n_points))
        angle = math.nan
    else:
        obj_h, faces_h = cube_object(ph0, human_thumb, None)
        obj_r, faces_r = cube_object(pr0, robot_thumb, k_sc * obj_h.size[0])
        d_h = h.hand_frame @ obj_h.rotation[:, 0]
        d_r = r.hand_frame @ obj_r.rotation[:, 0]
        angle = math.degrees(math.acos(float(np.clip(d_h @ d_r, -1.0, 1.0))))
    grasp_h = _hand_grasp(h, qh0, obj_h, faces_h, params)
    grasp_r = _hand_grasp(r, qr0, obj_r, faces_r, params)
    k_grasp = min_enclosing_sphere(grasp_r.contacts)[1] / min_enclosing_sphere(grasp_h.contacts)[1]
    return GraspSetup(
        kind=kind,
        human=grasp_h,
        robot=grasp_r,
        k_sc=float(k_sc),
        k_sc_grasp=float(k_grasp),
        pairs=pairs,
        axis_angle=angle,
        synergy_name=label,
        human_hand=h,
        robot_hand=r,
    )
