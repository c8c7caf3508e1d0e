"""The check that a trajectory fits the two hands it is to be shown with."""

from __future__ import annotations

import numpy as np

from synergy_kin.errors import ConfigurationError
from synergy_kin.hands import Hand
from synergy_kin.mapping import Trajectory

__all__ = ["_check_trajectory"]


def _check_trajectory(traj: Trajectory, human: Hand, robot: Hand) -> None:
    """Raise ConfigurationError unless every array the scene draws is there, of the hands'
    shapes and finite (checked before a meshcat server is started for nothing)."""
    n = len(traj)
    expect = {
        "q_h": (n, human.nq),
        "q_r": (n, robot.nq),
        "p_h": (n, human.n_points, 3),
        "p_r": (n, robot.n_points, 3),
        "center_h": (n, 3),
        "center_r": (n, 3),
        "semi_axes_h": (n, 3),
        "semi_axes_r": (n, 3),
        "axes_h": (n, 3, 3),
        "axes_r": (n, 3, 3),
    }
    for key, shape in expect.items():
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
