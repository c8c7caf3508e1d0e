"""Enclosing spheres and ellipsoids, virtual objects and their A matrices."""

from synergy_kin.objects.enclosing import *  # noqa: F401,F403
from synergy_kin.objects.virtual_object import *  # noqa: F401,F403
