"""Helpers shared by the tests of synergy_kin.mapping: the human hand and a random synergy basis.

Test modules import :func:`random_synergies` by name and load the ``human`` fixture with
``pytest_plugins = ["mapping_cases"]`` (a fixture imported by name would read as an unused import
shadowed by the test's argument). Not a conftest.py: a second one would shadow the root conftest
that tests import with ``from conftest import ...``. tests/conftest.py registers this module for
assertion rewriting before the tests import it, as pytest expects of a plugin.
"""

from __future__ import annotations

import numpy as np
import pytest

import synergy_kin as sk


@pytest.fixture(scope="module")
def human() -> sk.Hand:
    return sk.load_hand("paradigmatic")


def random_synergies(nq: int, nz: int, seed: int = 7) -> np.ndarray:
    """An orthonormal S_h: the invariant holds for any S, so the test does not need real data."""
    q, _ = np.linalg.qr(np.random.default_rng(seed).normal(size=(nq, nz)))
    return q
