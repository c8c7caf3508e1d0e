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

from typing import TYPE_CHECKING

from synergy_kin._lazy import lazy_attributes
from synergy_kin._math import skew

# imported now, not lazily: the function shares its module's name, and a later import of the
# module would otherwise bind the package's attribute to the module (numpy only)
from synergy_kin.grasp.grasp_matrix import grasp_matrix, grasp_pinv

if TYPE_CHECKING:
    from synergy_kin.grasp.analysis import (
        GraspAnalysis,
        analyse_grasp,
    )
    from synergy_kin.grasp.closing import (
        Closure,
        GeometricContacts,
        close_hand,
    )
    from synergy_kin.grasp.closure_analysis import (
        analyse_closure,
        closure_jacobian,
    )
    from synergy_kin.grasp.contacts import (
        Contacts,
        contact_jacobian,
        hard_finger_contacts,
    )
    from synergy_kin.grasp.epsilon import (
        EpsilonQuality,
        ferrari_canny,
        primitive_wrenches,
    )
    from synergy_kin.grasp.force_closure import (
        contact_constraints,
        contact_forces,
        force_closure_cost,
        penalty,
    )
    from synergy_kin.grasp.internal_forces import (
        ForceClosureResult,
        optimise_internal_forces,
    )
    from synergy_kin.grasp.object_pose import (
        default_object_pose,
    )
    from synergy_kin.grasp.objects import (
        GraspObject,
        parse_object,
    )
    from synergy_kin.grasp.pose_search import (
        PoseSearch,
        search_object_pose,
    )
    from synergy_kin.grasp.quasistatic import (
        QuasistaticMaps,
        quasistatic_maps,
    )
    from synergy_kin.grasp.remapped import (
        RemappedSynergies,
    )
    from synergy_kin.grasp.stiffness import (
        stiffness_matrix,
    )
    from synergy_kin.grasp.subspaces import (
        RANK_RTOL,
        RigidBodyMotions,
        internal_force_basis,
        rigid_body_motions,
    )

__getattr__, __dir__ = lazy_attributes(
    __name__,
    {
        "GraspAnalysis": "synergy_kin.grasp.analysis",
        "analyse_grasp": "synergy_kin.grasp.analysis",
        "Closure": "synergy_kin.grasp.closing",
        "GeometricContacts": "synergy_kin.grasp.closing",
        "close_hand": "synergy_kin.grasp.closing",
        "analyse_closure": "synergy_kin.grasp.closure_analysis",
        "closure_jacobian": "synergy_kin.grasp.closure_analysis",
        "EpsilonQuality": "synergy_kin.grasp.epsilon",
        "ferrari_canny": "synergy_kin.grasp.epsilon",
        "primitive_wrenches": "synergy_kin.grasp.epsilon",
        "default_object_pose": "synergy_kin.grasp.object_pose",
        "GraspObject": "synergy_kin.grasp.objects",
        "parse_object": "synergy_kin.grasp.objects",
        "Contacts": "synergy_kin.grasp.contacts",
        "contact_jacobian": "synergy_kin.grasp.contacts",
        "hard_finger_contacts": "synergy_kin.grasp.contacts",
        "contact_constraints": "synergy_kin.grasp.force_closure",
        "contact_forces": "synergy_kin.grasp.force_closure",
        "force_closure_cost": "synergy_kin.grasp.force_closure",
        "penalty": "synergy_kin.grasp.force_closure",
        "ForceClosureResult": "synergy_kin.grasp.internal_forces",
        "optimise_internal_forces": "synergy_kin.grasp.internal_forces",
        "RemappedSynergies": "synergy_kin.grasp.remapped",
        "PoseSearch": "synergy_kin.grasp.pose_search",
        "search_object_pose": "synergy_kin.grasp.pose_search",
        "QuasistaticMaps": "synergy_kin.grasp.quasistatic",
        "quasistatic_maps": "synergy_kin.grasp.quasistatic",
        "stiffness_matrix": "synergy_kin.grasp.stiffness",
        "RANK_RTOL": "synergy_kin.grasp.subspaces",
        "RigidBodyMotions": "synergy_kin.grasp.subspaces",
        "internal_force_basis": "synergy_kin.grasp.subspaces",
        "rigid_body_motions": "synergy_kin.grasp.subspaces",
    },
)

__all__ = [
    "RANK_RTOL",
    "Contacts",
    "QuasistaticMaps",
    "RemappedSynergies",
    "PoseSearch",
    "search_object_pose",
    "RigidBodyMotions",
    "ForceClosureResult",
    "GraspAnalysis",
    "skew",
    "hard_finger_contacts",
    "grasp_matrix",
    "grasp_pinv",
    "contact_jacobian",
    "stiffness_matrix",
    "quasistatic_maps",
    "internal_force_basis",
    "rigid_body_motions",
    "contact_forces",
    "contact_constraints",
    "penalty",
    "force_closure_cost",
    "optimise_internal_forces",
    "analyse_grasp",
    "Closure",
    "GeometricContacts",
    "close_hand",
    "analyse_closure",
    "closure_jacobian",
    "EpsilonQuality",
    "ferrari_canny",
    "primitive_wrenches",
    "default_object_pose",
    "GraspObject",
    "parse_object",
]
