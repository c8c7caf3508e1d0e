"""The outputs of a run: the directories of a mapping (``mapping``), a retargeting (``retarget``)
and a grasp (``grasp``), their plots (``plots``, ``grasp_plot``) and the overlay video of a
tracked hand (``overlay``). Each is written atomically through :mod:`synergy_kin.io`."""

import lazy_loader

__getattr__, __dir__, __all__ = lazy_loader.attach_stub(__name__, __file__)
