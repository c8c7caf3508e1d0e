"""Synergy bases: the matrix S_h and mean posture of a hand, their files, PCA and the default."""

from synergy_kin.errors import SynergyWarning
from synergy_kin.synergies.basis import SynergyBasis
from synergy_kin.synergies.default import DEFAULT_SYNERGIES_PATH, default_synergies
from synergy_kin.synergies.formats import npz_bytes
from synergy_kin.synergies.learn import learn_synergies, read_postures

__all__ = [
    "SynergyBasis",
    "SynergyWarning",
    "default_synergies",
    "read_postures",
    "learn_synergies",
    "npz_bytes",
    "DEFAULT_SYNERGIES_PATH",
]
