"""The synergy basis argument of the set-ups, tables and Fig. 4: :func:`resolve_synergies`."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from synergy_kin.errors import SynergyError
from synergy_kin.hands import Hand
from synergy_kin.synergies.arrays import synergy_arrays

__all__ = ["resolve_synergies"]

FloatArray = NDArray[np.float64]


def resolve_synergies(
    synergies: Any, hand: Hand, name: str | None = None
) -> tuple[FloatArray, FloatArray | None, str]:
    """The synergy matrix and mean posture of a basis for ``hand``, and a label for the report.

    Parameters
    ----------
    synergies
        ``None`` for :func:`synergy_kin.synergies.default_synergies`; a basis with ``for_hand``
        (whose result has ``S`` and ``mean``); a pair ``(S, mean)``; or a matrix ``S``
        (``hand.nq`` x nz, no mean posture).
    hand
        The human hand (rows of S in its joint order).
    name
        Label of the basis; default: the basis's ``name`` attribute, else a description.

    Returns
    -------
    S : ndarray, shape (nq, nz)
        Synergy matrix [rad per synergy unit].
    mean : ndarray, shape (nq,), or None
        Mean posture [rad].
    name : str
    """
    label = name
    if synergies is None:
        try:
            from synergy_kin.synergies import default_synergies
        except ImportError as exc:  # the module is optional at this layer
            raise SynergyError(
                f"the default synergy basis is unavailable ({exc}); pass synergies= a basis, "
                "a matrix or an (S, mean) pair"
            ) from None
        synergies = default_synergies()
        label = label or f"default_synergies() ({getattr(synergies, 'name', 'default')})"
    if hasattr(synergies, "for_hand"):
        label = label or str(getattr(synergies, "name", type(synergies).__name__))
    S, mean_arr = synergy_arrays(synergies, hand)
    label = label or f"synergy matrix {S.shape[0]} x {S.shape[1]}"
    return S, mean_arr, label
