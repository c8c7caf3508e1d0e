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

import lazy_loader

__getattr__, __dir__, __all__ = lazy_loader.attach_stub(__name__, __file__)
