"""What the scene of a retargeting run holds (:class:`RetargetSceneInfo`): made by
:func:`~synergy_kin.viz.retarget_scene.build_retarget_scene`, read by the page over it
(:mod:`.retarget_page`)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["RetargetSceneInfo"]


@dataclass(frozen=True)
class RetargetSceneInfo:
    """What :func:`build_retarget_scene` put into the viewer.

    Attributes
    ----------
    paths
        Every meshcat node created, as absolute paths (``/meshcat/synergy_kin/...``).
    animated
        The nodes the animation moves (a subset of ``paths``).
    frame_indices
        The samples of the run shown as animation frames (ascending, first and last included;
        all of them up to ``max_frames``).
    n_samples
        The run's number of samples.
    fps
        Frame rate of the animation clip; frame ``k`` plays at ``t[frame_indices[k]] - t[0]``
        divided by ``speed``.
    duration
        Length of one playback [s].
    speed
        The playback speed (1: the run's time).
    placements
        ``{"human": T, "robot": T}``: 4 x 4 transform of the keypoint frame and of the robot's
        base frame in the scene root's frame [m].
    held
        (T,) bool: the samples whose landmarks were lost (NaN) and show another frame's.
    labels
        ``{name: text}`` of the labels drawn (``human``, ``robot``, ``human_object``,
        ``robot_object``, ``lost``), at ``/meshcat/synergy_kin/labels/<name>``.
    clock
        The node whose x position is the animation frame shown (absolute path).
    """

    paths: tuple[str, ...]
    animated: tuple[str, ...]
    frame_indices: np.ndarray
    n_samples: int
    fps: float
    duration: float
    speed: float
    placements: dict[str, np.ndarray]
    held: np.ndarray = field(repr=False)
    labels: dict[str, str] = field(default_factory=dict)
    clock: str = ""

    @property
    def n_frames(self) -> int:
        """Number of animation frames."""
        return int(self.frame_indices.size)

    @property
    def every_frame(self) -> bool:
        """Whether every sample of the run is an animation frame."""
        return self.n_frames == self.n_samples
