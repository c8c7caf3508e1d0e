"""Sets of points fixed on a hand's frames, resolved once against its Pinocchio model.

A :class:`PointSet` is a parameter of whatever uses it (the hand's reference points, the
landmarks a fit compares, a task's points): the model is never changed for it, so one model
serves every set. Its positions and Jacobian come from a Pinocchio data on which
``computeJointJacobians`` has run (:class:`synergy_kin.hands.state.HandState` does it once a
step): a point at a frame's origin is that frame's placement, a point at an offset is placed the
way Pinocchio places an operational frame there (the offset composed with the frame's placement
on its joint first), so both agree with Pinocchio to the last bit.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from synergy_kin.errors import FrameError
from synergy_kin.hands.reference import ReferencePoint, ReferencePointLike

__all__ = ["PointSet", "frame_id"]


def frame_id(model: pin.Model, frame: str, hand: str) -> int:
    """The id of ``frame`` in ``model``, or a :class:`FrameError` naming the links there are."""
    if not model.existFrame(frame):
        known = [f.name for f in model.frames if f.type == pin.FrameType.BODY]
        hint = ", ".join(known[:8]) + (", ..." if len(known) > 8 else "")
        raise FrameError(f"{hand} has no frame {frame!r}; known links include {hint}")
    return int(model.getFrameId(frame))


@dataclass(frozen=True, eq=False)
class PointSet:
    """Points fixed in frames of one Pinocchio model.

    Build it with :meth:`resolve`. Attributes are read-only arrays.

    Attributes
    ----------
    points
        The points (:class:`~synergy_kin.hands.reference.ReferencePoint`).
    frames
        Each point's frame id (n,).
    joints
        Each point's parent joint id (n,).
    local
        Each point in its parent joint's frame [m] (n, 3), for the points at an offset.
    offset
        Whether each point is at an offset from its frame's origin (n,).
    supports
        The velocity coordinates that move each point (n, nv).
    frame_ids, joint_ids
        :attr:`frames` and :attr:`joints` as Python ints (what Pinocchio's bindings take fastest).
    any_offset
        Whether any point is at an offset from its frame's origin.
    """

    points: tuple[ReferencePoint, ...]
    frames: np.ndarray
    joints: np.ndarray
    local: np.ndarray
    offset: np.ndarray
    supports: np.ndarray
    frame_ids: tuple[int, ...]
    joint_ids: tuple[int, ...]
    any_offset: bool

    @classmethod
    def resolve(
        cls, model: pin.Model, points: Sequence[ReferencePointLike] | str, hand: str = "hand"
    ) -> PointSet:
        """The points ``points`` (frame names, ``(frame, offset [m])`` pairs or
        :class:`ReferencePoint`) on ``model``; ``hand`` names it in messages."""
        if isinstance(points, str):
            points = [points]
        refs = tuple(ReferencePoint.coerce(p) for p in points)
        if not refs:
            raise FrameError(f"{hand}: no reference points given; name at least one frame")
        labels = [r.label for r in refs]
        dup = sorted({n for n in labels if labels.count(n) > 1})
        if dup:
            raise FrameError(f"{hand}: duplicate reference point {', '.join(dup)}; name each once")
        frames = np.array([frame_id(model, r.frame, hand) for r in refs], dtype=np.int64)
        joints = np.array([model.frames[int(f)].parentJoint for f in frames], dtype=np.int64)
        local = np.zeros((len(refs), 3))
        for i, (ref, fid) in enumerate(zip(refs, frames, strict=True)):
            # as Pinocchio places an operational frame at the offset: on the parent joint
            on_joint = model.frames[int(fid)].placement * pin.SE3(np.eye(3), np.array(ref.offset))
            local[i] = on_joint.translation
        offset = np.array([any(v != 0.0 for v in r.offset) for r in refs], dtype=bool)
        supports = np.zeros((len(refs), model.nv), dtype=np.bool_)
        for i, joint_id in enumerate(joints):
            for j in model.supports[int(joint_id)]:
                joint = model.joints[j]
                if j > 0 and joint.nv > 0:
                    supports[i, joint.idx_v : joint.idx_v + joint.nv] = True
        return cls._made(refs, frames, joints, local, offset, supports)

    @classmethod
    def _made(
        cls, refs: tuple[ReferencePoint, ...], frames: np.ndarray, joints: np.ndarray,
        local: np.ndarray, offset: np.ndarray, supports: np.ndarray,
    ) -> PointSet:  # fmt: skip
        for arr in (frames, joints, local, offset, supports):
            arr.setflags(write=False)
        return cls(refs, frames, joints, local, offset, supports, tuple(frames.tolist()),
                   tuple(joints.tolist()), bool(offset.any()))  # fmt: skip

    def __len__(self) -> int:
        return len(self.points)

    @property
    def names(self) -> tuple[str, ...]:
        """The points' labels."""
        return tuple(r.label for r in self.points)

    def world(self, model: pin.Model, data: pin.Data) -> np.ndarray:
        """The points in the model's world frame (n, 3) [m], from ``data`` after forward
        kinematics."""
        upd = pin.updateFramePlacement
        if not self.any_offset:  # a loop's usual set: frames' origins
            return np.array([upd(model, data, f).translation for f in self.frame_ids])
        oMi = data.oMi
        return np.array([
            oMi[j].act(t) if off else upd(model, data, f).translation
            for f, j, t, off in zip(self.frame_ids, self.joint_ids, self.local, self.offset,
                                    strict=True)
        ])  # fmt: skip
