"""The routes of a retargeting, one a module: how a frame of the human hand becomes the human
points (:class:`~synergy_kin.human.routes.route.Route`), registered by name
(:mod:`synergy_kin.human.routes.registry`)."""

from synergy_kin.human.routes.registry import BUILTIN_ROUTES, ROUTES, route_class, route_names

__all__ = ["BUILTIN_ROUTES", "ROUTES", "route_class", "route_names"]
