"""The fingertip baseline: each robot reference point moves as ``k_sc`` times its human point.

Cartesian point-to-point: ``ṗ_r,i = k_sc R ṗ_h,pair(i)``, solved for joints by the Mapper's solver.
Each robot point's human point is the robot config's ``[point_pairs]`` entry; else a point on the
human finger of the same name (thumb with thumb, index with index ...:
:func:`synergy_kin.hands.fingers.name_fingers` on both hands); else the human point of the same
name; else the one at the same position in the list. The pairs and how each was found are the
method's :meth:`~Fingertip.choices` (recorded in ``mapping.json``) and :meth:`~Fingertip.notes`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from synergy_kin.errors import MappingError
from synergy_kin.mapping.method import MappingMethod, register_method

if TYPE_CHECKING:
    from synergy_kin.hands import Hand
    from synergy_kin.mapping.state import MappingState

__all__ = ["Fingertip"]


@register_method
class Fingertip(MappingMethod):
    """Each robot point follows its paired human point, scaled by ``k_sc``.

    Parameters
    ----------
    point_pairs
        The human point index for each robot point; default: the robot config's
        ``[point_pairs]`` (by name), else a human point on the same finger, else the human point
        of the same name, else human point i (see the module docstring).
    """

    name = "fingertip"
    options = ("point_pairs",)

    def __init__(
        self,
        human: Hand,
        robot: Hand,
        rotation: np.ndarray,
        point_pairs: Sequence[int] | None = None,
    ) -> None:
        super().__init__(human, robot, rotation)
        self.point_pairs = self._pairs(point_pairs)
        self._rows = (3 * self.point_pairs[:, None] + np.arange(3)).reshape(-1)

    def _pairs(self, pairs: Sequence[int] | None) -> np.ndarray:
        n_h, n_r = self.human.n_points, self.robot.n_points
        if pairs is None:
            pairs, self.pairs_from = self._default_pairs()
        else:
            self.pairs_from = ("given",) * len(pairs)
        out = np.asarray(pairs, dtype=int)
        if out.shape != (n_r,) or out.min() < 0 or out.max() >= n_h:
            raise MappingError(
                f"fingertip mapping needs one human point (0..{n_h - 1}) for each of "
                f"the robot's {n_r} points; give point_pairs of length {n_r}"
            )
        return out

    def _default_pairs(self) -> tuple[list[int], tuple[str, ...]]:
        """The config's pairs, else by finger, by name, by position (the module docstring)."""
        from synergy_kin.hands.pairing import point_pairs

        return point_pairs(self.human, self.robot)

    def choices(self) -> dict[str, Any]:
        """``point_pairs`` (robot point -> human point) and ``point_pairs_from`` (robot point ->
        how: ``[point_pairs]``, ``same finger: index`` ..., ``by name``, ``by position``,
        ``given``)."""
        r_names, h_names = self.robot.point_names, self.human.point_names
        return {
            "point_pairs": {r: h_names[h] for r, h in zip(r_names, self.point_pairs, strict=True)},
            "point_pairs_from": dict(zip(r_names, self.pairs_from, strict=True)),
        }

    def notes(self) -> list[str]:
        pairs = self.choices()
        listed = ", ".join(
            f"{r} <- {h} ({pairs['point_pairs_from'][r]})" for r, h in pairs["point_pairs"].items()
        )
        return [f"fingertip pairs (robot <- human): {listed}"]

    def velocity_map(self, state: MappingState) -> np.ndarray:
        """``k_sc R J_h`` on the paired points (3 n_r, nq_h)."""
        blocks = np.kron(np.eye(len(self.point_pairs)), self.rotation)
        return state.k_sc * blocks @ state.J_h[self._rows]

    def robot_target(self, state: MappingState, qdot_h: np.ndarray) -> np.ndarray:
        pdot_h = state.J_h @ qdot_h
        return state.k_sc * (pdot_h.reshape(-1, 3)[self.point_pairs] @ self.rotation.T).reshape(-1)
