"""The synergy mapping: methods behind one interface, the Mapper's state and step loop, the
recorded trajectory.

Methods, registered by name (:func:`method_names`): ``ellipsoid`` (the paper's virtual
ellipsoid), ``sphere`` (the virtual sphere of T-RO 2013 and SynGrasp), and the baselines
``joint_to_joint`` and ``fingertip``. A new method is a :class:`MappingMethod` subclass decorated
with :func:`register_method`.
"""

from typing import TYPE_CHECKING

from synergy_kin._lazy import lazy_attributes

if TYPE_CHECKING:
    from synergy_kin.mapping.fingertip import (
        Fingertip,
    )
    from synergy_kin.mapping.joint_to_joint import (
        JointToJoint,
        joint_to_joint_matrix,
    )
    from synergy_kin.mapping.mapper import (
        Mapper,
    )
    from synergy_kin.mapping.method import (
        MappingMethod,
        method_class,
        method_names,
        register_method,
    )
    from synergy_kin.mapping.object_mapping import (
        EllipsoidMapping,
        ObjectMapping,
        SphereMapping,
    )
    from synergy_kin.mapping.state import (
        MappingState,
    )
    from synergy_kin.mapping.trajectory import (
        ARRAY_KEYS,
        FIELDS,
        Trajectory,
        field_shape,
    )

__getattr__, __dir__ = lazy_attributes(
    __name__,
    {
        "MappingMethod": "synergy_kin.mapping.method",
        "method_class": "synergy_kin.mapping.method",
        "method_names": "synergy_kin.mapping.method",
        "register_method": "synergy_kin.mapping.method",
        "EllipsoidMapping": "synergy_kin.mapping.object_mapping",
        "ObjectMapping": "synergy_kin.mapping.object_mapping",
        "SphereMapping": "synergy_kin.mapping.object_mapping",
        "JointToJoint": "synergy_kin.mapping.joint_to_joint",
        "joint_to_joint_matrix": "synergy_kin.mapping.joint_to_joint",
        "Fingertip": "synergy_kin.mapping.fingertip",
        "MappingState": "synergy_kin.mapping.state",
        "ARRAY_KEYS": "synergy_kin.mapping.trajectory",
        "FIELDS": "synergy_kin.mapping.trajectory",
        "Trajectory": "synergy_kin.mapping.trajectory",
        "field_shape": "synergy_kin.mapping.trajectory",
        "Mapper": "synergy_kin.mapping.mapper",
    },
)

__all__ = [
    "MappingMethod",
    "register_method",
    "method_names",
    "method_class",
    "ObjectMapping",
    "EllipsoidMapping",
    "SphereMapping",
    "JointToJoint",
    "joint_to_joint_matrix",
    "Fingertip",
    "MappingState",
    "Mapper",
    "Trajectory",
    "FIELDS",
    "ARRAY_KEYS",
    "field_shape",
]
