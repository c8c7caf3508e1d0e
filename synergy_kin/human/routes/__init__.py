"""The routes of a retargeting, one a module: how a frame of the human hand becomes the human
points (:class:`~synergy_kin.human.routes.route.Route`), registered by name
(:mod:`synergy_kin.human.routes.registry`)."""

import lazy_loader

__getattr__, __dir__, __all__ = lazy_loader.attach_stub(__name__, __file__)
