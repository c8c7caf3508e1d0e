"""Joint-velocity solvers: ``q̇`` with ``J q̇ ≈ ṗ*`` for the robot's reference points.

One small interface (:class:`Solver`, which declares whether it enforces the joint limits) and a
registry by name (:func:`register_solver`, :func:`make_solver`), with three solvers:

- ``pinv`` (:class:`PinvSolver`): the paper's Moore-Penrose pseudo-inverse;
- ``dls`` (:class:`DlsSolver`): damped least squares, damping raised near singular configurations;
- ``qp`` (:class:`QpSolver`): the DLS objective under the joint limits reachable in one step.

``pinv`` and ``dls`` ignore joint limits; ``qp`` keeps them exactly.
"""

from typing import TYPE_CHECKING

from synergy_kin._lazy import lazy_attributes

if TYPE_CHECKING:
    from synergy_kin.solvers.dls import (
        DlsSolver,
        smallest_singular_value,
    )
    from synergy_kin.solvers.limits import (
        JointLimits,
    )
    from synergy_kin.solvers.pinv import (
        PinvSolver,
    )
    from synergy_kin.solvers.qp import (
        QP_BACKENDS,
        QpSolver,
        qp_backends,
    )
    from synergy_kin.solvers.solver import (
        Solver,
        make_solver,
        register_solver,
        solver_names,
    )

__getattr__, __dir__ = lazy_attributes(
    __name__,
    {
        "Solver": "synergy_kin.solvers.solver",
        "make_solver": "synergy_kin.solvers.solver",
        "register_solver": "synergy_kin.solvers.solver",
        "solver_names": "synergy_kin.solvers.solver",
        "JointLimits": "synergy_kin.solvers.limits",
        "PinvSolver": "synergy_kin.solvers.pinv",
        "DlsSolver": "synergy_kin.solvers.dls",
        "smallest_singular_value": "synergy_kin.solvers.dls",
        "QP_BACKENDS": "synergy_kin.solvers.qp",
        "QpSolver": "synergy_kin.solvers.qp",
        "qp_backends": "synergy_kin.solvers.qp",
    },
)

__all__ = [
    "Solver",
    "register_solver",
    "make_solver",
    "solver_names",
    "JointLimits",
    "PinvSolver",
    "DlsSolver",
    "QpSolver",
    "QP_BACKENDS",
    "qp_backends",
    "smallest_singular_value",
]
