"""Fig. 4: a rigid zdot, the recorded paths, and the VE invariant on the DLR/HIT II hand."""

from __future__ import annotations

import math

import numpy as np
import paper_cases as cases
import pytest

import synergy_kin as sk
from synergy_kin.mapping import Mapper
from synergy_kin.objects import object_matrix, object_pinv
from synergy_kin.paper import QualityParameters, RigidBodyResults, analyse_hand_grasp


@pytest.fixture(scope="module")
def basis() -> tuple[np.ndarray, np.ndarray | None]:
    return cases.basis()


@pytest.fixture(scope="module")
def rigid() -> RigidBodyResults:
    return cases.rigid()


@pytest.mark.parametrize("robot, n_contacts, n_syn", [("modular", 3, 4), ("dlr_hit2", 4, 7)])
def test_rigid_body_zdot_moves_the_human_object_rigidly(rigid, basis, robot, n_contacts, n_syn):
    run = rigid.run(robot)
    assert len(run.human_contacts) == n_contacts and run.synergy_indices == tuple(range(n_syn))
    assert run.null_dim >= 1
    setup = run.setup
    used = [setup.human.points.index(c) for c in run.human_contacts]
    params = QualityParameters()
    ana = analyse_hand_grasp(
        setup.human, setup.human_hand, basis[0], list(range(n_syn)), params, used
    )
    P = ana.maps.P
    # contact forces do not change ...
    assert np.linalg.norm(P @ run.zdot) <= 1e-9 * np.linalg.norm(P, 2) * np.linalg.norm(run.zdot)
    assert run.force_change < 1e-9
    # ... and the contacts move as one rigid body with the object: J S dz = G^T V dz
    tips = ana.J @ (basis[0][:, :n_syn] @ run.zdot)
    rigid_motion = ana.G.T @ (ana.maps.V @ run.zdot)
    assert np.linalg.norm(tips - rigid_motion) <= 1e-9 * np.linalg.norm(tips)
    assert np.allclose(run.twist, ana.maps.V @ run.zdot)
    # the fastest contact moves tip_travel over the run at first order
    fastest = np.linalg.norm(tips.reshape(-1, 3), axis=1).max() * rigid.duration
    assert fastest == pytest.approx(rigid.tip_travel, rel=1e-12)


def test_rigid_body_paths_start_at_zero_and_cover_every_method(rigid):
    for run in rigid.runs:
        assert set(run.paths) == {"P", "VE", "VS", "JtJ", "F"}
        assert set(run.rms) == set(run.rotation_rms) == {"VE", "VS", "JtJ", "F"}
        n = int(round(rigid.duration / rigid.dt)) + 1
        for path in run.paths.values():
            assert path.shape == (n, 3) and np.array_equal(path[0], np.zeros(3))
        for m, value in run.rms.items():
            dev = np.linalg.norm(run.paths[m] - run.paths["P"], axis=1)
            assert value == pytest.approx(math.sqrt(np.mean(dev**2)), rel=1e-12)
            assert run.final_error[m] == pytest.approx(dev[-1], rel=1e-12)


def test_ve_with_pinv_and_unit_k_sc_reproduces_the_commanded_object_velocity(rigid, basis):
    """DLR/HIT II: J_r (12 x 15) has full row rank, so pinv realises A_r v exactly and the
    robot ellipsoid moves as commanded, its translation and rotation equal to the human's in the
    common frame (k_sc = 1)."""
    run = rigid.run("dlr_hit2")
    setup = run.setup
    human = sk.load_hand("paradigmatic", reference_points=list(run.human_contacts))
    robot = setup.robot_hand
    mapper = Mapper(
        human,
        robot,
        "ellipsoid",
        "pinv",
        basis[0][:, list(run.synergy_indices)],
        human_q0=setup.human.q,
        robot_q0=setup.robot.q,
        k_sc=1.0,
    )
    st = mapper.state()
    qdot = mapper.robot_velocity(run.zdot, rigid.dt)
    achieved = object_pinv(object_matrix(st.object_r, st.p_r), st.object_r.param_mask) @ (
        st.J_r @ qdot
    )
    commanded = mapper.object_velocity_matrix() @ run.zdot
    assert np.linalg.norm(achieved - commanded) <= 1e-8 * np.linalg.norm(commanded)
    human_rates = object_pinv(object_matrix(st.object_h, st.p_h), st.object_h.param_mask) @ (
        st.J_h @ mapper.S_h @ run.zdot
    )
    for part in (slice(0, 3), slice(3, 6)):
        assert np.allclose(
            robot.hand_frame @ achieved[part], human.hand_frame @ human_rates[part], atol=1e-9
        )
