"""Compiled self-collision pieces: which pairs may have come near, and the distances' rows."""

from __future__ import annotations

import numpy as np

from synergy_kin._kernels.jit import Examples, calls, kernel
from synergy_kin._kernels.samples import fortran, generator

__all__ = ["distance_rows", "pair_motion", "pairs_moving_beyond", "unsure_pairs"]


@kernel
def distance_rows(J6, supports_a, supports_b, points_a, points_b, normals):
    """Rows (k, nv) of ``d(distance)/dv`` for k pairs: ``n^T (J_b(p_b) - J_a(p_a))``, a point's
    velocity ``v + ω × p`` from Pinocchio's world Jacobian J6 (6, nv) on the velocity
    coordinates that move its geometry (``supports_*`` (k, nv)), witness points and normals
    (k, 3) [world frame]."""
    k, nv = normals.shape[0], J6.shape[1]
    rows = np.zeros((k, nv))
    for i in range(k):
        nx, ny, nz = normals[i, 0], normals[i, 1], normals[i, 2]
        for side in range(2):
            if side == 0:
                px, py, pz, sign = points_b[i, 0], points_b[i, 1], points_b[i, 2], 1.0
            else:
                px, py, pz, sign = points_a[i, 0], points_a[i, 1], points_a[i, 2], -1.0
            # (p × n) · ω + n · v
            cx, cy, cz = py * nz - pz * ny, pz * nx - px * nz, px * ny - py * nx
            for c in range(nv):
                moves = supports_b[i, c] if side == 0 else supports_a[i, c]
                if moves:
                    rows[i, c] += sign * (
                        nx * J6[0, c] + ny * J6[1, c] + nz * J6[2, c]
                        + cx * J6[3, c] + cy * J6[4, c] + cz * J6[5, c]
                    )
    return rows


@kernel
def pair_motion(sweep, a, b, q, ref):
    """The most [m] the distance of geometries a and b can change between joints ``ref`` and
    ``q`` (nq,): ``sum_j (sweep[a, j] + sweep[b, j]) |q_j - ref_j|`` (``sweep`` (G, nq), the
    broad phase's bound), an unbounded sweep (inf) counting only where its joint moved."""
    moved = 0.0
    for j in range(q.shape[0]):
        change = abs(q[j] - ref[j])
        if change > 0.0:
            moved += (sweep[a, j] + sweep[b, j]) * change
    return moved


@kernel
def unsure_pairs(q, ref_q, last, first, second, sweep, reach):
    """Indices of the pairs that may be within ``reach`` [m] now: those whose distance when last
    computed (``last``, at joints ``ref_q`` (P, nq)) less the most their geometries can have
    moved since is below ``reach``. No point of geometry g moves more than ``sum_j sweep[g, j]
    |q_j - ref_q_j|`` (``sweep`` (G, nq), inf where it cannot be bounded)."""
    out = np.empty(first.shape[0], dtype=np.int64)
    n = 0
    for k in range(first.shape[0]):
        if not last[k] - pair_motion(sweep, first[k], second[k], q, ref_q[k]) >= reach:
            out[n] = k
            n += 1
    return out[:n]


@kernel
def pairs_moving_beyond(step, pairs, skip, room, first, second, sweep):
    """Indices k (into ``pairs``, ``skip[k]`` False) of the pairs whose distance may change by
    more than ``room[k]`` [m] for the joint change ``step`` (nq,): by the bound ``sum_j
    (sweep[a, j] + sweep[b, j]) |step_j|`` for geometries a, b (``first``, ``second`` of each
    pair), an unbounded sweep (inf) counting only where its joint moves."""
    out = np.empty(pairs.shape[0], dtype=np.int64)
    start = np.zeros(step.shape[0])
    n = 0
    for k in range(pairs.shape[0]):
        if skip[k]:
            continue
        if pair_motion(sweep, first[pairs[k]], second[pairs[k]], step, start) > room[k]:
            out[n] = k
            n += 1
    return out[:n]


# -- the calls a run makes (synergy_kin._kernels.jit.calls): a retargeting's self-collision limit
# and pinch (HandState in hands/state.py); all arrays C-contiguous but Pinocchio's Jacobians


def _pairs(nq: int = 4) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Three pairs of four geometries: their first and second geometries (int64), the
    geometries' sweep bounds (G, nq) [m/rad] (one unbounded), the pairs' last distances [m]."""
    first = np.array([0, 0, 1], dtype=np.int64)
    second = np.array([2, 3, 3], dtype=np.int64)
    sweep = 0.05 * generator(2).random((4, nq))
    sweep[3, 0] = np.inf
    return first, second, sweep, np.array([0.004, 0.02, 0.05])


@calls(distance_rows, runs=("retargeting",))
def _distance_rows_calls() -> Examples:
    """``HandState.distance_jacobians``: ``data.J`` (6, nv) in Fortran order, the pairs'
    supports (k, nv, bool), witness points and normals (k, 3)."""
    rng = generator(3)
    normals = rng.normal(size=(2, 3))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    supports = rng.random((2, 2, 5)) < 0.5
    return [(fortran(rng.normal(size=(6, 5))), supports[0], supports[1],
             0.05 * rng.normal(size=(2, 3)), 0.05 * rng.normal(size=(2, 3)), normals)]  # fmt: skip


@calls(unsure_pairs, runs=("retargeting",))
def _unsure_pairs_calls() -> Examples:
    """``HandState.unsure_pairs``: q (nq,), each pair's joints when last computed (P, nq), its
    distances then, the pairs' geometries, the sweep bounds; reach a Python float [m]."""
    first, second, sweep, last = _pairs()
    q = np.array([0.1, 0.2, 0.3, 0.4])
    ref = np.tile(q - 0.01, (3, 1))
    return [(q, ref, last, first, second, sweep, 0.01)]


@calls(pairs_moving_beyond, runs=("retargeting",))
def _pairs_moving_beyond_calls() -> Examples:
    """``HandState.pairs_moving_beyond``: a joint step (nq,), pair indices (int64), the pairs to
    skip (bool), the room of each [m], the pairs' geometries and the sweep bounds."""
    first, second, sweep, _ = _pairs()
    pairs = np.array([0, 2], dtype=np.int64)
    step = np.array([0.0, 0.02, -0.01, 0.0])
    return [(step, pairs, np.array([False, False]), np.array([1e-4, 1e-2]), first, second,
             sweep)]  # fmt: skip
