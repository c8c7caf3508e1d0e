"""Synergy bases: the matrix S_h and mean posture of a hand, their files, PCA and the default."""

from typing import TYPE_CHECKING

from synergy_kin._lazy import lazy_attributes
from synergy_kin.errors import SynergyWarning

if TYPE_CHECKING:
    from synergy_kin.synergies.basis import (
        SynergyBasis,
    )
    from synergy_kin.synergies.default import (
        DEFAULT_SYNERGIES_PATH,
        default_synergies,
    )
    from synergy_kin.synergies.formats import (
        npz_bytes,
    )
    from synergy_kin.synergies.learn import (
        learn_synergies,
        read_postures,
    )

__getattr__, __dir__ = lazy_attributes(
    __name__,
    {
        "SynergyBasis": "synergy_kin.synergies.basis",
        "DEFAULT_SYNERGIES_PATH": "synergy_kin.synergies.default",
        "default_synergies": "synergy_kin.synergies.default",
        "npz_bytes": "synergy_kin.synergies.formats",
        "learn_synergies": "synergy_kin.synergies.learn",
        "read_postures": "synergy_kin.synergies.learn",
    },
)

__all__ = [
    "SynergyBasis",
    "SynergyWarning",
    "default_synergies",
    "read_postures",
    "learn_synergies",
    "npz_bytes",
    "DEFAULT_SYNERGIES_PATH",
]
