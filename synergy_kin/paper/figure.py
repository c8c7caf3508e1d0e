"""Fig. 4 drawn: :func:`plot_rigid_body`, the object-centre paths of each run in 3-D."""

from __future__ import annotations

from pathlib import Path

from synergy_kin.paper.common import ROBOT_TITLES
from synergy_kin.paper.rigid_body import RigidBodyResults

__all__ = ["plot_rigid_body"]

# the paradigmatic hand in red, each mapping in its own colour, the same in every panel
_FIG4_COLOURS = {
    "P": "tab:red",
    "VE": "tab:blue",
    "VS": "tab:orange",
    "JtJ": "tab:green",
    "F": "tab:purple",
}


def plot_rigid_body(results: RigidBodyResults, path: str | Path) -> Path:
    """Fig. 4: the object-centre paths of each run in 3-D [mm], one panel per robot hand.

    Drawn with matplotlib's Agg canvas (no display, no change of the global backend).

    Parameters
    ----------
    results : RigidBodyResults
    path : str or Path
        The image file (PNG by its suffix) to write.

    Returns
    -------
    Path
        ``path``.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    n = len(results.runs)
    fig = Figure(figsize=(6.0 * n, 5.4), constrained_layout=True)
    FigureCanvasAgg(fig)
    for i, run in enumerate(results.runs):
        ax = fig.add_subplot(1, n, i + 1, projection="3d")
        for label, xyz in run.paths.items():
            mm = 1e3 * xyz
            style = "-" if label in ("P", "VE") else "--"
            width = 2.4 if label == "P" else 1.6
            text = "P (paradigmatic)" if label == "P" else label
            ax.plot(*mm.T, style, color=_FIG4_COLOURS.get(label), lw=width, label=text)
        ax.scatter([0.0], [0.0], [0.0], color="k", s=12)
        ax.set_xlabel("x [mm]")
        ax.set_ylabel("y [mm]")
        ax.set_zlabel("z [mm]")
        ax.set_title(
            f"{ROBOT_TITLES.get(run.robot, run.robot)}: {len(run.human_contacts)} contacts, "
            f"synergies 1-{len(run.synergy_indices)}",
            fontsize=10,
        )
        ax.legend(loc="upper left", fontsize=8)
    fig.suptitle(
        "Virtual-ellipsoid centre under a rigid-body synergy motion (common hand frame, "
        f"k_sc = {results.k_sc:g}, {results.solver})",
        fontsize=11,
    )
    path = Path(path)
    fig.savefig(path, dpi=110)
    return path
