"""A synergy argument as arrays: :func:`synergy_arrays`, the one reading of "a basis, a pair
``(S, mean)`` or a matrix" that the Mapper, the Retargeter, the closures and the paper's
experiment accept."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from synergy_kin.errors import SynergyError

if TYPE_CHECKING:
    from synergy_kin.hands.hand import Hand

__all__ = ["synergy_arrays"]

FloatArray = NDArray[np.float64]


def synergy_arrays(synergies: Any, hand: Hand) -> tuple[FloatArray, FloatArray | None]:
    """S (nq, nz) in ``hand``'s joint order and the mean posture, if the argument has one.

    Parameters
    ----------
    synergies
        A basis (anything with ``for_hand``, e.g. :class:`~synergy_kin.SynergyBasis`: its
        rows matched to the hand's joints, its mean kept); a pair ``(S, mean)`` with a 2-D
        ``S``; or a matrix S (``hand.nq`` x nz; a vector is one synergy), no mean.
    hand
        The hand whose joints the rows are.

    Returns
    -------
    S : ndarray, (nq, nz)
        The synergy matrix [rad per synergy unit], finite.
    mean : ndarray, (nq,), or None
        The mean posture [rad], finite.

    Raises
    ------
    SynergyError
        A matrix of the wrong shape or with NaN or inf, or a mean posture of the wrong shape.
    """
    mean: Any = None
    if hasattr(synergies, "for_hand"):
        basis = synergies.for_hand(hand)
        S, mean = basis.S, basis.mean
    elif isinstance(synergies, tuple) and len(synergies) == 2 and np.ndim(synergies[0]) == 2:
        S, mean = synergies
    else:
        S = synergies
    try:
        S = np.array(S, dtype=float)
        mean_arr = None if mean is None else np.array(mean, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise SynergyError(
            "synergies must be a basis, a pair (S, mean) or a matrix of numbers (one row per "
            f"joint of {hand.name})"
        ) from None
    if S.ndim == 1:
        S = S[:, None]
    if S.ndim != 2 or S.shape[0] != hand.nq or S.shape[1] < 1:
        raise SynergyError(
            f"synergy matrix has shape {S.shape}, expected ({hand.nq}, nz): one row per joint "
            f"of {hand.name}"
        )
    if not np.all(np.isfinite(S)):
        raise SynergyError("synergy matrix contains NaN or inf; give finite values")
    if mean_arr is None:
        return S, None
    if mean_arr.shape != (hand.nq,) or not np.all(np.isfinite(mean_arr)):
        raise SynergyError(
            f"mean posture has shape {mean_arr.shape}, expected finite ({hand.nq},): one value "
            f"per joint of {hand.name}"
        )
    return S, mean_arr
