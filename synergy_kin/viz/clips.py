"""Animation clips as typed arrays: how a long recording's view fits in a page.

meshcat-python's :class:`meshcat.animation.Animation` writes every keyframe as a msgpack map
``{"time": t, "value": [...]}`` of 64-bit floats, about 110 bytes a node a frame for a pose.
three.js (the viewer's ``AnimationClip.parse``) also reads a track given as flat ``times`` and
``values`` arrays, and msgpack carries those as Float32Array extensions, which meshcat's viewer
decodes as it does for point clouds: 4 bytes a number, 36 bytes a pose. A track whose values
never change is left out (the node keeps the transform it was loaded with, the same values).

:class:`Clips` gathers the tracks of the scene's nodes at the animation's frames and makes the
one ``set_animation`` command that sends them all; it is sent like any meshcat command
(``vis.window.send(command)``), so a live server and its static page hold it alike.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import umsgpack

from synergy_kin.viz._transforms import rotation_quaternions

__all__ = ["Clips", "SetClips"]

_FLOAT32_ARRAY = 0x17  # msgpack-lite's extension type of a Float32Array (meshcat's viewer)
# A track that moves less than this between any frame and the first is not sent [m, or a unit
# quaternion's component, or a scale factor]: below what float32 resolves at a hand's size.
_STILL = 1e-7


def _float32(values: np.ndarray) -> umsgpack.Ext:
    """``values`` flattened as a little-endian Float32Array extension."""
    return umsgpack.Ext(_FLOAT32_ARRAY, np.ascontiguousarray(values, dtype="<f4").tobytes())


class SetClips:
    """A meshcat ``set_animation`` command of typed-array tracks (:class:`Clips`).

    ``lower()`` gives the dictionary meshcat's windows pack and send, as meshcat's own commands
    do.
    """

    __slots__ = ("animations", "play", "repetitions")

    def __init__(self, animations: list[dict[str, Any]], play: bool, repetitions: int) -> None:
        self.animations, self.play, self.repetitions = animations, play, repetitions

    def lower(self) -> dict[str, Any]:
        return {
            "type": "set_animation",
            "animations": self.animations,
            "options": {"play": self.play, "repetitions": self.repetitions},
            "path": "",
        }


class Clips:
    """Tracks of scene nodes at the animation's frames.

    Parameters
    ----------
    frames
        (F,) the animation frame of each sample, ascending (frame ``k`` plays at ``frames[k] /
        fps`` seconds).
    fps
        The clip's frame rate.
    root
        The viewer's path (``/meshcat``) that the nodes, named relative to it as
        ``vis[node]`` names them, are under: an animation names its nodes by absolute paths.
    """

    def __init__(self, frames: np.ndarray, fps: float, root: str = "/meshcat") -> None:
        self.frames = np.asarray(frames, dtype=float)
        self.fps = float(fps)
        self.root = root.rstrip("/")
        self._tracks: dict[str, list[dict[str, Any]]] = {}

    @property
    def paths(self) -> tuple[str, ...]:
        """The nodes with at least one track (absolute paths), in the order they were added."""
        return tuple(self._tracks)

    def _add(self, node: str, track: dict[str, Any]) -> None:
        self._tracks.setdefault(f"{self.root}/{node}", []).append(track)

    def _numbers(self, node: str, name: str, jstype: str, values: np.ndarray, keep: bool) -> None:
        values = np.asarray(values, dtype=float).reshape(self.frames.size, -1)
        if not keep and np.all(np.abs(values - values[0]) <= _STILL):
            return
        self._add(
            node,
            {"name": f".{name}", "type": jstype, "times": _float32(self.frames),
             "values": _float32(values)},
        )  # fmt: skip

    def vectors(self, node: str, name: str, values: np.ndarray, *, keep: bool = False) -> None:
        """A vector3 track (``position`` or ``scale``) of ``values`` (F, 3); a still one is left
        out unless ``keep``."""
        self._numbers(node, name, "vector3", values, keep)

    def poses(self, node: str, rotations: np.ndarray, positions: np.ndarray) -> None:
        """Position and quaternion tracks of a node at rotations (F, 3, 3) and positions (F, 3)
        [m]; a still one is left out."""
        self._numbers(node, "position", "vector3", positions, False)
        self.rotations(node, rotation_quaternions(rotations))

    def rotations(self, node: str, quaternions: np.ndarray) -> None:
        """A quaternion track (F, 4), three.js order ``x, y, z, w``; a still one is left out."""
        self._numbers(node, "quaternion", "quaternion", quaternions, False)

    def switch(self, node: str, name: str, values: np.ndarray) -> None:
        """A boolean track (``visible``) of ``values`` (F,): a key at the first frame, at each
        change, and at the last frame (three.js holds a boolean until the next key; a clip ends
        at its last key, and each node's clip loops on its own, so every clip must end at the
        last frame). Sent as plain booleans: three.js tests ``visible === false``, which a
        number never is."""
        values = np.asarray(values, dtype=bool).reshape(-1)
        changes = np.r_[True, values[1:] != values[:-1]]
        changes[-1] = True
        keys = np.flatnonzero(changes)
        self._add(
            node,
            {"name": f".{name}", "type": "bool",
             "times": [float(self.frames[k]) for k in keys],
             "values": [bool(values[k]) for k in keys]},
        )  # fmt: skip

    def command(self, *, play: bool, loop: bool) -> SetClips:
        """The ``set_animation`` command of every track."""
        animations = [
            {"path": node, "clip": {"fps": self.fps, "name": "default", "tracks": tracks}}
            for node, tracks in self._tracks.items()
        ]
        return SetClips(animations, play=play, repetitions=1_000_000 if loop else 1)
