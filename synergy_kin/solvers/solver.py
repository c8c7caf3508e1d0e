"""Joint-velocity solves: find ``q̇`` with ``J q̇ ≈ ṗ*`` for the robot's reference points.

One small interface, three solvers:

- ``pinv``: the paper's Moore-Penrose pseudo-inverse, ``q̇ = J^# ṗ*``;
- ``dls``: damped least squares, ``q̇ = J^T (J J^T + λ² I)^-1 ṗ*``, with the damping λ [m] raised
  near singular configurations (Nakamura-Hanafusa style: when the smallest singular value σ_min of
  J falls below ``singular_threshold`` ε, ``λ² = damping² + max_damping² (1 - (σ_min/ε)²)``;
  σ_min is taken at J's generic rank, so a Jacobian rank-deficient by design is not damped);
- ``qp``: ``min ||J q̇ - ṗ*||² + λ² ||q̇||²`` subject to the position limits reachable in one step
  ``dt`` and the velocity limits, through qpsolvers (``daqp`` by default, ``proxqp`` available). The
  objective is the DLS one, so with no limit active the QP returns the DLS solution.

``pinv`` and ``dls`` ignore joint limits; ``qp`` keeps them exactly (its output is projected onto
the bounds, so solver tolerances never leak out as violations).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import qpsolvers
from numba import njit

from synergy_kin._kernels.linalg import cholesky_solve
from synergy_kin.errors import SolverError

__all__ = [
    "SOLVERS",
    "QP_BACKENDS",
    "JointLimits",
    "Solver",
    "PinvSolver",
    "DlsSolver",
    "QpSolver",
    "make_solver",
    "step_bounds",
    "smallest_singular_value",
]

#: Solver names accepted by :func:`make_solver`.
SOLVERS: tuple[str, ...] = ("pinv", "dls", "qp")
#: qpsolvers backends the QP solver may use; the first is the default (faster, exact on boxes).
QP_BACKENDS: tuple[str, ...] = ("daqp", "proxqp")

#: Default damping λ [m]: small against the 0.02-0.2 m singular values of a hand's tip Jacobian,
#: so DLS matches pinv away from singularities.
DEFAULT_DAMPING = 1e-3
#: σ_min [m] below which the damping is raised.
DEFAULT_SINGULAR_THRESHOLD = 1e-2
#: Damping [m] reached at an exact singularity.
DEFAULT_MAX_DAMPING = 2e-2
#: Relative singular-value cut-off of the plain pseudo-inverse.
PINV_RCOND = 1e-12


@dataclass(frozen=True)
class JointLimits:
    """Position [rad] and velocity [rad/s] limits, in the hand's joint order."""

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


def step_bounds(q: np.ndarray, limits: JointLimits, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Joint-velocity bounds that keep ``q + q̇ dt`` within the limits and ``|q̇|`` within speed."""
    q = np.ascontiguousarray(q, dtype=float)
    if q.shape != limits.lower.shape:
        raise SolverError(f"q has shape {q.shape}; give one angle per joint {limits.lower.shape}")
    return _step_bounds(q, limits.lower, limits.upper, limits.velocity, float(dt))


@njit(cache=True)
def _step_bounds(q, lower, upper, velocity, dt):
    lb = np.maximum(-velocity, (lower - q) / dt)
    ub = np.minimum(velocity, (upper - q) / dt)
    # A configuration already past a limit may only move back: keep the box non-empty.
    return np.minimum(lb, ub), ub


def smallest_singular_value(J: np.ndarray, rank: int | None = None) -> float:
    """σ_rank(J): the smallest singular value among the first ``rank`` (default: all).

    A Jacobian that is rank-deficient by design (a planar finger's tip cannot leave its plane)
    has exact zeros that no motion approaches; damping must react to the smallest singular value
    of its *generic* rank (:attr:`synergy_kin.Hand.generic_rank`), the one that shrinks as a
    finger straightens. Computed from the eigenvalues of the smaller Gram matrix.
    """
    return _gram_sigma(_check_jacobian(J), _rank_arg(rank))[1]


def _check_jacobian(J: np.ndarray) -> np.ndarray:
    arr = np.ascontiguousarray(J, dtype=float)
    if arr.ndim != 2 or arr.size == 0:
        raise SolverError(f"J has shape {arr.shape}; give a (3n, nq) Jacobian")
    return arr


def _check_system(
    J: np.ndarray, target: np.ndarray, columns: bool
) -> tuple[np.ndarray, np.ndarray]:
    """J and the target velocity as contiguous float arrays, one target row per row of J (a
    vector, or with ``columns`` a matrix of several right-hand sides)."""
    J = _check_jacobian(J)
    target = np.ascontiguousarray(target, dtype=float)
    rows_ok = target.shape[:1] == J.shape[:1] and target.ndim <= (2 if columns else 1)
    if not rows_ok:
        raise SolverError(
            f"the target has shape {target.shape} for J of shape {J.shape}; give one velocity "
            "per row of J"
        )
    return J, target


def _rank_arg(rank: int | None) -> int:
    return 0 if rank is None else max(1, int(rank))


@njit(cache=True)
def _gram_sigma(J: np.ndarray, rank: int):
    """The smaller Gram matrix of J and σ_rank(J) (``rank`` 0: all)."""
    gram = J @ J.T if J.shape[0] <= J.shape[1] else J.T @ J
    n = gram.shape[0]
    r = n if rank == 0 else min(rank, n)
    try:
        w = np.linalg.eigvalsh(gram)  # ascending
    except Exception:  # numba raises LinAlgError when it does not converge
        return gram, math.nan
    return gram, math.sqrt(max(w[n - r], 0.0))


_DLS_OK, _DLS_UNDAMPED, _DLS_NOT_DEFINITE, _DLS_NO_EIGENVALUES = 0, 1, 2, 3


@njit(cache=True)
def _damping_squared(sigma: float, damping: float, threshold: float, max_damping: float) -> float:
    """λ² = damping², raised by max_damping² (1 - (σ/ε)²) when σ < ε (see the module)."""
    lam2 = damping * damping
    if threshold > 0 and sigma < threshold:
        lam2 += max_damping * max_damping * (1.0 - (sigma / threshold) ** 2)
    return lam2


@njit(cache=True)
def _dls(J, rhs, rank, damping, threshold, max_damping):
    """``J^T (J J^T + λ² I)^-1 rhs`` with λ² from σ_rank(J), by Cholesky on the smaller Gram
    matrix; returns the solution and a status (``_DLS_*``)."""
    m, n = J.shape
    gram, sigma = _gram_sigma(J, rank)
    b = rhs if m <= n else J.T @ rhs
    if not math.isfinite(sigma):
        return b, _DLS_NO_EIGENVALUES
    lam2 = _damping_squared(sigma, damping, threshold, max_damping)
    if lam2 == 0.0:
        return b, _DLS_UNDAMPED
    for i in range(gram.shape[0]):
        gram[i, i] += lam2
    b, ok = cholesky_solve(gram, b)
    if not ok:
        return b, _DLS_NOT_DEFINITE
    return (J.T @ b if m <= n else b), _DLS_OK


@njit(cache=True)
def _qp_objective(J, target, rank, damping, threshold, max_damping):
    """The DLS objective as a QP: ``P = J^T J + λ² I``, ``c = -J^T target`` with the damping of
    :func:`_dls`; ok flag False when σ_rank(J) could not be computed."""
    _, sigma = _gram_sigma(J, rank)
    P = J.T @ J
    lam2 = _damping_squared(sigma, damping, threshold, max_damping)
    for i in range(P.shape[0]):
        P[i, i] += lam2
    return P, -(J.T @ target), math.isfinite(sigma)


class Solver:
    """Interface of a joint-velocity solver.

    ``solve`` gives one joint velocity; ``matrix`` the linear map ``ṗ* -> q̇`` at ``J`` (the
    ``J_r^#`` of eq. 19), the unconstrained one for the QP.
    """

    name = "solver"

    def matrix(self, J: np.ndarray, rank: int | None = None) -> np.ndarray:  # pragma: no cover
        """The inverse used for ``S_r``, shape (nq, 3n); ``rank`` is J's generic rank."""
        raise NotImplementedError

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

        ``q`` [rad], ``limits`` and ``dt`` [s] are used by the QP only; ``rank`` is J's generic
        rank (for the damping near singularities).
        """
        return self.matrix(J, rank) @ target


class PinvSolver(Solver):
    """The paper's ``q̇ = J^# ṗ*`` (Moore-Penrose pseudo-inverse)."""

    name = "pinv"

    def matrix(self, J: np.ndarray, rank: int | None = None) -> np.ndarray:
        return np.linalg.pinv(J, rcond=PINV_RCOND)


class DlsSolver(Solver):
    """Damped least squares with damping raised near singular configurations.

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
            if not (np.isfinite(value) and value >= 0):
                raise SolverError(f"{label} must be a finite number >= 0 [m], got {value!r}")
        self.damping = float(damping)
        self.singular_threshold = float(singular_threshold)
        self.max_damping = float(max_damping)

    def damping_squared(self, sigma_min: float) -> float:
        """λ² [m²] for the smallest singular value ``sigma_min`` of J."""
        return _damping_squared(
            sigma_min, self.damping, self.singular_threshold, self.max_damping
        )

    def _gram_solve(self, J: np.ndarray, rhs: np.ndarray, rank: int | None) -> np.ndarray:
        """``J^T (J J^T + λ² I)^-1 rhs`` through the smaller Gram matrix (Cholesky); ``rhs`` a
        vector, or a matrix solved column by column."""
        J, rhs = _check_system(J, rhs, columns=True)
        if rhs.ndim == 2:
            return np.column_stack([self._gram_solve(J, col, rank) for col in rhs.T])
        x, status = _dls(
            J,
            rhs,
            _rank_arg(rank),
            self.damping,
            self.singular_threshold,
            self.max_damping,
        )
        if status == _DLS_UNDAMPED:
            return np.linalg.pinv(J, rcond=PINV_RCOND) @ rhs
        if status == _DLS_NOT_DEFINITE:
            raise SolverError("damped least-squares system is not positive definite; raise damping")
        if status == _DLS_NO_EIGENVALUES:
            raise SolverError("eigenvalues of J J^T did not converge; check J for NaN or inf")
        return x

    def matrix(self, J: np.ndarray, rank: int | None = None) -> np.ndarray:
        return self._gram_solve(J, np.eye(J.shape[0]), rank)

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


class QpSolver(DlsSolver):
    """The DLS objective with joint position (one step ahead) and velocity limits.

    Parameters
    ----------
    backend
        qpsolvers backend: ``"daqp"`` (default) or ``"proxqp"``.
    damping, singular_threshold, max_damping
        As :class:`DlsSolver` (the same λ², so that the unconstrained QP is the DLS solve).
    """

    name = "qp"

    def __init__(
        self,
        backend: str = QP_BACKENDS[0],
        damping: float = DEFAULT_DAMPING,
        singular_threshold: float = DEFAULT_SINGULAR_THRESHOLD,
        max_damping: float = DEFAULT_MAX_DAMPING,
    ) -> None:
        super().__init__(damping, singular_threshold, max_damping)
        if backend not in QP_BACKENDS:
            raise SolverError(
                f"unknown QP backend {backend!r}; choose one of {', '.join(QP_BACKENDS)}"
            )
        if backend not in qpsolvers.available_solvers:
            raise SolverError(f"QP backend {backend!r} is not installed; pip install {backend}")
        self.backend = backend
        # proxqp stops at its tolerance; tighten it so the projection below moves the solution
        # by no more than rounding.
        self._options = {"eps_abs": 1e-10, "eps_rel": 0.0} if backend == "proxqp" else {}

    def solve(
        self,
        J: np.ndarray,
        target: np.ndarray,
        q: np.ndarray | None = None,
        limits: JointLimits | None = None,
        dt: float | None = None,
        rank: int | None = None,
    ) -> np.ndarray:
        if q is None or limits is None or dt is None:
            raise SolverError("the qp solver needs q, limits and dt; pass them or use dls")
        J, target = _check_system(J, target, columns=False)
        P, c, ok = _qp_objective(
            J, target, _rank_arg(rank), self.damping, self.singular_threshold, self.max_damping
        )
        if not ok:
            raise SolverError("eigenvalues of J J^T did not converge; check J for NaN or inf")
        lb, ub = step_bounds(q, limits, dt)
        x = qpsolvers.solve_qp(P, c, lb=lb, ub=ub, solver=self.backend, **self._options)
        if x is None or not np.all(np.isfinite(x)):
            raise SolverError(
                f"QP backend {self.backend} found no solution; try the other backend or dls"
            )
        return np.clip(x, lb, ub)


def make_solver(name: str | Solver, **options: float | str) -> Solver:
    """Build a solver by name (``pinv``, ``dls``, ``qp``) with its options, or pass one through."""
    if isinstance(name, Solver):
        return name
    if name == "pinv":
        if options:
            raise SolverError(f"pinv takes no options, got {', '.join(options)}; drop them")
        return PinvSolver()
    try:
        if name == "dls":
            return DlsSolver(**options)  # type: ignore[arg-type]
        if name == "qp":
            return QpSolver(**options)  # type: ignore[arg-type]
    except TypeError as exc:
        raise SolverError(f"bad option for solver {name}: {exc}; see synergy_kin.solvers") from None
    raise SolverError(f"unknown solver {name!r}; choose one of {', '.join(SOLVERS)}")
