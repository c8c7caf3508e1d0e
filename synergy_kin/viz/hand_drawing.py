"""One hand in the meshcat scene: its geometry loaded as nodes, placed at a configuration.

:class:`HandDrawing` loads the geometry that :mod:`.hand_geometry` chooses through Pinocchio's
``MeshcatVisualizer``, shaded in the hand's colour family, under ``/meshcat/synergy_kin/<side>``,
and names the nodes of the hand's points, object and path. It gives the geometry placements at
any configuration (for the animation) and their bounding boxes (for laying the scene out).
"""

from __future__ import annotations

import warnings
from typing import Any

import meshcat
import numpy as np
import pinocchio as pin

from synergy_kin.errors import HandError
from synergy_kin.hands import Hand
from synergy_kin.viz.hand_geometry import visual_model
from synergy_kin.viz.style import SCENE_ROOT, shaded

__all__ = ["HandDrawing"]

# Pinocchio's MeshcatVisualizer warns (instead of raising) with these when it cannot draw a link.
_LOAD_PROBLEMS = ("not supported", "Unsupported", "Unknown mesh", "Error while loading")


def _node_name(label: str) -> str:
    """A meshcat node name for a point label (``/`` would open a subtree)."""
    return label.replace("/", "_") or "_"


def _box_corners(geometry: Any) -> np.ndarray:
    """The 8 corners of a coal geometry's local bounding box (its origin if it has none)."""
    try:
        geometry.computeLocalAABB()
        lo = np.asarray(geometry.aabb_local.min_, dtype=float)
        hi = np.asarray(geometry.aabb_local.max_, dtype=float)
    except (AttributeError, RuntimeError):
        return np.zeros((1, 3))
    if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi))):
        return np.zeros((1, 3))
    return np.array(
        [
            [(lo, hi)[i][0], (lo, hi)[j][1], (lo, hi)[k][2]]
            for i in (0, 1)
            for j in (0, 1)
            for k in (0, 1)
        ]
    )


class HandDrawing:
    """One hand of the scene: its Pinocchio visualizer and the nodes it animates.

    Parameters
    ----------
    vis
        The viewer the geometry is loaded into.
    side
        ``"human"`` or ``"robot"``: the node ``SCENE_ROOT/<side>`` the hand is drawn under.
    hand
        The hand.
    color
        RGB in [0, 1] of the hand's colour family; ``None`` keeps the URDF colours.

    Raises
    ------
    HandError
        A mesh cannot be found or meshcat cannot draw it.
    """

    def __init__(
        self,
        vis: meshcat.Visualizer,
        side: str,
        hand: Hand,
        color: np.ndarray | None,
    ) -> None:
        from pinocchio.visualize import MeshcatVisualizer

        self.side, self.hand = side, hand
        self.root = f"{SCENE_ROOT}/{side}"
        self.geom = visual_model(hand)
        for obj in self.geom.geometryObjects:
            obj.meshColor = shaded(color, obj.meshColor)
        self.gdata = pin.GeometryData(self.geom)
        self.data = hand.model.createData()
        self.viz = MeshcatVisualizer(
            hand.model, None, self.geom, data=self.data, visual_data=self.gdata
        )
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            self.viz.initViewer(viewer=vis, open=False, loadModel=False)
            self.viz.loadViewerModel(rootNodeName=self.root)
        problems = [
            str(w.message)
            for w in caught
            if issubclass(w.category, UserWarning)
            and any(k in str(w.message) for k in _LOAD_PROBLEMS)
        ]
        if problems:
            first = " ".join(problems[0].split())
            raise HandError(
                f"meshcat cannot draw the geometry of {hand.name} ({first}); give the links "
                "STL, OBJ or DAE meshes or primitive shapes"
            )
        self.geom_nodes = [
            self.viz.getViewerNodeName(obj, pin.GeometryType.VISUAL)
            for obj in self.geom.geometryObjects
        ]
        self.scales = [np.asarray(obj.meshScale, dtype=float) for obj in self.geom.geometryObjects]
        self.boxes = [_box_corners(obj.geometry) for obj in self.geom.geometryObjects]
        self.point_nodes = [f"{self.root}/points/{_node_name(n)}" for n in hand.point_names]
        self.object_node = f"{self.root}/object"
        self.path_node = f"{self.root}/path"

    def geometry_placements(self, q: np.ndarray) -> list[pin.SE3]:
        """Placements of the geometry objects in the hand's base frame at ``q`` (hand order)."""
        qp = self.hand.to_pinocchio(q)
        pin.forwardKinematics(self.hand.model, self.data, qp)
        pin.updateGeometryPlacements(self.hand.model, self.data, self.geom, self.gdata)
        return [self.gdata.oMg[i].copy() for i in range(self.geom.ngeoms)]

    def corners(self, q: np.ndarray) -> np.ndarray:
        """Corners (k x 3) of the geometry objects' bounding boxes in the base frame at ``q``
        [m]."""
        out = []
        for M, box, scale in zip(self.geometry_placements(q), self.boxes, self.scales, strict=True):
            out.append((box * scale) @ M.rotation.T + M.translation)
        return np.vstack(out) if out else np.zeros((0, 3))
