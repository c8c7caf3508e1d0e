"""The object-based mapping: SynGrasp parity, the method's invariant, solvers, baselines."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import mm, syngrasp_json

import synergy_kin as sk
from synergy_kin.mapping import Mapper
from synergy_kin.objects import object_matrix, object_pinv, scale_matrix
from synergy_kin.solvers import DlsSolver, QpSolver, make_solver


@pytest.fixture(scope="module")
def human() -> sk.Hand:
    return sk.load_hand("paradigmatic")


def random_synergies(nq: int, nz: int, seed: int = 7) -> np.ndarray:
    """An orthonormal S_h: the invariant holds for any S, so the test does not need real data."""
    q, _ = np.linalg.qr(np.random.default_rng(seed).normal(size=(nq, nz)))
    return q


# ------------------------------------------------------------------------- SynGrasp parity
def test_sphere_pinv_matches_syngrasp_mapping_example(human):
    case = syngrasp_json("mapping_example_modular.json")["case"]
    from conftest import SYNGRASP

    S = np.loadtxt(SYNGRASP / "santello_synergies.csv", delimiter=",", comments="#")
    robot = sk.load_hand("modular")
    mapper = Mapper(
        human,
        robot,
        method="sphere",
        solver="pinv",
        synergies=S,
        human_q0=case["q_human"],
        robot_q0=case["q_robot"],
        align_frames=False,
    )
    st = mapper.state()

    def close(actual, expected, rtol=1e-8):
        expected = np.asarray(expected, dtype=float)
        assert np.linalg.norm(actual - expected) <= rtol * np.linalg.norm(expected)

    close(st.p_h, mm(case["human_tips"]).T)
    close(st.p_r, mm(case["robot_tips"]).T)
    close(st.object_h.center, mm(case["human_sphere_center"]))
    close(st.object_r.center, mm(case["robot_sphere_center"]))
    close(st.object_h.radius, mm(case["human_sphere_radius"]))
    close(st.object_r.radius, mm(case["robot_sphere_radius"]))
    close(st.k_sc, case["k_sc"])
    close(st.J_h, mm(case["J_h"]))
    close(st.J_r, mm(case["J_r"]))
    # A's rotation and strain columns are lengths: mm -> m; translation columns are unitless
    to_m = np.array([1, 1, 1, 1e-3, 1e-3, 1e-3, 1e-3])
    close(object_matrix(st.object_h, st.p_h), np.asarray(case["A_h"]) * to_m)
    close(object_matrix(st.object_r, st.p_r), np.asarray(case["A_r"]) * to_m)
    close(mapper.synergy_matrix(), case["S_r"])  # dimensionless: the same in mm and m


# ---------------------------------------------------------------------------- the invariant
@pytest.mark.parametrize("robot_name", ["allegro_right", "dlr_hit2"])
@pytest.mark.parametrize("method", ["sphere", "ellipsoid"])
def test_robot_object_moves_as_scaled_human_object(human, robot_name, method):
    """A_r^# J_r q̇_r = K_c A_h^# J_h S_h ż (pinv, robot with enough DoF), along a motion."""
    robot = sk.load_hand(robot_name)
    S = random_synergies(human.nq, 3)
    mapper = Mapper(human, robot, method=method, solver="pinv", synergies=S, human_q0=human.start)
    rng = np.random.default_rng(3)
    for _ in range(5):
        zdot = rng.normal(size=3)
        st = mapper.state()
        qdot_r = mapper.robot_velocity(zdot, dt=0.01)
        mask = st.object_r.param_mask
        robot_rates = object_pinv(object_matrix(st.object_r, st.p_r), mask) @ st.J_r @ qdot_r
        commanded = mapper.object_velocity_matrix() @ zdot
        assert mask[:6].all()
        assert np.allclose(robot_rates[mask], commanded[mask], rtol=0, atol=1e-9)
        # and the commanded rates are K_c times the human object's own rates, turned from the
        # human's into the robot's base frame
        A_h = object_matrix(st.object_h, st.p_h)
        human_rates = scale_matrix(st.k_sc, method) @ (
            object_pinv(A_h, st.object_h.param_mask) @ st.J_h @ S @ zdot
        )
        R = robot.hand_frame.T @ human.hand_frame
        assert np.allclose(commanded[:3], R @ human_rates[:3], atol=1e-12)
        assert np.allclose(commanded[3:6], R @ human_rates[3:6], atol=1e-12)
        assert np.allclose(commanded[6:], human_rates[6:], atol=1e-12)
        mapper.step(0.2 * zdot, dt=0.01)


def test_synergy_matrix_is_the_step_velocity(human):
    robot = sk.load_hand("allegro_right")
    mapper = Mapper(human, robot, "ellipsoid", "dls", random_synergies(human.nq, 4))
    zdot = np.array([0.3, -0.2, 0.1, 0.05])
    assert np.allclose(mapper.synergy_matrix() @ zdot, mapper.robot_velocity(zdot, 0.01))
    assert mapper.synergy_matrix().shape == (robot.nq, 4)


def test_k_sc_is_the_ratio_of_enclosing_spheres(human):
    robot = sk.load_hand("modular")
    st = Mapper(human, robot, "ellipsoid", "dls", random_synergies(human.nq, 2)).state()
    assert st.k_sc == pytest.approx(st.object_r.radius / st.object_h.radius, rel=1e-15)
    fixed = Mapper(human, robot, "ellipsoid", "dls", random_synergies(human.nq, 2), k_sc=1.0)
    assert fixed.state().k_sc == 1.0


def test_synergy_subset_selects_columns(human):
    robot = sk.load_hand("dlr_hit2")
    S = random_synergies(human.nq, 5)
    full = Mapper(human, robot, "ellipsoid", "pinv", S).synergy_matrix()
    sub = Mapper(human, robot, "ellipsoid", "pinv", S, synergy_indices=[1, 3]).synergy_matrix()
    assert np.allclose(sub, full[:, [1, 3]], atol=1e-12)


def test_different_numbers_of_reference_points(human):
    """n_h != n_r: 5 human points onto 3 robot points (and a robot with 2 points)."""
    robot = sk.load_hand("dlr_hit2", reference_points=["thumb_tip", "index_tip", "middle_tip"])
    mapper = Mapper(human, robot, "ellipsoid", "pinv", random_synergies(human.nq, 2))
    st = mapper.state()
    qdot = mapper.robot_velocity([1.0, 0.0], 0.01)
    target = mapper.point_velocity_map() @ mapper.S_h @ np.array([1.0, 0.0])
    assert np.allclose(st.J_r @ qdot, target, atol=1e-10)


# -------------------------------------------------------------------------------- solvers
def test_qp_without_active_limits_is_dls(rng):
    J = rng.normal(scale=0.05, size=(12, 16))
    target = rng.normal(scale=0.01, size=12)
    from synergy_kin.solvers import JointLimits

    wide = JointLimits(np.full(16, -10.0), np.full(16, 10.0), np.full(16, 100.0))
    dls = DlsSolver().solve(J, target)
    # daqp solves the box QP exactly; proxqp stops at its (tightened) tolerance
    for backend, rtol in (("daqp", 1e-10), ("proxqp", 1e-5)):
        qp = QpSolver(backend=backend).solve(J, target, np.zeros(16), wide, 0.01)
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
        lam2 = solver.damping**2
        if sigma < solver.singular_threshold:
            lam2 += solver.max_damping**2 * (1 - (sigma / solver.singular_threshold) ** 2)
        ref = J.T @ np.linalg.solve(J @ J.T + lam2 * np.eye(m), target)
        got = solver.solve(J, target)
        assert np.linalg.norm(got - ref) <= 1e-10 * np.linalg.norm(ref)
        np.testing.assert_allclose(solver.matrix(J) @ target, got, rtol=1e-10, atol=1e-14)


def test_object_rates_are_the_pseudo_inverse_rates(rng):
    from synergy_kin.objects import fit_ellipsoid, object_rates

    for n in (3, 4, 5):
        pts = 0.05 * rng.normal(size=(n, 3))
        obj = fit_ellipsoid(pts)
        A = object_matrix(obj, pts)
        pdot = rng.normal(scale=0.01, size=3 * n)
        expected = object_pinv(A, obj.param_mask) @ pdot
        np.testing.assert_allclose(object_rates(A, obj.param_mask, pdot), expected, atol=1e-10)
        np.testing.assert_array_equal(obj.matrix, A)  # the fit's own A, at its points
        sphere = sk.objects.fit_sphere(pts)
        np.testing.assert_array_equal(sphere.matrix, object_matrix(sphere, pts))
        # a strain is observable when the points spread along its axis (the norm of its column)
        spread = np.linalg.norm(A[:, 6:], axis=0)
        np.testing.assert_array_equal(obj.observable, spread > 1e-2 * spread.max())
    # two coincident points: the normal equations are singular, the pseudo-inverse takes over
    pts = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.05, 0.0, 0.0]])
    mask = np.ones(9, dtype=bool)
    A = object_matrix(fit_ellipsoid(pts), pts)
    pdot = rng.normal(scale=0.01, size=9)
    rates = object_rates(A, mask, pdot)
    assert np.all(np.isfinite(rates))
    np.testing.assert_allclose(rates, np.linalg.pinv(A, rcond=1e-10) @ pdot, atol=1e-10)


@pytest.mark.parametrize("backend", ["daqp", "proxqp"])
def test_qp_run_into_limits_never_leaves_them(human, backend):
    robot = sk.load_hand("allegro_right")
    mapper = Mapper(
        human,
        robot,
        "ellipsoid",
        "qp",
        random_synergies(human.nq, 2),
        human_q0=human.start,
        backend=backend,
    )
    traj = mapper.run([3.0, 1.5], duration=2.0, dt=0.01)
    q = traj.q_r
    assert np.all(q >= robot.lower) and np.all(q <= robot.upper)  # exactly, no tolerance
    at_limit = np.isclose(q, robot.lower, atol=1e-12) | np.isclose(q, robot.upper, atol=1e-12)
    assert at_limit[-1].any(), "the run should have driven some joint into its limit"
    assert np.all(np.abs(traj.qdot_r) <= robot.velocity_limit)


def test_dls_bounded_where_pinv_is_not_at_straight_fingers():
    robot = sk.load_hand("dlr_hit2")
    q = np.zeros(robot.nq)
    q[1::3] = 1e-7  # MCP flexion: all but straight
    q[2::3] = 1e-7  # PIP
    _, J = robot.kinematics(q)
    target = np.tile([1e-3, 0.0, 0.0], robot.n_points)  # 1 mm/s on every tip, x
    pinv = make_solver("pinv").solve(J, target)
    dls = make_solver("dls").solve(J, target)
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
    dq = dls.solve(J, target, rank=robot.generic_rank)
    assert np.linalg.norm(J @ dq - target) <= 1e-3 * np.linalg.norm(target)
    assert np.linalg.norm(dq - pinv.solve(J, target)) <= 1e-3 * np.linalg.norm(
        pinv.solve(J, target)
    )
    blind = dls.solve(J, target)
    assert np.linalg.norm(J @ blind - target) > 0.1 * np.linalg.norm(target)


# ------------------------------------------------------------------------------ baselines
def test_joint_to_joint_moves_only_matched_joints(human):
    robot = sk.load_hand("modular")
    corr = {"f1_j1": "index_j2", "f2_j2": ["thumb_j3", -0.5]}
    S = random_synergies(human.nq, 3)
    mapper = Mapper(human, robot, "joint_to_joint", "dls", S, joint_to_joint=corr)
    Sr = mapper.synergy_matrix()
    assert np.allclose(Sr[robot.joint_names.index("f1_j1")], S[human.joint_names.index("index_j2")])
    assert np.allclose(
        Sr[robot.joint_names.index("f2_j2")], -0.5 * S[human.joint_names.index("thumb_j3")]
    )
    moved = {"f1_j1", "f2_j2"}
    for name, row in zip(robot.joint_names, Sr, strict=True):
        if name not in moved:
            assert not row.any()


def test_fingertip_robot_points_follow_scaled_human_points(human):
    robot = sk.load_hand("allegro_right")
    S = random_synergies(human.nq, 3)
    mapper = Mapper(human, robot, "fingertip", "pinv", S)
    st = mapper.state()
    zdot = np.array([0.2, -0.1, 0.3])
    pdot_h = (st.J_h @ S @ zdot).reshape(-1, 3)
    pdot_r = (st.J_r @ mapper.robot_velocity(zdot, 0.01)).reshape(-1, 3)
    # allegro's points are listed thumb, index, middle, ring: the first four human points; their
    # velocities are turned from the human's base frame into the robot's
    R = robot.hand_frame.T @ human.hand_frame
    assert np.allclose(pdot_r, st.k_sc * pdot_h[:4] @ R.T, atol=1e-10)


def test_hand_frames_make_closing_motions_correspond(human):
    """Flexing the human fingers moves its object towards the palm (-z of the common frame);
    the DLR/HIT II hand's palm faces +x of its base, and its object must move that way."""
    robot = sk.load_hand("dlr_hit2")
    flex = np.zeros((human.nq, 1))
    for finger in ("index", "middle", "ring", "little"):
        for j in (2, 3, 4):
            flex[human.joint_names.index(f"{finger}_j{j}")] = 1.0
    mapper = Mapper(human, robot, "sphere", "pinv", flex)
    v_h = (
        np.linalg.inv(robot.hand_frame.T @ human.hand_frame)
        @ mapper.object_velocity_matrix()[:3, 0]
    )
    v_r = mapper.object_velocity_matrix()[:3, 0]
    assert v_h[2] < 0  # human: towards its palm
    assert v_r[0] > 0 and abs(v_r[0]) > abs(v_r[1])  # robot: towards its palm, +x of its base
    assert np.allclose(robot.hand_frame @ v_r, human.hand_frame @ v_h)


# --------------------------------------------------------------------- runs and trajectories
def test_run_records_consistent_trajectory(human, tmp_path):
    robot = sk.load_hand("modular")
    mapper = Mapper(human, robot, "ellipsoid", "dls", random_synergies(human.nq, 2))
    traj = mapper.run([0.5, 0.0], duration=0.2, dt=0.01)
    assert len(traj) == 21
    assert np.allclose(traj.t, np.arange(21) * 0.01)
    assert np.allclose(traj.z[-1], [0.1, 0.0])
    assert np.allclose(traj.q_h[-1], mapper.human_q0 + mapper.S_h @ np.array([0.1, 0.0]))
    assert np.allclose(traj.p_r[-1], robot.positions(traj.q_r[-1]))
    assert np.allclose(np.diff(traj.q_r, axis=0), traj.qdot_r[:-1] * 0.01)
    path = tmp_path / "t.npz"
    traj.save_npz(path)
    back = sk.Trajectory.load_npz(path)
    assert np.array_equal(back.q_r, traj.q_r) and back.robot_joints == robot.joint_names


def test_run_with_series_and_function_inputs(human):
    robot = sk.load_hand("modular")
    S = random_synergies(human.nq, 2)
    series = np.tile([0.3, 0.1], (10, 1))
    a = Mapper(human, robot, "sphere", "dls", S).run(series, dt=0.01)
    b = Mapper(human, robot, "sphere", "dls", S).run(lambda t: np.array([0.3, 0.1]), 0.1, 0.01)
    c = Mapper(human, robot, "sphere", "dls", S).run([0.3, 0.1], 0.1, 0.01)
    assert np.allclose(a.q_r, c.q_r) and np.allclose(b.q_r, c.q_r)


def test_ellipsoid_axes_stay_continuous_along_a_run(human):
    robot = sk.load_hand("allegro_right")
    traj = Mapper(human, robot, "ellipsoid", "dls", random_synergies(human.nq, 2)).run(
        [1.0, 0.5], duration=0.5, dt=0.01
    )
    for axes in (traj.axes_h, traj.axes_r):
        dots = np.einsum("tij,tij->tj", axes[1:], axes[:-1])
        assert dots.min() > 0.9


# ---------------------------------------------------------------------------- bad inputs
def test_bad_inputs_raise(human):
    robot = sk.load_hand("modular")
    S = random_synergies(human.nq, 2)
    with pytest.raises(sk.MappingError, match="unknown method"):
        Mapper(human, robot, "cartesian", "dls", S)
    with pytest.raises(sk.SolverError, match="unknown solver"):
        Mapper(human, robot, "ellipsoid", "lsq", S)
    with pytest.raises(sk.SynergyError, match="shape"):
        Mapper(human, robot, "ellipsoid", "dls", S[:10])
    with pytest.raises(sk.SynergyError, match="NaN"):
        Mapper(human, robot, "ellipsoid", "dls", np.full_like(S, np.nan))
    mapper = Mapper(human, robot, "ellipsoid", "dls", S)
    with pytest.raises(sk.MappingError, match="zdot has shape"):
        mapper.step([1.0, 2.0, 3.0], 0.01)
    with pytest.raises(sk.MappingError, match="NaN"):
        mapper.step([np.nan, 0.0], 0.01)
    with pytest.raises(sk.MappingError, match="positive"):
        mapper.step([0.0, 0.0], 0.0)
    with pytest.raises(sk.MappingError, match="duration"):
        mapper.run([0.0, 0.0], duration=-1.0, dt=0.01)
    with pytest.raises(sk.ConfigurationError, match="outside the joint limits"):
        Mapper(human, robot, "ellipsoid", "dls", S, robot_q0=robot.upper + 1.0)
    one = sk.load_hand("modular", reference_points=["f1_tip"])
    with pytest.raises(sk.MappingError, match="at least 2"):
        Mapper(human, one, "ellipsoid", "dls", S)


def test_streaming_step_allocates_nothing_large(human):
    """After set-up a control-loop step keeps no memory and allocates only small temporaries."""
    import tracemalloc

    robot = sk.load_hand("allegro_right")
    mapper = Mapper(human, robot, "ellipsoid", "dls", random_synergies(human.nq, 3))
    zdot = np.array([0.2, 0.1, 0.0])
    for _ in range(20):
        mapper.step(zdot, 1e-3)
    tracemalloc.start()
    before = tracemalloc.take_snapshot()
    tracemalloc.reset_peak()
    for _ in range(200):
        mapper.step(zdot, 1e-3)
    _, peak = tracemalloc.get_traced_memory()
    after = tracemalloc.take_snapshot()
    tracemalloc.stop()
    grown = sum(s.size_diff for s in after.compare_to(before, "filename"))
    assert peak < 64 * 1024, f"a step's temporaries peaked at {peak} bytes"
    assert grown < 16 * 1024, f"200 steps kept {grown} bytes"
    # the compiled kernels allocate through numba's runtime, which tracemalloc does not see:
    # every array they allocate in a step must be freed by the next
    from numba.core.runtime import _nrt_python, rtsys

    _nrt_python.memsys_enable_stats()  # what NUMBA_NRT_STATS=1 switches on at start-up
    try:
        start = rtsys.get_allocation_stats()
        for _ in range(200):
            mapper.step(zdot, 1e-3)
        end = rtsys.get_allocation_stats()
    finally:
        _nrt_python.memsys_disable_stats()
    allocated, freed = end.alloc - start.alloc, end.free - start.free
    assert allocated > 0  # the kernels ran
    assert allocated - freed <= 64, f"{allocated - freed} of {allocated} kernel arrays kept"


def test_compiled_kernels_get_checked_shapes(rng):
    """The kernels read arrays by index without bounds checks: the public functions in front of
    them must turn mismatched shapes into one-line errors (not a crash)."""
    from synergy_kin.objects import (
        EllipsoidFit,
        ellipsoid_matrix,
        mvee,
        object_rates,
        sphere_matrix,
    )
    from synergy_kin.solvers import JointLimits, smallest_singular_value

    wide = JointLimits([-1.0, -1.0, -1.0], [1.0, 1.0, 1.0], [5.0, 5.0, 5.0])  # lists are fine

    pts = 0.05 * rng.normal(size=(4, 3))
    A = ellipsoid_matrix(pts, pts.mean(axis=0), np.eye(3))
    cases = [
        (sk.MappingError, lambda: object_rates(A, np.ones(7, dtype=bool), np.zeros(12))),
        (sk.MappingError, lambda: object_rates(A, np.ones(9, dtype=bool), np.zeros(9))),
        (sk.GeometryError, lambda: ellipsoid_matrix(pts, np.zeros(2), np.eye(3))),
        (sk.GeometryError, lambda: ellipsoid_matrix(pts, np.zeros(3), np.eye(2))),
        (sk.GeometryError, lambda: sphere_matrix(pts[:, :2], np.zeros(3))),
        (sk.SolverError, lambda: DlsSolver().solve(rng.normal(size=(12, 16)), np.zeros(9))),
        (sk.SolverError, lambda: smallest_singular_value(np.zeros(3))),
        (sk.SolverError, lambda: JointLimits(np.zeros(3), np.ones(3), np.ones(2))),
        (sk.SolverError, lambda: wide.step_bounds(np.zeros(2), 0.01)),
        (sk.SolverError, lambda: QpSolver().solve(np.eye(3), np.zeros(2), np.zeros(3), wide, 0.01)),
    ]
    bad_prev = EllipsoidFit(np.zeros(3), np.ones(2), np.eye(2), 3, 0, np.ones(4) / 4, 0.0, True)
    cases.append((sk.GeometryError, lambda: mvee(pts, previous=bad_prev)))
    for error, call in cases:
        with pytest.raises(error) as info:
            call()
        assert "\n" not in str(info.value)
