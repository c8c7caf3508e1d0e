"""synergy_kin: map the postural synergies of a human hand onto robotic hands of any kinematics.

The method is the object-based mapping of Gioioso, Salvietti, Malvezzi and Prattichizzo: a virtual
object defined by reference points on the paradigmatic human hand moves and strains along the
synergies, and the robot hand's virtual object is made to do the same, scaled.
"""

from importlib import metadata as _metadata

from synergy_kin._kernels.warmup import precompile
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
from synergy_kin.grasp import (
    Contacts,
    ForceClosureResult,
    GraspAnalysis,
    QuasistaticMaps,
    RigidBodyMotions,
    analyse_grasp,
    contact_jacobian,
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
from synergy_kin.human import Recording, Retargeter, read_joint_angles, read_keypoints
from synergy_kin.mapping import (
    Mapper,
    MappingMethod,
    MappingState,
    Trajectory,
    method_names,
    register_method,
)
from synergy_kin.objects import VirtualObject
from synergy_kin.solvers import JointLimits, Solver, make_solver, register_solver, solver_names
from synergy_kin.synergies import SynergyBasis, default_synergies, learn_synergies, read_postures

try:
    __version__ = _metadata.version("synergy_kin")
except _metadata.PackageNotFoundError:  # a source tree that was never installed
    __version__ = "0+unknown"

__all__ = [
    "BUILTIN_HANDS",
    "ConfigurationError",
    "Contacts",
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
    "Recording",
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
    "analyse_grasp",
    "contact_jacobian",
    "default_synergies",
    "example_robot_data_dir",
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
    "rigid_body_motions",
    "solver_names",
    "__version__",
]
