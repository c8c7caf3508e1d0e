"""Grasp analysis."""

from synergy_kin.grasp.analysis import *  # noqa: F401,F403
