"""Compiled reference-point kinematics from Pinocchio's joint Jacobians.

After ``pinocchio.computeJointJacobians`` the model's data holds ``J`` (6, nv): for each velocity
coordinate the spatial velocity, in the world frame, of the body it moves (``[v; ω]``, v the
velocity of the body point at the world origin). A point p moved by that coordinate has velocity
``v + ω × p``; a coordinate that does not support the point's frame does not move it. One call
turns ``J`` and the points' world positions into the stacked translational Jacobian in the hand's
base frame, through the joint coupling (``J_all M``, sparse: one entry per coupled coordinate),
replacing one Pinocchio frame-Jacobian call per point.
"""

from __future__ import annotations

import numpy as np

from synergy_kin._kernels.jit import Examples, calls, kernel
from synergy_kin._kernels.samples import fingertips, fortran, generator, readonly, rotation

__all__ = ["configuration", "point_kinematics"]


@kernel
def configuration(q, neutral, q_index, offset, rows, cols, gains, qp):
    """Pinocchio's configuration vector from the hand's independent joints ``q``, into ``qp``:
    ``neutral`` with each movable joint ``r`` (at ``q_index[r]``) set to
    ``offset[r] + sum M[r, k] q[k]``, the coupling M given by its non-zeros
    ``M[rows[e], cols[e]] = gains[e]``. (The caller allocates the outputs of the kernels a step
    calls: an array a kernel returns costs numba's boxing more than its allocation.)"""
    qp[:] = neutral
    for r in range(q_index.shape[0]):
        qp[q_index[r]] = offset[r]
    for e in range(rows.shape[0]):
        qp[q_index[rows[e]]] += gains[e] * q[cols[e]]


@kernel
def point_kinematics(J6, world, supports, rows, cols, gains, base_rot, base_pos, pos, jac):
    """Positions ``pos`` (n, 3) and Jacobian ``jac`` (3n, nq, zeros on entry) of the points in
    the base frame (outputs of the caller's, as :func:`configuration`'s).

    ``world`` (n, 3): point positions in the model's world frame [m]; ``supports`` (n, nv): the
    velocity coordinates that move each point; the coupling ``M`` (nv, nq) as its non-zeros
    ``M[rows[e], cols[e]] = gains[e]``; the base frame's placement in the world (``base_rot``
    with the base axes as columns, ``base_pos`` [m]): base coordinates ``R^T (x - t)``.
    """
    n = world.shape[0]
    R = base_rot
    for i in range(n):
        px, py, pz = world[i, 0], world[i, 1], world[i, 2]
        dx, dy, dz = px - base_pos[0], py - base_pos[1], pz - base_pos[2]
        for a in range(3):
            pos[i, a] = R[0, a] * dx + R[1, a] * dy + R[2, a] * dz
        for e in range(rows.shape[0]):
            v = rows[e]
            if not supports[i, v]:
                continue
            wx, wy, wz = J6[3, v], J6[4, v], J6[5, v]
            # v + ω × p, in world axes
            jx = J6[0, v] + wy * pz - wz * py
            jy = J6[1, v] + wz * px - wx * pz
            jz = J6[2, v] + wx * py - wy * px
            g, k = gains[e], cols[e]
            for a in range(3):
                jac[3 * i + a, k] += g * (R[0, a] * jx + R[1, a] * jy + R[2, a] * jz)


# -- the calls a run makes (synergy_kin._kernels.jit.calls)


def _coupling() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """A hand of 4 independent joints and one mimic (the 5th movable joint follows the 4th):
    the Pinocchio index of each movable joint, the coupling's offsets and its non-zeros (rows,
    columns, gains)."""
    q_index = np.array([0, 1, 2, 3, 5], dtype=np.int64)
    rows = np.arange(5, dtype=np.int64)
    cols = np.array([0, 1, 2, 3, 3], dtype=np.int64)
    return q_index, np.zeros(5), rows, cols, np.array([1.0, 1.0, 1.0, 1.0, 0.8])


@calls(configuration)
def _configuration_calls() -> Examples:
    """``Hand.to_pinocchio`` (hands/hand.py), every step: the hand's joints q (nq,) and its
    coupling, all C-contiguous, float64 but the int64 indices, and the output (Pinocchio's nq,)."""
    q_index, offset, rows, cols, gains = _coupling()
    return [(np.linspace(0.1, 0.4, 4), np.zeros(6), q_index, offset, rows, cols, gains,
             np.empty(6))]  # fmt: skip


@calls(point_kinematics)
def _point_kinematics_calls() -> Examples:
    """``Hand.point_kinematics`` (hands/hand.py), every step: Pinocchio's joint Jacobians
    ``data.J`` (6, nv) in Fortran order, the points' world positions (n, 3) and their supports
    (n, nv, bool), the coupling's non-zeros, the base placement, and the outputs (n, 3) and
    (3n, nq)."""
    rng = generator(1)
    _, _, rows, cols, gains = _coupling()
    J6 = fortran(rng.normal(size=(6, 5)))
    supports = readonly(rng.random((5, 5)) < 0.6)  # a PointSet's (read-only)
    return [(J6, fingertips(5), supports, rows, cols, gains, rotation(), np.zeros(3) + 0.01,
             np.empty((5, 3)), np.zeros((15, 4)))]  # fmt: skip
