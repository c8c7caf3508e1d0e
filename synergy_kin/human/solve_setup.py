"""What a retargeting's solve is made of, from its settings: the solver, the tracking's damping,
the limits and the tasks besides the tracking (one place where the settings' names become
objects)."""

from __future__ import annotations

from typing import Any, NamedTuple

from synergy_kin.errors import HandError
from synergy_kin.hands.hand import Hand
from synergy_kin.human.config import TRACKING_DAMPING, RetargetConfig
from synergy_kin.human.fidelity import thumb_and_index
from synergy_kin.solvers.damping import DEFAULT_MAX_DAMPING, Damping
from synergy_kin.solvers.limits import Limit, SelfCollisionLimit
from synergy_kin.solvers.solver import Solver, make_solver
from synergy_kin.solvers.tasks import PinchTask

__all__ = ["SolveSetup", "solve_setup"]


class SolveSetup(NamedTuple):
    """A retargeting's solve.

    Attributes
    ----------
    solver
        The one solver (the tracking's and the rate map's).
    damping
        The tracking solve's damping (None: the solver's own).
    limits
        The limits besides the joint limits (the self-collision limit).
    pinch
        The pinch tasks.
    notes
        Why a limit or task asked for is not there.
    """

    solver: Solver
    damping: Damping | None
    limits: tuple[Limit, ...]
    pinch: tuple[PinchTask, ...]
    notes: tuple[str, ...]


def solve_setup(
    robot: Hand, config: RetargetConfig, solver: str | Solver | None, options: dict[str, Any]
) -> SolveSetup:
    """The solve of ``config`` on ``robot``: the solver (an instance given, else by name with
    ``options`` and the config's damping and backend), the tracking damping
    (:data:`~synergy_kin.human.config.TRACKING_DAMPING` for a solver named without a damping:
    it dwarfs the singularity damping, <= max_damping² = 4e-4 m²; the rate map keeps the
    solver's own), the self-collision limit and the pinch where the settings ask for them and
    the robot has the geometry (else a note says why not)."""
    solver_options = dict(options)
    if config.damping is not None:
        solver_options["damping"] = config.damping
    if config.backend is not None:
        solver_options["backend"] = config.backend
    chosen = solver if isinstance(solver, Solver) else config.solver
    made = make_solver(chosen, **solver_options)
    damping = None
    if isinstance(chosen, str) and "damping" not in solver_options:
        damping = Damping(
            TRACKING_DAMPING,
            float(solver_options.get("singular_threshold", 0.0)),
            float(solver_options.get("max_damping", DEFAULT_MAX_DAMPING)),
        )
    limits: list[Limit] = []
    pinch: list[PinchTask] = []
    notes: list[str] = []
    if config.collisions or config.pinch:
        try:
            robot.collision_model()
        except HandError as exc:
            return SolveSetup(made, damping, (), (), (f"no self-collision limit or pinch: {exc}",))
        if config.collisions and made.enforces_limits:
            limits.append(SelfCollisionLimit())
        if config.pinch:
            thumb, index = thumb_and_index(robot)
            if thumb == index:
                notes.append("no pinch: the robot has no thumb and index finger")
            else:
                pinch.append(PinchTask(robot, thumb, index))
    return SolveSetup(made, damping, tuple(limits), tuple(pinch), tuple(notes))
