"""The start configuration chosen for a hand that names none, and the generic rank of its points'
Jacobian."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from synergy_kin.hands.model import HandModel
from synergy_kin.hands.points import PointSet

__all__ = ["START_FRACTIONS", "choose_start", "generic_rank", "point_jacobian"]

#: Fractions of each joint's range tried in turn, the middle first.
START_FRACTIONS: tuple[float, ...] = (0.5, 0.35, 0.65, 0.2, 0.8)
#: The reference points' Jacobian must keep σ_min / σ_max at its generic rank above this.
WELL_CONDITIONED = 1e-2


def point_jacobian(model: HandModel, points: PointSet, q: np.ndarray) -> np.ndarray:
    """The Jacobian (3n, nq) of ``points`` at ``q`` [rad, a checked float array]."""
    data = model.model.createData()
    pin.computeJointJacobians(model.model, data, model.to_pinocchio_unchecked(q))
    return model.point_kinematics(data, points)[1]


def generic_rank(model: HandModel, points: PointSet) -> int:
    """Rank of the points' Jacobian at a generic configuration: the largest rank seen at a few
    seeded random configurations within the limits. A hand whose fingers are planar (the modular
    hand) has fewer than 3n point directions by design, and only a drop *below* this rank is a
    singular configuration."""
    rng = np.random.default_rng(0)
    ranks = [
        np.linalg.matrix_rank(point_jacobian(model, points, rng.uniform(model.lower, model.upper)))
        for _ in range(5)
    ]
    return int(max(ranks))


def choose_start(model: HandModel, points: PointSet) -> tuple[np.ndarray, str]:
    """A start configuration [rad] away from the limits and from singular configurations, and a
    note saying how it was chosen.

    Tries :data:`START_FRACTIONS` of each joint's range and takes the first where the points'
    Jacobian keeps its generic rank with σ_min >= 1e-2 σ_max (a straight finger drops rank);
    else the best-conditioned one tried.
    """
    rank = generic_rank(model, points)
    best, best_ratio, best_frac = model.lower.copy(), -1.0, START_FRACTIONS[0]
    for frac in START_FRACTIONS:
        q = model.lower + frac * (model.upper - model.lower)
        s = np.linalg.svd(point_jacobian(model, points, q), compute_uv=False)
        ratio = float(s[rank - 1] / s[0]) if s[0] > 0 else 0.0
        if ratio > best_ratio:
            best, best_ratio, best_frac = q, ratio, frac
        if ratio >= WELL_CONDITIONED:
            break
    note = (
        f"start configuration: {best_frac:.0%} of each joint's range (no start given); "
        f"point Jacobian sigma_min/sigma_max = {best_ratio:.2g} at rank {rank}"
    )
    return best, note
