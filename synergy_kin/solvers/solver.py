"""The solver interface, the registry of solvers by name, and :func:`make_solver`.

A solver finds the robot's joint velocity ``q̇`` with ``J q̇ ≈ ṗ*`` for a target velocity ``ṗ*`` of
its reference points (the ``J_r^#`` of eq. 19). It declares what it enforces: a solver with
``enforces_limits = True`` keeps the joint limits one step ahead, and the
:class:`synergy_kin.Mapper` then keeps every configuration inside them (it never asks a solver its
name to decide). A new solver is one file: a :class:`Solver` subclass decorated with
:func:`register_solver`.
"""

from __future__ import annotations

import importlib
from abc import ABC, abstractmethod
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any, ClassVar, TypeVar

import numpy as np

from synergy_kin.errors import SolverError
from synergy_kin.solvers.limits import JointLimits
from synergy_kin.solvers.problem import (
    Constraint,
    Objective,
    stack_constraints,
    stack_objectives,
)

if TYPE_CHECKING:
    from synergy_kin.hands.state import HandState
    from synergy_kin.solvers.limits import Limit

__all__ = [
    "BUILTIN_SOLVERS",
    "Solver",
    "register_solver",
    "make_solver",
    "solver_names",
    "solver_class",
]


class Solver(ABC):
    """Interface of a joint-velocity solver.

    Attributes
    ----------
    name
        The registered name.
    enforces_limits
        Whether :meth:`solve` returns only velocities that keep ``q + q̇ dt`` within the joint
        limits (it then needs ``q``, ``limits`` and ``dt``).
    """

    name: ClassVar[str] = "solver"
    enforces_limits: ClassVar[bool] = False

    @abstractmethod
    def matrix(self, J: np.ndarray, rank: int | None = None) -> np.ndarray:
        """The linear map ``ṗ* -> q̇`` at ``J`` (nq, 3n), used for ``S_r``: the unconstrained one
        for a solver that enforces limits. ``rank`` is J's generic rank."""

    def solve(
        self,
        J: np.ndarray,
        target: np.ndarray,
        q: np.ndarray | None = None,
        limits: JointLimits | None = None,
        dt: float | None = None,
        rank: int | None = None,
    ) -> np.ndarray:
        """Joint velocity [rad/s] for the reference-point velocity ``target`` [m/s].

        Parameters
        ----------
        J
            The reference points' Jacobian (3n, nq).
        target
            Reference-point velocity (3n,) [m/s].
        q, limits, dt
            Configuration [rad], joint limits and step [s]; needed by a solver that enforces
            limits.
        rank
            J's generic rank (the damping near singularities reacts to its smallest singular
            value).
        """
        return self.matrix(J, rank) @ target

    def solve_problem(
        self,
        objectives: Sequence[Objective],
        q: np.ndarray | None = None,
        limits: JointLimits | None = None,
        dt: float | None = None,
        constraints: Sequence[Constraint | None] = (),
        rank: int | None = None,
    ) -> np.ndarray:
        """Joint velocity [rad/s] for several weighted tasks at once (the sum of their costs),
        under the joint box and the ``constraints`` rows when the solver enforces limits (a
        solver that does not ignores both).

        Parameters
        ----------
        objectives
            The tasks' objectives (:class:`synergy_kin.solvers.problem.Objective`).
        q, limits, dt
            As :meth:`solve`.
        constraints
            Rows ``G q̇ <= h`` of the limits (None entries: nothing binds).
        rank
            As :meth:`solve`, for the stacked system.
        """
        J, e = stack_objectives(objectives)
        rows = stack_constraints(constraints, J.shape[1]) if self.enforces_limits else None
        if rows is None:
            return self.solve(J, e, q, limits, dt, rank)
        return self.solve_with_rows(J, e, rows, q, limits, dt, rank)

    def solve_limited(
        self,
        objectives: Sequence[Objective],
        q: np.ndarray,
        limits: JointLimits,
        dt: float,
        rows: Sequence[Limit],
        state: HandState,
        rank: int | None = None,
    ) -> np.ndarray:
        """:meth:`solve_problem` under the rows of the limits ``rows`` at ``state``, each added
        as a solution may break it (row generation: :meth:`Limit.missing_rows
        <synergy_kin.solvers.limits.Limit.missing_rows>`). The problem is convex, so the
        solution that every row left out holds at is the solution with all of them; a solver
        that keeps no rows solves once, without them."""
        if not self.enforces_limits or not rows:
            return self.solve_problem(objectives, q, limits, dt, (), rank)
        solve = self.problem_solver(objectives, q, limits, dt, rank)
        given = [limit.initial_rows(state, dt) for limit in rows]
        while True:  # each round adds rows, of finitely many
            qdot = solve(given)
            more = [limit.missing_rows(state, dt, qdot) for limit in rows]
            if all(c is None for c in more):
                return qdot
            given += more

    def problem_solver(
        self,
        objectives: Sequence[Objective],
        q: np.ndarray,
        limits: JointLimits,
        dt: float,
        rank: int | None = None,
    ) -> Callable[[Sequence[Constraint | None]], np.ndarray]:
        """The solve of one step's problem under any rows (:meth:`solve_limited`'s rounds); a
        solver may build what the rounds share once."""
        return lambda given: self.solve_problem(objectives, q, limits, dt, given, rank)

    def solve_with_rows(
        self,
        J: np.ndarray,
        target: np.ndarray,
        rows: Constraint,
        q: np.ndarray | None = None,
        limits: JointLimits | None = None,
        dt: float | None = None,
        rank: int | None = None,
    ) -> np.ndarray:
        """:meth:`solve` under the extra rows ``G q̇ <= h``; a solver that enforces limits
        implements it."""
        raise SolverError(f"the {self.name} solver keeps no constraint rows; use qp")


_REGISTRY: dict[str, type[Solver]] = {}
#: The built-in solvers and the modules that register them, imported on first use.
BUILTIN_SOLVERS: dict[str, str] = {
    "pinv": "synergy_kin.solvers.pinv",
    "dls": "synergy_kin.solvers.dls",
    "qp": "synergy_kin.solvers.qp",
}
S = TypeVar("S", bound=type[Solver])


def register_solver(cls: S) -> S:
    """Class decorator: make ``cls`` available to :func:`make_solver` by its ``name``."""
    if not (isinstance(cls, type) and issubclass(cls, Solver)):
        raise SolverError(f"{cls!r} is not a Solver subclass; derive it from synergy_kin.Solver")
    _REGISTRY[cls.name] = cls
    return cls


def solver_names() -> tuple[str, ...]:
    """The solver names: the built-in ones, then those registered, in registration order."""
    return tuple(dict.fromkeys([*BUILTIN_SOLVERS, *_REGISTRY]))


def solver_class(name: str) -> type[Solver] | None:
    """The solver class registered as ``name`` (a built-in one imported on first use), or
    None."""
    if name not in _REGISTRY and name in BUILTIN_SOLVERS:
        importlib.import_module(BUILTIN_SOLVERS[name])
    return _REGISTRY.get(name)


def make_solver(solver: str | Solver, **options: Any) -> Solver:
    """A solver by registered name (``pinv``, ``dls``, ``qp``, ...) built with ``options``, or a
    :class:`Solver` instance passed through (options then are an error: build the instance
    with them)."""
    if isinstance(solver, Solver):
        if options:
            raise SolverError(
                f"options {', '.join(sorted(options))} given with a {solver.name} solver instance "
                "would be ignored; build the instance with them, or pass the solver by name"
            )
        return solver
    cls = solver_class(solver) if isinstance(solver, str) else None
    if cls is None:
        raise SolverError(f"unknown solver {solver!r}; choose one of {', '.join(solver_names())}")
    try:
        return cls(**options)
    except TypeError as exc:
        raise SolverError(
            f"bad option for solver {solver}: {exc}; see synergy_kin.solvers"
        ) from None
