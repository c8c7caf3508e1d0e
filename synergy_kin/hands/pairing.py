"""Which human point each robot reference point follows: by the robot config's ``[point_pairs]``,
else by finger (thumb with thumb, index with index: :func:`synergy_kin.hands.fingers.
name_fingers` on both hands), else by name, else by position in the list."""

from __future__ import annotations

from synergy_kin.errors import MappingError
from synergy_kin.hands.fingers import name_fingers, point_fingers
from synergy_kin.hands.hand import Hand

__all__ = ["point_pairs"]


def point_pairs(human: Hand, robot: Hand) -> tuple[list[int], tuple[str, ...]]:
    """For each of ``robot``'s reference points, the index of the ``human`` reference point it
    follows, and how each pair was found (``[point_pairs]``, ``same finger: index``, ``by
    name``, ``by position``)."""
    names = human.point_names
    config = robot.point_pairs
    for r, h in config.items():
        if r in robot.point_names and h not in names:
            raise MappingError(
                f"[point_pairs] of {robot.name} pairs {r} with {h!r}, which is not a "
                f"reference point of {human.name} ({', '.join(names)}); name one of them"
            )
    robot_fingers = point_fingers(robot, name_fingers(robot))
    human_fingers = point_fingers(human, name_fingers(human))
    pairs, how = [], []
    for i, (n, finger) in enumerate(zip(robot.point_names, robot_fingers, strict=True)):
        if n in config:
            pairs.append(names.index(config[n]))
            how.append("[point_pairs]")
        elif finger is not None and finger in human_fingers:
            pairs.append(human_fingers.index(finger))
            how.append(f"same finger: {finger}")
        elif n in names:
            pairs.append(names.index(n))
            how.append("by name")
        else:
            pairs.append(i)
            how.append("by position")
    return pairs, tuple(how)
