"""A timed image, what video and camera sources yield before a hand is tracked in it."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import Protocol

import numpy as np

__all__ = ["TimedImage", "ImageSource"]


@dataclass(frozen=True)
class TimedImage:
    """One image of a video or camera.

    Attributes
    ----------
    t
        Time [s]: a file's decoder timestamp (else its frame rate), a camera's grab time since
        the first image.
    image
        (H, W, 3) uint8, BGR (OpenCV's channel order).
    index
        The image's number in its source, from 0 (a camera counts the images it dropped).
    """

    t: float
    image: np.ndarray
    index: int

    @property
    def size(self) -> tuple[int, int]:
        """(width, height) [px]."""
        return int(self.image.shape[1]), int(self.image.shape[0])


class ImageSource(Protocol):
    """What a video file or a camera is to the detector: timed images, in order."""

    name: str

    def __iter__(self) -> Iterator[TimedImage]: ...
