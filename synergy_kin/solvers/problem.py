"""What a solve is made of: least-squares objectives from tasks and linear constraints from
limits (mink's ``Objective`` and ``Constraint``), and the joint box.

A task asks the joint velocity ``q̇`` [rad/s] for ``J q̇ ≈ e`` with a weight; a limit asks
``G q̇ <= h`` or ``lb <= q̇ <= ub`` (a box). A solve stacks every objective (rows scaled by the
square root of their weight) into one least-squares problem and keeps the box and the
constraints (a solver that enforces limits) or ignores them (one that does not).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from synergy_kin.errors import SolverError

__all__ = ["Objective", "Constraint", "Box", "stack_objectives", "stack_constraints", "meet"]

#: ``(lb, ub)``: bounds on the joint velocity [rad/s], one of each per joint.
Box = tuple[np.ndarray, np.ndarray]


class Objective(NamedTuple):
    """``weight |J q̇ - e|²``: J (m, nq), e (m,) [the task's units per second], weight >= 0."""

    J: np.ndarray
    e: np.ndarray
    weight: float = 1.0


class Constraint(NamedTuple):
    """``G q̇ <= h``: G (k, nq), h (k,)."""

    G: np.ndarray
    h: np.ndarray


def stack_objectives(objectives: Sequence[Objective]) -> tuple[np.ndarray, np.ndarray]:
    """One least-squares system ``(J, e)`` whose cost is the sum of the objectives': each block
    of rows scaled by the square root of its weight."""
    if len(objectives) == 1 and objectives[0].weight == 1.0 and objectives[0].J.shape[0] > 0:
        return objectives[0].J, objectives[0].e  # a loop's usual single task, as it is
    live = [o for o in objectives if o.weight > 0.0 and o.J.shape[0] > 0]
    if not live:
        raise SolverError("no task to solve: give at least one objective with a weight > 0")
    if len(live) == 1 and live[0].weight == 1.0:
        return live[0].J, live[0].e
    scale = [np.sqrt(o.weight) for o in live]
    J = np.vstack([s * o.J for s, o in zip(scale, live, strict=True)])
    e = np.concatenate([s * o.e for s, o in zip(scale, live, strict=True)])
    return J, e


def stack_constraints(constraints: Sequence[Constraint | None], nq: int) -> Constraint | None:
    """All constraints as one ``G q̇ <= h`` (None when there is no row)."""
    live = [c for c in constraints if c is not None and c.G.shape[0] > 0]
    if not live:
        return None
    G = np.vstack([c.G for c in live]) if len(live) > 1 else live[0].G
    if G.shape[1] != nq:
        raise SolverError(f"a constraint has {G.shape[1]} columns for {nq} joints")
    h = np.concatenate([c.h for c in live]) if len(live) > 1 else live[0].h
    return Constraint(np.ascontiguousarray(G), h)


def meet(a: Box | None, b: Box | None) -> Box | None:
    """The intersection of two boxes (None: unbounded); an empty one keeps ``lb <= ub`` at the
    upper bound (a configuration past a limit may only move back)."""
    if a is None or b is None:
        return b if a is None else a
    ub = np.minimum(a[1], b[1])
    return np.minimum(np.maximum(a[0], b[0]), ub), ub
