"""The self-collision limit: rows the QP keeps, so that fingers driven into each other stop at the
margin (coal's distance after every step), where the same drive without it goes through."""

from __future__ import annotations

import numpy as np
import pytest

import synergy_kin as sk
from synergy_kin.errors import SolverError
from synergy_kin.hands.state import HandState
from synergy_kin.solvers import JointLimits, make_solver, solve
from synergy_kin.solvers.limits import Limit, LimitStep, SelfCollisionLimit
from synergy_kin.solvers.tasks import DampingTask, PointsTask

DT = 1.0 / 30.0


class AllAtOnce(Limit):
    """A limit's every row given to the first solve (no rows generated, no step check)."""

    needs_collisions = True

    def __init__(self, limit: SelfCollisionLimit) -> None:
        self.limit = limit

    def step(self, state, dt):  # noqa: ANN001
        return LimitStep(rows=self.limit.step(state, dt).rest())


def _drive(hand, q, use_limit, steps=45, generated=False):
    """Every reference point pulled to their common centroid from ``q``; the smallest distance
    between fingers over the motion [m] (every pair, from coal), and the steps whose rows could
    not be met. ``generated``: the limit's rows added as each solution needs them, else all at
    once."""
    solver = make_solver("qp", damping=0.3, singular_threshold=0.0)
    limits = [JointLimits(hand.lower, hand.upper, hand.velocity_limit)]
    if use_limit:
        limits.append(SelfCollisionLimit() if generated else AllAtOnce(SelfCollisionLimit()))
    state = HandState(hand, q, collisions=True)
    task = PointsTask(np.tile(state.points.mean(axis=0), (hand.n_points, 1)))
    low, infeasible = np.inf, 0
    for _ in range(steps):
        solution = solve(state, [task], limits, DT, solver)
        infeasible += not solution.feasible
        state.update(np.clip(state.q + DT * solution.qdot, hand.lower, hand.upper))
        low = min(low, state.near_pairs(1.0)[1].min())  # distances(1.0)'s, witness points aside
    return low, infeasible


@pytest.mark.parametrize("name", ["allegro_right", "dlr_hit2"])
def test_fingers_driven_into_each_other_stop_at_the_margin(name):
    hand = sk.load_hand(name)
    rng = np.random.default_rng(0)
    for _ in range(3):
        while True:  # a random posture with the fingers apart
            q = rng.uniform(hand.lower, hand.upper)
            if min(_near(hand, q).values()) > 2e-3:
                break
        without, _ = _drive(hand, q, False)
        for generated in (False, True):
            with_limit, infeasible = _drive(hand, q, True, generated=generated)
            # the margin (1 mm) less what the linearised step misses: a fraction of a
            # micrometre per step here (coal's distance to 1e-9 m)
            assert with_limit >= SelfCollisionLimit().margin - 5e-5, with_limit
            assert infeasible == 0
        assert without < -1e-3  # the same drive without the limit goes through


def test_the_rows_are_the_velocity_damper():
    """Each row is ``-d(distance)/dq`` and its bound ``gain (d - margin) / dt``, with the round
    shapes' own gain for a pair of them."""
    hand = sk.load_hand("allegro_right")
    q = hand.start.copy()
    state = HandState(hand, q, collisions=True)
    limit = SelfCollisionLimit(reach=1.0, margin=1e-3, gain=0.25, smooth_gain=0.75)
    rows = limit.step(state, DT).rest()
    near = state.distances(1.0)
    assert state.collision is not None
    smooth = state.collision.smooth_pairs
    assert smooth.any() and not smooth.all()  # the tips' spheres and the links' boxes
    assert rows is not None and rows.G.shape == (len(near), hand.nq)
    for i, pd in enumerate(near):
        # coal starts each query from the last one's GJK guess: witness points agree to its
        # tolerance (1e-9 m), rows to that times the joints' lever arms
        np.testing.assert_allclose(rows.G[i], -state.distance_jacobian(pd), rtol=0, atol=1e-8)
        gain = 0.75 if smooth[pd.pair] else 0.25
        # h is (d - margin) gain / dt: d to coal's 1e-9 m, over dt
        assert rows.h[i] == pytest.approx(gain * (pd.distance - 1e-3) / DT, abs=1e-7)
    close = SelfCollisionLimit(reach=0.0).step(state, DT).rest()  # bounding spheres overlapping
    assert close is None or close.G.shape[0] < rows.G.shape[0]


@pytest.mark.parametrize("name", ["allegro_right", "dlr_hit2"])
def test_rows_added_as_the_solution_needs_them_give_the_solve_with_all_rows(name):
    """Row generation on postures with fingers within 10 mm: the rows left out hold at its
    solution, which is the solve given every row at once, and it leaves rows out."""
    hand = sk.load_hand(name)
    rng = np.random.default_rng(3)
    solver = make_solver("qp", damping=0.3, singular_threshold=0.0)
    joints = JointLimits(hand.lower, hand.upper, hand.velocity_limit)
    limit = SelfCollisionLimit()  # one instance for every solve: it keeps nothing of a step
    left_out = 0
    for _ in range(8):
        q = _postures(hand, rng, lambda d: 0.0 < d < 0.01)
        state = HandState(hand, q, collisions=True)
        task = PointsTask(np.tile(state.points.mean(axis=0), (hand.n_points, 1)))
        e = task.error(state) / DT
        every_step = limit.step(state, DT)
        every = every_step.rest()
        assert every is not None
        full = solve(state, [task], [joints, AllAtOnce(limit)], DT, solver).qdot
        solution = solve(state, [task], [joints, limit], DT, solver)
        generated, step = solution.qdot, solution.steps[1]
        assert step.missing(generated) is None
        # every row left out holds at the solution (the bound keeps it, not the QP's
        # tolerance; the rows here from queries of their own, to coal's 1e-9 m on the witness
        # points, times the joint speeds); the rows given are daqp's to keep, as with all
        given = np.isin(every_step.pairs, step.pairs)
        slack = (every.G @ generated - every.h)[~given]
        assert np.all(slack <= 1e-9 * np.abs(generated).sum()), slack.max()
        # one round, then every row left at once (the cap on the rounds)
        capped = solve(state, [task], [joints, limit], DT, solver, max_rounds=1)
        assert capped.rounds <= 2 and capped.feasible
        # solutions each within daqp's tolerance of their active rows (different working sets,
        # and coal's witness points to its 1e-9 m, each query starting from the last one's
        # guess): their costs, of (0.3 m/s)² per point, agree to that tolerance's effect
        costs = [float(np.sum((state.jacobian @ v - e) ** 2) + 0.09 * np.sum(v**2))
                 for v in (generated, capped.qdot, full)]  # fmt: skip
        assert costs[0] == pytest.approx(costs[2], rel=1e-4)
        assert costs[1] == pytest.approx(costs[2], rel=1e-4)
        left_out += every.G.shape[0] - len(step.pairs)
    assert left_out > 0


@pytest.mark.parametrize(
    "kwargs",
    [{"reach": -1.0}, {"margin": float("nan")}, {"gain": 0.0}, {"gain": 1.5}, {"smooth_gain": 0.0}],
)
def test_bad_parameters_are_refused(kwargs):
    with pytest.raises(SolverError):
        SelfCollisionLimit(**kwargs)


def test_solvers_that_ignore_limits_ignore_the_rows_and_the_qp_keeps_them():
    hand = sk.load_hand("allegro_right")
    state = HandState(hand, hand.start, collisions=True)
    joints = JointLimits(hand.lower, hand.upper, hand.velocity_limit)
    every = AllAtOnce(SelfCollisionLimit(reach=1.0))
    task = PointsTask(state.points + DT)  # e = 1 on every row
    e = task.error(state) / DT
    rows = every.step(state, DT).rows
    assert rows is not None
    dls = make_solver("dls")
    np.testing.assert_array_equal(
        solve(state, [task], [joints, every], DT, dls).qdot,
        dls.problem(state.jacobian, e).solve(),
    )
    qp = make_solver("qp")
    qdot = solve(state, [task], [joints, every], DT, qp).qdot
    assert np.all(rows.G @ qdot <= rows.h + 1e-9)
    # two weighted tasks are the stacked one
    both = solve(state, [PointsTask(state.points + DT, 4.0), DampingTask(1.0)], [joints], DT, qp)
    J = np.vstack([2.0 * state.jacobian, np.eye(hand.nq)])
    box = joints.step_bounds(state.q, DT)
    np.testing.assert_allclose(
        both.qdot, qp.problem(J, np.concatenate([2.0 * e, np.zeros(hand.nq)]), box=box).solve(),
        rtol=0, atol=1e-12,
    )  # fmt: skip


#: One state per hand for :func:`_near` (a new one per posture costs more than the queries).
_STATES: dict[int, HandState] = {}


def _near(hand, q) -> dict[int, float]:
    """Every self-collision pair's distance at ``q`` [m], by pair: what a new state's
    ``distances(1.0)`` gives (a reset state remembers no earlier query), witness points aside."""
    state = _STATES.get(id(hand))
    if state is None or state.hand is not hand:
        state = _STATES[id(hand)] = HandState(hand, hand.start, collisions=True)
    state.reset()
    state.update(np.asarray(q, dtype=float))
    pairs, d = state.near_pairs(1.0)
    return dict(zip(pairs.tolist(), d.tolist(), strict=True))


def _postures(hand, rng, keep, tries=4000):
    """A random posture inside the limits whose least finger distance [m] ``keep`` accepts."""
    for _ in range(tries):
        q = rng.uniform(hand.lower, hand.upper)
        if keep(min(_near(hand, q).values())):
            return q
    raise AssertionError("no such posture found")


@pytest.mark.parametrize("name", ["allegro_right", "dlr_hit2"])
def test_a_step_longer_than_the_reach_does_not_end_inside(name):
    """One step from fingers apart to links inside each other, the pair that ends inside
    beyond the reach at the start (no row for it): the step is shortened until no link is
    inside another."""
    hand = sk.load_hand(name)
    rng = np.random.default_rng(1)
    limit = SelfCollisionLimit()
    done = 0
    while done < 3:
        q_from = _postures(hand, rng, lambda d: d > 2e-3)
        q_to = _postures(hand, rng, lambda d: d < -2e-3)
        start = _near(hand, q_from)
        inside = [k for k, d in _near(hand, q_to).items() if d < 0]
        if min(start[k] for k in inside) <= limit.reach:
            continue  # a pair with a row: the other tests' case
        state = HandState(hand, q_from, collisions=True)
        step = limit.step(state, DT)
        step.rest()
        q = step.correct(q_from, q_to)
        # coal's distance to 1e-9 m
        assert min(_near(hand, q).values()) >= -1e-8
        done += 1


@pytest.mark.parametrize("name", ["allegro_right", "dlr_hit2"])
def test_a_step_whose_rows_predict_room_but_that_ends_inside_is_shortened(name):
    """A long step (along a random direction, to where a pair first overlaps) whose every
    overlapping pair has a row that predicts it ends more than 6 mm apart (the linearisation
    fooled by a turn): the step's check trusts no prediction, and no link ends inside another."""
    hand = sk.load_hand(name)
    rng = np.random.default_rng(0)
    limit = SelfCollisionLimit()
    done = 0
    for _ in range(2000):
        q_from = _postures(hand, rng, lambda d: 0.0 < d < limit.reach)
        state = HandState(hand, q_from, collisions=True)
        step = limit.step(state, DT)
        rows = step.rest()
        if rows is None:
            continue
        direction = rng.normal(size=hand.nq)
        for scale in np.linspace(0.05, 1.5, 30):
            q_to = np.clip(q_from + scale * direction, hand.lower, hand.upper)
            inside = [k for k, d in _near(hand, q_to).items() if d < 0]
            if inside:
                break
        start = _near(hand, q_from)
        predicted = dict(zip(step.pairs, -(rows.G @ (q_to - q_from)), strict=True))
        if not inside or not all(
            k in predicted and start[k] + predicted[k] > 6e-3 for k in inside
        ):
            continue
        q = step.correct(q_from, q_to)
        # coal's distance to 1e-9 m
        assert min(_near(hand, q).values()) >= -1e-8
        done += 1
        if done == 3:
            return
    raise AssertionError(f"only {done} such steps found")


def test_a_finger_already_inside_another_does_not_stop_the_hand():
    """A start with links inside each other (a posture given, a limit that could not hold): a
    step of another finger, which leaves that overlap as it is, is taken whole (refusing every
    step that does not undo the overlap at once would freeze the hand for good)."""
    hand = sk.load_hand("allegro_right")
    rng = np.random.default_rng(2)
    limit = SelfCollisionLimit()
    q_from = _postures(hand, rng, lambda d: -6e-3 < d < -1e-3)
    state = HandState(hand, q_from, collisions=True)
    step = limit.step(state, DT)
    step.rest()
    model = state.collision
    assert model is not None
    inside = [pd.pair for pd in state.distances(1.0) if pd.distance < 0]
    fingers = {int(model.finger[g]) for k in inside for g in model.pairs[k]}
    # the joints that move no geometry of the fingers inside each other
    free = [j for j in range(hand.nq)
            if not model.supports[np.isin(model.finger, list(fingers)), j].any()]  # fmt: skip
    assert free
    q_to = q_from.copy()
    q_to[free] += 0.1 * (0.5 * (hand.lower + hand.upper)[free] - q_from[free])
    q = step.correct(q_from, q_to)
    assert np.array_equal(q, q_to)


def test_a_step_with_no_pair_in_reach_after_one_with_some():
    """The rows of the last step with pairs in reach are not the next step's."""
    hand = sk.load_hand("allegro_right")
    rng = np.random.default_rng(3)
    limit = SelfCollisionLimit(reach=2e-3)
    near = _postures(hand, rng, lambda d: d < 1e-3)
    apart = _postures(hand, rng, lambda d: d > 4e-3)
    assert limit.step(HandState(hand, near, collisions=True), DT).rest() is not None
    state = HandState(hand, apart, collisions=True)
    step = limit.step(state, DT)
    assert step.rest() is None
    q_to = apart + 1e-3 * (hand.start - apart)
    assert np.array_equal(step.correct(apart, q_to), q_to)
