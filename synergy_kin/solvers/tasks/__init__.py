"""Tasks of a solve, one a module: each gives a least-squares objective from the hand's state."""

import lazy_loader

__getattr__, __dir__, __all__ = lazy_loader.attach_stub(__name__, __file__)
