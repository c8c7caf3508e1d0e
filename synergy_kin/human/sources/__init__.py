"""Sources of a real hand: each an iterable of timed images or frames, in order. A video file
(:class:`VideoFile`) and a camera (:class:`Camera`) give timed images for a detector
(:class:`synergy_kin.human.detection.HandDetector`); a tracked recording (:class:`TrackedRecording`)
gives the frames back. OpenCV is imported only when a video or camera is opened."""

from typing import TYPE_CHECKING

from synergy_kin._lazy import lazy_attributes

if TYPE_CHECKING:
    from synergy_kin.human.sources.camera import Camera, ReplayCapture
    from synergy_kin.human.sources.images import TimedImage
    from synergy_kin.human.sources.tracked import TrackedRecording, collect
    from synergy_kin.human.sources.video import VideoFile

__getattr__, __dir__ = lazy_attributes(
    __name__,
    {
        "Camera": "synergy_kin.human.sources.camera",
        "ReplayCapture": "synergy_kin.human.sources.camera",
        "TimedImage": "synergy_kin.human.sources.images",
        "TrackedRecording": "synergy_kin.human.sources.tracked",
        "collect": "synergy_kin.human.sources.tracked",
        "VideoFile": "synergy_kin.human.sources.video",
    },
)

__all__ = ["Camera", "ReplayCapture", "TimedImage", "TrackedRecording", "VideoFile", "collect"]
