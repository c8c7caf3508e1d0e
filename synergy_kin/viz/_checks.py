"""The checks that a trajectory fits the hands it is to be shown with (run before a meshcat
server is started for nothing)."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from synergy_kin.errors import ConfigurationError
from synergy_kin.hands import Hand
from synergy_kin.human.landmarks import N_LANDMARKS
from synergy_kin.mapping import FIELDS, Trajectory, field_shape

# the arrays the mapping scene draws
_DRAWN = ("q_h", "q_r", "p_h", "p_r", "center_h", "center_r", "semi_axes_h", "semi_axes_r",
          "axes_h", "axes_r")  # fmt: skip
# the arrays the retargeting scene draws: the robot's must be finite, the human's may hold NaN
# frames (tracking loss)
_RETARGET_ROBOT = ("t", "q_r", "p_r", "center_r", "axes_r", "semi_axes_r")
_RETARGET_HUMAN = ("landmarks", "center_h", "axes_h", "semi_axes_h")
# shapes of the arrays a retargeting run records beyond the mapping's table
_EXTRA_FIELDS: dict[str, tuple[str | int, ...]] = {"landmarks": ("T", N_LANDMARKS, 3)}

__all__ = ["check_retarget", "check_trajectory"]


def _shape(key: str, sizes: Mapping[str, int]) -> tuple[int, ...]:
    """The expected shape of array ``key``: the mapping's table first, so that one table rules
    where it has the key."""
    if key in FIELDS:
        return field_shape(key, sizes)
    return tuple(d if isinstance(d, int) else int(sizes[d]) for d in _EXTRA_FIELDS[key])


def _check_array(
    traj: Trajectory, key: str, sizes: Mapping[str, int], hint: str, *, finite: bool = True
) -> np.ndarray:
    """Array ``key`` of ``traj``, checked for its shape (``hint`` ends the message) and for
    finite values (``finite=False`` lets NaN through, never inf)."""
    shape = _shape(key, sizes)
    arr = traj.arrays.get(key)
    if arr is None or np.shape(arr) != shape:
        got = "missing" if arr is None else f"shape {np.shape(arr)}"
        raise ConfigurationError(f"trajectory array {key} is {got}, expected {shape}{hint}")
    values = np.asarray(arr, dtype=float)
    if finite and not np.all(np.isfinite(values)):
        raise ConfigurationError(f"trajectory array {key} contains NaN or inf; it cannot be shown")
    if not finite and np.any(np.isinf(values)):
        raise ConfigurationError(
            f"trajectory array {key} contains inf; only NaN marks a lost frame"
        )
    return values


def check_trajectory(traj: Trajectory, human: Hand, robot: Hand) -> None:
    """Raise ConfigurationError unless every array the mapping scene draws is there, of the
    hands' shapes and finite."""
    sizes = {
        "T": len(traj), "nq_h": human.nq, "nq_r": robot.nq,
        "n_h": human.n_points, "n_r": robot.n_points,
    }  # fmt: skip
    hint = f" for {human.name} -> {robot.name}; pass the hands the trajectory was made with"
    for key in _DRAWN:
        _check_array(traj, key, sizes, hint)


def check_retarget(traj: Trajectory, robot: Hand) -> None:
    """Raise ConfigurationError unless ``traj`` is a retargeting run onto ``robot``: the robot's
    arrays of its shapes and finite, the human's landmarks and object of their shapes with at
    least one finite frame each (NaN frames are lost ones)."""
    hint = (
        f" for a retargeting run onto {robot.name}; give the trajectory of a retargeting run "
        "(t, q_r, p_r, landmarks and both objects) made with this robot"
    )
    t = traj.arrays.get("t")
    n = int(np.shape(t)[0]) if t is not None and np.ndim(t) == 1 else 0
    if n == 0:
        got = "missing" if t is None else f"shape {np.shape(t)}"
        raise ConfigurationError(f"trajectory array t is {got}, expected (T,) with T >= 1{hint}")
    sizes = {"T": n, "nq_r": robot.nq, "n_r": robot.n_points}
    for key in _RETARGET_ROBOT:
        _check_array(traj, key, sizes, hint)
    human = {key: _check_array(traj, key, sizes, hint, finite=False) for key in _RETARGET_HUMAN}
    if not finite_frames(human["landmarks"]).any():
        raise ConfigurationError(
            "trajectory array landmarks has no finite frame (the hand was never tracked); "
            "there is no human hand to show"
        )
    if not finite_frames(human["center_h"], human["axes_h"], human["semi_axes_h"]).any():
        raise ConfigurationError(
            "trajectory arrays center_h, axes_h, semi_axes_h have no finite frame together; "
            "there is no human object to show"
        )


def finite_frames(*arrays: np.ndarray) -> np.ndarray:
    """(T,) bool: the frames at which every one of ``arrays`` (T, ...) is finite."""
    ok = np.ones(len(arrays[0]), dtype=bool)
    for arr in arrays:
        ok &= np.isfinite(arr.reshape(len(arr), -1)).all(axis=1)
    return ok
