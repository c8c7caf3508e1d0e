"""The joint-limit QP: the damped least-squares objective under the limits reachable in one step.

``min ||J q̇ - ṗ*||² + λ² ||q̇||²`` subject to the position limits reachable in one step ``dt`` and
the velocity limits. The objective is the DLS one (:mod:`synergy_kin.solvers.dls`, the same λ²),
so with no limit active the QP returns the DLS solution. ``daqp`` (the default) is called through
its own interface, the fastest path for a box-constrained QP; any other backend installed for
qpsolvers (``proxqp``, ...) through qpsolvers. The output is projected onto the bounds, so a
backend's tolerance never leaks out as a limit violation.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from ctypes import c_int
from typing import Any

import numpy as np

from synergy_kin._kernels import solve as kernels
from synergy_kin.errors import SolverError
from synergy_kin.solvers.dls import (
    DEFAULT_DAMPING,
    DEFAULT_MAX_DAMPING,
    DEFAULT_SINGULAR_THRESHOLD,
    DlsSolver,
    check_system,
    rank_arg,
)
from synergy_kin.solvers.limits import JointLimits
from synergy_kin.solvers.problem import (
    Constraint,
    Objective,
    stack_constraints,
    stack_objectives,
)
from synergy_kin.solvers.solver import register_solver

__all__ = ["QP_BACKENDS", "Daqp", "qp_backends", "QpSolver"]

#: The QP backends the project tests; the first is the default (fastest, exact on boxes).
QP_BACKENDS: tuple[str, ...] = ("daqp", "proxqp")

# a row's lower bound that binds nothing (daqp takes no infinities)
_NO_BOUND = 1e30

# Backend options: proxqp stops at its tolerance; tighten it so that the projection onto the
# bounds moves the solution by no more than rounding.
_BACKEND_OPTIONS: dict[str, dict[str, float]] = {"proxqp": {"eps_abs": 1e-10, "eps_rel": 0.0}}


def qp_backends() -> tuple[str, ...]:
    """The backends a :class:`QpSolver` can use here: the tested ones first, then any other
    qpsolvers backend that is installed."""
    import qpsolvers  # imported here: a second to import, only a QP needs it

    installed = tuple(qpsolvers.available_solvers)
    return tuple(b for b in QP_BACKENDS if b in installed) + tuple(
        b for b in installed if b not in QP_BACKENDS
    )


class Daqp:
    """A box-constrained QP through daqp's own interface: the first ``len(ub)`` constraints of
    daqp are simple bounds when its constraint matrix has no rows. The empty matrix and the
    constraint senses are made once per problem size."""

    def __init__(self) -> None:
        import daqp

        self._solve = daqp.solve
        self._n = -1
        self._no_rows = np.zeros((0, 0))
        self._sense = np.zeros(0, dtype=c_int)

    def __call__(
        self, P: np.ndarray, c: np.ndarray, lb: np.ndarray, ub: np.ndarray
    ) -> np.ndarray | None:
        n = c.shape[0]
        if n != self._n:
            self._n, self._no_rows, self._sense = n, np.zeros((0, n)), np.zeros(n, dtype=c_int)
        x, _, exitflag, _ = self._solve(P, c, self._no_rows, ub, lb, self._sense)
        return np.asarray(x) if exitflag > 0 else None

    def rows(
        self, P: np.ndarray, c: np.ndarray, lb: np.ndarray, ub: np.ndarray, rows: Constraint
    ) -> np.ndarray | None:
        """The box and the rows ``G x <= h`` (daqp: simple bounds first, then the rows)."""
        k = rows.h.shape[0]
        upper = np.concatenate([ub, rows.h])
        lower = np.concatenate([lb, np.full(k, -_NO_BOUND)])
        sense = np.zeros(lb.shape[0] + k, dtype=c_int)
        x, _, exitflag, _ = self._solve(P, c, np.ascontiguousarray(rows.G), upper, lower, sense)
        return np.asarray(x) if exitflag > 0 else None


@register_solver
class QpSolver(DlsSolver):
    """The DLS objective with joint position (one step ahead) and velocity limits; its output
    never leaves the limits.

    Parameters
    ----------
    backend
        ``"daqp"`` (default) or another qpsolvers backend (:func:`qp_backends`).
    damping, singular_threshold, max_damping
        As :class:`synergy_kin.solvers.DlsSolver` (the same λ², so that the unconstrained QP is
        the DLS solve).
    """

    name = "qp"
    enforces_limits = True

    def __init__(
        self,
        backend: str = QP_BACKENDS[0],
        damping: float = DEFAULT_DAMPING,
        singular_threshold: float = DEFAULT_SINGULAR_THRESHOLD,
        max_damping: float = DEFAULT_MAX_DAMPING,
    ) -> None:
        super().__init__(damping, singular_threshold, max_damping)
        if backend != QP_BACKENDS[0] and backend not in qp_backends():
            known = ", ".join(qp_backends()) or "none"
            if backend in QP_BACKENDS:
                raise SolverError(f"QP backend {backend!r} is not installed; pip install {backend}")
            raise SolverError(f"unknown QP backend {backend!r}; choose one of {known}")
        self.backend = backend
        self._options: dict[str, Any] = dict(_BACKEND_OPTIONS.get(backend, {}))
        self._daqp = Daqp() if backend == "daqp" else None
        #: Steps whose constraint rows could not be kept with the box (solved without them).
        self.infeasible = 0

    def _solve_box(
        self, P: np.ndarray, c: np.ndarray, lb: np.ndarray, ub: np.ndarray
    ) -> np.ndarray | None:
        if self._daqp is not None:
            return self._daqp(P, c, lb, ub)
        import qpsolvers

        return qpsolvers.solve_qp(P, c, lb=lb, ub=ub, solver=self.backend, **self._options)

    def _objective(
        self, J: np.ndarray, target: np.ndarray, rank: int | None
    ) -> tuple[np.ndarray, np.ndarray]:
        """The QP's ``P`` and ``c`` (the DLS objective) of a checked system."""
        r = rank_arg(rank)
        P, c, status = kernels.qp_objective(
            J, target, r, self.damping, self.singular_threshold, -1.0
        )
        if status == kernels.DLS_NEEDS_SIGMA:
            P, c, _ = kernels.qp_objective(J, target, r, self.damping, 0.0, self.lam2(J, r))
        return P, c

    def _solve_qp(
        self,
        P: np.ndarray,
        c: np.ndarray,
        lb: np.ndarray,
        ub: np.ndarray,
        rows: Constraint | None,
    ) -> np.ndarray:
        """The QP's solution in the box (and under ``rows``), projected onto the box. Where the
        rows and the box have no common point, the box-only solution (:attr:`infeasible`
        counts it)."""
        if rows is None:
            x = self._solve_box(P, c, lb, ub)
            if x is None or not np.isfinite(x).all():
                raise SolverError(
                    f"QP backend {self.backend} found no solution; try another backend or dls"
                )
        else:
            if self._daqp is not None:
                x = self._daqp.rows(P, c, lb, ub, rows)
            else:
                import qpsolvers

                x = qpsolvers.solve_qp(
                    P, c, G=rows.G, h=rows.h, lb=lb, ub=ub, solver=self.backend, **self._options
                )
            if x is None or not np.isfinite(x).all():
                self.infeasible += 1
                return self._solve_qp(P, c, lb, ub, None)
        return kernels.clip(np.ascontiguousarray(x, dtype=float), lb, ub)

    def _bounds(
        self, q: np.ndarray | None, limits: JointLimits | None, dt: float | None
    ) -> tuple[np.ndarray, np.ndarray]:
        if q is None or limits is None or dt is None:
            raise SolverError("the qp solver needs q, limits and dt; pass them or use dls")
        return limits.step_bounds(q, dt)

    def solve(
        self,
        J: np.ndarray,
        target: np.ndarray,
        q: np.ndarray | None = None,
        limits: JointLimits | None = None,
        dt: float | None = None,
        rank: int | None = None,
    ) -> np.ndarray:
        lb, ub = self._bounds(q, limits, dt)
        J, target = check_system(J, target, columns=False)
        P, c = self._objective(J, target, rank)
        return self._solve_qp(P, c, lb, ub, None)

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
        """:meth:`solve` under the rows ``G q̇ <= h`` too. Where the rows and the box have no
        common point (a step cannot undo a penetration within the joint limits), the box-only
        solution is returned and :attr:`infeasible` counts it."""
        lb, ub = self._bounds(q, limits, dt)
        J, target = check_system(J, target, columns=False)
        P, c = self._objective(J, target, rank)
        return self._solve_qp(P, c, lb, ub, rows)

    def problem_solver(
        self,
        objectives: Sequence[Objective],
        q: np.ndarray,
        limits: JointLimits,
        dt: float,
        rank: int | None = None,
    ) -> Callable[[Sequence[Constraint | None]], np.ndarray]:
        # the objective and the box built once for every round
        lb, ub = self._bounds(q, limits, dt)
        J, e = check_system(*stack_objectives(objectives), columns=False)
        P, c = self._objective(J, e, rank)
        return lambda given: self._solve_qp(P, c, lb, ub, stack_constraints(given, J.shape[1]))
