"""Solvers by name, what they declare they enforce, and options that would be dropped."""

from __future__ import annotations

import numpy as np
import pytest

import synergy_kin as sk
from synergy_kin.solvers import DlsSolver, Solver, make_solver, register_solver, solver_names
from synergy_kin.solvers.solver import Solved


@register_solver
class ClippedPinv(Solver):
    """A user's solver that enforces the limits by clipping the pseudo-inverse step."""

    name = "test_clipped_pinv"
    enforces_limits = True

    def matrix(self, J: np.ndarray, rank: int | None = None) -> np.ndarray:
        return np.linalg.pinv(J)

    def problem(self, J, e, rank=None, damping=None, box=None):  # noqa: ANN001
        assert box is not None
        return Solved(np.clip(self.matrix(J) @ e, *box))


def test_options_with_a_solver_instance_are_an_error():
    with pytest.raises(sk.SolverError, match="damping"):
        make_solver(DlsSolver(), damping=0.5)
    solver = DlsSolver(damping=0.5)
    assert make_solver(solver) is solver


def test_registered_solvers_are_made_by_name():
    assert {"pinv", "dls", "qp", "test_clipped_pinv"} <= set(solver_names())
    assert isinstance(make_solver("test_clipped_pinv"), ClippedPinv)
    with pytest.raises(sk.SolverError, match="unknown solver"):
        make_solver("no_such_solver")


@pytest.mark.parametrize("method", ["joint_to_joint", "ellipsoid"])
def test_a_users_solver_that_enforces_limits_gets_them_kept(method):
    """The Mapper asks what a solver enforces, not its name: a user's limit-enforcing solver
    keeps the robot inside its limits on a motion that runs far past them."""
    human, robot = sk.load_hand("paradigmatic"), sk.load_hand("modular")
    table = {name: "index_j2" for name in robot.joint_names}
    options = {"joint_to_joint": table} if method == "joint_to_joint" else {}
    mapper = sk.Mapper(human, robot, method, "test_clipped_pinv", **options)
    zdot = np.zeros(mapper.nz)
    zdot[0] = 50.0  # far beyond the joint ranges within the run
    traj = mapper.run(zdot, duration=0.5, dt=0.01)
    assert np.all(traj.q_r >= robot.lower - 1e-12) and np.all(traj.q_r <= robot.upper + 1e-12)
    free = sk.Mapper(human, robot, method, "pinv", **options).run(zdot, 0.5, 0.01)
    assert np.any(free.q_r > robot.upper + 1e-6) or np.any(free.q_r < robot.lower - 1e-6)
