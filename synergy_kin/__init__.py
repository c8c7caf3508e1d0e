"""synergy_kin: map the postural synergies of a human hand onto robotic hands of any kinematics.

The method is the object-based mapping of Gioioso, Salvietti, Malvezzi and Prattichizzo: a virtual
object defined by reference points on the paradigmatic human hand moves and strains along the
synergies, and the robot hand's virtual object is made to do the same, scaled.

The names below are imported on first use (:mod:`synergy_kin._lazy`): ``import synergy_kin`` loads
none of the heavy dependencies (Pinocchio, numba, SciPy, matplotlib) until they are needed.
"""

from typing import TYPE_CHECKING

from synergy_kin._lazy import lazy_attributes as _lazy_attributes
from synergy_kin._version import __version__
from synergy_kin.errors import (
    ConfigurationError,
    FrameError,
    GeometryError,
    HandError,
    HandWarning,
    MappingError,
    OutputError,
    SolverError,
    SynergyError,
    SynergyKinError,
    SynergyKinWarning,
    SynergyWarning,
    UsageError,
)

if TYPE_CHECKING:  # the lazy names, for type checkers
    from synergy_kin.datasets import (
        retarget_many,
    )
    from synergy_kin.grasp import (
        Closure,
        Contacts,
        EpsilonQuality,
        ForceClosureResult,
        GraspAnalysis,
        GraspObject,
        QuasistaticMaps,
        RigidBodyMotions,
        analyse_closure,
        analyse_grasp,
        close_hand,
        contact_jacobian,
        ferrari_canny,
        force_closure_cost,
        grasp_matrix,
        internal_force_basis,
        optimise_internal_forces,
        quasistatic_maps,
        rigid_body_motions,
    )
    from synergy_kin.hands import (
        BUILTIN_HANDS,
        Hand,
        HandConfig,
        ReferencePoint,
        example_robot_data_dir,
        load_hand,
        read_config,
    )
    from synergy_kin.human import (
        Recording,
        RetargetConfig,
        Retargeter,
        read_joint_angles,
        read_keypoints,
    )
    from synergy_kin.mapping import (
        Mapper,
        MappingMethod,
        MappingState,
        Trajectory,
        method_names,
        register_method,
    )
    from synergy_kin.objects import (
        VirtualObject,
    )
    from synergy_kin.solvers import (
        JointLimits,
        Solver,
        make_solver,
        register_solver,
        solver_names,
    )
    from synergy_kin.synergies import (
        SynergyBasis,
        default_synergies,
        learn_synergies,
        read_postures,
    )
    from synergy_kin.warmup import (
        precompile,
    )

#: Where each lazy name lives.
_EXPORTS: dict[str, str] = {
    "precompile": "synergy_kin.warmup",
    "retarget_many": "synergy_kin.datasets.run",
    "Closure": "synergy_kin.grasp",
    "Contacts": "synergy_kin.grasp",
    "EpsilonQuality": "synergy_kin.grasp",
    "GraspObject": "synergy_kin.grasp",
    "analyse_closure": "synergy_kin.grasp",
    "close_hand": "synergy_kin.grasp",
    "ferrari_canny": "synergy_kin.grasp",
    "ForceClosureResult": "synergy_kin.grasp",
    "GraspAnalysis": "synergy_kin.grasp",
    "QuasistaticMaps": "synergy_kin.grasp",
    "RigidBodyMotions": "synergy_kin.grasp",
    "analyse_grasp": "synergy_kin.grasp",
    "contact_jacobian": "synergy_kin.grasp",
    "force_closure_cost": "synergy_kin.grasp",
    "grasp_matrix": "synergy_kin.grasp",
    "internal_force_basis": "synergy_kin.grasp",
    "optimise_internal_forces": "synergy_kin.grasp",
    "quasistatic_maps": "synergy_kin.grasp",
    "rigid_body_motions": "synergy_kin.grasp",
    "BUILTIN_HANDS": "synergy_kin.hands",
    "Hand": "synergy_kin.hands",
    "HandConfig": "synergy_kin.hands",
    "ReferencePoint": "synergy_kin.hands",
    "example_robot_data_dir": "synergy_kin.hands",
    "load_hand": "synergy_kin.hands",
    "read_config": "synergy_kin.hands",
    "Recording": "synergy_kin.human",
    "Retargeter": "synergy_kin.human",
    "RetargetConfig": "synergy_kin.human",
    "read_joint_angles": "synergy_kin.human",
    "read_keypoints": "synergy_kin.human",
    "Mapper": "synergy_kin.mapping",
    "MappingMethod": "synergy_kin.mapping",
    "MappingState": "synergy_kin.mapping",
    "Trajectory": "synergy_kin.mapping",
    "method_names": "synergy_kin.mapping",
    "register_method": "synergy_kin.mapping",
    "VirtualObject": "synergy_kin.objects",
    "JointLimits": "synergy_kin.solvers",
    "Solver": "synergy_kin.solvers",
    "make_solver": "synergy_kin.solvers",
    "register_solver": "synergy_kin.solvers",
    "solver_names": "synergy_kin.solvers",
    "SynergyBasis": "synergy_kin.synergies",
    "default_synergies": "synergy_kin.synergies",
    "learn_synergies": "synergy_kin.synergies",
    "read_postures": "synergy_kin.synergies",
}
#: The subpackages, also reachable as attributes (``synergy_kin.grasp``).
_SUBPACKAGES = (
    "datasets",
    "grasp",
    "hands",
    "human",
    "io",
    "mapping",
    "objects",
    "paper",
    "solvers",
    "synergies",
    "viz",
)
_EXPORTS.update({name: f"synergy_kin.{name}" for name in _SUBPACKAGES})
__getattr__, __dir__ = _lazy_attributes(__name__, _EXPORTS)


__all__ = [
    "BUILTIN_HANDS",
    "Closure",
    "ConfigurationError",
    "Contacts",
    "EpsilonQuality",
    "ForceClosureResult",
    "FrameError",
    "GeometryError",
    "GraspAnalysis",
    "Hand",
    "HandConfig",
    "HandError",
    "HandWarning",
    "JointLimits",
    "Mapper",
    "GraspObject",
    "Recording",
    "RetargetConfig",
    "Retargeter",
    "read_joint_angles",
    "read_keypoints",
    "MappingError",
    "MappingMethod",
    "MappingState",
    "OutputError",
    "QuasistaticMaps",
    "ReferencePoint",
    "RigidBodyMotions",
    "Solver",
    "SolverError",
    "SynergyBasis",
    "SynergyError",
    "SynergyKinError",
    "SynergyKinWarning",
    "SynergyWarning",
    "Trajectory",
    "UsageError",
    "VirtualObject",
    "analyse_closure",
    "analyse_grasp",
    "close_hand",
    "contact_jacobian",
    "default_synergies",
    "example_robot_data_dir",
    "ferrari_canny",
    "force_closure_cost",
    "grasp_matrix",
    "internal_force_basis",
    "learn_synergies",
    "load_hand",
    "make_solver",
    "method_names",
    "optimise_internal_forces",
    "precompile",
    "quasistatic_maps",
    "read_config",
    "read_postures",
    "register_method",
    "register_solver",
    "retarget_many",
    "rigid_body_motions",
    "solver_names",
    "__version__",
]
