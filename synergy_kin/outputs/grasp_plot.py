"""The figure of a closed grasp (``DIR/grasp.png`` of ``synergy-kin grasp``; no screen needed).

One 3-D view in the hand's base frame [mm]: the hand's links as a stick figure at the closed
``q`` (joint origins joined parent to child, and on to the reference points), its reference
points, the object as a wireframe (a mesh: its convex hull's vertices), the contact points and
their inward normals as short arrows; the title says ε, the number of contacts and whether a
grasp was formed.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import matplotlib

matplotlib.use("Agg")  # files only: runs on machines without a display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pinocchio as pin  # noqa: E402

if TYPE_CHECKING:
    from mpl_toolkits.mplot3d import Axes3D

    from synergy_kin.grasp.closing import Closure
    from synergy_kin.grasp.objects import GraspObject
    from synergy_kin.hands.hand import Hand

__all__ = ["grasp_title", "object_outline", "plot_grasp", "stick_figure"]

_MM = 1e3  # the figure's unit: a hand is tens of millimetres, metres would read 0.0x everywhere


def stick_figure(hand: Hand, q: np.ndarray) -> list[np.ndarray]:
    """The hand's links at ``q`` as segments, each (2, 3) [m, hand base frame]: every joint's
    origin joined to its parent joint's, and every reference point to its link's joint."""
    model, data = hand.model, hand.model.createData()
    pin.forwardKinematics(model, data, hand.to_pinocchio(q))
    R, o = hand.base_pose

    def base(p: np.ndarray) -> np.ndarray:  # world (the model's) -> hand base frame
        return R.T @ (np.asarray(p, dtype=float) - o)

    origins = [base(data.oMi[j].translation) for j in range(model.njoints)]
    segments = [np.array([origins[model.parents[j]], origins[j]]) for j in range(1, model.njoints)]
    points = hand.positions(q)
    for ref, p in zip(hand.reference_points, points, strict=True):
        joint = model.frames[model.getFrameId(ref.frame)].parentJoint
        segments.append(np.array([origins[joint], p]))
    # a joint at its parent's origin (a universal joint as two revolutes) is no segment
    return [s for s in segments if np.linalg.norm(s[1] - s[0]) > 1e-9]


def _sphere_lines(radius: float, n: int = 24) -> list[np.ndarray]:
    """Meridians and parallels of a sphere about the origin, each (n, 3) [m]."""
    t = np.linspace(0.0, 2.0 * np.pi, n)
    lines = []
    for lat in np.linspace(-60.0, 60.0, 5) * np.pi / 180.0:
        ring = np.stack([np.cos(t), np.sin(t), np.zeros_like(t)], 1) * np.cos(lat)
        lines.append(radius * (ring + [0.0, 0.0, np.sin(lat)]))
    for lon in np.linspace(0.0, np.pi, 4, endpoint=False):
        lines.append(radius * np.stack([np.cos(t) * np.cos(lon), np.cos(t) * np.sin(lon),
                                        np.sin(t)], 1))  # fmt: skip
    return lines


def _box_lines(size: tuple[float, ...]) -> list[np.ndarray]:
    """The 12 edges of a box centred on the origin, each (2, 3) [m]."""
    half = 0.5 * np.asarray(size, dtype=float)
    corners = np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)]) * half
    # two corners share an edge when they differ in one coordinate only
    return [
        corners[[a, b]]
        for a in range(8)
        for b in range(a + 1, 8)
        if np.count_nonzero(corners[a] != corners[b]) == 1
    ]


def _cylinder_lines(radius: float, length: float, n: int = 24) -> list[np.ndarray]:
    """Both rims, a middle ring and 8 generatrices of a cylinder along z, each (k, 3) [m]."""
    t = np.linspace(0.0, 2.0 * np.pi, n)
    ring = np.stack([radius * np.cos(t), radius * np.sin(t), np.zeros_like(t)], 1)
    lines = [ring + [0.0, 0.0, z] for z in (-0.5 * length, 0.0, 0.5 * length)]
    for a in np.linspace(0.0, 2.0 * np.pi, 8, endpoint=False):
        x, y = radius * np.cos(a), radius * np.sin(a)
        lines.append(np.array([[x, y, -0.5 * length], [x, y, 0.5 * length]]))
    return lines


def object_outline(obj: GraspObject) -> tuple[list[np.ndarray], np.ndarray]:
    """What draws ``obj`` [m, hand base frame]: wireframe lines (each (k, 3)) of a primitive, and
    points (m, 3): a mesh's convex-hull vertices (none for a primitive)."""
    from synergy_kin.grasp.objects import convex_points

    R, c = obj.rotation, obj.center
    if obj.kind == "mesh":
        return [], convex_points(obj.coal_geometry()) @ R.T + c
    if obj.kind == "sphere":
        lines = _sphere_lines(obj.size[0])
    elif obj.kind == "box":
        lines = _box_lines(obj.size)
    else:
        lines = _cylinder_lines(obj.size[0], obj.size[1])
    return [line @ R.T + c for line in lines], np.zeros((0, 3))


def grasp_title(hand: Hand, closure: Closure, epsilon: float) -> str:
    """The figure's title: the hand, the object, ε, the contacts and the verdict."""
    n = closure.contacts.n
    verdict = "a grasp" if closure.formed else "no grasp formed"
    closure_word = "force closure" if epsilon > 0 else "no force closure"
    return (
        f"{hand.name} on a {closure.object.kind}: epsilon = {epsilon:.3g} ({closure_word}), "
        f"{n} contact{'s' if n != 1 else ''}, {verdict}"
    )


def _equal_axes(ax: Axes3D, points: np.ndarray) -> None:
    """One scale on the three axes (a sphere looks round), bounding ``points``."""
    lo, hi = points.min(axis=0), points.max(axis=0)
    mid, half = 0.5 * (lo + hi), 0.5 * float(np.max(hi - lo)) * 1.05 + 1e-9
    ax.set_xlim(mid[0] - half, mid[0] + half)
    ax.set_ylim(mid[1] - half, mid[1] + half)
    ax.set_zlim(mid[2] - half, mid[2] + half)
    ax.set_box_aspect((1.0, 1.0, 1.0))


def plot_grasp(
    hand: Hand,
    closure: Closure,
    path: str | Path,
    *,
    epsilon: float = 0.0,
    title: str = "",
) -> Path:
    """Draw a closed grasp into a PNG file.

    Parameters
    ----------
    hand
        The hand that closed.
    closure
        Its closure (:func:`synergy_kin.close_hand`): the closed ``q``, the contacts, the object.
    path
        The PNG file to write.
    epsilon
        The grasp's Ferrari–Canny ε (0 without force closure), for the title.
    title
        The title; default :func:`grasp_title`.

    Returns
    -------
    Path
        ``path``.
    """
    segments = [_MM * s for s in stick_figure(hand, closure.q)]
    points = _MM * hand.positions(closure.q)
    lines, hull = object_outline(closure.object)
    c = closure.contacts
    arrow = 0.5 * closure.object.radius  # long enough to read, short of the object's far side
    fig = plt.figure(figsize=(7.5, 6.5), constrained_layout=True)
    ax: Axes3D = fig.add_subplot(projection="3d")
    for i, s in enumerate(segments):
        ax.plot(*s.T, color="tab:blue", lw=2, label="hand links" if i == 0 else None)
    ax.scatter(*points.T, color="navy", s=18, label="reference points", depthshade=False)
    for i, line in enumerate(lines):
        ax.plot(*(_MM * line).T, color="0.55", lw=0.7, label="object" if i == 0 else None)
    if hull.size:
        ax.scatter(*(_MM * hull).T, color="0.55", s=4, label="object (convex hull)")
    if c.n:
        ax.scatter(*(_MM * c.points).T, color="tab:red", s=30, label="contacts", depthshade=False)
        ax.quiver(*(_MM * c.points).T, *(_MM * arrow * c.normals).T, color="tab:red", lw=1.2,
                  arrow_length_ratio=0.25, label="inward normals")  # fmt: skip
    bound = [np.vstack(segments) if segments else np.zeros((0, 3)), points, hull * _MM]
    bound += [_MM * line for line in lines]
    _equal_axes(ax, np.vstack(bound))
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_zlabel("z [mm]")
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title(title or grasp_title(hand, closure, epsilon), fontsize=10)
    path = Path(path)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
