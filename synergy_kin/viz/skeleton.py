"""The human hand as a skeleton of its 21 landmarks: spheres at the landmarks, thin cylinders for
the bones (:data:`synergy_kin.human.landmarks.BONES`), under a node in the keypoint frame.

Shared by the retargeting view of a recording (:mod:`.retarget_scene`) and the live camera view
(:mod:`.live_retarget`), so that both draw the same skeleton under the same node names::

    <root>/landmarks/<name>   a landmark (LANDMARKS names: wrist, thumb_cmc, ...)
    <root>/bones/<a>-<b>      the bone between landmarks a and b
"""

from __future__ import annotations

import functools
from typing import Any

import meshcat
import meshcat.geometry as mg
import numpy as np

from synergy_kin.human.landmarks import BONES, LANDMARKS
from synergy_kin.viz._transforms import quaternion_rotations, transform_matrix, translation_matrix
from synergy_kin.viz.style import HUMAN_COLOR, POINT_COLOR, rgb_int

__all__ = ["BONE_RADIUS", "LOST_GREY", "Skeleton", "bone_frames", "keypoint_to_common"]

BONE_RADIUS = 0.5  # of the landmark radius: the joints stand out of the bones
#: The colour of a lost hand's skeleton (the live view greys it at the last tracked frame).
LOST_GREY = (0.62, 0.62, 0.62)
_A = np.array([a for a, _ in BONES])
_B = np.array([b for _, b in BONES])


@functools.cache
def keypoint_to_common() -> np.ndarray:
    """Rotation from the keypoint frame to the common hand frame
    (:attr:`synergy_kin.human.hand_fit.HandFit.keypoint_to_common`)."""
    # imported here: HandFit loads the paradigmatic hand, which only a drawing needs
    from synergy_kin.human.hand_fit import HandFit

    R = HandFit().keypoint_to_common.copy()
    R.setflags(write=False)  # cached: shared by every call
    return R


def bone_frames(landmarks: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Where the bones' unit cylinders go: quaternions (..., 20, 4) in three.js order, midpoints
    (..., 20, 3) [m] and lengths (..., 20) [m] of the bones of ``landmarks`` (..., 21, 3).

    meshcat's cylinder lies along y: the quaternion is the shortest turn from +y onto the bone
    (a half-turn about x for a bone along -y, none for a zero-length bone). A length is at least
    1 um: a zero scale makes the node's matrix singular in three.js.
    """
    a, b = landmarks[..., _A, :], landmarks[..., _B, :]
    d = b - a
    length = np.linalg.norm(d, axis=-1)
    u = d / np.maximum(length, 1e-12)[..., None]
    # q = (y x u, 1 + y.u), normalised: the half-angle form of the turn from y to u
    q = np.stack([u[..., 2], np.zeros_like(length), -u[..., 0], 1.0 + u[..., 1]], axis=-1)
    norm = np.linalg.norm(q, axis=-1)
    antiparallel = norm < 1e-9
    q = q / np.where(antiparallel, 1.0, norm)[..., None]
    q[antiparallel] = (1.0, 0.0, 0.0, 0.0)
    q[length <= 1e-9] = (0.0, 0.0, 0.0, 1.0)
    return q, 0.5 * (a + b), np.maximum(length, 1e-6)


class Skeleton:
    """The nodes of a skeleton under ``root`` (a meshcat path relative to the viewer's root).

    Parameters
    ----------
    root
        The node whose frame is the keypoint frame.
    """

    def __init__(self, root: str) -> None:
        self.root = root
        self.landmark_nodes = [f"{root}/landmarks/{name}" for name in LANDMARKS]
        self.bone_nodes = [f"{root}/bones/{LANDMARKS[a]}-{LANDMARKS[b]}" for a, b in BONES]

    @property
    def nodes(self) -> list[str]:
        """Every landmark and bone node."""
        return [*self.landmark_nodes, *self.bone_nodes]

    def objects(self, point_radius: float, grey: bool = False) -> list[tuple[str, Any, Any]]:
        """(node, geometry, material) of every landmark and bone: in the human colours, or
        grey (a lost hand)."""
        if grey:
            joint_color = bone_color = rgb_int(LOST_GREY)
        else:
            joint_color, bone_color = rgb_int(POINT_COLOR["human"]), rgb_int(HUMAN_COLOR)
        joint = (mg.Sphere(point_radius), mg.MeshPhongMaterial(color=joint_color))
        bone = (
            mg.Cylinder(1.0, radius=BONE_RADIUS * point_radius),
            mg.MeshPhongMaterial(color=bone_color),
        )
        return [(n, *joint) for n in self.landmark_nodes] + [(n, *bone) for n in self.bone_nodes]

    def load(
        self,
        vis: meshcat.Visualizer,
        landmarks: np.ndarray,
        point_radius: float,
        grey: bool = False,
    ) -> None:
        """Create the spheres and cylinders (grey with ``grey``), posed at ``landmarks`` (21, 3)
        [m]."""
        for node, geometry, material in self.objects(point_radius, grey):
            vis[node].set_object(geometry, material)
        self.pose(vis, landmarks)

    def transforms(self, landmarks: np.ndarray) -> list[tuple[str, np.ndarray]]:
        """(node, 4 x 4 transform) of every landmark and bone at ``landmarks`` (21, 3) [m]; a
        bone's length is its transform's scale along y."""
        q, mid, length = bone_frames(landmarks)
        R = quaternion_rotations(q)
        out = [
            (n, translation_matrix(p))
            for n, p in zip(self.landmark_nodes, landmarks, strict=True)
        ]
        out += [
            (n, transform_matrix(R[i], mid[i], np.array([1.0, length[i], 1.0])))
            for i, n in enumerate(self.bone_nodes)
        ]
        return out

    def pose(self, vis: meshcat.Visualizer, landmarks: np.ndarray) -> None:
        """Place every landmark and bone at ``landmarks`` (21, 3) [m]."""
        for node, T in self.transforms(landmarks):
            vis[node].set_transform(T)
