"""Compiled self-collision pieces: which pairs may have come near, and the distances' rows."""

from __future__ import annotations

import numpy as np

from synergy_kin._kernels.jit import kernel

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
