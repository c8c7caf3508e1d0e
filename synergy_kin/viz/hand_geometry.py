"""Which geometry a hand is drawn with: its URDF's visual model, or a stick figure.

:func:`visual_model` is the one place that decides. A hand whose URDF has visual geometry is
drawn with it (primitives, or meshes that must be files on disk); a hand with none gets
:func:`_skeleton`, drawn from its kinematics alone. Other fallbacks built from the kinematics
belong here too.
"""

from __future__ import annotations

import os

import numpy as np
import pinocchio as pin

from synergy_kin.errors import HandError
from synergy_kin.hands import Hand
from synergy_kin.hands.description import MESH_DIRS_HINT

__all__ = ["visual_model"]

# Pinocchio's names of the primitive shapes it draws without a mesh file.
_PRIMITIVES = ("BOX", "SPHERE", "CYLINDER", "CAPSULE", "CONE")


def _skeleton(hand: Hand) -> pin.GeometryModel:
    """Stick geometry (a cylinder per link segment, a sphere per joint) for a hand whose URDF has
    no visual geometry."""
    import coal

    model = hand.model
    segments: list[tuple[int, np.ndarray]] = []  # (joint, end point in the joint's frame)
    for j in range(1, model.njoints):
        segments.append((model.parents[j], model.jointPlacements[j].translation.copy()))
    ends = [(f, np.zeros(3)) for f in hand.tip_frames]
    ends += [(r.frame, np.asarray(r.offset, dtype=float)) for r in hand.reference_points]
    for name, offset in ends:
        if model.existFrame(name):
            frame = model.frames[model.getFrameId(name)]
            segments.append((frame.parentJoint, frame.placement.act(offset)))
    lengths = [float(np.linalg.norm(p)) for _, p in segments if np.linalg.norm(p) > 1e-6]
    radius = float(np.clip(0.12 * np.median(lengths), 0.002, 0.008)) if lengths else 0.005
    gm = pin.GeometryModel()
    grey = np.array([0.7, 0.7, 0.7, 1.0])
    for j in range(1, model.njoints):
        obj = pin.GeometryObject(f"joint_{j}", j, pin.SE3.Identity(), coal.Sphere(1.3 * radius))
        obj.meshColor = grey
        gm.addGeometryObject(obj)
    for i, (joint, end) in enumerate(segments):
        length = float(np.linalg.norm(end))
        if length <= 1e-6:
            continue
        rot = pin.Quaternion.FromTwoVectors(np.array([0.0, 0.0, 1.0]), end / length)
        placement = pin.SE3(rot.toRotationMatrix(), 0.5 * end)
        obj = pin.GeometryObject(f"link_{i}", joint, placement, coal.Cylinder(radius, length))
        obj.meshColor = grey
        gm.addGeometryObject(obj)
    return gm


def visual_model(hand: Hand) -> pin.GeometryModel:
    """The hand's visual geometry, checked for what meshcat can draw; drawn from its kinematics
    (links as sticks, with the URDF's primitive shapes) when meshes are missing. The hand warned
    about those when it was loaded (:class:`~synergy_kin.hands.Hand`), saying so: once is
    enough."""
    if hand.missing_meshes:
        gm = hand.geometry_model("visual", meshes=False)
        for obj in _skeleton(hand).geometryObjects:
            gm.addGeometryObject(obj)
        return gm
    gm = hand.geometry_model("visual")
    if gm.ngeoms == 0:
        return _skeleton(hand)
    for obj in gm.geometryObjects:
        path = obj.meshPath
        if not path or path.upper() in _PRIMITIVES:
            continue
        if not os.path.isfile(path):
            raise HandError(
                f"mesh {path!r} of {hand.name} ({obj.name}) is not a file; install the hand's "
                f"mesh package or {MESH_DIRS_HINT}"
            )
    return gm
