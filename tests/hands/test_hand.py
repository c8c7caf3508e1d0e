"""Hands (synergy_kin.hands.hand): SynGrasp fingertip parity, joint order, Jacobians against finite
differences, reference points, a hand cut out of a humanoid, bad configurations."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import mm, syngrasp_json

import synergy_kin as sk

FIVE = ["thumb", "index", "middle", "ring", "little"]


CASES = [  # built-in name, key in hands.json, fingers, joints per finger (with the coupled one)
    ("paradigmatic", "paradigmatic", FIVE, 4),
    ("modular", "modular", ["f1", "f2", "f3"], 3),
    ("dlr_hit2", "dlr", FIVE, 4),
]


def syngrasp_q_to_hand(hand: sk.Hand, q_syngrasp: np.ndarray, fingers, per_finger) -> np.ndarray:
    """SynGrasp's joint vector (wrist dropped) to the hand's order, dropping coupled joints."""
    names = [f"{f}_j{i}" for f in fingers for i in range(1, per_finger + 1)]
    by_name = dict(zip(names, q_syngrasp, strict=True))
    return np.array([by_name[n] for n in hand.joint_names])


@pytest.mark.parametrize(("builtin", "key", "fingers", "per_finger"), CASES)
@pytest.mark.parametrize("which", ["q0", "q_other"])
def test_fingertips_match_syngrasp(builtin, key, fingers, per_finger, which):
    ref = syngrasp_json("hands.json")[key]
    q_syn = np.asarray(ref[which][1:])  # entry 0 is SynGrasp's virtual wrist
    hand = sk.load_hand(builtin)
    assert list(hand.point_names) == [f"{f}_tip" for f in fingers]
    q = syngrasp_q_to_hand(hand, q_syn, fingers, per_finger)
    if builtin == "dlr_hit2":  # the configurations in hands.json respect the 1:1 coupling
        assert np.allclose(q_syn.reshape(5, 4)[:, 3], q_syn.reshape(5, 4)[:, 2])
    tips = hand.positions(q)
    expected = mm(ref["ftips_" + which]).T  # SynGrasp stores 3 x n
    # SynGrasp prints the DLR/HIT II finger bases to 6 digits, so they are not exactly rotations
    # (|B^T B - I| ~ 5e-7); the URDF uses the nearest proper rotation, which moves the tips by up
    # to ~3e-8 m. The other hands' bases are exact.
    tol = 1e-7 if builtin == "dlr_hit2" else 1e-9
    assert np.abs(tips - expected).max() < tol


def test_pinocchio_order_differs_and_permutation_is_needed():
    """Feeding SynGrasp's vector to Pinocchio unpermuted gives wrong fingertips."""
    ref = syngrasp_json("hands.json")["paradigmatic"]
    hand = sk.load_hand("paradigmatic")
    assert hand.joint_names[:4] == ("thumb_j1", "thumb_j2", "thumb_j3", "thumb_j4")
    assert hand.pin_joint_names[0] == "index_j1"  # siblings sorted by name
    assert hand.pin_joint_names != hand.joint_names
    q_syn = np.asarray(ref["q_other"][1:])
    expected = mm(ref["ftips_q_other"]).T
    assert np.abs(hand.positions(q_syn) - expected).max() < 1e-9
    import pinocchio as pin

    data = hand.model.createData()
    pin.framesForwardKinematics(hand.model, data, q_syn)  # unpermuted
    wrong = np.array([data.oMf[hand.model.getFrameId(f"{f}_tip")].translation for f in FIVE])
    assert np.abs(wrong - expected).max() > 1e-3


def test_to_from_pinocchio_round_trip(rng):
    hand = sk.load_hand("allegro_right")
    q = rng.uniform(hand.lower, hand.upper)
    qp = hand.to_pinocchio(q)
    assert np.array_equal(hand.from_pinocchio(qp), q)
    for k, name in enumerate(hand.joint_names):
        jid = hand.model.getJointId(name)
        assert qp[hand.model.joints[jid].idx_q] == q[k]
    assert hand.joint_names[:4] == ("joint_0.0", "joint_1.0", "joint_2.0", "joint_3.0")
    assert hand.pin_joint_names[4] == "joint_12.0"


def _fd_jacobian(hand: sk.Hand, q: np.ndarray, h: float = 1e-6) -> np.ndarray:
    cols = []
    for k in range(hand.nq):
        dq = np.zeros(hand.nq)
        dq[k] = h
        cols.append(((hand.positions(q + dq) - hand.positions(q - dq)) / (2 * h)).reshape(-1))
    return np.array(cols).T


@pytest.mark.parametrize("builtin", list(sk.BUILTIN_HANDS) + ["dlr_hit2:independent"])
def test_jacobian_matches_finite_differences(builtin, rng):
    name, _, mode = builtin.partition(":")
    hand = sk.load_hand(name, mimic=mode != "independent")
    for _ in range(20):
        q = rng.uniform(hand.lower, hand.upper)
        pos, jac = hand.kinematics(q)
        assert jac.shape == (3 * hand.n_points, hand.nq)
        assert np.allclose(pos, hand.positions(q), atol=0)
        fd = _fd_jacobian(hand, q)
        assert np.linalg.norm(jac - fd) <= 1e-6 * np.linalg.norm(fd)


def test_offset_reference_point_jacobian(rng):
    hand = sk.load_hand(
        "dlr_hit2", reference_points=[("index_link3", (0.01, 0.005, 0.0)), "thumb_tip"]
    )
    q = rng.uniform(hand.lower, hand.upper)
    fd = _fd_jacobian(hand, q)
    assert np.linalg.norm(hand.jacobian(q) - fd) <= 1e-6 * np.linalg.norm(fd)
    # the offset point is the frame origin moved by the offset expressed in the frame
    import pinocchio as pin

    data = hand.model.createData()
    pin.framesForwardKinematics(hand.model, data, hand.to_pinocchio(q))
    frame = data.oMf[hand.model.getFrameId("index_link3")]
    assert np.allclose(hand.positions(q)[0], frame.act(np.array([0.01, 0.005, 0.0])), atol=1e-15)


def test_unknown_and_duplicate_frames_raise():
    with pytest.raises(sk.FrameError, match="no frame 'pinky_tip'"):
        sk.load_hand("paradigmatic", reference_points=["thumb_tip", "pinky_tip"])
    with pytest.raises(sk.FrameError, match="duplicate"):
        sk.load_hand("paradigmatic", reference_points=["thumb_tip", "thumb_tip"])


@pytest.mark.parametrize("bad", [np.zeros(19), np.zeros(21), np.zeros((4, 5)), [np.nan] * 20])
def test_configuration_of_wrong_length_or_nan_raises(bad):
    hand = sk.load_hand("paradigmatic")
    with pytest.raises(sk.ConfigurationError):
        hand.positions(bad)


def _g1_urdf():
    from synergy_kin.hands import example_robot_data_dir

    return (
        example_robot_data_dir()
        / "example-robot-data"
        / "robots"
        / "g1_description"
        / "urdf"
        / "g1_29dof_with_hand_rev_1_0.urdf"
    )


def test_root_link_cuts_a_hand_out_of_a_humanoid(rng):
    hand = sk.load_hand(_g1_urdf(), root_link="right_hand_palm_link")
    assert hand.nq == 7 and all(n.startswith("right_hand_") for n in hand.joint_names)
    assert set(hand.tip_frames) == {
        "right_hand_thumb_2_link",
        "right_hand_middle_1_link",
        "right_hand_index_1_link",
    }
    assert any("root link right_hand_palm_link" in n for n in hand.notes)
    # positions are in the palm link's frame: compare with the whole humanoid at zero elsewhere
    import pinocchio as pin

    whole = pin.buildModelFromUrdf(str(_g1_urdf()))
    data = whole.createData()
    q = rng.uniform(hand.lower, hand.upper)
    q_whole = pin.neutral(whole)
    for name, v in zip(hand.joint_names, q, strict=True):
        q_whole[whole.joints[whole.getJointId(name)].idx_q] = v
    pin.framesForwardKinematics(whole, data, q_whole)
    palm = data.oMf[whole.getFrameId("right_hand_palm_link")]
    # Dex3's distal links have no tip frame: each tip is at an offset in its link (at the far
    # end of the link's geometry), the point the humanoid's own frame carries there
    expected = [
        palm.actInv(data.oMf[whole.getFrameId(r.frame)].act(np.asarray(r.offset)))
        for r in hand.reference_points
    ]
    assert np.allclose(hand.positions(q), expected, atol=1e-12)
    assert all(np.linalg.norm(r.offset) > 0.02 for r in hand.reference_points)
    fd = _fd_jacobian(hand, q)
    assert np.linalg.norm(hand.jacobian(q) - fd) <= 1e-6 * np.linalg.norm(fd)
    assert hand.geometry_model("visual").ngeoms > 0  # package:// meshes found above the file


def test_unknown_root_link_raises():
    with pytest.raises(sk.FrameError, match="no link 'right_paw'"):
        sk.load_hand(_g1_urdf(), root_link="right_paw")
