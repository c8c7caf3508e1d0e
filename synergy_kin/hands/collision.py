"""A hand's self-collision geometry: the links of each finger, the pairs that can collide, and
their signed distances with witness points and normals (coal, through Pinocchio).

Each collision geometry belongs to the finger whose own chain of joints moves it (the joints of
that finger that support no other fingertip, :func:`synergy_kin.hands.frame.finger_chain`), or
to no finger (the palm, a base, anything moved by joints several fingers share). The pairs are
every geometry of one finger against every geometry of another: links of one finger are never
checked against each other (adjacent ones touch by construction), nor against the palm. A link
that a URDF gives no collision geometry gets a capsule fitted to its visual geometry
(:func:`synergy_kin.hands.capsules.fitted_capsule`).

Distances are coal's (GJK/EPA, negative when the geometries overlap: their penetration depth),
through Pinocchio; a loop's :class:`~synergy_kin.hands.state.HandState` computes them only for the
pairs that may have come within reach since it last did (:attr:`CollisionModel.sweep`).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import coal
import numpy as np
import pinocchio as pin

from synergy_kin.errors import HandError
from synergy_kin.hands.capsules import add_fitted_capsules
from synergy_kin.hands.frame import own_chain
from synergy_kin.hands.model import HandModel

__all__ = ["GJK_TOLERANCE", "CollisionModel", "PairDistance"]

#: coal's GJK and EPA tolerance [m] for the distances and witness points (coal's default 1e-6
#: moves a witness point by up to a micrometre, a visible error in a limit's Jacobian row).
GJK_TOLERANCE = 1e-9


class PairDistance(NamedTuple):
    """One pair's distance now (a named tuple: a loop builds several a step, and a frozen
    dataclass costs three times as much to build).

    Attributes
    ----------
    pair
        Index of the pair in :attr:`CollisionModel.pairs`.
    distance
        Signed distance [m] (negative: penetration depth).
    point_a, point_b
        Witness points on each geometry [m, the model's world frame].
    normal
        Unit vector from a toward b [world frame]: the distance grows as b moves along it.
    """

    pair: int
    distance: float
    point_a: np.ndarray
    point_b: np.ndarray
    normal: np.ndarray


class CollisionModel:
    """The collision geometry of ``hand`` and the pairs of links of different fingers.

    Parameters
    ----------
    hand
        The hand; its tips define the fingers.

    Attributes
    ----------
    geometry
        Pinocchio's collision geometry model (the hand's reduced model's joints), with one
        collision pair registered per pair of :attr:`pairs`.
    finger
        The finger index (a tip of ``hand.tip_frames``) of each geometry, -1 for none.
    pairs
        ``(a, b)`` geometry indices of the pairs checked.
    source
        Where the geometry came from, for messages.
    """

    def __init__(self, hand: HandModel) -> None:
        self.hand = hand
        geometry, self.source = _collision_geometry(hand)
        self.geometry = add_fitted_capsules(hand, geometry)
        if not self.geometry.geometryObjects:
            raise HandError(
                f"{hand.name} has no collision or visual geometry; give its links <collision> "
                "elements, or turn the self-collision limit off"
            )
        model = hand.model
        owner: dict[int, int] = {}
        for k, tip in enumerate(hand.tip_choices):
            for joint in own_chain(hand, tip.joint):
                owner[int(model.getJointId(joint))] = k
        self.finger = np.array(
            [owner.get(int(g.parentJoint), -1) for g in self.geometry.geometryObjects], dtype=int
        )
        self.pairs: tuple[tuple[int, int], ...] = tuple(
            (a, b)
            for a in range(len(self.finger))
            for b in range(a + 1, len(self.finger))
            if self.finger[a] >= 0 and self.finger[b] >= 0 and self.finger[a] != self.finger[b]
        )
        for a, b in self.pairs:
            self.geometry.addCollisionPair(pin.CollisionPair(a, b))
        #: the radius [m] of a sphere about each geometry's placement that holds it
        self.radius = np.array([_bounding_radius(g) for g in self.geometry.geometryObjects])
        # the velocity coordinates that move each geometry (its joint's supports)
        self.supports = np.zeros((len(self.finger), model.nv), dtype=bool)
        for g, obj in enumerate(self.geometry.geometryObjects):
            for j in model.supports[obj.parentJoint]:
                joint = model.joints[j]
                if j > 0 and joint.nv > 0:
                    self.supports[g, joint.idx_v : joint.idx_v + joint.nv] = True
        #: how far each geometry can move for a change of the joints (the broad phase's bound)
        self.sweep = self._sweep()
        objects = self.geometry.geometryObjects
        round_ = [isinstance(g.geometry, coal.Sphere | coal.Capsule) for g in objects]
        #: whether both shapes of each pair are round (spheres, capsules): a smooth distance
        self.smooth_pairs = np.array([round_[a] and round_[b] for a, b in self.pairs], dtype=bool)

    def _sweep(self) -> np.ndarray:
        """S (G, nq): no point of geometry g moves more than ``sum_j S[g, j] |Δq_j|`` [m] for a
        change Δq of the hand's joints, whatever the configuration (the broad phase's bound).

        A revolute joint moves a point by at most its distance from the joint's origin times
        the angle; that distance is at most the geometry's radius plus the lengths of the
        links between the joint and the geometry (and the travel of the prismatic joints
        between). A prismatic joint moves it by its own travel; a joint of any other kind is
        not bounded (inf: the pair is computed whenever it moves).
        """
        model = self.hand.model
        lower, upper = model.lowerPositionLimit, model.upperPositionLimit
        sweep = np.zeros((len(self.finger), model.nv))
        for g, obj in enumerate(self.geometry.geometryObjects):
            chain = [j for j in model.supports[obj.parentJoint] if j > 0]
            lever = float(np.linalg.norm(obj.placement.translation)) + self.radius[g]
            for j in reversed(chain):  # from the geometry's own joint toward the palm
                joint = model.joints[j]
                kind = joint.shortname()
                slides = kind.startswith("JointModelP") and not kind.startswith("JointModelPlanar")
                columns = slice(joint.idx_v, joint.idx_v + joint.nv)
                if slides:
                    sweep[g, columns] = 1.0
                elif kind.startswith("JointModelR"):  # revolute: bounded, unbounded, any axis
                    sweep[g, columns] = lever
                else:
                    sweep[g, columns] = np.inf
                # the joints nearer the palm turn this link too: its length, and the joint's
                # travel if it slides
                lever += float(np.linalg.norm(model.jointPlacements[j].translation))
                if slides:
                    span = slice(joint.idx_q, joint.idx_q + joint.nq)
                    lever += float(np.max(np.maximum(np.abs(lower[span]), np.abs(upper[span]))))
        coupling = np.abs(self.hand.velocity_coupling)
        out = np.zeros((len(self.finger), coupling.shape[1]))
        for v, i in zip(*np.nonzero(coupling), strict=True):  # inf x 0 stays out
            out[:, i] += sweep[:, v] * coupling[v, i]
        return out

    @property
    def names(self) -> tuple[str, ...]:
        """The geometries' names."""
        return tuple(g.name for g in self.geometry.geometryObjects)

    def data(self) -> pin.GeometryData:
        """A fresh geometry data for this model (one per loop state)."""
        data = pin.GeometryData(self.geometry)
        for request in data.distanceRequests:
            request.enable_signed_distance = True
            # witness points to 1e-9 m apart (the limit rows are their velocities); EPA, for the
            # penetrations, keeps its own tolerance (tighter, it fails to converge)
            request.gjk_tolerance = GJK_TOLERANCE
        for collision in data.collisionRequests:  # the same tolerance for "do they overlap"
            collision.gjk_tolerance = GJK_TOLERANCE
        return data

    def point_geometries(self, frame: str) -> list[int]:
        """The geometries on the link a frame (e.g. a fingertip) is fixed to: those moved by
        its joint alone."""
        model = self.hand.model
        joint = int(model.frames[model.getFrameId(frame)].parentJoint)
        objects = self.geometry.geometryObjects
        return [g for g, obj in enumerate(objects) if obj.parentJoint == joint]

    def pairs_between(self, first: Sequence[int], second: Sequence[int]) -> list[int]:
        """The indices of the pairs joining a geometry of ``first`` with one of ``second``."""
        a, b = set(first), set(second)
        return [
            k for k, (x, y) in enumerate(self.pairs) if (x in a and y in b) or (x in b and y in a)
        ]

    def pair_distances(self, data: pin.GeometryData, pairs: Sequence[int]) -> list[PairDistance]:
        """The signed distances of the pairs ``pairs`` (indices into :attr:`pairs`)."""
        self.distance_values(data, pairs)
        return self.last_results(data, pairs)

    def touching(self, data: pin.GeometryData, pairs: Sequence[int]) -> bool:
        """Whether any of the pairs ``pairs`` (indices into :attr:`pairs`) overlaps now (coal's
        collision test: cheaper than a distance where only its sign matters)."""
        compute, geometry = pin.computeCollision, self.geometry
        return any(compute(geometry, data, int(k)) for k in pairs)

    def distance_values(
        self, data: pin.GeometryData, pairs: Sequence[int] | np.ndarray
    ) -> np.ndarray:
        """The signed distances [m] of the pairs ``pairs`` computed now (each pair's result,
        witness points included, kept in ``data`` for :meth:`last_results`)."""
        compute, geometry = pin.computeDistance, self.geometry
        return np.array([compute(geometry, data, int(k)).min_distance for k in pairs], dtype=float)

    def last_results(
        self, data: pin.GeometryData, pairs: Sequence[int] | np.ndarray
    ) -> list[PairDistance]:
        """The pairs' results as last computed by :meth:`distance_values` in ``data``."""
        results = data.distanceResults
        out = []
        for k in pairs:
            r = results[int(k)]
            # the normal is unit, from a to b (coal's convention)
            out.append(PairDistance(int(k), r.min_distance, r.getNearestPoint1(),
                                    r.getNearestPoint2(), r.normal))  # fmt: skip
        return out


def _collision_geometry(hand: HandModel) -> tuple[pin.GeometryModel, str]:
    """The URDF's collision geometry, meshes included when they are found."""
    meshes = not hand.missing_meshes
    geometry = hand.geometry_model("collision", meshes=meshes)
    source = "the URDF's collision geometry" + ("" if meshes else " (primitives: meshes missing)")
    return geometry, source


def _bounding_radius(obj: pin.GeometryObject) -> float:
    """The radius [m] of a sphere about the geometry's placement that holds it."""
    geometry = obj.geometry
    geometry.computeLocalAABB()
    box = geometry.aabb_local
    far = np.maximum(np.abs(np.asarray(box.min_)), np.abs(np.asarray(box.max_)))
    return float(np.linalg.norm(far))  # the box's farthest corner
