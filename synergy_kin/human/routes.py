"""The names of the Retargeter's routes and calibrations (what the command line offers, without
importing the Retargeter)."""

from __future__ import annotations

__all__ = ["ROUTES", "CALIBRATIONS"]

#: The routes of :class:`synergy_kin.Retargeter`.
ROUTES: tuple[str, ...] = ("object", "synergies")
#: The named calibrations (a frame can be given instead).
CALIBRATIONS: tuple[str, ...] = ("reference", "first", "open")
