"""The one way into a solve: a hand's state, tasks, limits, a step and a solver (pink's and
mink's ``solve_ik``).

Every task's objective is stacked into one least-squares problem; every limit's step gives its
box and rows. A solver that enforces limits solves under them, the rows added as the solution
needs them (:class:`~synergy_kin.solvers.limits.LimitStep`): a round solves, each limit names the
rows the solution may break, and the next round adds them, until none is missing (by
convexity, the solution with every row), or :data:`MAX_ROUNDS` rounds have run (then every row
left is given at once, for one last round). Where the rows and the box have no common point (a
step cannot undo a penetration within the joint limits), the box's solution is taken and the
:class:`Solution` says so (``feasible`` False): the caller reports it. A solver that does not
enforce limits solves once and ignores them.

A solve may also run in a subspace of the joint velocities, ``q̇ = S ż`` (a hand's synergies):
the tasks' Jacobians are taken times ``S``, each limit's rows too, and its box becomes the rows
``±S ż <= ±bounds``, given as the solution leaves the box.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from synergy_kin.hands.state import HandState
from synergy_kin.solvers.damping import Damping
from synergy_kin.solvers.limits.limit import Limit, LimitStep
from synergy_kin.solvers.problem import Box, Constraint, meet, stack_constraints, stack_objectives
from synergy_kin.solvers.solver import Problem, Solver
from synergy_kin.solvers.tasks.task import Task

__all__ = ["MAX_ROUNDS", "Solution", "solve"]

#: The most rounds of rows a solve runs before it gives every row left at once.
MAX_ROUNDS = 16


class Solution:
    """A solve's joint velocity, and how it was found.

    Attributes
    ----------
    qdot
        The joint velocity [rad/s], hand order.
    variables
        What was solved for: ``qdot``, or ``ż`` of a solve in a subspace (``qdot = S ż``).
    rounds
        The solves run (rounds of rows).
    feasible
        False where the limits' rows and the box had no common point (``qdot`` keeps the box
        alone).
    steps
        The limits' steps (their rows given, their corrections).
    """

    __slots__ = ("qdot", "variables", "rounds", "feasible", "steps")

    def __init__(
        self,
        variables: np.ndarray,
        rounds: int,
        feasible: bool,
        steps: Sequence[LimitStep],
        subspace: np.ndarray | None = None,
    ) -> None:
        self.variables = variables
        self.qdot = variables if subspace is None else subspace @ variables
        self.rounds, self.feasible, self.steps = rounds, feasible, steps

    def integrate(self, q: np.ndarray, dt: float) -> np.ndarray:
        """The configuration [rad] a step ``dt`` [s] from ``q`` ends at: ``q + q̇ dt``, as each
        limit corrects it (the joint limits clip it, the collision check shortens it)."""
        q_to = q + dt * self.qdot
        for step in self.steps:
            q_to = step.correct(q, q_to)
        return q_to


def solve(
    state: HandState,
    tasks: Sequence[Task],
    limits: Sequence[Limit],
    dt: float,
    solver: Solver,
    *,
    damping: Damping | None = None,
    rank: int | None = None,
    max_rounds: int = MAX_ROUNDS,
    subspace: np.ndarray | None = None,
) -> Solution:
    """The joint velocity of one step.

    Parameters
    ----------
    state
        The hand's state at the step's start (updated by the caller).
    tasks
        The tasks (:class:`~synergy_kin.solvers.tasks.Task`), their costs summed.
    limits
        The limits (:class:`~synergy_kin.solvers.limits.Limit`), kept by a solver that enforces
        limits.
    dt
        The step [s].
    solver
        The solver (:mod:`synergy_kin.solvers`).
    damping
        The damping of this solve (default: the solver's own).
    rank
        The generic rank of the tasks' Jacobian (the damping near singular configurations reacts
        to its smallest singular value); default: all.
    max_rounds
        The most rounds of rows (>= 1).
    subspace
        ``S`` (nq, k): solve for ``ż`` with ``q̇ = S ż`` (default: for ``q̇``).

    Returns
    -------
    Solution
    """
    objectives = []
    for task in tasks:
        objective = task.objective(state, dt)
        if objective is not None:
            objectives.append(objective)
    J, e = stack_objectives(objectives)
    if subspace is not None:
        J = J @ subspace
    if not solver.enforces_limits:
        x = solver.problem(J, e, rank, damping).solve()
        assert x is not None  # a problem without rows always has a solution (or raises)
        return Solution(x, 1, True, (), subspace)
    steps: list[LimitStep] = []
    growing: list[LimitStep] = []  # the steps that may name rows later (a box's never does)
    given: list[Constraint | None] = []
    box: Box | None = None
    for limit in limits:
        step = limit.step(state, dt)
        if subspace is not None:
            step = _InSubspace(step, subspace)
        steps.append(step)
        if step.box is not None:
            box = step.box if box is None else meet(box, step.box)
        rows = step.first()
        if rows is not None:
            given.append(rows)
        if type(step).missing is not LimitStep.missing:
            growing.append(step)
    problem = solver.problem(J, e, rank, damping, box)
    nq, rounds = J.shape[1], 1
    first = problem.solve(stack_constraints(given, nq) if given else None)
    feasible = first is not None
    qdot = first if first is not None else _box_only(problem)
    while growing:
        more = [rows for step in growing if (rows := step.missing(qdot)) is not None]
        if not more:
            break
        last = rounds >= max_rounds
        given += more + ([step.rest() for step in growing] if last else [])
        rounds += 1
        if feasible:  # rows only grow: once they cannot be met, they never can
            found = problem.solve(stack_constraints(given, nq))
            feasible = found is not None
            qdot = found if found is not None else _box_only(problem)
        if last:  # every row was given
            break
    return Solution(qdot, rounds, feasible, steps, subspace)


class _InSubspace(LimitStep):
    """A limit's step in a subspace ``q̇ = S ż``: its rows times ``S``, its box as the rows
    ``±S ż <= ±bounds``, built and given once a solution leaves the box (most steps of a fit
    along synergies stay inside: they build nothing)."""

    def __init__(self, step: LimitStep, S: np.ndarray) -> None:
        super().__init__()
        self.step, self.S, self.bounds = step, S, step.box
        self.grows = type(step).missing is not LimitStep.missing
        self.box_given = step.box is None

    def _mapped(self, rows: Constraint | None) -> Constraint | None:
        return None if rows is None else Constraint(rows.G @ self.S, rows.h)

    def _box(self) -> Constraint | None:
        if self.box_given or self.bounds is None:
            return None
        self.box_given = True
        lb, ub = self.bounds
        return Constraint(np.vstack([self.S, -self.S]), np.concatenate([ub, -lb]))

    def first(self) -> Constraint | None:
        return self._mapped(self.step.first())

    def missing(self, qdot: np.ndarray) -> Constraint | None:
        if self.box_given and not self.grows:
            return None  # every row it has was given
        joint = self.S @ qdot
        rows = self._mapped(self.step.missing(joint)) if self.grows else None
        if not self.box_given and self.bounds is not None:
            lb, ub = self.bounds
            if (joint > ub).any() or (joint < lb).any():
                box = self._box()
                rows = box if rows is None else stack_constraints([rows, box], self.S.shape[1])
        return rows

    def rest(self) -> Constraint | None:
        return stack_constraints([self._mapped(self.step.rest()), self._box()], self.S.shape[1])

    def correct(self, q_from: np.ndarray, q_to: np.ndarray) -> np.ndarray:
        return self.step.correct(q_from, q_to)


def _box_only(problem: Problem) -> np.ndarray:
    """The solution of the box alone (a problem raises where it finds none)."""
    x = problem.solve()
    assert x is not None
    return x
