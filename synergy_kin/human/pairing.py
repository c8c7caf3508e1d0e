"""Which human landmarks a retargeting tracks, and which of them each robot point follows."""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from synergy_kin.hands.hand import Hand
from synergy_kin.hands.loading import load_hand
from synergy_kin.hands.pairing import point_pairs
from synergy_kin.human.human_model import landmark_indices
from synergy_kin.human.landmarks import LANDMARKS, PARADIGMATIC_FRAMES, TIPS

__all__ = ["TIP_FINGER", "LandmarkPairs", "landmark_pairs"]

#: The finger of each fingertip landmark.
TIP_FINGER = {4: "thumb", 8: "index", 12: "middle", 16: "ring", 20: "little"}


class LandmarkPairs(NamedTuple):
    """The landmarks tracked and the robot points' partners.

    Attributes
    ----------
    tracked
        The landmarks tracked (indices 0-20), in the order of the human points.
    pairs
        For each robot point, the tracked point it follows with its own motion (-1: none).
    described
        Robot point -> (the human landmark it follows, how the pair was found).
    fingers
        For each robot point, the human finger it pairs with (None: none).
    """

    tracked: np.ndarray
    pairs: np.ndarray
    described: dict[str, tuple[str, str]]
    fingers: list[str | None]


def landmark_pairs(robot: Hand, human_keypoints: Sequence[int] | None) -> LandmarkPairs:
    """By default the fingertips of the robot's fingers, finger by finger
    (:func:`synergy_kin.hands.pairing.point_pairs`; all five tips when the pairing repeats a tip
    or finds fewer than two), else the landmarks given; each robot point follows its fingertip
    where that is tracked."""
    tips = load_hand("paradigmatic").with_reference_points([PARADIGMATIC_FRAMES[i] for i in TIPS])
    pairs, how = point_pairs(tips, robot)
    paired = [TIPS[j] for j in pairs]
    if human_keypoints is None:
        unique = len(set(paired)) == len(paired) and len(paired) >= 2
        chosen: Sequence[int] = paired if unique else TIPS
    else:
        chosen = list(human_keypoints)
    tracked = landmark_indices(chosen)
    listed = tracked.tolist()
    index = np.array([listed.index(k) if k in listed else -1 for k in paired])
    described = {
        name: (LANDMARKS[k], why)
        for name, k, why in zip(robot.point_names, paired, how, strict=True)
    }
    fingers = [TIP_FINGER.get(int(tracked[j])) if j >= 0 else None for j in index]
    return LandmarkPairs(tracked, index, described, fingers)
