"""The shared wording of counts (synergy_kin._text)."""

from __future__ import annotations

from synergy_kin._text import counted


def test_a_count_is_singular_for_one_only():
    assert counted(1, "finger") == "1 finger"
    assert counted(2, "finger") == "2 fingers" and counted(0, "finger") == "0 fingers"
    assert counted(1, "entry", "entries") == "1 entry"
    assert counted(3, "entry", "entries") == "3 entries"
