"""Compiled pieces of one mapping step: the object method's robot target and the Euler step."""

from __future__ import annotations

import math

import numpy as np

from synergy_kin._kernels.jit import kernel
from synergy_kin._kernels.layout import STRAIN, TRANSLATION
from synergy_kin._kernels.linalg import matvec
from synergy_kin._kernels.objects import normal_rates

__all__ = ["object_target", "euler"]


@kernel
def object_target(J_h, qdot_h, A_h, observable, k_sc, R_params, A_r):
    """``A_r R K_c A_h^# J_h q̇_h`` by the normal equations of A_h (see
    :func:`synergy_kin.objects.object_rates`); ok flag False when they are singular (the caller
    then takes the pseudo-inverse)."""
    mask = np.ones(A_h.shape[1], dtype=np.bool_)  # VirtualObject.param_mask
    for j in range(observable.shape[0]):
        mask[STRAIN + j] = observable[j]
    rates, ok = normal_rates(A_h, mask, matvec(J_h, qdot_h))
    for j in range(3):
        rates[TRANSLATION + j] *= k_sc
    return matvec(A_r, matvec(R_params, rates)), ok


@kernel
def euler(q_h, qdot_h, q_r, qdot_r, z, zdot, dt):
    """One explicit Euler step of both hands and of z; flag: both configurations finite."""
    finite = True
    new_h, new_r, new_z = np.empty_like(q_h), np.empty_like(q_r), np.empty_like(z)
    for i in range(q_h.shape[0]):
        new_h[i] = q_h[i] + dt * qdot_h[i]
        finite = finite and math.isfinite(new_h[i])
    for i in range(q_r.shape[0]):
        new_r[i] = q_r[i] + dt * qdot_r[i]
        finite = finite and math.isfinite(new_r[i])
    for i in range(z.shape[0]):
        new_z[i] = z[i] + dt * zdot[i]
    return new_h, new_r, new_z, finite
