"""Matplotlib figures of a mapping run (PNG files, no screen needed)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only: runs on machines without a display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from synergy_kin.mapping import Trajectory  # noqa: E402

__all__ = ["plot_object_centres", "plot_joints"]


def plot_object_centres(traj: Trajectory, path: str | Path, title: str = "") -> Path:
    """Virtual-object centre displacement: the human's scaled by k_sc against the robot's.

    Both are displacements from their start [mm] in the common hand frame the mapping used
    (``traj.meta["hand_frame_h"]`` / ``["hand_frame_r"]``, identity when absent); the human's is
    multiplied by ``k_sc`` at each sample, which is what the robot's object is asked to follow.
    """
    t = traj.t
    k = traj.k_sc[:, None]
    R_h = np.asarray(traj.meta.get("hand_frame_h", np.eye(3)))
    R_r = np.asarray(traj.meta.get("hand_frame_r", np.eye(3)))
    steps = np.diff(traj.center_h, axis=0) * k[1:]
    human = np.cumsum(np.vstack([np.zeros(3), steps]), axis=0) @ R_h.T
    robot = (traj.center_r - traj.center_r[0]) @ R_r.T
    fig, axes = plt.subplots(1, 4, figsize=(15, 3.6), constrained_layout=True)
    for i, label in enumerate("xyz"):
        ax = axes[i]
        ax.plot(t, 1e3 * human[:, i], color="tab:red", label="human x k_sc")
        ax.plot(t, 1e3 * robot[:, i], color="tab:blue", ls="--", label="robot")
        ax.set_xlabel("t [s]")
        ax.set_ylabel(f"centre {label} displacement, common frame [mm]")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="best", fontsize=8)
    ax = axes[3]
    ax.plot(1e3 * human[:, 0], 1e3 * human[:, 1], color="tab:red", label="human x k_sc")
    ax.plot(1e3 * robot[:, 0], 1e3 * robot[:, 1], color="tab:blue", ls="--", label="robot")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    fig.suptitle(title or f"{traj.meta.get('method', '')}: virtual-object centre")
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_joints(traj: Trajectory, path: str | Path, title: str = "") -> Path:
    """Joint trajectories of both hands [rad] against time."""
    fig, axes = plt.subplots(1, 2, figsize=(13, 4), constrained_layout=True, sharex=True)
    for ax, q, names, label in (
        (axes[0], traj.q_h, traj.human_joints, "human"),
        (axes[1], traj.q_r, traj.robot_joints, "robot"),
    ):
        for j in range(q.shape[1]):
            ax.plot(traj.t, q[:, j], lw=1, label=names[j] if j < len(names) else str(j))
        ax.set_title(f"{label} joints")
        ax.set_xlabel("t [s]")
        ax.set_ylabel("q [rad]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6, ncol=2, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    fig.suptitle(title or "joint trajectories")
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
