"""The check that a trajectory fits the two hands it is to be shown with."""

from __future__ import annotations

import numpy as np

from synergy_kin.errors import ConfigurationError
from synergy_kin.hands import Hand
from synergy_kin.mapping import Trajectory, field_shape

# the arrays the scene draws
_DRAWN = ("q_h", "q_r", "p_h", "p_r", "center_h", "center_r", "semi_axes_h", "semi_axes_r",
          "axes_h", "axes_r")  # fmt: skip

__all__ = ["_check_trajectory"]


def _check_trajectory(traj: Trajectory, human: Hand, robot: Hand) -> None:
    """Raise ConfigurationError unless every array the scene draws is there, of the hands'
    shapes and finite (checked before a meshcat server is started for nothing)."""
    sizes = {
        "T": len(traj), "nq_h": human.nq, "nq_r": robot.nq,
        "n_h": human.n_points, "n_r": robot.n_points,
    }  # fmt: skip
    for key in _DRAWN:
        shape = field_shape(key, sizes)
        arr = traj.arrays.get(key)
        if arr is None or np.shape(arr) != shape:
            got = "missing" if arr is None else f"shape {np.shape(arr)}"
            raise ConfigurationError(
                f"trajectory array {key} is {got}, expected {shape} for {human.name} -> "
                f"{robot.name}; pass the hands the trajectory was made with"
            )
        if not np.all(np.isfinite(arr)):
            raise ConfigurationError(
                f"trajectory array {key} contains NaN or inf; it cannot be shown"
            )
