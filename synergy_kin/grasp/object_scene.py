"""A hand's collision geometries and an object, placed in Pinocchio's world frame, with coal's
signed distances: :class:`ObjectScene`, what a closing loop queries.

The scene's *items* are numbered: item ``g < G`` is the hand's geometry ``g`` against the object
(``G`` geometries, :meth:`synergy_kin.Hand.collision_model`), item ``G + k`` the ``k``-th pair of
the hand's own geometries given as ``between`` (a finger against the palm, say), whose touch
stops a closing finger as the object's does.
"""

from __future__ import annotations

from collections.abc import Sequence

import coal
import numpy as np
import pinocchio as pin

from synergy_kin.errors import ConfigurationError
from synergy_kin.grasp.objects import GraspObject
from synergy_kin.hands.collision import GJK_TOLERANCE
from synergy_kin.hands.hand import Hand
from synergy_kin.hands.state import HandState

__all__ = ["ObjectScene"]


class ObjectScene:
    """The hand's collision geometries and the object in Pinocchio's world frame, with the
    signed distances of coal.

    Parameters
    ----------
    hand
        The hand (its collision model is built on first use).
    obj
        The object; :meth:`move_object` moves it.
    between
        Pairs ``(a, b)`` of the hand's geometries (indices into its collision model's
        geometries) watched besides the object: items ``G + k``.
    """

    def __init__(
        self, hand: Hand, obj: GraspObject, between: Sequence[tuple[int, int]] = ()
    ) -> None:
        self.hand = hand
        self.collision = hand.collision_model()
        model = self.collision.geometry
        self.objects = list(model.geometryObjects)
        n = len(self.objects)
        try:
            #: the hand's pairs of geometries watched besides the object (P, 2)
            self.pairs = np.array(between, dtype=int).reshape(-1, 2)
        except (TypeError, ValueError):
            self.pairs = np.full((1, 2), -1)
        if self.pairs.size and (
            self.pairs.min() < 0
            or self.pairs.max() >= n
            or np.any(self.pairs[:, 0] == self.pairs[:, 1])
        ):
            raise ConfigurationError(
                f"a pair of geometries to watch is not two of {hand.name}'s {n} collision "
                "geometries; give indices into hand.collision_model().geometry"
            )
        #: the number of items: geometries against the object, then the pairs
        self.n_items = n + len(self.pairs)
        #: the hand placed (its geometries' placements; no Jacobians)
        self.state = HandState(hand, collisions=True, jacobians=False)
        # the hand's base frame in Pinocchio's world (not the identity for a hand cut out of a
        # larger model at a root link)
        self.base_rot, self.base_pos = hand.base_pose
        self.shape = obj.coal_geometry()
        self.object_radius = obj.radius
        self.move_object(obj)
        self.request = coal.DistanceRequest()
        self.request.enable_signed_distance = True
        self.request.gjk_tolerance = GJK_TOLERANCE
        self.result = coal.DistanceResult()
        C = np.abs(hand.velocity_coupling)
        moved = (self.collision.supports.astype(float) @ C) > 0
        #: the hand's joints that move each item (G + P, nq): a pair's, those moving either shape
        self.moved_by = np.vstack([moved, moved[self.pairs[:, 0]] | moved[self.pairs[:, 1]]])
        self.queries = 0

    def move_object(self, obj: GraspObject) -> None:
        """Put the object (the same shape) at ``obj``'s pose."""
        centre = self.base_rot @ obj.center + self.base_pos
        self.placement = pin.SE3(self.base_rot @ obj.rotation, centre)
        self.object_centre = self.placement.translation.copy()

    @property
    def geometry_data(self) -> pin.GeometryData:
        """The hand's geometries' placements (the state's)."""
        data = self.state.geometry_data
        assert data is not None
        return data

    def place(self, q: np.ndarray) -> None:
        """Put the hand's geometries at ``q`` (hand order, a float array)."""
        self.state.update(q)

    def lower_bounds(self, items: np.ndarray) -> np.ndarray:
        """A lower bound on each item's distance [m]: the distance of the bounding spheres of
        its two shapes (a query costs far more than this)."""
        oMg, radius, n = self.geometry_data.oMg, self.collision.radius, len(self.objects)
        paired = np.asarray(items) >= n if len(self.pairs) else None
        if paired is None or not paired.any():  # the common case: geometries and the object
            centres = np.array([oMg[int(g)].translation for g in items]).reshape(-1, 3)
            gap = np.linalg.norm(centres - self.object_centre, axis=1)
            return gap - radius[items] - self.object_radius
        items = np.asarray(items, dtype=int)
        a, b = self.pairs[items[paired] - n].T
        first = items.copy()
        first[paired] = a
        centres = np.array([oMg[int(g)].translation for g in first]).reshape(-1, 3)
        other = np.tile(self.object_centre, (len(items), 1))
        other[paired] = [oMg[int(g)].translation for g in b]
        other_radius = np.full(len(items), self.object_radius)
        other_radius[paired] = radius[b]
        gap = np.linalg.norm(centres - other, axis=1)
        return gap - radius[first] - other_radius

    def distance(self, item: int) -> float:
        """The signed distance of an item [m] (coal; negative: depth)."""
        self.result.clear()
        self.queries += 1
        n, oMg = len(self.objects), self.geometry_data.oMg
        if item < n:
            return float(
                coal.distance(self.objects[item].geometry, oMg[item], self.shape,
                              self.placement, self.request, self.result)
            )  # fmt: skip
        a, b = (int(g) for g in self.pairs[item - n])
        return float(
            coal.distance(self.objects[a].geometry, oMg[a], self.objects[b].geometry, oMg[b],
                          self.request, self.result)
        )  # fmt: skip

    def distances(self, items: np.ndarray, reach: float) -> np.ndarray:
        """Each item's signed distance, exact where it may be within ``reach``, else its lower
        bound (> ``reach``)."""
        d = self.lower_bounds(items)
        for i in np.flatnonzero(d <= reach):
            d[i] = self.distance(int(items[i]))
        return d

    def witness(self, g: int) -> tuple[float, np.ndarray, np.ndarray]:
        """Distance, the witness point on the object and the normal into it (base frame) of
        geometry ``g`` (an item against the object)."""
        d = self.distance(g)
        # coal's normal goes from the first shape (the link) to the second (the object)
        point = self.base_rot.T @ (np.asarray(self.result.getNearestPoint2()) - self.base_pos)
        normal = self.base_rot.T @ np.asarray(self.result.normal)
        return d, point, normal / np.linalg.norm(normal)
