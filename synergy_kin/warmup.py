"""The first run after an install: the compiled kernels ahead of a run, or in the background.

The public names of :mod:`synergy_kin._kernels.warmup`, where the warm-up lives beside the kernels
whose declared calls it compiles (see there).
"""

from __future__ import annotations

from synergy_kin._kernels.warmup import (
    GROUPS,
    MAPPING,
    RETARGETING,
    BackgroundCompile,
    is_cold,
    precompile,
)

__all__ = ["GROUPS", "MAPPING", "RETARGETING", "BackgroundCompile", "is_cold", "precompile"]
