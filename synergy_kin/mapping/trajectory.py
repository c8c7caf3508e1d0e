"""The recorded trajectory of a mapping run and its files (NPZ, CSV, JSON).

Keys of ``trajectory.npz`` (T samples: the start and one per step; h = human, r = robot):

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

The baselines (joint_to_joint, fingertip) record the objects too, fitted with the ellipsoid, so that
every method's object motion can be compared.
"""

from __future__ import annotations

import csv
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["Trajectory", "ARRAY_KEYS"]

ARRAY_KEYS: tuple[str, ...] = (
    "t", "z", "zdot", "q_h", "q_r", "qdot_r", "p_h", "p_r",
    "center_h", "center_r", "semi_axes_h", "semi_axes_r", "axes_h", "axes_r",
    "radius_h", "radius_r", "k_sc",
)  # fmt: skip


@dataclass
class Trajectory:
    """Arrays of a mapping run (see the module docstring for keys and shapes) and its metadata."""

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
        """Write the arrays and the name lists to an ``.npz`` file."""
        names = {
            "human_joints": np.array(self.human_joints, dtype=str),
            "robot_joints": np.array(self.robot_joints, dtype=str),
            "human_points": np.array(self.human_points, dtype=str),
            "robot_points": np.array(self.robot_points, dtype=str),
        }
        with open(path, "wb") as fh:
            np.savez(fh, **self.arrays, **names)

    @classmethod
    def load_npz(cls, path: str | Path) -> Trajectory:
        """Read a trajectory written by :meth:`save_npz`."""
        with np.load(path) as data:
            arrays = {k: data[k] for k in ARRAY_KEYS if k in data}
            names = {
                k: tuple(str(v) for v in data[k])
                for k in ("human_joints", "robot_joints", "human_points", "robot_points")
                if k in data
            }
        return cls(arrays, **names)

    def save_csv(self, path: str | Path) -> None:
        """Write one row per sample: time, robot joints, both object centres [SI units]."""
        header = (
            ["t"]
            + [f"q_r:{n}" for n in self.robot_joints]
            + [f"center_h_{a}" for a in "xyz"]
            + [f"center_r_{a}" for a in "xyz"]
        )
        rows = np.column_stack([self.t, self.q_r, self.center_h, self.center_r])
        with open(path, "w", newline="") as fh:
            writer = csv.writer(fh)
            writer.writerow(header)
            writer.writerows(rows.tolist())

    def summary(self) -> dict[str, Any]:
        """A JSON-ready summary: duration, samples, end configurations, object travel [m]."""
        travel_h = float(np.sum(np.linalg.norm(np.diff(self.center_h, axis=0), axis=1)))
        travel_r = float(np.sum(np.linalg.norm(np.diff(self.center_r, axis=0), axis=1)))
        return {
            "samples": len(self),
            "duration": float(self.t[-1] - self.t[0]),
            "q_r_end": self.q_r[-1].tolist(),
            "q_h_end": self.q_h[-1].tolist(),
            "center_travel_h": travel_h,
            "center_travel_r": travel_r,
        }

    def to_json(self) -> str:
        """The summary and metadata as JSON text."""
        return json.dumps({**self.meta, **self.summary()}, indent=2)
