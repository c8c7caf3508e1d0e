"""The joint-limit QP: the damped least-squares objective under the joint box and any rows.

``min ||J q̇ - ṗ*||² + λ² ||q̇||²`` subject to the box ``lb <= q̇ <= ub`` (the position limits
reachable in one step and the velocity limits, :class:`~synergy_kin.solvers.limits.JointLimits`)
and rows ``G q̇ <= h`` (other limits). The objective is the DLS one (the same λ²,
:mod:`synergy_kin.solvers.damping`), so with no limit active the QP returns the DLS solution.
``daqp`` (the default) is called through its own interface, the fastest path for a
box-constrained QP; any other backend installed for qpsolvers (``proxqp``, ...) through
qpsolvers. The output is projected onto the box, so a backend's tolerance never leaks out as a
limit violation.
"""

from __future__ import annotations

from ctypes import c_int
from typing import Any

import numpy as np

from synergy_kin._kernels import solve as kernels
from synergy_kin.errors import SolverError
from synergy_kin.solvers.damping import (
    DEFAULT_DAMPING,
    DEFAULT_MAX_DAMPING,
    DEFAULT_SINGULAR_THRESHOLD,
    Damping,
    check_system,
    rank_arg,
)
from synergy_kin.solvers.dls import DampedSolver
from synergy_kin.solvers.problem import Box, Constraint
from synergy_kin.solvers.solver import Problem, register_solver

__all__ = ["QP_BACKENDS", "NO_BOUND", "Daqp", "qp_backends", "QpSolver"]

#: The QP backends the project tests; the first is the default (fastest, exact on boxes).
QP_BACKENDS: tuple[str, ...] = ("daqp", "proxqp")

#: A bound that binds nothing (daqp takes no infinities).
NO_BOUND = 1e30

# daqp's constraint senses (C ints), as a dtype made once: numpy converts a ctypes type anew at
# every call that names it
_SENSE = np.dtype(c_int)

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
        self._sense = np.zeros(0, dtype=_SENSE)

    def __call__(
        self, P: np.ndarray, c: np.ndarray, lb: np.ndarray, ub: np.ndarray
    ) -> np.ndarray | None:
        n = c.shape[0]
        if n != self._n:
            self._n, self._no_rows, self._sense = n, np.zeros((0, n)), np.zeros(n, dtype=_SENSE)
        x, _, exitflag, _ = self._solve(P, c, self._no_rows, ub, lb, self._sense)
        return np.asarray(x) if exitflag > 0 else None

    def rows(
        self, P: np.ndarray, c: np.ndarray, lb: np.ndarray, ub: np.ndarray, rows: Constraint
    ) -> np.ndarray | None:
        """The box and the rows ``G x <= h`` (daqp: simple bounds first, then the rows)."""
        k = rows.h.shape[0]
        upper = np.concatenate([ub, rows.h])
        lower = np.concatenate([lb, np.full(k, -NO_BOUND)])
        sense = np.zeros(lb.shape[0] + k, dtype=_SENSE)
        x, _, exitflag, _ = self._solve(P, c, np.ascontiguousarray(rows.G), upper, lower, sense)
        return np.asarray(x) if exitflag > 0 else None


class _QpProblem(Problem):
    """``P``, ``c`` and the box of one step, solved under any rows. Without a box (a solve in a
    subspace gives its bounds as rows) and without rows, the minimum is the unconstrained one,
    ``P x = -c``: one small linear solve instead of a QP (P is positive definite when damped)."""

    def __init__(self, solver: QpSolver, P: np.ndarray, c: np.ndarray, box: Box | None) -> None:
        self.solver, self.P, self.c, self.box = solver, P, c, box

    def _bounds(self) -> Box:
        """The box, or bounds that bind nothing where there is none (made only where a backend
        needs them)."""
        if self.box is not None:
            return self.box
        free = np.full(self.c.shape[0], NO_BOUND)
        return -free, free

    def solve(self, rows: Constraint | None = None) -> np.ndarray | None:
        P, c, solver = self.P, self.c, self.solver
        if rows is not None:
            lb, ub = self._bounds()
            x = solver.rows_solve(P, c, lb, ub, rows)
            if x is None or not np.isfinite(x).all():
                return None
            return kernels.clip(np.ascontiguousarray(x, dtype=float), lb, ub)
        x = self._unbounded() if self.box is None else solver.box_solve(P, c, *self.box)
        if x is None or not np.isfinite(x).all():
            raise SolverError(
                f"QP backend {solver.backend} found no solution; try another backend or dls"
            )
        if self.box is None:
            return x  # no bound to project onto
        return kernels.clip(np.ascontiguousarray(x, dtype=float), *self.box)

    def _unbounded(self) -> np.ndarray | None:
        try:
            return np.asarray(np.linalg.solve(self.P, -self.c))
        except np.linalg.LinAlgError:  # undamped and singular: the backend's minimum
            return self.solver.box_solve(self.P, self.c, *self._bounds())


@register_solver
class QpSolver(DampedSolver):
    """The DLS objective under the joint box and any rows; its output never leaves the box.

    Parameters
    ----------
    backend
        ``"daqp"`` (default) or another qpsolvers backend (:func:`qp_backends`).
    damping, singular_threshold, max_damping
        As :class:`~synergy_kin.solvers.dls.DampedSolver` (the same λ² as the DLS solver's, so
        that the unconstrained QP is the DLS solve).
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

    def problem(
        self,
        J: np.ndarray,
        e: np.ndarray,
        rank: int | None = None,
        damping: Damping | None = None,
        box: Box | None = None,
    ) -> Problem:
        J, e = check_system(J, e, columns=False)
        d = damping or self.damping
        r = rank_arg(rank)
        P, c, status = kernels.qp_objective(J, e, r, d.damping, d.singular_threshold, -1.0)
        if status == kernels.DLS_NEEDS_SIGMA:
            P, c, _ = kernels.qp_objective(J, e, r, d.damping, 0.0, d.lam2(J, r))
        return _QpProblem(self, P, c, box)

    def box_solve(
        self, P: np.ndarray, c: np.ndarray, lb: np.ndarray, ub: np.ndarray
    ) -> np.ndarray | None:
        """``min ½ x^T P x + c^T x`` in the box (None: the backend found no solution)."""
        if self._daqp is not None:
            return self._daqp(P, c, lb, ub)
        import qpsolvers

        return qpsolvers.solve_qp(P, c, lb=lb, ub=ub, solver=self.backend, **self._options)

    def rows_solve(
        self, P: np.ndarray, c: np.ndarray, lb: np.ndarray, ub: np.ndarray, rows: Constraint
    ) -> np.ndarray | None:
        """:meth:`box_solve` under the rows too (None: no common point, or no solution)."""
        if self._daqp is not None:
            return self._daqp.rows(P, c, lb, ub, rows)
        import qpsolvers

        return qpsolvers.solve_qp(
            P, c, G=rows.G, h=rows.h, lb=lb, ub=ub, solver=self.backend, **self._options
        )
