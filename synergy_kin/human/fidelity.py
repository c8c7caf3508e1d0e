"""How faithfully a robot hand followed a human hand: frame-free measures, human against robot.

- aperture: the thumb-index tip distance, its Pearson r between the hands;
- spread: the tips' mean distance from their centroid, its Pearson r;
- jerk: the RMS of the robot joints' third difference [rad per frame³];
- pinch: in the frames where the human's thumb and index tips are within 30 mm (a pinch, as
  MediaPipe's tip landmarks come no closer than about 15 mm), how often the robot's thumb and
  index fingertips are within 5 mm of touching (the distance between their collision geometry)
  and their median gap (:func:`pinch_closure`);
- penetration: the deepest one link of a finger goes into another's (:func:`penetration`);
- limits: how often each joint is at a position or velocity limit (:func:`limit_binding`).

No frame, scale or joint correspondence between the hands is needed: each measure is computed on
each hand's own points. Lost frames (NaN) are left out.
"""

from __future__ import annotations

import numpy as np

from synergy_kin.errors import ConfigurationError
from synergy_kin.hands.frame import is_thumb_name
from synergy_kin.hands.hand import Hand
from synergy_kin.hands.state import HandState
from synergy_kin.human.landmarks import INDEX_TIP, THUMB_TIP, TIPS

__all__ = [
    "aperture",
    "spread",
    "jerk",
    "pearson",
    "thumb_and_index",
    "pinch_closure",
    "penetration",
    "limit_binding",
    "fidelity",
]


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
    """The robot's thumb and index reference points: the points on the fingers named so
    (:func:`synergy_kin.hands.fingers.name_fingers`); else the thumb by name, or the point nearest
    the wrist along the fingers at the start (smallest y of the common frame), and the index the
    other point nearest the thumb's side (smallest x of the common frame)."""
    from synergy_kin.hands.fingers import name_fingers, point_fingers

    if robot.n_points < 2:
        raise ConfigurationError(f"{robot.name} has {robot.n_points} reference point; need two")
    fingers = point_fingers(robot, name_fingers(robot))
    if fingers.count("thumb") == 1 and fingers.count("index") == 1:
        return fingers.index("thumb"), fingers.index("index")
    common = robot.positions(robot.start) @ robot.hand_frame.T
    named = [i for i, name in enumerate(robot.point_names) if is_thumb_name([name])]
    thumb = named[0] if len(named) == 1 else int(np.argmin(common[:, 1]))
    others = [i for i in range(robot.n_points) if i != thumb]
    index = min(others, key=lambda i: common[i, 0])
    return thumb, index


#: The human aperture [m] under which a frame is a pinch, and the robot's fingertip gap [m]
#: within which it counts as closed.
PINCH_APERTURE, PINCH_TOUCH = 0.03, 0.005


def pinch_closure(robot: Hand, q_r: np.ndarray, landmarks: np.ndarray, thumb: int, index: int,
                  aperture: float = PINCH_APERTURE, touch: float = PINCH_TOUCH
                  ) -> dict[str, float]:  # fmt: skip
    """Over the frames where the human's thumb and index tips (``landmarks`` (T, 21, 3)) are
    within ``aperture`` [m]: the share where the robot's ``thumb`` and ``index`` fingertips (the
    collision geometry on their links) are within ``touch`` [m], and their median gap [m]
    (``frames``: how many such frames; NaN measures without any)."""
    human = np.linalg.norm(landmarks[:, THUMB_TIP] - landmarks[:, INDEX_TIP], axis=1)
    frames = np.flatnonzero(np.isfinite(human) & (human < aperture) & np.isfinite(q_r).all(1))
    out = {"frames": float(frames.size), "closed": float("nan"), "median_gap": float("nan")}
    if frames.size == 0:
        return out
    state = HandState(robot, robot.clip(q_r[frames[0]]), collisions=True)
    model = state.collision
    assert model is not None
    points = robot.reference_points
    pairs = model.pairs_between(
        model.point_geometries(points[thumb].frame), model.point_geometries(points[index].frame)
    )
    gaps = []
    for i in frames:
        state.update(robot.clip(q_r[i]))
        near = state.pair_distances(pairs)
        if near:
            gaps.append(min(pd.distance for pd in near))
        else:  # fingertips without geometry: their points
            p = state.points
            gaps.append(float(np.linalg.norm(p[thumb] - p[index])))
    gap = np.array(gaps)
    out["closed"] = float(np.mean(gap <= touch))
    out["median_gap"] = float(np.median(gap))
    return out


def penetration(robot: Hand, q_r: np.ndarray) -> float:
    """The deepest any link of a finger goes into a link of another over a run (T, nq) [m]
    (0: none), from the hand's collision geometry (:mod:`synergy_kin.hands.collision`)."""
    rows = q_r[np.isfinite(q_r).all(axis=1)]
    model = robot.collision_model()
    if rows.size == 0 or not model.pairs:
        return 0.0
    state = HandState(robot, collisions=True, jacobians=False)
    first = np.array([a for a, _ in model.pairs])
    second = np.array([b for _, b in model.pairs])
    reach = model.radius[first] + model.radius[second]
    deepest = 0.0
    for q in rows:
        state.update(robot.clip(q))
        assert state.geometry_data is not None
        centres = np.array([m.translation for m in state.geometry_data.oMg])
        # only pairs whose bounding spheres overlap can overlap
        apart = np.linalg.norm(centres[first] - centres[second], axis=1)
        maybe = np.flatnonzero(apart < reach)
        if maybe.size:
            near = state.pair_distances(maybe.tolist())
            deepest = max(deepest, -min(pd.distance for pd in near))
    return deepest


def limit_binding(robot: Hand, q_r: np.ndarray, t: np.ndarray, velocity: np.ndarray,
                  tol: float = 1e-6) -> dict[str, object]:  # fmt: skip
    """How the joint limits bound a run (T, nq) with times ``t`` [s] and the velocity limits
    used [rad/s]: per joint the share of frames at a position limit (within ``tol`` [rad]) and
    of steps at a velocity limit (``|Δq / Δt|`` within 0.1 % of it), and the share of frames
    with three or more joints at a position limit."""
    finite = np.isfinite(q_r).all(axis=1)
    q = q_r[finite]
    at_position = (q <= robot.lower + tol) | (q >= robot.upper - tol)
    rate = np.abs(np.diff(q_r, axis=0)) / np.diff(t)[:, None]
    ok = np.isfinite(rate).all(axis=1)
    with np.errstate(invalid="ignore"):
        at_velocity = rate[ok] >= 0.999 * np.asarray(velocity)[None, :]
    names = list(robot.joint_names)
    return {
        "position": dict(zip(names, at_position.mean(axis=0).tolist(), strict=True)),
        "velocity": dict(
            zip(
                names,
                (at_velocity.mean(axis=0) if ok.any() else np.zeros(len(names))).tolist(),
                strict=True,
            )  # fmt: skip
        ),
        "frames_with_3_pinned": float(np.mean(at_position.sum(axis=1) >= 3)) if q.size else 0.0,
    }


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
