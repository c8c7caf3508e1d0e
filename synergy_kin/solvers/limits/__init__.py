"""Limits of a solve: the joint box (position limits reachable in one step, velocity limits) and
limits that add rows ``G q̇ <= h`` (:class:`Limit`), such as self-collision avoidance."""

import lazy_loader

__getattr__, __dir__, __all__ = lazy_loader.attach_stub(__name__, __file__)
