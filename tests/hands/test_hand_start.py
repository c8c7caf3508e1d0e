"""A hand's start configuration (synergy_kin.hands.start): a given start inside the limits, a
documented one away from singularities otherwise."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import ROOT

import synergy_kin as sk


def test_start_outside_limits_raises():
    hand = sk.load_hand("modular")
    with pytest.raises(sk.ConfigurationError, match="outside the joint limits"):
        sk.load_hand("modular", start=hand.upper + 0.1)


def test_plain_urdf_gets_a_documented_start_away_from_singularities():
    hand = sk.load_hand(ROOT / "urdf" / "dlr_hit2.urdf")
    assert any(n.startswith("start configuration:") for n in hand.notes)
    assert any(n.startswith("tip frames:") for n in hand.notes)
    s = np.linalg.svd(hand.jacobian(hand.start), compute_uv=False)
    assert s[hand.generic_rank - 1] >= 1e-2 * s[0]
    assert np.all((hand.start > hand.lower) & (hand.start < hand.upper))
