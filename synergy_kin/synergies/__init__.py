"""Synergy bases."""

from synergy_kin.synergies.basis import *  # noqa: F401,F403
from synergy_kin.synergies.basis import DEFAULT_SYNERGIES_PATH, npz_bytes  # noqa: F401
