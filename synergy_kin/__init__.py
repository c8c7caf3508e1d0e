"""synergy_kin: map the postural synergies of a human hand onto robotic hands of any kinematics.

The method is the object-based mapping of Gioioso, Salvietti, Malvezzi and Prattichizzo: a virtual
object defined by reference points on the paradigmatic human hand moves and strains along the
synergies, and the robot hand's virtual object is made to do the same, scaled.
"""

from synergy_kin.errors import (
    ConfigurationError,
    FrameError,
    GeometryError,
    HandError,
    MappingError,
    SolverError,
    SynergyError,
    SynergyKinError,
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
from synergy_kin.hands.builtin import BUILTIN_HANDS
from synergy_kin.hands.config import HandConfig, load_hand, read_config
from synergy_kin.hands.hand import Hand, ReferencePoint
from synergy_kin.mapping import MAPPING_METHODS, Mapper, MappingState
from synergy_kin.mapping.trajectory import Trajectory
from synergy_kin.solvers import SOLVERS, make_solver
from synergy_kin.synergies import (
    SynergyBasis,
    SynergyWarning,
    default_synergies,
    learn_synergies,
    read_postures,
)

__version__ = "0.1.0"

__all__ = [
    "Contacts",
    "ForceClosureResult",
    "GraspAnalysis",
    "QuasistaticMaps",
    "RigidBodyMotions",
    "analyse_grasp",
    "contact_jacobian",
    "force_closure_cost",
    "grasp_matrix",
    "internal_force_basis",
    "optimise_internal_forces",
    "quasistatic_maps",
    "rigid_body_motions",
    "BUILTIN_HANDS",
    "ConfigurationError",
    "FrameError",
    "GeometryError",
    "Hand",
    "HandConfig",
    "HandError",
    "MappingError",
    "ReferencePoint",
    "SolverError",
    "SynergyError",
    "SynergyKinError",
    "load_hand",
    "make_solver",
    "MAPPING_METHODS",
    "Mapper",
    "MappingState",
    "SOLVERS",
    "SynergyBasis",
    "SynergyWarning",
    "default_synergies",
    "learn_synergies",
    "read_postures",
    "Trajectory",
    "read_config",
    "__version__",
]
