"""The synergy mapping: methods behind one interface, the Mapper's state and step loop, the
recorded trajectory.

Methods, registered by name (:func:`method_names`): ``ellipsoid`` (the paper's virtual
ellipsoid), ``sphere`` (the virtual sphere of T-RO 2013 and SynGrasp), and the baselines
``joint_to_joint`` and ``fingertip``. A new method is a :class:`MappingMethod` subclass decorated
with :func:`register_method`.
"""

import lazy_loader

__getattr__, __dir__, __all__ = lazy_loader.attach_stub(__name__, __file__)
