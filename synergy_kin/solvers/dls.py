"""Damped least squares, with the damping raised near singular configurations.

``q̇ = J^T (J J^T + λ² I)^-1 ṗ*``, with λ [m] raised Nakamura-Hanafusa style: when the smallest
singular value σ_min of J falls below ``singular_threshold`` ε,
``λ² = damping² + max_damping² (1 - (σ_min/ε)²)``. σ_min is taken at J's generic rank, so a Jacobian
that is rank-deficient by design (a planar finger's tip cannot leave its plane) is not damped.
"""

from __future__ import annotations

import math

import numpy as np

from synergy_kin._kernels import solve as kernels
from synergy_kin._math import pinv
from synergy_kin.errors import SolverError
from synergy_kin.solvers.limits import JointLimits
from synergy_kin.solvers.solver import Solver, register_solver

__all__ = [
    "DEFAULT_DAMPING",
    "DEFAULT_SINGULAR_THRESHOLD",
    "DEFAULT_MAX_DAMPING",
    "DlsSolver",
    "damping_squared",
    "smallest_singular_value",
    "check_jacobian",
    "check_system",
    "rank_arg",
]

#: Default damping λ [m]: small against the 0.02-0.2 m singular values of a hand's tip Jacobian,
#: so DLS matches pinv away from singularities.
DEFAULT_DAMPING = 1e-3
#: σ_min [m] below which the damping is raised.
DEFAULT_SINGULAR_THRESHOLD = 1e-2
#: Damping [m] reached at an exact singularity.
DEFAULT_MAX_DAMPING = 2e-2


def check_jacobian(J: np.ndarray) -> np.ndarray:
    """``J`` as a contiguous float (3n, nq) array, or a :class:`SolverError`."""
    arr = np.ascontiguousarray(J, dtype=float)
    if arr.ndim != 2 or arr.size == 0:
        raise SolverError(f"J has shape {arr.shape}; give a (3n, nq) Jacobian")
    return arr


def check_system(J: np.ndarray, target: np.ndarray, columns: bool) -> tuple[np.ndarray, np.ndarray]:
    """J and the target velocity as contiguous float arrays, one target row per row of J (a
    vector, or with ``columns`` a matrix of several right-hand sides)."""
    J = check_jacobian(J)
    target = np.ascontiguousarray(target, dtype=float)
    rows_ok = target.shape[:1] == J.shape[:1] and target.ndim <= (2 if columns else 1)
    if not rows_ok:
        raise SolverError(
            f"the target has shape {target.shape} for J of shape {J.shape}; give one velocity "
            "per row of J"
        )
    return J, target


def rank_arg(rank: int | None) -> int:
    """The kernels' rank argument: 0 for "all singular values"."""
    return 0 if rank is None else max(1, int(rank))


def damping_squared(sigma: float, damping: float, threshold: float, max_damping: float) -> float:
    """λ² [m²]: ``damping²``, raised by ``max_damping² (1 - (σ/ε)²)`` when σ < ε = ``threshold``
    (σ: the smallest singular value of J at its generic rank [m])."""
    lam2 = damping * damping
    if threshold > 0 and sigma < threshold:
        lam2 += max_damping * max_damping * (1.0 - (sigma / threshold) ** 2)
    return lam2


def smallest_singular_value(J: np.ndarray, rank: int | None = None) -> float:
    """σ_rank(J): the smallest singular value among the first ``rank`` (default: all).

    A Jacobian that is rank-deficient by design (a planar finger's tip cannot leave its plane)
    has exact zeros that no motion approaches; damping must react to the smallest singular value
    of its *generic* rank (:attr:`synergy_kin.Hand.generic_rank`), the one that shrinks as a
    finger straightens. Computed from the eigenvalues of the smaller Gram matrix.
    """
    return float(kernels.gram_sigma(check_jacobian(J), rank_arg(rank))[1])


@register_solver
class DlsSolver(Solver):
    """Damped least squares with damping raised near singular configurations; ignores joint
    limits.

    Parameters
    ----------
    damping
        Constant damping λ [m].
    singular_threshold
        ε [m]: the damping rises when σ_min(J) < ε. Zero disables the rise.
    max_damping
        Extra damping [m] reached at σ_min = 0.
    """

    name = "dls"

    def __init__(
        self,
        damping: float = DEFAULT_DAMPING,
        singular_threshold: float = DEFAULT_SINGULAR_THRESHOLD,
        max_damping: float = DEFAULT_MAX_DAMPING,
    ) -> None:
        for label, value in (
            ("damping", damping),
            ("singular_threshold", singular_threshold),
            ("max_damping", max_damping),
        ):
            try:
                number = float(value)
            except (TypeError, ValueError):
                number = math.nan
            if not (math.isfinite(number) and number >= 0):
                raise SolverError(f"{label} must be a finite number >= 0 [m], got {value!r}")
        self.damping = float(damping)
        self.singular_threshold = float(singular_threshold)
        self.max_damping = float(max_damping)

    def lam2(self, J: np.ndarray, rank: int) -> float:
        """λ² [m²] at J from σ_rank(J) (the eigenvalues; the kernels need them only near a
        singular configuration)."""
        sigma = float(kernels.gram_sigma(J, rank)[1])
        if not math.isfinite(sigma):
            raise SolverError("eigenvalues of J J^T did not converge; check J for NaN or inf")
        return damping_squared(sigma, self.damping, self.singular_threshold, self.max_damping)

    def _gram_solve(self, J: np.ndarray, rhs: np.ndarray, rank: int | None) -> np.ndarray:
        """``J^T (J J^T + λ² I)^-1 rhs`` through the smaller Gram matrix (Cholesky); ``rhs`` a
        vector, or a matrix solved column by column."""
        J, rhs = check_system(J, rhs, columns=True)
        if rhs.ndim == 2:
            return np.column_stack([self._gram_solve(J, col, rank) for col in rhs.T])
        r = rank_arg(rank)
        x, status = kernels.dls(J, rhs, r, self.damping, self.singular_threshold, -1.0)
        if status == kernels.DLS_NEEDS_SIGMA:
            x, status = kernels.dls(J, rhs, r, self.damping, 0.0, self.lam2(J, r))
        if status == kernels.DLS_UNDAMPED:
            return pinv(J) @ rhs
        if status == kernels.DLS_NOT_DEFINITE:
            raise SolverError("damped least-squares system is not positive definite; raise damping")
        return x

    def matrix(self, J: np.ndarray, rank: int | None = None) -> np.ndarray:
        return self._gram_solve(J, np.eye(np.shape(J)[0]), rank)

    def solve(
        self,
        J: np.ndarray,
        target: np.ndarray,
        q: np.ndarray | None = None,
        limits: JointLimits | None = None,
        dt: float | None = None,
        rank: int | None = None,
    ) -> np.ndarray:
        return self._gram_solve(J, target, rank)
