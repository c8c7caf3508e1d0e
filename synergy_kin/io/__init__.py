"""Files at the bottom of the layers: atomic files and directories that replace only
synergy_kin's own outputs, their markers and file heads. It imports nothing but the errors and
the version; the writers of a run's outputs are :mod:`synergy_kin.outputs`, above the library."""

import lazy_loader

__getattr__, __dir__, __all__ = lazy_loader.attach_stub(__name__, __file__)
