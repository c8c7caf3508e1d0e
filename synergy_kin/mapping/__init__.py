"""The synergy mapping."""

from synergy_kin.mapping.mapper import *  # noqa: F401,F403
from synergy_kin.mapping.trajectory import *  # noqa: F401,F403
