"""What a view of a retargeting run shows, computed after the run (untimed): the human hand and
object in the keypoint frame, the robot's points and object in its base frame."""

from __future__ import annotations

import numpy as np

from synergy_kin.hands.state import HandState
from synergy_kin.human.routes.route import Route
from synergy_kin.objects import fit_virtual_object

__all__ = ["run_views"]


def run_views(
    route: Route, method: str, frames: np.ndarray, human: np.ndarray,
    fields: dict[str, np.ndarray], q_r: np.ndarray,
) -> dict[str, np.ndarray]:  # fmt: skip
    """The arrays ``landmarks`` (T, 21, 3), ``p_r`` (T, n_r, 3) and both objects' ``center_*``,
    ``axes_*``, ``semi_axes_*`` (``h``: the human's of the tracked points ``human`` (T, n, 3),
    common frame, shown in the keypoint frame at the route's scale; ``r``: the robot's)."""
    n = len(q_r)
    to_kp = route.human.to_common  # common = kp @ G, so kp = common @ G^T
    out: dict[str, np.ndarray] = {"landmarks": route.landmarks(frames, fields)}
    state = HandState(route.context.robot)
    p_r = np.empty((n, state.points.shape[0], 3))
    for k, q in enumerate(q_r):
        state.update(np.asarray(q, dtype=float))
        p_r[k] = state.points
    out["p_r"] = p_r
    for side, pts, rot, factor in (("h", human, to_kp, route.scale), ("r", p_r, np.eye(3), 1.0)):
        center = np.full((n, 3), np.nan)
        axes = np.full((n, 3, 3), np.nan)
        semi = np.full((n, 3), np.nan)
        for i in np.flatnonzero(np.isfinite(pts).all(axis=(1, 2))):
            obj = fit_virtual_object(method, pts[i], None, check=False)
            center[i], axes[i] = factor * (rot @ obj.center), rot @ obj.axes
            semi[i] = factor * obj.semi_axes
        out[f"center_{side}"], out[f"axes_{side}"], out[f"semi_axes_{side}"] = center, axes, semi
    return out
