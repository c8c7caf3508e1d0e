"""The synergy basis that ships with the project: the paradigmatic hand's, from simulated grasps.

``scripts/build_default_synergies.py`` writes it (the PCA of the grasp corpus of
``scripts/posture_corpus.py``) to :data:`DEFAULT_SYNERGIES_PATH`, where
:func:`default_synergies` reads it.
"""

from __future__ import annotations

import functools
from pathlib import Path

from synergy_kin.errors import SynergyError
from synergy_kin.synergies.basis import SynergyBasis

__all__ = ["DEFAULT_SYNERGIES_PATH", "default_synergies"]

#: The committed default basis of the paradigmatic hand (``scripts/build_default_synergies.py``).
DEFAULT_SYNERGIES_PATH = Path(__file__).resolve().parent.parent / "data" / "default_synergies.npz"


@functools.lru_cache(maxsize=1)
def default_synergies() -> SynergyBasis:
    """The project's synergy basis of the paradigmatic hand (read once, then cached).

    It is the PCA of the simulated grasps of `scripts/posture_corpus.py`
    (``scripts/build_default_synergies.py`` regenerates it): 20 synergies in the paradigmatic
    hand's joint order, named, with the corpus' mean posture and the explained variance.

    Returns
    -------
    SynergyBasis
        The same object on every call.
    """
    if not DEFAULT_SYNERGIES_PATH.is_file():
        raise SynergyError(
            f"the default synergy file {DEFAULT_SYNERGIES_PATH} is missing; regenerate it with "
            "python scripts/build_default_synergies.py"
        )
    basis = SynergyBasis.load(DEFAULT_SYNERGIES_PATH)
    return basis._replace(source="default synergies (paradigmatic hand, simulated grasps)")
