"""Private helpers shared by the tables, Fig. 4 and the report (one definition each)."""

from __future__ import annotations

from typing import Any

import numpy as np

from synergy_kin.hands import Hand, load_hand
from synergy_kin.paper.basis import resolve_synergies
from synergy_kin.paper.parameters import QualityParameters
from synergy_kin.paper.setups import HUMAN_CONTACTS, HUMAN_HAND

__all__ = ["ROBOT_TITLES", "prepare", "replace_parameters"]

#: The robot hands' names in the report's titles.
ROBOT_TITLES = {"modular": "modular hand", "dlr_hit2": "DLR/HIT II hand"}


def prepare(
    params: QualityParameters | None, solver: str | None, synergies: Any, synergy_name: str | None
) -> tuple[QualityParameters, Hand, np.ndarray, np.ndarray | None, str]:
    """The parameters (with a solver override), the human hand on its contacts, its synergies."""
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
