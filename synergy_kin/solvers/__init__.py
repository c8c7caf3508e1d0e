"""Joint-velocity solvers."""

from synergy_kin.solvers.solver import *  # noqa: F401,F403
