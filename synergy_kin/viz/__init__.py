"""Browser view."""

from synergy_kin.viz.scene import *  # noqa: F401,F403
