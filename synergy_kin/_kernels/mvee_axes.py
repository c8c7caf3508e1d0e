"""Compiled continuity of ellipsoid axes along a motion: order and signs matched to the previous
fit."""

from __future__ import annotations

import numpy as np

from synergy_kin._kernels.jit import kernel

__all__ = ["match_previous"]

# A row of |dots| whose largest entry exceeds the others by this factor decides its slot alone.
_DOMINANCE = 1.0 + 1e-6
# The six permutations of three axes, in itertools.permutations order (ties go to the first).
_PERMUTATIONS = np.array(
    [[0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]], dtype=np.int64
)


@kernel
def _rank_order(semi: np.ndarray):
    """Rank of each entry in descending order: where axis i of a fit would sit once sorted.

    Fits are made with sorted semi-axes and then permuted to follow the previous fit, so a
    previous fit's slot i most likely matches the new axis of the same rank.
    """
    a, b, c = semi[0], semi[1], semi[2]
    ra = int(b > a) + int(c > a)
    rb = int(a >= b) + int(c > b)
    rc = int(a >= c) + int(b >= c)
    if ra == rb or ra == rc or rb == rc:  # only for NaN
        return 0, 1, 2
    return ra, rb, rc


@kernel
def _dot_cols(a: np.ndarray, i: int, b: np.ndarray, k: int) -> float:
    return a[0, i] * b[0, k] + a[1, i] * b[1, k] + a[2, i] * b[2, k]


@kernel
def _dominant_permutation(dots: np.ndarray):
    """The permutation taking each row's clearly largest |entry|, if those are distinct columns
    (it then beats every other permutation term by term); ok flag."""
    perm = np.zeros(3, dtype=np.int64)
    largest = np.zeros(3)
    for row in range(3):
        a, b, c = abs(dots[row, 0]), abs(dots[row, 1]), abs(dots[row, 2])
        if a > b and a > c:
            j, top, second = 0, a, max(b, c)
        elif b > c:
            j, top, second = 1, b, max(a, c)
        else:
            j, top, second = 2, c, max(a, b)
        if not top > _DOMINANCE * second:
            return perm, False
        perm[row] = j
        largest[row] = top
    # The margins must also stand out of the rounding of the three-term sums being compared.
    if perm[0] == perm[1] or perm[0] == perm[2] or perm[1] == perm[2]:
        return perm, False
    if largest.min() < 1e-6 * largest.max():
        return perm, False
    return perm, True


@kernel
def match_previous(
    axes: np.ndarray, semi: np.ndarray, prev_axes: np.ndarray, prev_semi: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Reorder and sign-flip the columns of the rotation ``axes`` so that axis i follows
    ``prev_axes[:, i]``; returns the new axes and semi-axes.

    The rank order of the previous semi-axes is the likely permutation and is tried first: the
    new axes are orthonormal, so previous axis p_i has ``|p_i . a_k|^2 <= |p_i|^2 - (p_i .
    a_guess)^2`` for the other k, and when that puts every other entry of each row well below the
    guessed one (dot^2 > 0.6 |p_i|^2) the guess is what the full search would pick. Otherwise
    each new axis takes the slot of the previous axis it is most aligned with: the best of the 6
    permutations by total |dot|.
    """
    o0, o1, o2 = _rank_order(prev_semi)
    perm = np.array([o0, o1, o2], dtype=np.int64)
    signed = np.zeros(3)
    guessed = True
    for slot in range(3):
        signed[slot] = _dot_cols(prev_axes, slot, axes, perm[slot])
        norm2 = _dot_cols(prev_axes, slot, prev_axes, slot)
        if not signed[slot] * signed[slot] > 0.6 * norm2:
            guessed = False
    if guessed:
        big = np.abs(signed).max()
        if np.abs(signed).min() < 1e-6 * big:
            guessed = False
    if not guessed:
        dots = np.zeros((3, 3))  # dots[i, k]: previous axis i . new axis k
        for i in range(3):
            for k in range(3):
                dots[i, k] = _dot_cols(prev_axes, i, axes, k)
        perm, dominant = _dominant_permutation(dots)
        if not dominant:
            best = -1.0
            for p in range(6):
                cand = _PERMUTATIONS[p]
                score = abs(dots[0, cand[0]]) + abs(dots[1, cand[1]]) + abs(dots[2, cand[2]])
                if score > best:
                    best, perm = score, cand.copy()
        for slot in range(3):
            signed[slot] = dots[slot, perm[slot]]
    out = np.empty((3, 3))
    out_semi = np.empty(3)
    flips = 0
    for slot in range(3):
        sign = 1.0
        if signed[slot] < 0.0:
            sign = -1.0
            flips += 1
        for r in range(3):
            out[r, slot] = sign * axes[r, perm[slot]]
        out_semi[slot] = semi[perm[slot]]
    # det(out) = sign(permutation) (-1)^flips det(axes), and det(axes) = +1.
    if (flips + int(perm[1] != (perm[0] + 1) % 3)) % 2:
        # Only possible after a jump of more than 90 degrees between two fits: give up the sign of
        # the least aligned axis rather than handedness.
        worst = int(np.argmin(np.abs(signed)))
        for r in range(3):
            out[r, worst] = -out[r, worst]
    return out, out_semi
