"""Limits of a solve: the joint box (position limits reachable in one step, velocity limits) and
limits that add rows ``G q̇ <= h`` (:class:`Limit`), such as self-collision avoidance."""

from synergy_kin.solvers.limits.collision import CollisionStep, SelfCollisionLimit
from synergy_kin.solvers.limits.joint import JointLimits
from synergy_kin.solvers.limits.limit import Limit, LimitStep

__all__ = ["CollisionStep", "JointLimits", "Limit", "LimitStep", "SelfCollisionLimit"]
