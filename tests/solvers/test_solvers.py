"""Joint-velocity solvers (synergy_kin.solvers): DLS against its formula, the QP without active
limits, bounded velocities near singularities, damping blind to structural zeros."""

from __future__ import annotations

import numpy as np
import pytest

import synergy_kin as sk
from synergy_kin.solvers import DlsSolver, QpSolver, make_solver


def test_qp_without_active_limits_is_dls(rng):
    J = rng.normal(scale=0.05, size=(12, 16))
    target = rng.normal(scale=0.01, size=12)
    from synergy_kin.solvers import JointLimits

    wide = JointLimits(np.full(16, -10.0), np.full(16, 10.0), np.full(16, 100.0))
    dls = DlsSolver().problem(J, target).solve()
    box = wide.step_bounds(np.zeros(16), 0.01)
    # daqp solves the box QP exactly; proxqp stops at its (tightened) tolerance
    for backend, rtol in (("daqp", 1e-10), ("proxqp", 1e-5)):
        qp = QpSolver(backend=backend).problem(J, target, box=box).solve()
        assert np.linalg.norm(qp - dls) <= rtol * np.linalg.norm(dls)


@pytest.mark.parametrize(("m", "n", "scale"), [(12, 16, 0.05), (9, 6, 0.05), (12, 16, 1e-4)])
def test_dls_is_the_damped_normal_equations(rng, m, n, scale):
    # The compiled solve against the formula in numpy: lambda^2 from sigma_min of J (raised
    # below the threshold, as at scale 1e-4), J^T (J J^T + lambda^2 I)^-1 target.
    solver = DlsSolver()
    for _ in range(10):
        J = rng.normal(scale=scale, size=(m, n))
        target = rng.normal(scale=0.01, size=m)
        sigma = np.linalg.svd(J, compute_uv=False)[-1]
        d = solver.damping
        lam2 = d.damping**2
        if sigma < d.singular_threshold:
            lam2 += d.max_damping**2 * (1 - (sigma / d.singular_threshold) ** 2)
        ref = J.T @ np.linalg.solve(J @ J.T + lam2 * np.eye(m), target)
        got = solver.problem(J, target).solve()
        assert np.linalg.norm(got - ref) <= 1e-10 * np.linalg.norm(ref)
        np.testing.assert_allclose(solver.matrix(J) @ target, got, rtol=1e-10, atol=1e-14)


def test_dls_bounded_where_pinv_is_not_at_straight_fingers():
    robot = sk.load_hand("dlr_hit2")
    q = np.zeros(robot.nq)
    q[1::3] = 1e-7  # MCP flexion: all but straight
    q[2::3] = 1e-7  # PIP
    _, J = robot.kinematics(q)
    target = np.tile([1e-3, 0.0, 0.0], robot.n_points)  # 1 mm/s on every tip, x
    pinv = make_solver("pinv").problem(J, target).solve()
    dls = make_solver("dls").problem(J, target).solve()
    assert np.abs(pinv).max() > 1e3
    assert np.abs(dls).max() < 1.0


def test_adaptive_damping_ignores_structural_zeros():
    """The modular hand's J is rank 6 by design (planar fingers): no extra damping there."""
    robot = sk.load_hand("modular")
    _, J = robot.kinematics(robot.start)
    from synergy_kin.solvers import smallest_singular_value

    s = np.linalg.svd(J, compute_uv=False)
    assert robot.generic_rank == 6
    assert s[-1] < 1e-15 and smallest_singular_value(J, robot.generic_rank) > 0.03
    dls, pinv = make_solver("dls"), make_solver("pinv")
    target = J @ np.random.default_rng(1).normal(size=robot.nq) * 0.01
    # only the constant 1 mm damping acts: (1e-3 / 0.0346)^2 ~ 8e-4 relative, not the 25 % of
    # the raised damping (which a rank-blind σ_min = 0 would switch on)
    dq = dls.problem(J, target, robot.generic_rank).solve()
    assert np.linalg.norm(J @ dq - target) <= 1e-3 * np.linalg.norm(target)
    free = pinv.problem(J, target).solve()
    assert np.linalg.norm(dq - free) <= 1e-3 * np.linalg.norm(free)
    blind = dls.problem(J, target).solve()
    assert np.linalg.norm(J @ blind - target) > 0.1 * np.linalg.norm(target)


def test_the_joint_limits_clip_is_numpy_s_clip(rng):
    from synergy_kin.solvers.limits import JointLimits

    lower = -rng.uniform(0.1, 1.0, 16)
    upper = rng.uniform(0.1, 1.0, 16)
    limits = JointLimits(lower, upper, np.ones(16))
    for scale in (0.5, 1.0, 3.0):  # inside, around and mostly outside the limits
        q = scale * rng.uniform(-1.0, 1.0, 16)
        q[0], q[1] = lower[0], upper[1]  # exactly at a limit
        clipped = limits.clip(q)
        assert np.array_equal(clipped, np.clip(q, lower, upper))
        assert clipped is not q
