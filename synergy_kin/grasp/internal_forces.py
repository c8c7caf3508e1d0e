"""Minimisation of the force-closure cost over the controllable internal forces (Newton).

SynGrasp minimises ``SGVcost`` with ``fminsearch``; here the cost's analytic gradient and Hessian
drive scipy's ``trust-exact``, with restarts until the Newton decrement certifies the minimum.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, overload

import numpy as np
import scipy.optimize
from numpy.typing import ArrayLike

from synergy_kin.errors import MappingError, SolverError
from synergy_kin.grasp._checks import (
    FloatArray,
    as_array,
    as_matrix,
    freeze,
    friction_args,
    positive,
    unit_normals,
)
from synergy_kin.grasp.force_closure import constraint_values, contact_forces, penalty_derivatives

__all__ = ["ForceClosureResult", "optimise_internal_forces"]

# A contact force shorter than this (in the forces' unit, relative to fmin + fmax) is treated as
# zero when differentiating |lambda_i|: the norm has no gradient at 0 (its subgradient 0 is used).
_TINY_FORCE = 1e-12
_NEWTON_MAX_ITER = 200
_RESTARTS = 20
_TINY_COST = 1e-300


@dataclass(frozen=True, eq=False)
class ForceClosureResult:
    """Optimal internal forces of a grasp under SGVcost. Arrays are read-only.

    Attributes
    ----------
    y : ndarray, (h,)
        Optimal coordinates in the basis ``E`` used.
    cost : float
        Minimum cost.
    forces : ndarray, (3n,)
        Contact forces ``lambda = -G^# w + E y`` at the optimum.
    sigma : ndarray, (n, 3)
        Constraint values (:func:`contact_constraints`) at the optimum.
    force_closure : bool
        Whether every constraint holds with margin, ``sigma < -k``: the synergies can squeeze the
        object within friction cones and force bounds.
    iterations : int
        Newton iterations of the optimiser.
    converged : bool
        Whether the optimiser's stopping test was met (the cost is exact at ``y`` either way).
    """

    y: FloatArray
    cost: float
    forces: FloatArray
    sigma: FloatArray
    force_closure: bool
    iterations: int
    converged: bool

    def __post_init__(self) -> None:
        freeze(self, ("y", "forces", "sigma"))


# The order fixes which derivatives come back: the overloads tell the type checker.
@overload
def _cost_derivatives(
    y: FloatArray,
    e3: FloatArray,
    lam0: FloatArray,
    nrm: FloatArray,
    params: tuple[float, float, float, float],
    order: Literal[0],
) -> tuple[float, None, None]: ...
@overload
def _cost_derivatives(
    y: FloatArray,
    e3: FloatArray,
    lam0: FloatArray,
    nrm: FloatArray,
    params: tuple[float, float, float, float],
    order: Literal[1],
) -> tuple[float, FloatArray, None]: ...
@overload
def _cost_derivatives(
    y: FloatArray,
    e3: FloatArray,
    lam0: FloatArray,
    nrm: FloatArray,
    params: tuple[float, float, float, float],
    order: Literal[2],
) -> tuple[float, FloatArray, FloatArray]: ...
def _cost_derivatives(
    y: FloatArray,
    e3: FloatArray,
    lam0: FloatArray,
    nrm: FloatArray,
    params: tuple[float, float, float, float],
    order: Literal[0, 1, 2],
) -> tuple[float, FloatArray | None, FloatArray | None]:
    """Cost, gradient (order >= 1) and Hessian (order 2) in y.

    ``e3`` is E reshaped (n, 3, h), ``lam0`` the load-balancing forces (n, 3).
    """
    mu, fmin, fmax, k = params
    lam = lam0 + e3 @ y
    sigma, norm, alpha = constraint_values(lam, nrm, mu, fmin, fmax)
    v, dv, d2v = penalty_derivatives(sigma, k)
    cost = float(v.sum())
    if order == 0:
        return cost, None, None
    tiny = _TINY_FORCE * (fmin + fmax)
    safe = np.where(norm > tiny, norm, 1.0)
    unit = np.where((norm > tiny)[:, None], lam / safe[:, None], 0.0)
    # d sigma_j / d lambda_i (n, 3 constraints, 3 components)
    ds = np.stack([-nrm, unit, alpha * unit - nrm], axis=1)
    # gradient: sum_ij dv_ij * ds_ij . E_i
    g_lam = np.einsum("ij,ijc->ic", dv, ds)  # (n, 3)
    grad = np.einsum("ic,ich->h", g_lam, e3)
    if order == 1:
        return cost, grad, None
    # Hessian in lambda_i: sum_j d2v ds ds^T + dv * d2sigma, d2|l| = (I - u u^T) / |l|
    h_lam = np.einsum("ij,ijc,ijd->icd", d2v, ds, ds)
    curv = np.where(norm > tiny, (dv[:, 1] + alpha * dv[:, 2]) / safe, 0.0)
    proj = np.eye(3)[None] - unit[:, :, None] * unit[:, None, :]
    h_lam += curv[:, None, None] * proj
    hess = np.einsum("ich,icd,idg->hg", e3, h_lam, e3)
    return cost, grad, hess


def optimise_internal_forces(
    E: ArrayLike,
    normals: ArrayLike,
    *,
    mu: float = 0.8,
    fmin: float = 1.0,
    fmax: float = 30.0,
    k: float = 0.01,
    w: ArrayLike | None = None,
    G_pinv: ArrayLike | None = None,
    y0: ArrayLike | None = None,
    rtol: float = 1e-12,
) -> ForceClosureResult:
    """Minimise the force-closure cost over the controllable internal forces.

    The cost is convex in ``y`` (a non-decreasing convex penalty of constraints that are convex
    in ``lambda``, which is affine in ``y``) and grows without bound as ``|y| -> inf`` (through
    ``|lambda_i| - fmax``), so it has a global minimiser and any local method finds it. This one
    runs scipy's ``trust-exact`` (Newton with an exact trust-region subproblem) with the analytic
    gradient and Hessian on the cost divided by its value at the start, restarting (rescaled)
    until the Newton decrement certifies ``cost - min <= rtol * cost``; this is robust across the
    1e-2 .. 1e11 range of SynGrasp-scale costs, where a fixed gradient tolerance is not. SynGrasp
    minimises the same function with ``fminsearch``; the minimum does not depend on the basis
    ``E`` of the same space (only ``y`` does).

    Parameters
    ----------
    E : array_like, shape (3n, h)
        Internal-force basis. ``h = 0`` is allowed: then ``y`` is empty and the cost is that of
        ``-G^# w``.
    normals : array_like, shape (n, 3)
        Inward contact normals.
    mu, fmin, fmax, k : float
        See :func:`force_closure_cost`.
    w, G_pinv
        External wrench and right inverse of ``G`` (see :func:`contact_forces`).
    y0 : array_like, shape (h,), optional
        Start. Default: the least-squares fit in ``range(E)`` of pushing forces of magnitude
        ``(fmin + fmax) / 2`` along every normal (minus the load-balancing part), which lies
        inside the friction cones whenever ``range(E)`` allows it.
    rtol : float
        Stop when the Newton decrement estimate of ``cost - min`` falls below ``rtol * cost``.

    Returns
    -------
    ForceClosureResult
    """
    e = as_matrix(E, "internal-force basis E")
    nrm = unit_normals(normals)
    n, h = nrm.shape[0], e.shape[1]
    if e.shape[0] != 3 * n:
        raise MappingError(
            f"E has {e.shape[0]} rows for {n} contacts; give 3 rows per contact (3n = {3 * n})"
        )
    params = friction_args(mu, fmin, fmax, k)
    rtol = positive(rtol, "optimiser tolerance rtol")
    lam0 = contact_forces(np.zeros(h), e, w, G_pinv).reshape(n, 3)
    e3 = e.reshape(n, 3, h)

    if y0 is None:
        target = 0.5 * (params[1] + params[2]) * nrm - lam0
        if h:
            y_start = np.asarray(np.linalg.lstsq(e, target.reshape(-1), rcond=None)[0], np.float64)
        else:
            y_start = np.zeros(0)
    else:
        y_start = as_array(y0, "start y0").reshape(-1)
        if y_start.shape != (h,):
            raise MappingError(f"y0 has {y_start.shape[0]} entries, E {h} columns; match them")

    iterations, converged = 0, True
    y = y_start
    if h:
        # trust-exact stops on an absolute gradient norm, which cannot express a relative cost
        # accuracy over costs from 1e-2 to 1e11: run it on the cost divided by its current value,
        # rescaling and restarting until the Newton decrement puts the cost within rtol of the
        # minimum.
        for _ in range(_RESTARTS):
            scale = max(_cost_derivatives(y, e3, lam0, nrm, params, 0)[0], _TINY_COST)

            def fun(yy: FloatArray, scale: float = scale) -> tuple[float, FloatArray]:
                c, g, _ = _cost_derivatives(yy, e3, lam0, nrm, params, 1)
                return c / scale, g / scale

            def hess(yy: FloatArray, scale: float = scale) -> FloatArray:
                return _cost_derivatives(yy, e3, lam0, nrm, params, 2)[2] / scale

            res = scipy.optimize.minimize(
                fun,
                y,
                jac=True,
                hess=hess,
                method="trust-exact",
                options={"gtol": 1e-12, "maxiter": _NEWTON_MAX_ITER},
            )
            iterations += int(res.nit)
            y = np.asarray(res.x, dtype=np.float64)
            if _newton_gap(y, e3, lam0, nrm, params) <= rtol:
                break
        else:
            converged = False
        if not np.isfinite(y).all():
            raise SolverError(
                "the force-closure optimiser diverged; check that E and the normals are finite "
                "and consistent"
            )

    lam = lam0 + e3 @ y
    sigma = constraint_values(lam, nrm, *params[:3])[0]
    cost = float(penalty_derivatives(sigma, params[3])[0].sum())
    return ForceClosureResult(
        y=y,
        cost=cost,
        forces=lam.reshape(-1),
        sigma=sigma,
        force_closure=bool(np.all(sigma < -params[3])),
        iterations=iterations,
        converged=converged,
    )


def _newton_gap(
    y: FloatArray,
    e3: FloatArray,
    lam0: FloatArray,
    nrm: FloatArray,
    params: tuple[float, float, float, float],
) -> float:
    """Newton-decrement estimate of (cost - min) / cost at y."""
    c, g, hs = _cost_derivatives(y, e3, lam0, nrm, params, 2)
    if c <= 0.0:
        return 0.0
    step = np.linalg.lstsq(hs, g, rcond=None)[0]
    return max(float(g @ step), 0.0) / (2.0 * c)
