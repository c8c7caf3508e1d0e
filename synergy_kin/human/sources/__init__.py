"""Sources of a real hand: each an iterable of timed images or frames, in order. A video file
(:class:`VideoFile`) and a camera (:class:`Camera`) give timed images for a detector
(:class:`synergy_kin.human.detection.HandDetector`); a tracked recording (:class:`TrackedRecording`)
gives the frames back. OpenCV is imported only when a video or camera is opened."""

import lazy_loader

__getattr__, __dir__, __all__ = lazy_loader.attach_stub(__name__, __file__)
