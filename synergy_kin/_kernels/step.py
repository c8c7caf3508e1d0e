"""Compiled pieces of one mapping step: the object method's robot target and the Euler step."""

from __future__ import annotations

import numpy as np
from numba import njit

from synergy_kin._kernels.layout import STRAIN, TRANSLATION
from synergy_kin._kernels.objects import normal_rates

__all__ = ["object_target", "euler"]


@njit(cache=True)
def object_target(J_h, qdot_h, A_h, observable, k_sc, R_params, A_r):
    """``A_r R K_c A_h^# J_h q̇_h`` by the normal equations of A_h (see
    :func:`synergy_kin.objects.object_rates`); ok flag False when they are singular (the caller
    then takes the pseudo-inverse)."""
    mask = np.ones(A_h.shape[1], dtype=np.bool_)  # VirtualObject.param_mask
    mask[STRAIN:] = observable
    rates, ok = normal_rates(A_h, mask, J_h @ qdot_h)
    rates[TRANSLATION : TRANSLATION + 3] *= k_sc
    return A_r @ (R_params @ rates), ok


@njit(cache=True)
def euler(q_h, qdot_h, q_r, qdot_r, z, zdot, dt):
    """One explicit Euler step of both hands and of z; flag: both configurations finite."""
    q_h = q_h + dt * qdot_h
    q_r = q_r + dt * qdot_r
    return q_h, q_r, z + dt * zdot, bool(np.isfinite(q_h).all() and np.isfinite(q_r).all())
