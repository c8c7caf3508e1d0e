"""A person's postures from keypoint recordings: the paradigmatic hand fitted to every tracked
frame (:class:`~synergy_kin.human.hand_fit.HandFit`, as the synergies route fits it), so that a
synergy basis can be learnt from the person's own motion (``synergy-kin synergies learn
--keypoints``, :func:`synergy_kin.synergies.learn_synergies`).

Each recording is fitted on its own: its own scale (the person's bones at its first tracked
frame) and a fit warm-started from frame to frame, as a run of the synergies route does; a frame
with a lost landmark is left out.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from synergy_kin.errors import ConfigurationError
from synergy_kin.human.hand_fit import HandFit
from synergy_kin.human.landmarks import mirror_left
from synergy_kin.human.recording import Recording, check_keypoints

__all__ = ["FittedPostures", "postures_from_keypoints"]


@dataclass(frozen=True)
class FittedPostures:
    """The paradigmatic hand's postures fitted to keypoint recordings.

    Attributes
    ----------
    postures
        (m, 20) joint angles [rad], the paradigmatic hand's joint order, one row per tracked
        frame of every recording in turn.
    joint_names
        The paradigmatic hand's joints (the columns).
    residual
        (m,) each frame's RMS landmark distance left by the fit [m, at the person's size].
    frames_lost
        Frames left out (a landmark not finite), over all recordings.
    """

    postures: np.ndarray
    joint_names: tuple[str, ...]
    residual: np.ndarray
    frames_lost: int


def postures_from_keypoints(
    recordings: Sequence[Recording | np.ndarray], left: bool = False, fit: HandFit | None = None
) -> FittedPostures:
    """The paradigmatic hand fitted to every tracked frame of keypoint recordings.

    Parameters
    ----------
    recordings
        Keypoint recordings (:func:`~synergy_kin.human.read_keypoints`), or their frames
        ((T, 21, 3) [m] in the keypoint frame; :func:`~synergy_kin.human.read_keypoint_frames`).
    left
        The recordings are a left hand's (mirrored into a right one, as the retargeting does).
    fit
        The fit to use (default: :class:`~synergy_kin.human.hand_fit.HandFit`'s defaults).

    Returns
    -------
    FittedPostures
        The postures, the fit's residual per frame and the frames left out.

    Raises
    ------
    ConfigurationError
        A recording is not of keypoints, or no frame of any recording is tracked.
    """
    fit = HandFit() if fit is None else fit
    postures, residual, lost = [], [], 0
    for k, recording in enumerate(recordings):
        if isinstance(recording, Recording):
            if recording.kind != "keypoints":
                raise ConfigurationError(
                    f"{recording.source} holds joint angles, not keypoints: learn from its "
                    "angles as postures instead (synergy-kin synergies learn FILE)"
                )
            frames = recording.frames
        else:
            frames = check_keypoints(recording, f"recording {k + 1}")
        frames = mirror_left(frames) if left else frames
        tracked = np.isfinite(frames).all(axis=(1, 2))
        lost += int((~tracked).sum())
        fit.reset()  # each recording at its own scale, from a cold start
        for keypoints in frames[tracked]:
            q, rms = fit.fit(keypoints)
            postures.append(q)
            residual.append(rms * (fit.scale or 1.0))  # the fit's size back to the person's
    if not postures:
        raise ConfigurationError(
            "no frame of the keypoint recordings has every landmark tracked; check the files"
        )
    return FittedPostures(np.array(postures), tuple(fit.hand.joint_names), np.array(residual), lost)
