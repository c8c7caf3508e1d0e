"""What the tables, Fig. 4 and the report share: their inputs resolved once, the hands' titles."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from synergy_kin.hands import Hand, load_hand
from synergy_kin.paper.basis import resolve_synergies
from synergy_kin.paper.parameters import QualityParameters
from synergy_kin.paper.setups import HUMAN_CONTACTS, HUMAN_HAND

__all__ = ["ROBOT_TITLES", "format_vector", "prepare", "replace_parameters"]

#: The robot hands' names in the report's titles.
ROBOT_TITLES = {"modular": "modular hand", "dlr_hit2": "DLR/HIT II hand"}


def prepare(
    params: QualityParameters | None, solver: str | None, synergies: Any, synergy_name: str | None
) -> tuple[QualityParameters, Hand, np.ndarray, np.ndarray | None, str]:
    """The parameters (with a solver override), the human hand on its contacts, its synergies.

    Parameters
    ----------
    params : QualityParameters, optional
        Default SynGrasp's.
    solver : str, optional
        Overrides ``params.solver``.
    synergies
        The synergy basis (:func:`~synergy_kin.paper.resolve_synergies`).
    synergy_name : str, optional
        Its label.

    Returns
    -------
    params : QualityParameters
    human : Hand
        The paradigmatic hand, its reference points the human contacts.
    S_h : ndarray, (human nq, nz)
        Its synergy matrix [rad per synergy unit].
    mean : ndarray, (human nq,), or None
        The basis's mean posture [rad].
    label : str
        The basis's label.
    """
    params = params or QualityParameters()
    if solver is not None:
        params = replace_parameters(params, solver=solver)
    human = load_hand(HUMAN_HAND, reference_points=list(HUMAN_CONTACTS))
    S_h, mean, label = resolve_synergies(synergies, human, synergy_name)
    return params, human, S_h, mean, label


def replace_parameters(params: QualityParameters, **changes: Any) -> QualityParameters:
    """``params`` with some fields changed, validated again."""
    values = params.as_dict()
    values.update(changes)
    return QualityParameters(**values)


def format_vector(values: ArrayLike, digits: int = 4) -> str:
    """``[a, b, ...]`` with ``digits`` decimals: a vector in the report's text."""
    return "[" + ", ".join(f"{v:.{digits}f}" for v in np.asarray(values).reshape(-1)) + "]"
