"""Inputs from a real human hand: tracked keypoints and glove joint angles, a video or camera
tracked by MediaPipe (the ``video`` extra), the paradigmatic hand fitted to keypoints,
position-level object tracking, and the Retargeter."""

import lazy_loader

__getattr__, __dir__, __all__ = lazy_loader.attach_stub(__name__, __file__)
