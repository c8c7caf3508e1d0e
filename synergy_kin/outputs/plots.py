"""Matplotlib figures of a mapping run (PNG files, no screen needed)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only: runs on machines without a display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from synergy_kin.mapping import Trajectory  # noqa: E402

__all__ = ["plot_object_centres", "plot_joints", "plot_retarget", "centre_jumps", "joint_styles"]

#: A step of an object centre this many times the run's median step, and at least
#: :data:`JUMP_MIN` [m], is a jump of the fit rather than of the motion.
JUMP_FACTOR = 5.0
JUMP_MIN = 5e-4


#: The line styles that tell apart joints whose colours repeat, solid first.
LINE_STYLES: tuple[str, ...] = ("-", "--", ":", "-.")


def joint_styles(n: int) -> list[tuple[tuple[float, float, float, float], str]]:
    """A colour and a line style for each of ``n`` joints' lines, no two the same: the tab10
    colours, solid, then dashed, dotted and dash-dotted (40 joints); tab20's colours so for more
    than 40 (80). A hand has fewer.

    Parameters
    ----------
    n
        How many lines.

    Returns
    -------
    list of (RGBA, str)
        Matplotlib's ``color`` and ``linestyle`` of each line.
    """
    palette = plt.get_cmap("tab10" if n <= 10 * len(LINE_STYLES) else "tab20")
    k = palette.N
    return [(palette(i % k), LINE_STYLES[(i // k) % len(LINE_STYLES)]) for i in range(n)]


def centre_jumps(centers: np.ndarray) -> np.ndarray:
    """The samples (indices into ``centers``, (N, 3) [m]) where a virtual object's centre jumps:
    a step far above the run's median step. The minimum-volume ellipsoid's centre does so where
    its points pass near a plane (three or more fingertips nearly coplanar) and the points that
    support it change: the true fit, which a mapping of rates does not carry to the robot."""
    steps = np.linalg.norm(np.diff(np.asarray(centers, dtype=float), axis=0), axis=1)
    finite = steps[np.isfinite(steps)]
    if finite.size < 3:
        return np.zeros(0, dtype=int)
    limit = max(JUMP_FACTOR * float(np.median(finite)), JUMP_MIN)
    return np.flatnonzero(steps > limit) + 1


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
    jumps = centre_jumps(traj.center_h)
    fig, axes = plt.subplots(1, 4, figsize=(15, 3.6), constrained_layout=True)
    for i, label in enumerate("xyz"):
        ax = axes[i]
        ax.plot(t, 1e3 * human[:, i], color="tab:red", label="human x k_sc")
        ax.plot(t, 1e3 * robot[:, i], color="tab:blue", ls="--", label="robot")
        for j, at in enumerate(jumps):
            label_j = "human ellipsoid's support switches" if j == 0 else None
            ax.axvline(t[at], color="0.5", ls=":", lw=1, label=label_j)
        ax.set_xlabel("t [s]")
        ax.set_ylabel(f"centre {label} displacement, common frame [mm]")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="best", fontsize=8)
    if jumps.size:
        fig.supxlabel(
            "dotted: the human's tips pass near a plane and its minimum-volume ellipsoid changes "
            "the points that support it; its centre jumps (the true fit), a jump that no rate "
            "carries to the robot (README, 'Python')", fontsize=7, color="0.35",
        )  # fmt: skip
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
        for j, (colour, style) in enumerate(joint_styles(q.shape[1])):
            label_j = names[j] if j < len(names) else str(j)
            ax.plot(traj.t, q[:, j], lw=1, color=colour, ls=style, label=label_j)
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


def plot_retarget(
    traj: Trajectory, thumb: int, index: int, path: str | Path, title: str = ""
) -> Path:
    """A retargeting run: the thumb-index aperture and the tips' spread of the human hand and of
    the robot [mm] against time, and the robot's joints [rad]; held frames shaded."""
    from synergy_kin.human.fidelity import aperture, spread
    from synergy_kin.human.landmarks import INDEX_TIP, THUMB_TIP, TIPS

    t, lm, p_r = traj.t, traj.landmarks, traj.p_r
    fig, axes = plt.subplots(1, 3, figsize=(15, 3.8), constrained_layout=True, sharex=True)
    series = (
        ("thumb-index aperture", aperture(lm, THUMB_TIP, INDEX_TIP), aperture(p_r, thumb, index)),
        ("tips' spread", spread(lm[:, list(TIPS)]), spread(p_r)),
    )
    for ax, (label, human, robot) in zip(axes[:2], series, strict=True):
        ax.plot(t, 1e3 * human, color="tab:red", label="human")
        ax.plot(t, 1e3 * robot, color="tab:blue", ls="--", label="robot")
        ax.set_ylabel(f"{label} [mm]")
    for j, (colour, style) in enumerate(joint_styles(traj.q_r.shape[1])):
        axes[2].plot(t, traj.q_r[:, j], lw=1, color=colour, ls=style)
    axes[2].set_ylabel("robot joints [rad]")
    held = traj.arrays.get("held")
    for ax in axes:
        ax.set_xlabel("t [s]")
        ax.grid(alpha=0.3)
        if held is not None:
            for i in np.flatnonzero(held).tolist():
                ax.axvspan(float(t[max(i - 1, 0)]), float(t[i]), color="0.85", lw=0)
    axes[0].legend(loc="best", fontsize=8)
    fig.suptitle(title or "retargeting run")
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
