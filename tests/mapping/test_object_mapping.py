"""The object-based mapping (synergy_kin.mapping.object_mapping): SynGrasp parity and the method's
invariant, the robot's object moving as the scaled human one."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import mm, syngrasp_json
from mapping_cases import random_synergies

import synergy_kin as sk
from synergy_kin.mapping import Mapper
from synergy_kin.objects import object_matrix, object_pinv, scale_matrix

# the `human` fixture (mapping_cases.py)
pytest_plugins = ["mapping_cases"]


# -------------------------------------------------------------------------- SynGrasp parity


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


def test_k_sc_is_the_ratio_of_enclosing_spheres(human):
    robot = sk.load_hand("modular")
    st = Mapper(human, robot, "ellipsoid", "dls", random_synergies(human.nq, 2)).state()
    assert st.k_sc == pytest.approx(st.object_r.radius / st.object_h.radius, rel=1e-15)
    fixed = Mapper(human, robot, "ellipsoid", "dls", random_synergies(human.nq, 2), k_sc=1.0)
    assert fixed.state().k_sc == 1.0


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


# ------------------------------------------------------------------------------ padded strain


def test_padded_strain_passes_each_strain_on_as_the_rate_of_its_padded_semi_axis(human):
    """``pad``: the robot object's strain rates are the human's times ``s_j / (s_j + pad s_max)``
    of the human's semi-axes; translation and rotation rates as without it; pad 0 is the paper."""
    robot = sk.load_hand("dlr_hit2")
    S = random_synergies(human.nq, 3)
    plain = Mapper(human, robot, "ellipsoid", "dls", S)
    padded = Mapper(human, robot, "ellipsoid", "dls", S, pad=0.3)
    zero = Mapper(human, robot, "ellipsoid", "dls", S, pad=0.0)
    semi = plain.state().object_h.semi_axes
    weights = semi / (semi + 0.3 * semi.max())
    v_plain, v_padded = plain.object_velocity_matrix(), padded.object_velocity_matrix()
    np.testing.assert_allclose(v_padded[:6], v_plain[:6], rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(v_padded[6:], weights[:, None] * v_plain[6:], rtol=1e-12,
                               atol=1e-15)  # fmt: skip
    assert weights.max() < 1 / 1.3 + 1e-12 and weights.min() < weights.max()  # a real change
    np.testing.assert_array_equal(zero.synergy_matrix(), plain.synergy_matrix())
    # the step's vector path and the matrix agree
    zdot = np.array([1.0, -0.5, 0.3])
    st = padded.state()
    target = padded.method.robot_target(st, padded.S_h @ zdot)
    np.testing.assert_allclose(target, padded.point_velocity_map() @ padded.S_h @ zdot,
                               rtol=1e-9, atol=1e-15)  # fmt: skip


@pytest.mark.parametrize("pad", [-0.1, float("nan"), "0.3"])
def test_a_bad_pad_is_refused(human, pad):
    with pytest.raises(sk.MappingError, match="pad must be"):
        Mapper(human, sk.load_hand("modular"), "ellipsoid", pad=pad)
