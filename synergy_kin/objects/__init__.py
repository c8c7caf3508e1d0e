"""Virtual objects: the enclosing sphere and ellipsoid of a hand's reference points, their A
matrices (eq. 11) and the object rates ``A^# ṗ``."""

import lazy_loader

__getattr__, __dir__, __all__ = lazy_loader.attach_stub(__name__, __file__)
