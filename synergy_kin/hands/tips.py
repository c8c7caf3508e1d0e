"""Fingertips: which links of a hand's tree end its fingers."""

from __future__ import annotations

from collections.abc import Sequence

import pinocchio as pin
import yourdfpy

from synergy_kin.errors import FrameError

__all__ = ["leaf_frames"]


def leaf_frames(
    joints: Sequence[yourdfpy.Joint], model: pin.Model, hand: str
) -> tuple[str, ...]:
    """Links that no joint hangs from, in declaration order: the ends of the finger chains.

    Only chains with a movable joint count (a fixed sensor link on the palm is no fingertip).
    ``joints`` are the hand's joints (below its root link).
    """
    parents = {j.parent for j in joints}
    by_child = {j.child: j for j in joints}
    leaves = []
    for joint in joints:
        if joint.child in parents:
            continue
        link, movable = joint.child, False
        while link in by_child and not movable:
            movable = by_child[link].type != "fixed"
            link = by_child[link].parent
        if movable and model.existFrame(joint.child):
            leaves.append(joint.child)
    if not leaves:
        raise FrameError(
            f"{hand} has no fingertip candidates (no leaf link below a "
            "movable joint); name the reference frames"
        )
    return tuple(leaves)
