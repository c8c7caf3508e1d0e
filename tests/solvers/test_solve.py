"""The one solve (synergy_kin.solvers.solve): tasks stacked, limits' boxes and rows, rows that
cannot be met reported, a subspace of the joint velocities, and the tasks' objectives."""

from __future__ import annotations

import numpy as np
import pytest

import synergy_kin as sk
from synergy_kin.hands.state import HandState
from synergy_kin.solvers import JointLimits, make_solver, solve
from synergy_kin.solvers.limits import Limit, LimitStep
from synergy_kin.solvers.limits.box import BoxLimit
from synergy_kin.solvers.problem import Constraint
from synergy_kin.solvers.tasks import DampingTask, PointsTask, PostureTask, ShapeTask

DT = 0.01


@pytest.fixture(scope="module")
def hand():
    return sk.load_hand("allegro_right")


class Rows(Limit):
    """A limit of fixed rows ``G q̇ <= h``, given at the first solve."""

    def __init__(self, G: np.ndarray, h: np.ndarray) -> None:
        self.rows = Constraint(G, h)

    def step(self, state, dt):  # noqa: ANN001
        return LimitStep(rows=self.rows)


def test_the_joint_limits_are_the_qps_box(hand):
    state = HandState(hand, hand.start)
    joints = JointLimits(hand.lower, hand.upper, 0.5 * hand.velocity_limit)
    task = PointsTask(state.points + 0.05)  # far: the box binds
    qp = make_solver("qp")
    solution = solve(state, [task], [joints], DT, qp)
    lb, ub = joints.step_bounds(state.q, DT)
    assert np.all(solution.qdot >= lb) and np.all(solution.qdot <= ub)
    assert np.any(np.isclose(solution.qdot, ub) | np.isclose(solution.qdot, lb))
    direct = qp.problem(state.jacobian, task.error(state) / DT, box=(lb, ub)).solve()
    np.testing.assert_array_equal(solution.qdot, direct)
    assert solution.rounds == 1 and solution.feasible
    # the step ends inside the position limits, clipped by the joint limits' step
    q = solution.integrate(state.q, DT)
    assert np.all(q >= hand.lower) and np.all(q <= hand.upper)


def test_rows_that_the_box_cannot_meet_are_reported_and_the_box_kept(hand):
    state = HandState(hand, hand.start)
    joints = JointLimits(hand.lower, hand.upper, hand.velocity_limit)
    lb, ub = joints.step_bounds(state.q, DT)
    # q̇_0 >= ub_0 + 1 [rad/s]: outside the box
    impossible = Rows(-np.eye(hand.nq)[:1], np.array([-(ub[0] + 1.0)]))
    task = PointsTask(state.points + 1e-3)
    qp = make_solver("qp")
    solution = solve(state, [task], [joints, impossible], DT, qp)
    assert not solution.feasible
    np.testing.assert_array_equal(solution.qdot, solve(state, [task], [joints], DT, qp).qdot)
    # a solver that keeps no rows never finds them infeasible
    assert solve(state, [task], [joints, impossible], DT, make_solver("dls")).feasible


def test_a_subspace_solves_for_the_synergy_rates_and_keeps_the_box_as_rows(hand):
    """``q̇ = S ż``: the solution is the least-squares one in ż (damped), and a box on q̇ is kept
    as rows once the free solution leaves it."""
    rng = np.random.default_rng(4)
    S = rng.normal(size=(hand.nq, 3))
    state = HandState(hand, hand.start)
    task = PointsTask(state.points + rng.normal(scale=0.01, size=state.points.shape))
    qp, lam = make_solver("qp"), 1e-3
    damping = sk.solvers.Damping.constant(lam)
    free = solve(state, [task], [], 1.0, qp, damping=damping, subspace=S)
    A, e = state.jacobian @ S, task.error(state)
    expected = np.linalg.solve(A.T @ A + lam**2 * np.eye(3), A.T @ e)
    np.testing.assert_allclose(free.variables, expected, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(free.qdot, S @ free.variables, rtol=0, atol=1e-15)
    assert free.rounds == 1
    # a box the free step leaves: its rows are added, and the step keeps them (daqp's 1e-6)
    bound = 0.5 * np.abs(free.qdot).max()
    box = BoxLimit(np.full(hand.nq, -bound), np.full(hand.nq, bound))
    kept = solve(state, [task], [box], 1.0, qp, damping=damping, subspace=S)
    assert kept.rounds == 2 and kept.feasible
    assert np.abs(kept.qdot).max() <= bound + 1e-6
    # a box it does not leave: one round, the free solution
    wide = BoxLimit(np.full(hand.nq, -10 * bound), np.full(hand.nq, 10 * bound))
    same = solve(state, [task], [wide], 1.0, qp, damping=damping, subspace=S)
    assert same.rounds == 1
    np.testing.assert_array_equal(same.variables, free.variables)


def test_the_corrections_run_in_the_limits_order(hand):
    order: list[str] = []

    class Marks(Limit):
        def __init__(self, name: str) -> None:
            self.name = name

        def step(self, state, dt):  # noqa: ANN001
            limit = self

            class Step(LimitStep):
                def correct(self, q_from, q_to):  # noqa: ANN001
                    order.append(limit.name)
                    return q_to + 1.0

            return Step()

    state = HandState(hand, hand.start)
    solution = solve(state, [DampingTask()], [Marks("a"), Marks("b")], DT, make_solver("qp"))
    q = solution.integrate(state.q, DT)
    assert order == ["a", "b"]
    np.testing.assert_allclose(q, state.q + DT * solution.qdot + 2.0)


def test_the_shape_task_leaves_the_offset_free(hand):
    """Targets moved as a whole give the same step; each misfit's mean is the offset."""
    rng = np.random.default_rng(5)
    state = HandState(hand, hand.start)
    targets = state.points + rng.normal(scale=0.005, size=state.points.shape)
    dls = make_solver("dls")
    one = solve(state, [ShapeTask(targets)], [], 1.0, dls).qdot
    moved = solve(state, [ShapeTask(targets + [0.1, -0.2, 0.3])], [], 1.0, dls).qdot
    np.testing.assert_allclose(one, moved, rtol=1e-9, atol=1e-12)
    shape, offset = ShapeTask(targets).misfit(state)
    np.testing.assert_allclose(shape.mean(axis=0), 0.0, atol=1e-15)
    np.testing.assert_allclose(offset, (state.points - targets).mean(axis=0), atol=1e-15)


def test_the_shape_tasks_rows_are_its_misfits_derivative(hand):
    """Finite differences of the shape misfit (points less their mean misfit) against the task's
    rows, whose target is minus the misfit."""
    rng = np.random.default_rng(6)
    q = rng.uniform(hand.lower, hand.upper)
    targets = rng.normal(scale=0.05, size=(hand.n_points, 3))
    task, state = ShapeTask(targets), HandState(hand, q)
    objective = task.objective(state, 1.0)
    assert objective is not None
    np.testing.assert_array_equal(objective.e, -task.misfit(state)[0].reshape(-1))
    h = 1e-6
    for j in range(hand.nq):
        dq = np.zeros(hand.nq)
        dq[j] = h
        plus = task.misfit(HandState(hand, q + dq))[0]
        minus = task.misfit(HandState(hand, q - dq))[0]
        # central differences: O(h²) of the second derivative (~0.1 m/rad²) plus rounding
        np.testing.assert_allclose(
            (plus - minus).reshape(-1) / (2 * h), objective.J[:, j], rtol=0, atol=1e-8
        )


def test_the_posture_and_damping_tasks(hand):
    state = HandState(hand, hand.start)
    middle = 0.5 * (hand.lower + hand.upper)
    posture = PostureTask(middle, 2.0).objective(state, 0.5)
    assert posture is not None and posture.weight == 2.0
    np.testing.assert_array_equal(posture.J, np.eye(hand.nq))
    np.testing.assert_allclose(posture.e, (middle - hand.start) / 0.5)
    # alone, a posture task reaches its posture in one step of a lightly damped solve
    step = solve(state, [PostureTask(middle)], [], 1.0, make_solver("dls", damping=1e-6)).qdot
    np.testing.assert_allclose(hand.start + step, middle, atol=1e-9)
    damping = DampingTask(3.0).objective(state, DT)
    assert damping is not None and damping.weight == 3.0 and not damping.e.any()


def test_an_undamped_singular_subspace_solve_gives_a_minimum_or_says_so(hand):
    """Two equal synergies and no damping: P x = -c is singular; the backend's minimum is taken
    (its cost the least-squares one), or the solver says it found none; numpy's LinAlgError
    never escapes."""
    rng = np.random.default_rng(5)
    column = rng.normal(size=(hand.nq, 1))
    S = np.hstack([column, column])
    state = HandState(hand, hand.start)
    task = PointsTask(state.points + rng.normal(scale=0.01, size=state.points.shape))
    A, e = state.jacobian @ S, task.error(state)
    best = np.linalg.lstsq(A, e, rcond=None)[0]
    try:
        found = solve(state, [task], [], 1.0, make_solver("qp"),
                      damping=sk.solvers.Damping.constant(0.0), subspace=S)  # fmt: skip
    except sk.errors.SolverError as error:
        assert "found no solution" in str(error)
    else:
        cost = np.sum((A @ found.variables - e) ** 2)
        assert cost <= np.sum((A @ best - e) ** 2) * (1 + 1e-6) + 1e-12
