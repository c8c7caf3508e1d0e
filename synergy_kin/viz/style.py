"""Colours of the browser view and the name of its scene root.

Each hand has a colour family (human: skin tone, robot: steel blue) that shades its link geometry;
its reference points, virtual object and centre path have colours of their own, per side, chosen
to stand out against the family.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from synergy_kin.errors import ConfigurationError

__all__ = ["HUMAN_COLOR", "ROBOT_COLOR", "SCENE_ROOT"]

RGB = tuple[float, float, float]

#: Colour family of the human hand (skin tone), RGB in [0, 1].
HUMAN_COLOR: RGB = (0.93, 0.71, 0.57)
#: Colour family of the robot hand (steel blue), RGB in [0, 1].
ROBOT_COLOR: RGB = (0.30, 0.52, 0.90)
#: Name of the scene's root node under meshcat's ``/meshcat``.
SCENE_ROOT = "synergy_kin"

# Everything else drawn, per side: points, object (translucent), centre path.
POINT_COLOR = {"human": (0.72, 0.16, 0.10), "robot": (0.08, 0.16, 0.55)}
OBJECT_COLOR = {"human": (1.00, 0.86, 0.20), "robot": (0.20, 0.85, 0.78)}
PATH_COLOR = {"human": (0.65, 0.30, 0.05), "robot": (0.05, 0.35, 0.55)}
OBJECT_OPACITY = 0.35


def rgb_int(rgb: Sequence[float]) -> int:
    """``0xRRGGBB`` of an RGB in [0, 1] (clipped), as meshcat's materials take it."""
    r, g, b = (int(round(255 * float(np.clip(c, 0.0, 1.0)))) for c in rgb[:3])
    return (r << 16) + (g << 8) + b


def checked_color(value: Sequence[float] | None, what: str) -> np.ndarray | None:
    """A user's colour option checked (3 or 4 numbers in [0, 1]), as RGB; ``None`` stays None."""
    if value is None:
        return None
    arr = np.asarray(value, dtype=float).reshape(-1)
    if arr.shape not in ((3,), (4,)) or not np.all((arr >= 0) & (arr <= 1)):
        raise ConfigurationError(f"{what} must be 3 (RGB) or 4 (RGBA) numbers in [0, 1]")
    return arr[:3]


def shaded(family: np.ndarray | None, urdf_rgba: np.ndarray) -> np.ndarray:
    """The hand's colour family, lighter or darker as the URDF colour is (keeps the URDF alpha).

    ``family=None`` keeps the URDF colour as it is.
    """
    rgba = np.asarray(urdf_rgba, dtype=float).copy()
    if family is None:
        return rgba
    lum = float(np.dot([0.2126, 0.7152, 0.0722], np.clip(rgba[:3], 0, 1)))
    rgba[:3] = np.clip(family * (0.85 + 0.3 * (lum - 0.5)), 0.0, 1.0)
    return rgba
