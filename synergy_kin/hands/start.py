"""The start configuration chosen for a hand that names none."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from synergy_kin.hands.hand import Hand

__all__ = ["START_FRACTIONS", "choose_start"]

#: Fractions of each joint's range tried in turn, the middle first.
START_FRACTIONS: tuple[float, ...] = (0.5, 0.35, 0.65, 0.2, 0.8)
#: The reference points' Jacobian must keep σ_min / σ_max at its generic rank above this.
_WELL_CONDITIONED = 1e-2


def choose_start(hand: Hand) -> tuple[np.ndarray, str]:
    """A start configuration [rad] away from the limits and from singular configurations, and a
    note saying how it was chosen.

    Tries :data:`START_FRACTIONS` of each joint's range and takes the first where the reference
    points' Jacobian keeps its generic rank with σ_min >= 1e-2 σ_max (a straight finger drops
    rank); else the best-conditioned one tried.
    """
    best, best_ratio, best_frac = hand.lower.copy(), -1.0, START_FRACTIONS[0]
    for frac in START_FRACTIONS:
        q = hand.lower + frac * (hand.upper - hand.lower)
        s = np.linalg.svd(hand.kinematics(q)[1], compute_uv=False)
        ratio = float(s[hand.generic_rank - 1] / s[0]) if s[0] > 0 else 0.0
        if ratio > best_ratio:
            best, best_ratio, best_frac = q, ratio, frac
        if ratio >= _WELL_CONDITIONED:
            break
    note = (
        f"start configuration: {best_frac:.0%} of each joint's range (no start given); "
        f"point Jacobian sigma_min/sigma_max = {best_ratio:.2g} at rank {hand.generic_rank}"
    )
    return best, note
