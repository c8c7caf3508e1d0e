"""Postures named by the joint ranges alone (no kinematics: light to import)."""

from __future__ import annotations

import numpy as np

__all__ = ["open_configuration"]


def open_configuration(lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """Every joint at the value in its range nearest zero [rad]: the open, straight hand of most
    URDFs."""
    return np.clip(np.zeros_like(lower), lower, upper)
