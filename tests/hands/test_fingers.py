"""Naming the fingers of a hand from its kinematics (synergy_kin.hands.fingers): the built-in
hands, the corpus of real-hand patterns, fewer fingers, no thumb, what the fingers share, and the
paradigmatic joint of each robot joint."""

from __future__ import annotations

import warnings

import pytest
from hand_patterns import DESIGNS, write_pattern

import synergy_kin as sk
from synergy_kin.hands.fingers import name_fingers, paradigmatic_joints, point_fingers

# What each built-in hand's fingers are (its config's baselines say so for the robots).
BUILTIN = {
    "paradigmatic": {"thumb_tip": "thumb", "index_tip": "index", "middle_tip": "middle",
                     "ring_tip": "ring", "little_tip": "little"},
    "modular": {"f1_tip": "index", "f2_tip": "thumb", "f3_tip": "middle"},
    "dlr_hit2": {"thumb_tip": "thumb", "index_tip": "index", "middle_tip": "middle",
                 "ring_tip": "ring", "little_tip": "little"},
    "allegro_right": {"link_15.0_tip": "thumb", "link_3.0_tip": "index",
                      "link_7.0_tip": "middle", "link_11.0_tip": "ring"},
}  # fmt: skip
BUILTIN["allegro_left"] = BUILTIN["allegro_right"]  # mirrored: its index is at the other side


@pytest.mark.parametrize("name", list(BUILTIN))
def test_the_builtin_hands_fingers_are_named_right(name):
    hand = sk.load_hand(name)
    named = name_fingers(hand)
    assert {f.tip: f.name for f in named.fingers} == BUILTIN[name]
    assert named.thumb_found and named.shared_joints == ()
    assert point_fingers(hand, named) == [BUILTIN[name][t] for t in hand.tip_frames]


@pytest.mark.parametrize("name", ["modular", "dlr_hit2", "allegro_right", "allegro_left"])
def test_the_paradigmatic_joints_agree_with_the_builtin_tables(name):
    """The configs' hand-made [joint_to_joint] tables are what the kinematics suggest."""
    hand = sk.load_hand(name)
    pairs = paradigmatic_joints(hand, name_fingers(hand))
    assert {j: h for j, h in pairs.items() if h is not None} == hand.joint_to_joint


def test_the_paradigmatic_hand_pairs_with_itself():
    hand = sk.load_hand("paradigmatic")
    assert paradigmatic_joints(hand, name_fingers(hand)) == {j: j for j in hand.joint_names}


def _finger_in(tip: str) -> str:
    """The finger a pattern's tip frame names (``Right_pinky_tip``: little)."""
    for word, finger in (("thumb", "thumb"), ("index", "index"), ("middle", "middle"),
                         ("ring", "ring"), ("little", "little"), ("pinky", "little")):  # fmt: skip
        if word in tip:
            return finger
    raise AssertionError(f"no finger in {tip}")


@pytest.mark.parametrize("name", list(DESIGNS))
def test_the_real_hand_patterns_fingers_are_named_right(name, tmp_path):
    design = DESIGNS[name]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sk.HandWarning)  # a pattern's known mimic warning
        hand = sk.load_hand(write_pattern(name, tmp_path), root_link=design.root_link)
    named = name_fingers(hand)
    assert {f.tip: f.name for f in named.fingers} == {t: _finger_in(t) for t in design.fingers}
    for finger in named.fingers:  # each finger's own joints, as designed
        assert finger.joints == design.fingers[finger.tip]


def test_a_hand_in_an_arm_shares_the_arm_joints_until_the_palm(tmp_path):
    path = write_pattern("hand_in_arm", tmp_path)
    named = name_fingers(sk.load_hand(path))
    assert named.shared_joints == ("shoulder_pan_joint", "elbow_joint", "wrist_joint")
    assert named.branch_link == "hand_palm_link"
    cut = name_fingers(sk.load_hand(path, root_link="hand_palm_link"))
    assert cut.shared_joints == () and cut.branch_link == "hand_palm_link"


def _gripper(fingers: int, thumb: bool) -> str:
    """``fingers`` identical parallel fingers in a row along x (two flexion joints each); with
    ``thumb``, one more opposite them, flexing toward them."""
    parts = ['<robot name="gripper">', '<link name="palm"/>']

    def finger(name: str, xyz: str, rpy: str) -> None:
        parts.extend([
            f'<link name="{name}_l1"/>', f'<link name="{name}_l2"/>', f'<link name="{name}_tip"/>',
            f'<joint name="{name}_a" type="revolute"><parent link="palm"/><child link="{name}_l1"/>'
            f'<origin xyz="{xyz}" rpy="{rpy}"/><axis xyz="1 0 0"/>'
            '<limit lower="-1.5" upper="0" effort="1" velocity="1"/></joint>',
            f'<joint name="{name}_b" type="revolute"><parent link="{name}_l1"/>'
            f'<child link="{name}_l2"/><origin xyz="0 0.04 0"/><axis xyz="1 0 0"/>'
            '<limit lower="-1.5" upper="0" effort="1" velocity="1"/></joint>',
            f'<joint name="{name}_t" type="fixed"><parent link="{name}_l2"/>'
            f'<child link="{name}_tip"/><origin xyz="0 0.03 0"/></joint>',
        ])  # fmt: skip

    for k in range(fingers):
        finger(f"f{k + 1}", f"{0.02 * k:.3f} 0.08 0", "0 0 0")
    if thumb:
        finger("opp", "0.02 0 0", "0 0 0")  # opposite the row, pointing the same way
    return "\n".join([*parts, "</robot>"])


def test_a_hand_with_fewer_fingers_gets_the_first_names():
    hand = sk.Hand(_gripper(3, thumb=True), name="three_and_thumb")
    named = name_fingers(hand)
    assert [f.name for f in named.fingers] == ["index", "middle", "ring", "thumb"]
    assert "thumb opp_tip" in named.how and "by its base" in named.how


def test_a_hand_with_no_thumb_found_says_so():
    hand = sk.Hand(_gripper(3, thumb=False), name="parallel")
    named = name_fingers(hand)
    assert not named.thumb_found
    assert named.how.startswith("no thumb found") and "thumb" not in [f.name for f in named.fingers]
    assert sorted(f.name for f in named.fingers) == ["index", "middle", "ring"]


def test_inspect_suggests_the_root_link_for_a_hand_in_an_arm(tmp_path, capsys):
    from synergy_kin.cli import main

    path = write_pattern("hand_in_arm", tmp_path)
    assert main(["inspect", str(path)]) == 0
    out = capsys.readouterr().out
    (note,) = [ln for ln in out.splitlines() if "--root-link" in ln]
    assert "3 movable joints before the fingers branch" in note
    assert "shoulder_pan_joint, elbow_joint, wrist_joint" in note
    assert note.rstrip().endswith("--root-link hand_palm_link (root_link)")
    assert main(["inspect", str(path), "--root-link", "hand_palm_link"]) == 0
    assert "--root-link" not in capsys.readouterr().out


def _serial_arm(n: int = 6) -> str:
    """A robot arm: ``n`` revolute joints in one chain (as a UR5's), no hand at its end."""
    parts = ['<robot name="arm">', '<link name="base_link"/>']
    limit = '<limit lower="-3.14" upper="3.14" effort="1" velocity="1"/>'
    for k in range(1, n + 1):
        axis = "0 0 1" if k % 3 == 1 else "0 1 0"
        parts += [
            f'<link name="link_{k}"/>',
            f'<joint name="joint_{k}" type="revolute"><parent link="'
            f'{"base_link" if k == 1 else f"link_{k - 1}"}"/><child link="link_{k}"/>'
            f'<origin xyz="0 0 0.2"/><axis xyz="{axis}"/>{limit}</joint>',
        ]
    parts += [
        '<link name="ee_link"/>',
        f'<joint name="ee_fixed" type="fixed"><parent link="link_{n}"/><child link="ee_link"/>'
        '<origin xyz="0 0 0.1"/></joint>',
    ]
    return "\n".join([*parts, "</robot>"])


def test_inspect_says_once_that_a_robot_arm_is_not_a_hand(tmp_path, capsys):
    """A 6-DoF serial arm has no fingers to branch: one line, exit 2, no description printed
    and no --root-link suggested (there is no link to cut a hand out at)."""
    from synergy_kin.cli import main

    path = tmp_path / "arm.urdf"
    path.write_text(_serial_arm(6))
    config = tmp_path / "arm.toml"
    assert main(["inspect", str(path), "--write-config", str(config)]) == 2
    out, err = capsys.readouterr()
    assert out == "" and not config.exists()
    (line,) = err.splitlines()
    assert line.startswith("synergy-kin: error: arm is not a hand: its 6 movable joints form one")
    assert "no branch into two or more fingers" in line and "give the URDF of a hand" in line
    assert "DoF" not in line and "thumb" not in line
    # cut below a link of the arm, it is still one chain: said so, with what to give instead
    assert main(["inspect", str(path), "--root-link", "link_3"]) == 2
    (line,) = capsys.readouterr().err.splitlines()
    assert "below link 'link_3' is not a hand: its 3 movable joints" in line
    assert "give --root-link the link its fingers branch from" in line


def test_a_root_link_is_suggested_only_where_the_cut_keeps_the_hand(tmp_path):
    """arm_note tries its cut before it names the link: a branch link the hand cannot be cut at
    is not suggested (the note says why), one it can is."""
    from synergy_kin.hands.fingers import HandFingers
    from synergy_kin.hands.inspect import arm_note

    hand = sk.load_hand(write_pattern("hand_in_arm", tmp_path))
    named = name_fingers(hand)
    assert arm_note(hand, named).endswith("--root-link hand_palm_link (root_link)")
    assert sk.load_hand(write_pattern("hand_in_arm", tmp_path), root_link="hand_palm_link")
    for bad in ("no_such_link", hand.tip_frames[0]):  # not a link / below one finger only
        wrong = HandFingers(named.fingers, named.thumb_found, named.how, named.shared_joints, bad)
        note = arm_note(hand, wrong)
        assert f"--root-link {bad}" not in note
        assert f"(not at {bad}, where the fingers branch" in note


def test_a_two_finger_hand_s_frame_is_said_in_the_singular():
    hand = sk.Hand(_gripper(1, thumb=True), name="pinch_gripper")
    assert "y along 1 finger," in hand.hand_frame_source, hand.hand_frame_source
