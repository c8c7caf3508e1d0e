"""Compiled pieces of one mapping step: the object method's robot target and the Euler step."""

from __future__ import annotations

import math

import numpy as np

from synergy_kin._kernels.jit import Examples, calls, kernel
from synergy_kin._kernels.layout import STRAIN, TRANSLATION
from synergy_kin._kernels.linalg import matvec
from synergy_kin._kernels.objects import normal_rates, object_matrix, observable_strains
from synergy_kin._kernels.samples import fingertips, generator, readonly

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
def euler(q_h, qdot_h, q_r, qdot_r, z, zdot, dt, new_h, new_r, new_z):
    """One explicit Euler step of both hands and of z, into ``new_h``, ``new_r``, ``new_z`` (the
    caller's new arrays: an array a kernel returns costs numba's boxing more than its
    allocation); returns whether both configurations are finite."""
    finite = True
    for i in range(q_h.shape[0]):
        new_h[i] = q_h[i] + dt * qdot_h[i]
        finite = finite and math.isfinite(new_h[i])
    for i in range(q_r.shape[0]):
        new_r[i] = q_r[i] + dt * qdot_r[i]
        finite = finite and math.isfinite(new_r[i])
    for i in range(z.shape[0]):
        new_z[i] = z[i] + dt * zdot[i]
    return finite


# -- the calls a run makes (synergy_kin._kernels.jit.calls): a mapping's step (mapping/)


@calls(object_target, runs=("mapping",))
def _object_target_calls() -> Examples:
    """``ObjectMapping`` (mapping/object_mapping.py): the human hand's Jacobian (3n, nq) and
    joint rates, its virtual object's A and observable strains (read-only, as a
    ``VirtualObject``'s), k_sc a Python float, the rates' map R (p, p), the robot object's A
    (read-only); the ellipsoid (9 parameters) and the sphere (7)."""
    rng = generator(4)
    out = []
    for ellipsoid, p in ((True, 9), (False, 7)):
        human, robot = fingertips(5, 5), fingertips(4, 6)
        axes = readonly(np.eye(3))
        A_h = object_matrix(human, human.mean(axis=0), axes, ellipsoid)
        observable = observable_strains(A_h) if ellipsoid else np.array([True])
        A_r = object_matrix(robot, robot.mean(axis=0), axes, ellipsoid)
        out.append((rng.normal(size=(15, 20)), rng.normal(size=20), readonly(A_h),
                    readonly(observable), 0.8, np.eye(p), readonly(A_r)))  # fmt: skip
    return out


@calls(euler, runs=("mapping",))
def _euler_calls() -> Examples:
    """``Mapper.step`` (mapping/mapper.py): both hands' joints and rates and z, ż (1-D float64,
    C-contiguous), dt a Python float [s], and the three new arrays."""
    rng = generator(5)
    return [(*(rng.normal(size=n) for n in (20, 20, 16, 16, 2, 2)), 0.01,
             np.empty(20), np.empty(16), np.empty(2))]  # fmt: skip
