"""The synergies route (the paper's pipeline): the human hand as the posture its first K
synergies can make, ``q̄ + S_K z``, whose landmarks give the human object.

Keypoints are fitted twice a frame: the paradigmatic hand's posture ``q_h`` (the free fit,
:mod:`synergy_kin.human.hand_fit`, for the reconstruction error) and, within the synergies, the
posture whose landmarks are nearest the keypoints (``z`` fitted inside the joint limits,
:mod:`synergy_kin.human.synergy_fit`). Joint angles skip the fits and are projected,
``z = S_K^+ (q_h - q̄)``. The rebuilt hand's landmarks are tracked as in the object route, at the
model's size; the paper's rate map (eq. 19) may add the change of ``z`` since the last frame as a
feed-forward term.
"""

from __future__ import annotations

import numpy as np

from synergy_kin._math import clip
from synergy_kin.errors import MappingError
from synergy_kin.hands.loading import load_hand
from synergy_kin.human.landmarks import INDEX_TIP, N_LANDMARKS, THUMB_TIP
from synergy_kin.human.routes.route import Route, RouteContext, register_route
from synergy_kin.human.synergy_fit import SynergyFit
from synergy_kin.mapping.mapper import Mapper

__all__ = ["SynergyRoute"]


@register_route
class SynergyRoute(Route):
    """Keypoints fitted, or joint angles projected, within the first K synergies (see the module
    docstring).

    Attributes
    ----------
    S_k
        The synergies kept (nq_h, K).
    q_h, z, reconstruction_error, q_k
        The last frame's posture [rad], synergy coordinates, RMS joint error of the rebuilt
        posture [rad], and the rebuilt posture [rad] (None or NaN before one).
    """

    name = "synergies"
    inputs = ("keypoints", "angles")

    def __init__(self, context: RouteContext, kind: str) -> None:
        super().__init__(context, kind)
        hand, k = self.human.hand, context.synergies_k
        S = context.S
        if isinstance(k, bool) or not (isinstance(k, int | np.integer) and 1 <= k <= S.shape[1]):
            raise MappingError(f"synergies_k must be an integer 1..{S.shape[1]}, got {k!r}")
        self.S_k = S[:, : int(k)]
        self.mean = context.mean
        self._S_pinv = np.linalg.pinv(self.S_k)
        self._lower, self._upper = hand.lower, hand.upper
        self.fit = SynergyFit(self.human.fit, self.S_k, self.mean)
        self._mapper: Mapper | None = None
        if context.feed_forward:
            # the paper's rate map S_r (eq. 19) between the same hands' tips
            self._mapper = Mapper(load_hand("paradigmatic"), context.robot, context.method,
                                  context.solver, self.S_k, human_q0=self.mean,
                                  robot_q0=context.robot_start)  # fmt: skip
        self.reset()

    def reset(self) -> None:
        self.human.fit.reset()
        self.fit.reset()
        if self._mapper is not None:
            self._mapper.reset()
        self.q_h: np.ndarray | None = None
        self.z: np.ndarray | None = None
        self.q_k: np.ndarray | None = None
        self.reconstruction_error = np.nan
        self._z_last: np.ndarray | None = None

    def rebuilt(self, q_h: np.ndarray) -> np.ndarray:
        """The posture rebuilt from its first K synergies, ``q̄ + S_K S_K^+ (q_h - q̄)``, inside
        the paradigmatic hand's limits."""
        return clip(self.mean + self.S_k @ (self._S_pinv @ (q_h - self.mean)), self._lower,
                    self._upper)  # fmt: skip

    def points(self, frame: np.ndarray) -> np.ndarray | None:
        if not np.isfinite(frame).all():
            return None
        if self.kind == "keypoints":  # fitted; the synergy posture nearest the hand seen
            keypoints = self.human.keypoints(frame)
            self.q_h, _ = self.human.fit.fit(keypoints)
            q_k, self.z = self.fit.fit_frame(keypoints)
        else:  # angles: given; the synergy posture nearest them
            self.q_h = frame
            self.z = self._S_pinv @ (self.q_h - self.mean)
            q_k = self.rebuilt(self.q_h)
        self.reconstruction_error = float(np.sqrt(np.mean((q_k - self.q_h) ** 2)))
        self.q_k = q_k
        return self.human.model_points(q_k, 1.0)

    def person_scale(self, frame: np.ndarray) -> float:
        return 1.0  # the model's own points, at its size

    def posture_points(self, q: np.ndarray, frame: np.ndarray) -> np.ndarray:
        return self.human.model_points(self.rebuilt(q), 1.0)

    def keypoint_frame_points(self, keypoints: np.ndarray) -> np.ndarray:
        q, _ = self.fit.fit_posture(self.human.keypoints(keypoints))  # as every frame's posture
        return self.human.model_points(q, 1.0)

    def angle_frame_points(self, angles: np.ndarray) -> np.ndarray:
        return self.human.model_points(self.rebuilt(angles), 1.0)

    def aperture(self, frame: np.ndarray, points: np.ndarray) -> float:
        tracked = self.human.tracked.tolist()
        if THUMB_TIP in tracked and INDEX_TIP in tracked:
            a, b = points[tracked.index(THUMB_TIP)], points[tracked.index(INDEX_TIP)]
            return float(np.linalg.norm(a - b))
        return float("nan")

    def feed_forward(self, q_r: np.ndarray, dt: float) -> np.ndarray:
        """The paper's rate map for the change of z since the last frame."""
        mapper, z = self._mapper, self.z
        if mapper is None or z is None:
            return q_r
        if self._z_last is not None:
            mapper.set_configuration(self.q_k, q_r)
            robot = self.context.robot
            q_r = robot.clip(q_r + dt * mapper.robot_velocity((z - self._z_last) / dt, dt))
        self._z_last = z.copy()
        return q_r

    @property
    def scale(self) -> float:
        return float(self.human.fit.scale or 1.0)

    def fields(self, n: int) -> dict[str, np.ndarray]:
        nq, k = self.S_k.shape
        return {
            "q_h": np.full((n, nq), np.nan),
            "z": np.full((n, k), np.nan),
            "reconstruction_error": np.full(n, np.nan),
            "q_k": np.full((n, nq), np.nan),
        }

    def store(self, fields: dict[str, np.ndarray], i: int) -> None:
        assert self.q_h is not None and self.z is not None and self.q_k is not None
        fields["q_h"][i], fields["z"][i] = self.q_h, self.z
        fields["reconstruction_error"][i], fields["q_k"][i] = self.reconstruction_error, self.q_k

    def records(self, fields: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        return {k: v for k, v in fields.items() if k != "q_k"}  # q_k: the view's posture

    def landmarks(self, frames: np.ndarray, fields: dict[str, np.ndarray]) -> np.ndarray:
        q_k, fit = fields["q_k"], self.human.fit
        out = np.full((len(q_k), N_LANDMARKS, 3), np.nan)
        for i in np.flatnonzero(np.isfinite(q_k).all(axis=1)):
            out[i] = self.scale * (fit.landmarks_at(q_k[i]) @ fit.frame.T)
        return out
