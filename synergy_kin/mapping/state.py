"""Both hands at one instant of a mapping: configurations, points, Jacobians, virtual objects."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from synergy_kin.objects import VirtualObject

__all__ = ["MappingState"]


class MappingState(NamedTuple):
    """Both hands at one instant, and the map between them (immutable; its arrays are not
    changed by the library after the state is made).

    Attributes
    ----------
    q_h, q_r
        Configurations [rad], hands' joint order.
    p_h, p_r
        Reference points [m], (n, 3).
    J_h, J_r
        Stacked point Jacobians (3n, nq).
    object_h, object_r
        Virtual objects (of the method's ``object_kind``: the ellipsoid for the baselines, for
        comparison).
    k_sc
        Scaling factor used.
    A_h, A_r
        The virtual objects' A matrices (eq. 11) at the points.
    """

    q_h: np.ndarray
    q_r: np.ndarray
    p_h: np.ndarray
    p_r: np.ndarray
    J_h: np.ndarray
    J_r: np.ndarray
    object_h: VirtualObject
    object_r: VirtualObject
    k_sc: float
    A_h: np.ndarray
    A_r: np.ndarray
