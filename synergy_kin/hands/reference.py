"""Reference points: points fixed in frames of a hand, whose motion defines its virtual object."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from synergy_kin.errors import FrameError

__all__ = ["ReferencePoint", "ReferencePointLike"]


@dataclass(frozen=True)
class ReferencePoint:
    """A point fixed in a frame of the hand.

    Parameters
    ----------
    frame
        Name of a Pinocchio frame (a link, a fixed-joint frame or a joint) of the hand.
    offset
        Position of the point in that frame [m].
    name
        Label of the point; defaults to the frame name.
    """

    frame: str
    offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    name: str = ""

    @property
    def label(self) -> str:
        """The point's name, or its frame's when it has none."""
        return self.name or self.frame

    @staticmethod
    def coerce(spec: str | tuple[str, Sequence[float]] | ReferencePoint) -> ReferencePoint:
        """Make a ReferencePoint of a frame name, a ``(frame, offset)`` pair or a ReferencePoint."""
        if isinstance(spec, ReferencePoint):
            return spec
        if isinstance(spec, str):
            return ReferencePoint(spec)
        try:
            frame, offset = spec
            off = tuple(float(v) for v in offset)
        except (TypeError, ValueError):
            raise FrameError(
                f"reference point {spec!r} is not a frame name or a (frame, (x, y, z)) pair; "
                "give one of those"
            ) from None
        if len(off) != 3 or not np.all(np.isfinite(off)):
            raise FrameError(
                f"reference point offset {offset!r} of frame {frame!r} must be 3 finite numbers [m]"
            )
        return ReferencePoint(str(frame), (off[0], off[1], off[2]))


#: What the API accepts as a reference point: a frame name, a ``(frame, offset [m])`` pair or a
#: :class:`ReferencePoint`.
ReferencePointLike = str | tuple[str, Sequence[float]] | ReferencePoint
