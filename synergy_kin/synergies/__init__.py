"""Synergy bases: the matrix S_h and mean posture of a hand, their files, PCA and the default."""

import lazy_loader

__getattr__, __dir__, __all__ = lazy_loader.attach_stub(__name__, __file__)
