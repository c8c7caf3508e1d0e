"""How faithfully a robot hand followed a human hand: frame-free measures, human against robot.

- aperture: the thumb-index tip distance, its Pearson r between the hands;
- spread: the tips' mean distance from their centroid, its Pearson r;
- jerk: the RMS of the robot joints' third difference [rad per frame³].

No frame, scale or joint correspondence between the hands is needed: each measure is computed on
each hand's own points. Lost frames (NaN) are left out.
"""

from __future__ import annotations

import numpy as np

from synergy_kin.errors import ConfigurationError
from synergy_kin.hands import Hand
from synergy_kin.hands.frame import is_thumb_name
from synergy_kin.human.landmarks import INDEX_TIP, THUMB_TIP, TIPS

__all__ = ["aperture", "spread", "jerk", "pearson", "thumb_and_index", "fidelity"]


def aperture(points: np.ndarray, thumb: int, index: int) -> np.ndarray:
    """The distance (T,) [m] between points ``thumb`` and ``index`` of (T, n, 3)."""
    return np.linalg.norm(points[:, thumb] - points[:, index], axis=1)


def spread(points: np.ndarray) -> np.ndarray:
    """The points' mean distance (T,) [m] from their centroid, of (T, n, 3)."""
    return np.linalg.norm(points - points.mean(axis=1, keepdims=True), axis=2).mean(axis=1)


def jerk(q: np.ndarray) -> float:
    """The RMS of the third difference of joint trajectories (T, nq) [rad per frame³]."""
    q = np.asarray(q, dtype=float)
    if len(q) < 4:
        return float("nan")
    return float(np.sqrt(np.nanmean(np.diff(q, 3, axis=0) ** 2)))


def pearson(a: np.ndarray, b: np.ndarray) -> float:
    """Pearson r of two series over the samples where both are finite (NaN when one is constant)."""
    ok = np.isfinite(a) & np.isfinite(b)
    if ok.sum() < 3 or _constant(a[ok]) or _constant(b[ok]):
        return float("nan")
    return float(np.corrcoef(a[ok], b[ok])[0, 1])


def _constant(x: np.ndarray) -> bool:
    # a constant series' std is the rounding of its mean, not 0
    return bool(np.std(x) <= 1e-12 * np.max(np.abs(x)))


def thumb_and_index(robot: Hand) -> tuple[int, int]:
    """The robot's thumb and index reference points: the thumb by name when one point is named
    so (``thumb``, ``th_`` ...), else the point nearest the wrist along the fingers at the start
    (smallest y of the common frame); the index is the other point on the thumb's side (smallest
    x of the common frame, from the thumb side toward the little finger)."""
    if robot.n_points < 2:
        raise ConfigurationError(f"{robot.name} has {robot.n_points} reference point; need two")
    common = robot.positions(robot.start) @ robot.hand_frame.T
    named = [i for i, name in enumerate(robot.point_names) if is_thumb_name([name])]
    thumb = named[0] if len(named) == 1 else int(np.argmin(common[:, 1]))
    others = [i for i in range(robot.n_points) if i != thumb]
    index = min(others, key=lambda i: common[i, 0])
    return thumb, index


def fidelity(landmarks: np.ndarray, robot_points: np.ndarray, q_r: np.ndarray,
             thumb: int, index: int) -> dict[str, float]:  # fmt: skip
    """Aperture r, spread r and jerk of a run: human ``landmarks`` (T, 21, 3), the robot's
    reference points (T, n, 3) and joints (T, nq), the robot's ``thumb`` and ``index`` points."""
    human_tips = landmarks[:, list(TIPS)]
    return {
        "aperture_r": pearson(
            aperture(landmarks, THUMB_TIP, INDEX_TIP), aperture(robot_points, thumb, index)
        ),
        "spread_r": pearson(spread(human_tips), spread(robot_points)),
        "jerk": jerk(q_r),
    }
