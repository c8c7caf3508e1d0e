"""Fitting the paradigmatic hand to a person's keypoints within its first K synergies.

The synergies route drives the robot with the human posture its synergies can make,
``q = q̄ + S_K z``. Projecting a freely fitted posture onto the synergies (``z = S_K^+ (q_h - q̄)``)
picks the posture nearest in joint angles, every joint weighing alike, and then clips it to the
limits: on a real recording that posture is far from the hand seen (the thumb's joints, which move
the tips most, lose most). Here ``z`` is fitted to the keypoints themselves: the landmarks of
``q̄ + S_K z`` are brought to the same targets as :class:`~synergy_kin.human.hand_fit.HandFit`'s (the
model's proportions, each finger from the model's own root), by damped Gauss-Newton steps in ``z``
whose every posture stays inside the joint limits (each step a small QP: the limits are linear in
``z``), warm-started from the last frame's ``z``.
"""

from __future__ import annotations

import numpy as np

from synergy_kin._math import clip
from synergy_kin.errors import MappingError
from synergy_kin.hands.state import HandState
from synergy_kin.human.hand_fit import HandFit
from synergy_kin.solvers.damping import Damping
from synergy_kin.solvers.limits.box import BoxLimit
from synergy_kin.solvers.qp import QpSolver
from synergy_kin.solvers.solve import solve
from synergy_kin.solvers.tasks.points import PointsTask

__all__ = ["SynergyFit"]


class SynergyFit:
    """The paradigmatic hand fitted to keypoints along the synergies ``S`` about ``mean``.

    Parameters
    ----------
    fit
        The free fit whose targets and scale this one shares (its hand is the model fitted).
    S
        The synergies (nq, K) [rad per unit of z].
    mean
        The posture ``z = 0`` stands for [rad], inside the hand's joint limits.
    iterations, cold_iterations, damping
        Gauss-Newton steps per frame warm-started from the last (one: at 30 frames per second
        the warm start is near enough that a second changes the fidelity by < 0.005 on the
        shared video), for the first frame, and the damping [m], as
        :class:`~synergy_kin.human.hand_fit.HandFit`'s.
    """

    def __init__(
        self,
        fit: HandFit,
        S: np.ndarray,
        mean: np.ndarray,
        iterations: int = 1,
        cold_iterations: int = 50,
        damping: float = 5e-3,
    ) -> None:
        hand = fit.hand
        if S.ndim != 2 or S.shape[0] != hand.nq or mean.shape != (hand.nq,):
            raise MappingError(
                f"the synergies must be ({hand.nq}, K) with a mean ({hand.nq},), got {S.shape} "
                f"and {mean.shape}"
            )
        if np.any(mean < hand.lower) or np.any(mean > hand.upper):
            raise MappingError("the synergies' mean posture is outside the joint limits; clip it")
        self.fit, self.S, self.mean = fit, np.ascontiguousarray(S, dtype=float), mean.copy()
        self.iterations, self.cold_iterations = int(iterations), int(cold_iterations)
        self.damping = Damping.constant(damping)
        self._qp = QpSolver()
        # the model's landmarks along the synergies (a state of its own: the free fit's moves
        # between the two fits of a frame)
        self.state = HandState(hand, mean, points=fit.landmarks)
        self.z = np.zeros(self.S.shape[1])
        self._warm = False

    def reset(self) -> None:
        """Forget the warm start (``z`` back to 0: the mean posture)."""
        self.z, self._warm = np.zeros(self.S.shape[1]), False

    def posture(self, z: np.ndarray) -> np.ndarray:
        """``q̄ + S z`` inside the limits (clipped: the QP keeps it within its feasibility
        tolerance of them)."""
        hand = self.fit.hand
        return clip(self.mean + self.S @ z, hand.lower, hand.upper)

    def fit_posture(self, keypoints: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`fit_frame` of one frame on its own (a calibration frame), at its own scale; the
        frame-by-frame state (this fit's and the free fit's) is left as it was."""
        state = self.z, self._warm
        with self.fit.alone():
            try:
                self.reset()
                return self.fit_frame(keypoints)
            finally:
                self.z, self._warm = state

    def fit_frame(self, keypoints: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The posture [rad] and the synergy coordinates ``z`` fitted to ``keypoints`` (21, 3)
        (a whole frame, in the keypoint frame)."""
        hand, S, z, state = self.fit.hand, self.S, self.z.copy(), self.state
        task: PointsTask | None = None
        for _ in range(self.iterations if self._warm else self.cold_iterations):
            raw = self.mean + S @ z
            state.update(clip(raw, hand.lower, hand.upper))
            if task is None:
                task = PointsTask(self.fit.proportioned(keypoints, state.points))
            # the limits from the posture itself, not its clipped copy: a step that ends outside
            # by the QP's feasibility tolerance is brought back by the next, never piles up
            within = BoxLimit(hand.lower - raw, hand.upper - raw)
            solution = solve(state, [task], [within], 1.0, self._qp, damping=self.damping,
                             subspace=S)  # fmt: skip
            if not solution.feasible:
                break  # no step keeps the limits (rounding at a vertex): stay
            z = z + solution.variables
        self.z, self._warm = z, True
        return self.posture(z), z.copy()
