"""Joint limits of a robot hand: the joint-velocity box they allow in one step."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from synergy_kin._kernels import solve as kernels
from synergy_kin._math import clip
from synergy_kin.errors import SolverError
from synergy_kin.hands.state import HandState
from synergy_kin.solvers.limits.limit import Limit, LimitStep

__all__ = ["JointLimits"]


class _Box(LimitStep):
    """A step of the joint limits: their box, and the end of the step clipped to the
    position limits (rounding in ``q + ((upper - q) / dt) dt`` must not cross them)."""

    def __init__(self, limits: JointLimits, box: tuple[np.ndarray, np.ndarray]) -> None:
        self.box, self.rows, self.limits = box, None, limits  # LimitStep's, set here (every step)

    def correct(self, q_from: np.ndarray, q_to: np.ndarray) -> np.ndarray:
        return self.limits.clip(q_to)


@dataclass(frozen=True, eq=False)
class JointLimits(Limit):
    """Position [rad] and velocity [rad/s] limits, in the hand's joint order: the box of one step
    keeps ``q + q̇ dt`` within the position limits and ``|q̇|`` within the velocity limits.

    The three vectors are converted to contiguous float arrays once, here, and checked to have one
    value per joint (the compiled bounds read them without checks).
    """

    lower: np.ndarray
    upper: np.ndarray
    velocity: np.ndarray

    def __post_init__(self) -> None:
        limits = (self.lower, self.upper, self.velocity)
        arrays = [np.ascontiguousarray(a, dtype=float) for a in limits]
        if arrays[0].ndim != 1 or any(a.shape != arrays[0].shape for a in arrays):
            raise SolverError(
                f"joint limits have shapes {[a.shape for a in arrays]}; give lower, upper and "
                "velocity limits as vectors of one value per joint"
            )
        for name, arr in zip(("lower", "upper", "velocity"), arrays, strict=True):
            object.__setattr__(self, name, arr)

    @property
    def n(self) -> int:
        """Number of joints."""
        return int(self.lower.shape[0])

    def step(self, state: HandState, dt: float) -> LimitStep:
        return _Box(self, self.step_bounds(state.q, dt))

    def step_bounds(self, q: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """Joint-velocity bounds [rad/s] that keep ``q + q̇ dt`` within the position limits and
        ``|q̇|`` within the velocity limits.

        Parameters
        ----------
        q
            Configuration [rad], one value per joint.
        dt
            Step [s], > 0.

        Returns
        -------
        (lb, ub) : ndarrays of shape (n,)
            ``lb <= ub`` always: a configuration already past a limit may only move back.
        """
        q = np.ascontiguousarray(q, dtype=float)
        if q.shape != self.lower.shape:
            raise SolverError(f"q has shape {q.shape}; give one angle per joint {self.lower.shape}")
        return kernels.step_bounds(q, self.lower, self.upper, self.velocity, float(dt))

    def clip_velocity(self, q: np.ndarray, qdot: np.ndarray, dt: float) -> np.ndarray:
        """The joint velocity nearest to ``qdot`` within :meth:`step_bounds` (a box, so the
        nearest point is the clip) [rad/s]."""
        lb, ub = self.step_bounds(q, dt)
        return np.clip(qdot, lb, ub)

    def clip(self, q: np.ndarray) -> np.ndarray:
        """``q`` clipped to the position limits [rad]."""
        return clip(q, self.lower, self.upper)
