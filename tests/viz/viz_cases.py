"""Shared cases of the viz tests: the hands, a mapping run, a viewer that records its commands.

Built once per test session (cached) and shared by the test modules of tests/viz, as one
module-scoped fixture shared them when the tests were one file; nothing here is mutated.
"""

from __future__ import annotations

import functools

import meshcat
import numpy as np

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
