"""Self-collision avoidance: the distance between links of different fingers kept >= a margin by
a velocity damper (mink's collision avoidance limit, pink's barriers).

For each pair of :class:`synergy_kin.hands.collision.CollisionModel` within ``reach`` [m], at
distance d with witness points and normal n, the distance moves as ``ḋ = n^T (J_b(p_b) -
J_a(p_a)) q̇``; the limit asks ``ḋ >= -gain (d - margin) / dt``, so that one step closes at most
``gain`` of the room left above the margin (a pair already closer than the margin must open
again). A pair beyond ``reach`` has no row: a step rarely closes it (0.6 m/s of relative speed
at 30 frames per second for 20 mm), and the step's check below catches the one that does. Nor
does a pair within reach whose distance cannot change by the room its row leaves for the step
solved (the broad phase's bound): the rows are added as the solutions need them
(:meth:`CollisionStep.missing`), and most steps build none.

The rows are the distances' first order: where a step turns a box's edge or face toward another,
the true distance can fall below the prediction, by millimetres in a long step (7.5 mm for a
thumb and index tip on the Allegro hand, in one step of the shared video at a 5 mm reach).
:meth:`CollisionStep.correct` therefore trusts no prediction: it checks every pair that the
step may have brought into contact by the broad phase's bound (its distance when last computed
less the most its links can have moved since, :meth:`HandState.unsure_pairs
<synergy_kin.hands.state.HandState.unsure_pairs>`), with or without a row, and shortens the step
(halving it, at most :data:`BACKTRACKS` times, else no step) until none overlaps, so no link ends
inside another. A pair that already overlaps (a start inside another link) may not go deeper, but
need not come out in one step: demanding it would stop the hand for good.
"""

from __future__ import annotations

import numpy as np

from synergy_kin.errors import SolverError
from synergy_kin.hands.state import HandState
from synergy_kin.solvers.limits.limit import Limit, LimitStep
from synergy_kin.solvers.problem import Constraint

__all__ = ["BACKTRACKS", "DEPTH_TOLERANCE", "SMOOTH_GAIN", "CollisionStep", "SelfCollisionLimit"]

#: How many times a step that ends in an overlap is halved before it is dropped.
BACKTRACKS = 4
#: How much deeper [m] an overlap already there may come back from coal while no deeper (EPA's
#: own tolerance is coarser than GJK's 1e-9 m).
DEPTH_TOLERANCE = 1e-6
#: The gain of a pair of round shapes (spheres, capsules): their distance is smooth, its first
#: order holds over a step, and they may close faster (a pinch's fingertips).
SMOOTH_GAIN = 0.9


class SelfCollisionLimit(Limit):
    """Keep every pair of links of different fingers at least ``margin`` apart.

    Parameters
    ----------
    reach
        Pairs within this distance [m] (coal's, between their geometries) may get rows.
    margin
        The smallest distance kept [m] (> 0: the linearised step keeps clear of contact).
    gain
        Fraction of the room above the margin one step may close, in (0, 1].
    smooth_gain
        The same for a pair of round shapes (spheres, capsules), in (0, 1].
    """

    needs_collisions = True

    def __init__(
        self,
        reach: float = 0.02,
        margin: float = 1e-3,
        gain: float = 0.5,
        smooth_gain: float = SMOOTH_GAIN,
    ) -> None:
        for label, value in (("reach", reach), ("margin", margin)):
            if not (np.isfinite(value) and value >= 0.0):
                raise SolverError(f"{label} must be a finite number >= 0 [m], got {value!r}")
        for label, value in (("gain", gain), ("smooth_gain", smooth_gain)):
            if not (np.isfinite(value) and 0.0 < value <= 1.0):
                raise SolverError(f"{label} must be in (0, 1], got {value!r}")
        self.reach, self.margin, self.gain = float(reach), float(margin), float(gain)
        self.smooth_gain = float(smooth_gain)

    def step(self, state: HandState, dt: float) -> CollisionStep:
        return CollisionStep(self, state, dt)


class CollisionStep(LimitStep):
    """One step of a :class:`SelfCollisionLimit`: the pairs within reach, their distances and the
    room each may close, the rows given so far (none at first), and the step's check.

    Parameters
    ----------
    limit
        The limit.
    state
        The hand's state at the step's start (with its collision geometry).
    dt
        The step [s].
    """

    def __init__(self, limit: SelfCollisionLimit, state: HandState, dt: float) -> None:
        super().__init__()
        self.state, self.dt = state, dt
        pairs, d = state.near_pairs(limit.reach)
        self.candidates, self.candidate_distance = pairs, d
        self.pending = pairs.shape[0]
        #: the pairs (indices into the collision model's) given rows, in row order, and their
        #: distances at the step's start [m]
        self.pairs: list[int] = []
        self.distance = np.zeros(0)
        self.room = np.zeros(0)
        self.given = np.zeros(0, dtype=bool)
        if self.pending and state.collision is not None:
            smooth = state.collision.smooth_pairs[pairs]
            gain = np.where(smooth, limit.smooth_gain, limit.gain)
            self.room = gain * (d - limit.margin)
            self.given = np.zeros(self.pending, dtype=bool)

    def first(self) -> Constraint | None:
        """No row yet: a row given before the first solution would be built in the many steps
        none binds."""
        return None

    def missing(self, qdot: np.ndarray) -> Constraint | None:
        """The rows of the pairs within reach that ``qdot`` may break: those whose distance
        may change by more than the room the row leaves them (the broad phase's bound, which
        holds for the row's first order too); a pair within that room keeps its row at
        ``qdot`` without it."""
        if self.pending == 0:
            return None
        moving = self.state.pairs_moving_beyond(
            self.candidates, self.dt * qdot, self.room, self.given
        )
        return self._add(moving)

    def rest(self) -> Constraint | None:
        """The rows of every pair within reach not given one yet."""
        return self._add(np.flatnonzero(~self.given)) if self.pending else None

    def _add(self, which: np.ndarray) -> Constraint | None:
        """The rows of the candidates ``which`` (indices into the step's candidates)."""
        if which.shape[0] == 0:
            return None
        state = self.state
        self.given[which] = True
        self.pending -= which.shape[0]
        near = state.last_results(self.candidates[which])
        G = -state.distance_jacobians(near)
        h = self.room[which] / self.dt
        d = self.candidate_distance[which]
        self.distance = np.concatenate([self.distance, d]) if self.pairs else d
        self.pairs = self.pairs + [pd.pair for pd in near]
        return Constraint(G, h)

    def correct(self, q_from: np.ndarray, q_to: np.ndarray) -> np.ndarray:
        """``q_to``, or the step toward it shortened until no pair overlaps that did not, and
        none that did goes deeper (see the module docstring)."""
        state = self.state
        q, step = q_to, q_to - q_from
        maybe = state.unsure_pairs(q, 0.0)
        if maybe.shape[0] == 0:
            return q_to
        # pair with a row -> the least distance [m] it may end at: 0, or where it starts if it
        # overlaps (less EPA's tolerance: a depth unchanged may come back a little deeper)
        floor = {k: min(0.0, d - DEPTH_TOLERANCE)
                 for k, d in zip(self.pairs, self.distance, strict=True)}  # fmt: skip
        for _ in range(BACKTRACKS + 1):
            state.update(q)
            pairs = maybe.tolist()
            measured = [k for k in pairs if k in floor]
            ends = state.distance_values(measured)
            if all(d >= floor[k] for k, d in zip(measured, ends.tolist(), strict=True)) and (
                not state.touching([k for k in pairs if k not in floor])
            ):
                return q
            step = 0.5 * step
            q = q_from + step
            maybe = state.unsure_pairs(q, 0.0)
        return q_from
