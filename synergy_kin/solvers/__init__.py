"""Joint-velocity solves: tasks and limits at a hand's state, solved by a solver.

One entry, :func:`solve` (pink's and mink's ``solve_ik``): a
:class:`~synergy_kin.hands.state.HandState`, tasks (:mod:`synergy_kin.solvers.tasks`: tracking,
points, shape, posture, damping, velocity, pinch), limits (:mod:`synergy_kin.solvers.limits`: the
joint box, self-collision), a step and a solver. Solvers are registered by name
(:func:`register_solver`, :func:`make_solver`):

- ``pinv`` (:class:`PinvSolver`): the paper's Moore-Penrose pseudo-inverse;
- ``dls`` (:class:`DlsSolver`): damped least squares, damping raised near singular configurations;
- ``qp`` (:class:`QpSolver`): the DLS objective under the joint box and the limits' rows.

``pinv`` and ``dls`` ignore limits; ``qp`` keeps them exactly.
"""

from typing import TYPE_CHECKING

from synergy_kin._lazy import lazy_attributes

if TYPE_CHECKING:
    from synergy_kin.solvers.damping import Damping, smallest_singular_value
    from synergy_kin.solvers.dls import DlsSolver
    from synergy_kin.solvers.limits import JointLimits, Limit, SelfCollisionLimit
    from synergy_kin.solvers.pinv import PinvSolver
    from synergy_kin.solvers.qp import QP_BACKENDS, QpSolver, qp_backends
    from synergy_kin.solvers.solve import Solution, solve
    from synergy_kin.solvers.solver import (
        Solver,
        make_solver,
        register_solver,
        solver_names,
    )
    from synergy_kin.solvers.tasks import Task

__getattr__, __dir__ = lazy_attributes(
    __name__,
    {
        "Damping": "synergy_kin.solvers.damping",
        "smallest_singular_value": "synergy_kin.solvers.damping",
        "DlsSolver": "synergy_kin.solvers.dls",
        "JointLimits": "synergy_kin.solvers.limits",
        "Limit": "synergy_kin.solvers.limits",
        "SelfCollisionLimit": "synergy_kin.solvers.limits",
        "PinvSolver": "synergy_kin.solvers.pinv",
        "QP_BACKENDS": "synergy_kin.solvers.qp",
        "QpSolver": "synergy_kin.solvers.qp",
        "qp_backends": "synergy_kin.solvers.qp",
        "Solution": "synergy_kin.solvers.solve",
        "solve": "synergy_kin.solvers.solve",
        "Solver": "synergy_kin.solvers.solver",
        "make_solver": "synergy_kin.solvers.solver",
        "register_solver": "synergy_kin.solvers.solver",
        "solver_names": "synergy_kin.solvers.solver",
        "Task": "synergy_kin.solvers.tasks",
    },
)

__all__ = [
    "Damping",
    "DlsSolver",
    "JointLimits",
    "Limit",
    "PinvSolver",
    "QP_BACKENDS",
    "QpSolver",
    "SelfCollisionLimit",
    "Solution",
    "Solver",
    "Task",
    "make_solver",
    "qp_backends",
    "register_solver",
    "smallest_singular_value",
    "solve",
    "solver_names",
]
