"""Text in the meshcat scene: labels that always face the camera.

A label is a three.js ``Sprite`` whose texture is meshcat's ``_text`` texture: the viewer draws
the text on a 256 x 256 canvas in the browser's own font, black, centred, the font shrunk until
the text fits the width. It needs no image file and no font on the Python side, shows the same
in a live server and in a static page, and a new text is one small ``set_object``. Labels are
drawn over the geometry (no depth test), so a hand never hides its own label, and keep their
size on the screen however near the camera comes (three.js's ``sizeAttenuation`` off), so that
they stay readable and never fill the view.
"""

from __future__ import annotations

import uuid
from typing import Any

import meshcat.geometry as mg
import numpy as np

__all__ = ["TextSprite", "LABEL_SIZE"]

#: The size of a label's square sprite on the screen, as the tangent of the angle it spans (the
#: view spans 2 tan(37.5 deg) = 1.53 from bottom to top): letters about 2.6 % of the view's
#: height, some 20 pixels in a window 800 pixels high.
LABEL_SIZE = 0.34
_FONT_PX = 30  # of the viewer's canvas
_CANVAS_PX = 256  # the width of the canvas meshcat's viewer draws a text on


def _fit(text: str, font_px: int) -> int:
    """The largest font size up to ``font_px`` at which ``text`` fits the canvas (about 0.62 em a
    character in a sans-serif font), so that the viewer need not shrink it."""
    return max(6, min(font_px, int(_CANVAS_PX / (0.62 * max(len(text), 1)))))


class TextSprite(mg.Object):
    """A camera-facing text label to ``set_object`` on a node.

    Every label's letters are the same height: a text too long for the canvas at ``font_px`` is
    drawn smaller on it, and its sprite made larger by as much.

    Parameters
    ----------
    text
        One line of text.
    size
        Width (and height) of the sprite of a short text on the screen, as the tangent of the
        angle it spans; the text is a band across its middle.
    font_px
        Font size on the viewer's 256-pixel canvas.
    opacity
        1 opaque; less shows the scene through the text.
    """

    def __init__(
        self, text: str, size: float = LABEL_SIZE, font_px: int = _FONT_PX, opacity: float = 1.0
    ) -> None:
        self.uuid = str(uuid.uuid1())
        self.text, self.opacity = text, opacity
        self.font_px = _fit(text, font_px)
        self.size = size * font_px / self.font_px

    def lower(self) -> dict[str, Any]:
        texture, material = str(uuid.uuid1()), str(uuid.uuid1())
        matrix = np.diag([self.size, self.size, 1.0, 1.0])
        return {
            "metadata": {"version": 4.5, "type": "Object"},
            "geometries": [],
            "textures": [
                {"uuid": texture, "type": "_text", "text": self.text,
                 "font_size": self.font_px, "font_face": "sans-serif"}
            ],
            "materials": [
                {"uuid": material, "type": "SpriteMaterial", "color": 0xFFFFFF, "map": texture,
                 "transparent": True, "opacity": self.opacity, "depthTest": False,
                 "depthWrite": False, "sizeAttenuation": False}
            ],
            "object": {"uuid": self.uuid, "type": "Sprite", "material": material,
                       "matrix": matrix.T.reshape(-1).tolist(), "renderOrder": 10},
        }  # fmt: skip
