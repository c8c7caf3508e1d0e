"""The damping of a least-squares joint solve, raised near singular configurations.

``q̇ = J^T (J J^T + λ² I)^-1 ṗ*``, with λ [m] raised Nakamura-Hanafusa style: when the smallest
singular value σ_min of J falls below ``singular_threshold`` ε,
``λ² = damping² + max_damping² (1 - (σ_min/ε)²)``. σ_min is taken at J's generic rank, so a Jacobian
that is rank-deficient by design (a planar finger's tip cannot leave its plane) is not damped.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from synergy_kin._kernels import solve as kernels
from synergy_kin.errors import SolverError

__all__ = [
    "DEFAULT_DAMPING",
    "DEFAULT_SINGULAR_THRESHOLD",
    "DEFAULT_MAX_DAMPING",
    "Damping",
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


@dataclass(frozen=True)
class Damping:
    """The damping schedule of a solve.

    Parameters
    ----------
    damping
        Constant damping λ [m].
    singular_threshold
        ε [m]: the damping rises when σ_min(J) < ε. Zero disables the rise.
    max_damping
        Extra damping [m] reached at σ_min = 0.
    """

    damping: float = DEFAULT_DAMPING
    singular_threshold: float = DEFAULT_SINGULAR_THRESHOLD
    max_damping: float = DEFAULT_MAX_DAMPING

    def __post_init__(self) -> None:
        for label in ("damping", "singular_threshold", "max_damping"):
            value = getattr(self, label)
            try:
                number = float(value)
            except (TypeError, ValueError):
                number = math.nan
            if not (math.isfinite(number) and number >= 0):
                raise SolverError(f"{label} must be a finite number >= 0 [m], got {value!r}")
            object.__setattr__(self, label, number)

    @classmethod
    def constant(cls, damping: float) -> Damping:
        """λ = ``damping`` [m] whatever σ_min (no rise near singular configurations)."""
        return cls(damping, 0.0, 0.0)

    def lam2(self, J: np.ndarray, rank: int) -> float:
        """λ² [m²] at J from σ_rank(J) (``rank`` as the kernels take it)."""
        sigma = float(kernels.gram_sigma(J, rank)[1])
        if not math.isfinite(sigma):
            raise SolverError("eigenvalues of J J^T did not converge; check J for NaN or inf")
        return damping_squared(sigma, self.damping, self.singular_threshold, self.max_damping)
