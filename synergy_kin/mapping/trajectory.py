"""The recorded trajectory of a mapping run, and its ``.npz`` file.

Keys of ``trajectory.npz`` (T samples: the start and one per step; h = human, r = robot), one
table (:data:`FIELDS`) read by the recorder, the file and the views:

========================  ==================  =====================================================
key                       shape               meaning
========================  ==================  =====================================================
``t``                     (T,)                time [s]
``z``                     (T, nz)             synergy coordinates, integrated from ż
``zdot``                  (T, nz)             synergy velocity applied from each sample on
``q_h`` / ``q_r``         (T, nq_h / nq_r)    joint configurations, hands' joint order [rad]
``qdot_r``                (T, nq_r)           robot joint velocity applied from each sample [rad/s]
``p_h`` / ``p_r``         (T, n_h / n_r, 3)   reference points in the hand frames [m]
``center_h`` / ``_r``     (T, 3)              virtual-object centres [m]
``semi_axes_h`` / ``_r``  (T, 3)              semi-axes [m] (sphere: the radius three times)
``axes_h`` / ``_r``       (T, 3, 3)           unit axes as columns (sphere: identity)
``radius_h`` / ``_r``     (T,)                minimum enclosing sphere radii [m]
``k_sc``                  (T,)                scaling factor r_r / r_h (or the fixed value)
========================  ==================  =====================================================

The file also holds the joint and point names and ``meta`` (method, solver, hands, the hand frames
the mapping used) as JSON. The baselines (joint_to_joint, fingertip) record the objects too,
fitted with the ellipsoid, so that every method's object motion can be compared.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["FIELDS", "ARRAY_KEYS", "NAME_KEYS", "field_shape", "Trajectory"]

#: Shape of each recorded array, in the sizes T (samples), nz (synergies), nq_h, nq_r (joints) and
#: n_h, n_r (reference points); integers are literal sizes.
FIELDS: dict[str, tuple[str | int, ...]] = {
    "t": ("T",), "z": ("T", "nz"), "zdot": ("T", "nz"),
    "q_h": ("T", "nq_h"), "q_r": ("T", "nq_r"), "qdot_r": ("T", "nq_r"),
    "p_h": ("T", "n_h", 3), "p_r": ("T", "n_r", 3),
    "center_h": ("T", 3), "center_r": ("T", 3),
    "semi_axes_h": ("T", 3), "semi_axes_r": ("T", 3),
    "axes_h": ("T", 3, 3), "axes_r": ("T", 3, 3),
    "radius_h": ("T",), "radius_r": ("T",),
    "k_sc": ("T",),
}  # fmt: skip
#: The recorded arrays, in file order.
ARRAY_KEYS: tuple[str, ...] = tuple(FIELDS)
#: The name lists stored beside them.
NAME_KEYS: tuple[str, ...] = ("human_joints", "robot_joints", "human_points", "robot_points")


def field_shape(key: str, sizes: Mapping[str, int]) -> tuple[int, ...]:
    """The shape of array ``key`` for the given sizes (``{"T": 51, "nz": 2, ...}``)."""
    return tuple(d if isinstance(d, int) else int(sizes[d]) for d in FIELDS[key])


@dataclass
class Trajectory:
    """Arrays of a mapping run (see the module docstring for keys and shapes) and its metadata.

    Arrays are attributes too: ``traj.q_r`` is ``traj.arrays["q_r"]``.
    """

    arrays: dict[str, np.ndarray]
    human_joints: tuple[str, ...] = ()
    robot_joints: tuple[str, ...] = ()
    human_points: tuple[str, ...] = ()
    robot_points: tuple[str, ...] = ()
    meta: dict[str, Any] = field(default_factory=dict)

    def __getattr__(self, key: str) -> np.ndarray:
        arrays = self.__dict__.get("arrays", {})
        if key in arrays:
            return arrays[key]
        raise AttributeError(key)

    def __len__(self) -> int:
        return int(self.arrays["t"].shape[0])

    def save_npz(self, path: str | Path) -> None:
        """Write the arrays, the name lists and ``meta`` (as JSON) to an ``.npz`` file."""
        arrays: dict[str, np.ndarray] = {**self.arrays}
        arrays.update({k: np.array(getattr(self, k), dtype=str) for k in NAME_KEYS})
        arrays["meta"] = np.array(json.dumps(self.meta))
        with open(path, "wb") as fh:
            np.savez(fh, **arrays)  # type: ignore[arg-type]  # numpy's stub types **kwds as bool

    @classmethod
    def load_npz(cls, path: str | Path) -> Trajectory:
        """Read a trajectory written by :meth:`save_npz` (every array it holds, those of
        :data:`FIELDS` and any other, such as a retargeting run's input frames)."""
        with np.load(path, allow_pickle=False) as data:
            arrays = {k: data[k] for k in data.files if k not in NAME_KEYS and k != "meta"}
            names = {k: tuple(str(v) for v in data[k]) for k in NAME_KEYS if k in data}
            meta = json.loads(str(data["meta"])) if "meta" in data else {}
        return cls(arrays, **names, meta=meta)

    def summary(self) -> dict[str, Any]:
        """A JSON-ready summary of what the trajectory holds: samples, duration [s], the last
        configurations (``q_r_end``, ``q_h_end``: the last sample without NaN), the distance the
        virtual-object centres travel [m] (``center_travel_h`` / ``_r``, over the samples that
        have one: a retargeting run has none on the frames it held) and ``frames_held``. A key
        whose array the trajectory does not hold is left out (a retargeting run's object route
        has no ``q_h``)."""
        arrays = self.arrays
        out: dict[str, Any] = {"samples": len(self), "duration": float(self.t[-1] - self.t[0])}
        for key in ("q_r", "q_h"):
            if key in arrays:
                rows = np.flatnonzero(np.isfinite(arrays[key]).all(axis=1))
                if rows.size:
                    out[f"{key}_end"] = arrays[key][rows[-1]].tolist()
        for side in ("h", "r"):
            if f"center_{side}" in arrays:
                center = arrays[f"center_{side}"]
                center = center[np.isfinite(center).all(axis=1)]
                steps = np.linalg.norm(np.diff(center, axis=0), axis=1)
                out[f"center_travel_{side}"] = float(np.sum(steps))
        if "held" in arrays:
            out["frames_held"] = int(np.sum(arrays["held"]))
        return out
