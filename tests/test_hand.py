"""Hands: SynGrasp fingertip parity, Jacobians against finite differences, joint order, errors."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import ROOT, mm, syngrasp_json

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


def test_mimic_joint_follows_master(rng):
    coupled = sk.load_hand("dlr_hit2")
    free = sk.load_hand("dlr_hit2", mimic=False)
    assert coupled.nq == 15 and free.nq == 20
    assert "index_j4" in free.joint_names and "index_j4" not in coupled.joint_names
    q = rng.uniform(coupled.lower, coupled.upper)
    by_name = dict(zip(coupled.joint_names, q, strict=True))
    q_free = np.array(
        [by_name.get(n, by_name.get(n.replace("_j4", "_j3"))) for n in free.joint_names]
    )
    assert np.allclose(coupled.positions(q), free.positions(q_free), atol=1e-14)
    # the coupled hand's column for j3 is the sum of the free hand's j3 and j4 columns
    j_free = free.jacobian(q_free)
    k3, k4 = free.joint_names.index("middle_j3"), free.joint_names.index("middle_j4")
    c3 = coupled.joint_names.index("middle_j3")
    assert np.allclose(coupled.jacobian(q)[:, c3], j_free[:, k3] + j_free[:, k4], atol=1e-14)


def test_limits_start_and_geometry_of_builtins():
    for name in sk.BUILTIN_HANDS:
        hand = sk.load_hand(name)
        assert np.all(hand.lower < hand.upper)
        assert np.all((hand.start >= hand.lower) & (hand.start <= hand.upper))
        assert np.all(hand.velocity_limit > 0)
    import xml.etree.ElementTree as ET

    for name in ("paradigmatic", "modular", "dlr_hit2"):
        root = ET.parse(ROOT / "urdf" / f"{name}.urdf").getroot()
        for link in root.iter("link"):
            assert link.find("visual") is not None, f"{name}:{link.get('name')} has no visual"
            assert link.find("collision") is not None, f"{name}:{link.get('name')} has no collision"


def test_committed_urdf_matches_xacro_sources():
    import importlib.util

    spec = importlib.util.spec_from_file_location("build_urdf", ROOT / "scripts" / "build_urdf.py")
    build = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(build)
    for name in build.HANDS:
        committed = (ROOT / "urdf" / f"{name}.urdf").read_text()
        assert committed == build.render(name), (
            f"urdf/{name}.urdf is stale: run scripts/build_urdf.py"
        )


def test_xacro_source_loads_like_the_urdf(tmp_path):
    from_xacro = sk.load_hand(
        ROOT / "xacro" / "modular.urdf.xacro", start=sk.load_hand("modular").start
    )
    from_urdf = sk.load_hand(ROOT / "urdf" / "modular.urdf")
    q = from_xacro.start
    assert from_xacro.joint_names == from_urdf.joint_names
    assert np.allclose(from_xacro.positions(q), from_urdf.positions(q), atol=0)


def test_xacro_arguments(tmp_path):
    src = tmp_path / "one.urdf.xacro"
    src.write_text(
        '<robot name="one" xmlns:xacro="http://www.ros.org/wiki/xacro">'
        '<xacro:arg name="length" default="0.1"/>'
        '<link name="base"/><link name="tip"/>'
        '<joint name="j" type="revolute"><parent link="base"/><child link="tip"/>'
        '<origin xyz="$(arg length) 0 0"/><axis xyz="0 0 1"/>'
        '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>'
    )
    assert np.allclose(sk.load_hand(src).positions([0.0]), [[0.1, 0, 0]])
    assert np.allclose(
        sk.load_hand(src, xacro_args={"length": "0.25"}).positions([0.0]), [[0.25, 0, 0]]
    )


# ----------------------------------------------------------------------------------- errors
def _write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_missing_file_raises(tmp_path):
    with pytest.raises(sk.HandError, match="not found"):
        sk.load_hand(tmp_path / "nope.urdf")
    with pytest.raises(sk.HandError, match="not a built-in name"):
        sk.load_hand("allegro")


def test_malformed_xml_raises(tmp_path):
    with pytest.raises(sk.HandError, match="not well-formed XML"):
        sk.load_hand(_write(tmp_path, "bad.urdf", "<robot name='x'><link name='a'></robot>"))


def test_xml_that_is_not_urdf_raises(tmp_path):
    with pytest.raises(sk.HandError, match="not a URDF"):
        sk.load_hand(_write(tmp_path, "page.urdf", "<html><body/></html>"))


def test_urdf_without_movable_joints_raises(tmp_path):
    text = (
        "<robot name='x'><link name='a'/><link name='b'/><joint name='f' type='fixed'>"
        "<parent link='a'/><child link='b'/></joint></robot>"
    )
    with pytest.raises(sk.HandError, match="no movable joints"):
        sk.load_hand(_write(tmp_path, "fixed.urdf", text))


def test_xacro_missing_argument_raises(tmp_path):
    src = _write(
        tmp_path,
        "needs.urdf.xacro",
        '<robot name="x" xmlns:xacro="http://www.ros.org/wiki/xacro">'
        '<link name="$(arg side)_palm"/></robot>',
    )
    with pytest.raises(sk.HandError, match="side"):
        sk.load_hand(src)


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


def test_start_outside_limits_raises():
    hand = sk.load_hand("modular")
    with pytest.raises(sk.ConfigurationError, match="outside the joint limits"):
        sk.load_hand("modular", start=hand.upper + 0.1)


@pytest.mark.parametrize("name", ["allegro_right", "allegro_left"])
def test_allegro_meshes_resolve_from_package_uris(name):
    hand = sk.load_hand(name)
    assert "package://" in hand.urdf_xml
    geom = hand.geometry_model("visual")
    meshes = [g.meshPath for g in geom.geometryObjects if g.meshPath]
    assert len(meshes) >= 16
    from pathlib import Path

    assert all(Path(m).is_file() and m.endswith(".STL") for m in meshes)


def test_own_hands_have_primitive_geometry():
    geom = sk.load_hand("paradigmatic").geometry_model("collision")
    assert geom.ngeoms >= 5 * 4 * 2 + 1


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
    expected = [palm.actInv(data.oMf[whole.getFrameId(f)].translation) for f in hand.point_names]
    assert np.allclose(hand.positions(q), expected, atol=1e-12)
    fd = _fd_jacobian(hand, q)
    assert np.linalg.norm(hand.jacobian(q) - fd) <= 1e-6 * np.linalg.norm(fd)
    assert hand.geometry_model("visual").ngeoms > 0  # package:// meshes found above the file


def test_unknown_root_link_raises():
    with pytest.raises(sk.FrameError, match="no link 'right_paw'"):
        sk.load_hand(_g1_urdf(), root_link="right_paw")


def test_plain_urdf_gets_a_documented_start_away_from_singularities():
    hand = sk.load_hand(ROOT / "urdf" / "dlr_hit2.urdf")
    assert any(n.startswith("start configuration:") for n in hand.notes)
    assert any(n.startswith("tip frames:") for n in hand.notes)
    s = np.linalg.svd(hand.jacobian(hand.start), compute_uv=False)
    assert s[hand.generic_rank - 1] >= 1e-2 * s[0]
    assert np.all((hand.start > hand.lower) & (hand.start < hand.upper))
