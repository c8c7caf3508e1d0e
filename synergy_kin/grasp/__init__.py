"""Grasp analysis of a compliant, synergy-actuated hand: hard-finger contacts, grasp matrix, the
quasistatic maps, controllable internal forces and the force-closure cost.

The quality measures of section IV of Gioioso et al. are those of SynGrasp 2.2: the linear maps of
``SGquasistaticMaps`` (Prattichizzo, Malvezzi, Bicchi, RSS 2010 / 2011) from a change of the
synergy references to object motion and contact forces, and the force-closure cost of ``SGVcost``
(Bicchi 1995; Gabiccini, Bicchi, Prattichizzo, Malvezzi, Autonomous Robots 31, 2011) minimised over
the internal forces that the synergies can control. The definitions of this package reproduce
SynGrasp's exactly (same signs, same stiffness placement, same penalty function).

Units. Every function is plain linear algebra and works in any consistent unit system: with lengths
in L and forces in F, the contact stiffness ``Ks`` is in F/L, the joint stiffness ``Kq`` in F L/rad,
the synergy stiffness ``Kz`` in F L per synergy unit, ``J`` in L/rad, the moment rows of ``G`` in L,
``fmin``/``fmax``/``k`` in F, and the cost in 1/F^2. The project uses SI (m, N, N/m, N m/rad).
SynGrasp works in millimetres with *numerically* unit stiffnesses (1 N/mm and 1 N mm/rad); the
same physical grasp in SI therefore has ``Ks = 1e3`` N/m and ``Kq = Kz = 1e-3`` N m/rad, and then
gives the same contact-force map ``P`` (N per synergy unit), hence the same internal-force basis,
costs and verdicts. Identity stiffnesses in metres describe a different, physically stiffer-jointed
hand (the ratio of joint to contact compliance changes by 1e6) and give a different ``P``.

Contacts are hard-finger (point contacts with friction): each transmits a 3-D force and no torque,
so the contact-force vector ``lambda`` has 3 entries per contact, contact by contact.

Modules, in the order of the analysis: ``contacts`` (contacts, contact Jacobian), ``grasp_matrix``
(``G`` and its right inverse), ``stiffness``, ``quasistatic`` (the maps of a synergy change),
``subspaces`` (internal forces ``range(P)``, rigid-body motions ``null(P)``), ``force_closure``
(contact forces, constraints, the ``SGVcost`` cost), ``internal_forces`` (its minimisation) and
``analysis`` (the whole chain, :func:`analyse_grasp`).

Grasps made by closing a hand on an object: ``objects`` (:class:`GraspObject`, the one object
of every grasp, as a coal geometry; ``surface``: targets on a sphere's or a box's surface, for
contacts placed on it), ``closing`` (:func:`close_hand` along a synergy direction, contacts from the
geometry; ``remapped``: the mapped synergies recomputed along it), ``object_pose`` (a default
pose where the fingers close; ``pose_search``: the best of several), ``epsilon`` (the
Ferrari–Canny ε) and ``closure_analysis`` (the analysis above on a closure's contacts).
"""

import lazy_loader

__getattr__, __dir__, __all__ = lazy_loader.attach_stub(__name__, __file__)
