"""The solver interface, the registry of solvers by name, and :func:`make_solver`.

A solver is the numerical back end of :func:`synergy_kin.solvers.solve`: for one step's stacked
least-squares task ``min |J q̇ - e|² + λ² |q̇|²`` (λ its :class:`~synergy_kin.solvers.damping.
Damping`, or the damping a solve asks for) it builds a :class:`Problem`, whose one method finds
``q̇`` under any rows ``G q̇ <= h`` (and the joint box) when the solver enforces limits, or
ignores both when it does not (it declares which with ``enforces_limits``). Its
:meth:`Solver.matrix` is the linear map ``ṗ* -> q̇`` (the ``J_r^#`` of eq. 19, for ``S_r``). A new
solver is one file: a :class:`Solver` subclass decorated with :func:`register_solver`.
"""

from __future__ import annotations

import importlib
from abc import ABC, abstractmethod
from typing import Any, ClassVar, TypeVar

import numpy as np

from synergy_kin.errors import SolverError
from synergy_kin.solvers.damping import Damping
from synergy_kin.solvers.problem import Box, Constraint

__all__ = [
    "BUILTIN_SOLVERS",
    "Problem",
    "Solved",
    "Solver",
    "register_solver",
    "make_solver",
    "solver_names",
    "solver_class",
]


class Problem(ABC):
    """One step's least-squares problem, built once for the rounds of rows it is solved with."""

    @abstractmethod
    def solve(self, rows: Constraint | None = None) -> np.ndarray | None:
        """Joint velocity [rad/s] under ``rows`` (and the box) for a solver that enforces
        limits, without them for one that does not; None when the rows and the box have no
        common point."""


class Solved(Problem):
    """The problem of a solver that keeps no rows: its solution, whatever the rows."""

    def __init__(self, x: np.ndarray) -> None:
        self.x = x

    def solve(self, rows: Constraint | None = None) -> np.ndarray:
        return self.x


class Solver(ABC):
    """Interface of a joint-velocity solver.

    Attributes
    ----------
    name
        The registered name.
    enforces_limits
        Whether its problems keep the joint box and the rows (a solve then gives them).
    damping
        Its damping schedule (:class:`~synergy_kin.solvers.damping.Damping`).
    """

    name: ClassVar[str] = "solver"
    enforces_limits: ClassVar[bool] = False
    damping: Damping = Damping()

    @abstractmethod
    def matrix(self, J: np.ndarray, rank: int | None = None) -> np.ndarray:
        """The linear map ``ṗ* -> q̇`` at ``J`` (3n, nq), used for ``S_r``: the unconstrained one
        for a solver that enforces limits. ``rank`` is J's generic rank."""

    @abstractmethod
    def problem(
        self,
        J: np.ndarray,
        e: np.ndarray,
        rank: int | None = None,
        damping: Damping | None = None,
        box: Box | None = None,
    ) -> Problem:
        """The problem ``min |J q̇ - e|² + λ² |q̇|²`` (subject to ``lb <= q̇ <= ub`` of ``box``
        for a solver that enforces limits).

        Parameters
        ----------
        J, e
            The stacked task (m, nq) and its target (m,) [the task's units per second].
        rank
            J's generic rank (the damping near singularities reacts to its smallest singular
            value).
        damping
            The damping schedule; default the solver's own.
        box
            ``(lb, ub)`` [rad/s]; None: unbounded.
        """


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
