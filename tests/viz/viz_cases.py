"""Shared cases of the viz tests: the hands, a mapping run, a viewer that records its commands.

Built once per test session (cached) and shared by the test modules of tests/viz, as one
module-scoped fixture shared them when the tests were one file; nothing here is mutated.
"""

from __future__ import annotations

import functools

import meshcat
import numpy as np
import umsgpack

import synergy_kin as sk

N_STEPS = 300  # 301 samples: more than the 200-frame cap of the animation


class RecordingWindow:
    """Stands in for meshcat's ViewerWindow: keeps the lowered commands, needs no server."""

    def __init__(self) -> None:
        self.commands: list[dict] = []

    def send(self, command) -> None:
        self.commands.append(command.lower())


def recording_visualizer() -> tuple[meshcat.Visualizer, RecordingWindow]:
    window = RecordingWindow()
    return meshcat.Visualizer(window=window), window


@functools.cache
def hands() -> tuple[sk.Hand, sk.Hand]:
    return sk.load_hand("paradigmatic"), sk.load_hand("allegro_right")


@functools.cache
def trajectory() -> sk.Trajectory:
    human, robot = hands()
    S = np.linalg.qr(np.random.default_rng(0).normal(size=(human.nq, 2)))[0]
    mapper = sk.Mapper(human, robot, method="ellipsoid", solver="dls", synergies=S)
    return mapper.run(np.array([0.6, 0.4]), duration=N_STEPS * 0.01, dt=0.01)


#: The head of a page an earlier export wrote (its generator tag): a later export may replace it.
EARLIER_VIEW = (
    '<!DOCTYPE html><html><head><title>old</title> <meta name="generator" '
    'content="synergy_kin 0.0.0"></head><body></body></html>'
)


_WIDTH = {"vector3": 3, "quaternion": 4, "bool": 1}


def track_arrays(track: dict) -> tuple[np.ndarray, np.ndarray]:
    """(times (K,), values (K, n)) of one lowered animation track: meshcat's keyframe list, or
    the typed arrays (Float32Array extensions) of synergy_kin.viz.clips, or plain lists."""
    width = _WIDTH[track["type"]]

    def numbers(v):
        if isinstance(v, umsgpack.Ext):
            assert v.type == 0x17, v.type  # a Float32Array
            return np.frombuffer(v.data, dtype="<f4").astype(float)
        return np.asarray(v, dtype=float)

    if "keys" in track:
        times = np.array([k["time"] for k in track["keys"]], dtype=float)
        values = np.array([k["value"] for k in track["keys"]], dtype=float)
    else:
        times, values = numbers(track["times"]), numbers(track["values"])
    return times, values.reshape(times.size, width)


def clips_of(commands: list[dict]) -> dict[str, dict[str, tuple[np.ndarray, np.ndarray]]]:
    """{node: {track name: (times, values)}} of the one set_animation among ``commands``."""
    (cmd,) = [c for c in commands if c["type"] == "set_animation"]
    return {
        a["path"]: {t["name"]: track_arrays(t) for t in a["clip"]["tracks"]}
        for a in cmd["animations"]
    }


def last_transforms(commands: list[dict]) -> dict[str, np.ndarray]:
    """{node: the 4 x 4 transform it was last sent} (meshcat's column-major matrices)."""
    out = {}
    for c in commands:
        if c["type"] == "set_transform":
            out[c["path"]] = np.asarray(c["matrix"], dtype=float).reshape(4, 4).T
    return out


def texts_of(commands: list[dict]) -> dict[str, str]:
    """{node: text} of the text labels among ``commands`` (the last set at each node)."""
    out = {}
    for c in commands:
        if c["type"] == "set_object":
            for tex in c["object"].get("textures", []):
                if tex.get("type") == "_text":
                    out[c["path"]] = tex["text"]
    return out
