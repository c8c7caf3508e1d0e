"""Hands built like real robot hands (issue "Real hand URDFs"): what the library must do with each.

The corpus is in ``hand_patterns.py`` (Schunk SVH cross-finger mimics, the Psyonic hand's missing
mimic leader, mimic chains and cycles, Shadow's non-finger leaves, Barrett / Dex3 distal links
without tip frames, a hand at the end of an arm). The truths the tests compare with come from the
URDF text itself (limits, mimic tags, parsed here with ElementTree) or from the pattern's
:class:`~hand_patterns.Design` (its fingers, its true common frame, its distal geometry).
"""

from __future__ import annotations

import io
import re
import warnings
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import yourdfpy
from hand_patterns import DESIGNS, write_pattern

import synergy_kin as sk
from synergy_kin.cli import main
from synergy_kin.hands import Mimic

# the Psyonic pattern's broken tag warns on every load; the test of that warning still sees it
pytestmark = pytest.mark.filterwarnings(
    "ignore:.*'Right_index_q2' mimics 'index_q1':synergy_kin.errors.HandWarning"
)

PATTERNS = list(DESIGNS)
COUPLED = [n for n, d in DESIGNS.items() if d.coupled]
TIPLESS = [n for n, d in DESIGNS.items() if d.tip_reach]
TIPLESS_WITH_GEOMETRY = [n for n in TIPLESS if max(DESIGNS[n].tip_reach.values()) > 0]

# What the mimic tags mean: each follower's direct leader as the URDF declares it ...
_SVH_DISTAL = {f"{f}_j3": Mimic(f"{f}_j2", 1.0, 0.0) for f in ("index", "middle", "ring", "little")}
_PSYONIC = (1.05851325, 0.72349796)
_CHAIN = {
    f"{f}_{j}": m
    for f in ("index", "middle")
    for j, m in (("j3", Mimic(f"{f}_j2", 0.5, 0.0)), ("j4", Mimic(f"{f}_j3", 0.8, 0.1)))
}
DECLARED: dict[str, dict[str, Mimic]] = {
    "cross_finger_mimic": {
        "index_spread": Mimic("little_spread", 0.5, 0.0),
        "ring_spread": Mimic("little_spread", 0.5, 0.0),
        **_SVH_DISTAL,
    },
    # Right_index_q2's leader "index_q1" does not exist: it is no coupling
    "missing_mimic_leader": {
        f"Right_{f}_q2": Mimic(f"Right_{f}_q1", *_PSYONIC) for f in ("middle", "ring", "pinky")
    },
    "mimic_chain": _CHAIN,
    "fixed_non_finger_leaves": {
        f"{p}J1": Mimic(f"{p}J2", 1.0, 0.0) for p in ("FF", "MF", "RF", "LF")
    },
    "hand_in_arm": {"middle_j3": Mimic("middle_j2", 1.0, 0.0)},
}
# ... and composed to the independent joint at the root of its chain (x0.8 (x0.5 j2) + 0.1)
RESOLVED = {
    **DECLARED,
    "mimic_chain": {
        **_CHAIN,
        "index_j4": Mimic("index_j2", 0.4, 0.1),
        "middle_j4": Mimic("middle_j2", 0.4, 0.1),
    },
}
# The leader ranges the followers' own limits cut (the corpus is built so that some must be).
CUT = {
    "cross_finger_mimic": {"little_spread": (0.0, 0.4), "index_j2": (0.0, 1.3)},
    "mimic_chain": {"index_j2": (0.0, 1.25)},
    "missing_mimic_leader": {
        f"Right_{f}_q1": (0.0, (2.6586 - _PSYONIC[1]) / _PSYONIC[0])
        for f in ("middle", "ring", "pinky")
    },
}
ZDOT = np.r_[1.0, 0.5, np.zeros(18)]


# ---------------------------------------------------------------------------------- helpers


def _write(name: str, tmp_path: Path) -> Path:
    return write_pattern(name, tmp_path / name)


def _load(name: str, tmp_path: Path, **kwargs) -> tuple[sk.Hand, Path]:
    path = _write(name, tmp_path)
    return sk.load_hand(path, root_link=DESIGNS[name].root_link, **kwargs), path


def _urdf_joints(xml: str, root_link: str | None = None) -> dict[str, dict]:
    """The URDF's joints below ``root_link`` (all without), in file order: type, limits, mimic."""
    root = ET.fromstring(xml)
    joints = {}
    for j in root.findall("joint"):
        limit, mimic = j.find("limit"), j.find("mimic")
        joints[j.get("name")] = {
            "type": j.get("type"),
            "parent": j.find("parent").get("link"),
            "child": j.find("child").get("link"),
            "limits": None
            if limit is None
            else (float(limit.get("lower")), float(limit.get("upper"))),
            "mimic": None
            if mimic is None
            else Mimic(
                mimic.get("joint"),
                float(mimic.get("multiplier", 1.0)),
                float(mimic.get("offset", 0.0)),
            ),
        }
    if root_link is None:
        return joints
    below, links = set(), {root_link}
    for _ in joints:  # grow the sub-tree to its fixed point
        for name, j in joints.items():
            if j["parent"] in links:
                below.add(name)
                links.add(j["child"])
    return {n: j for n, j in joints.items() if n in below}


def _movable(joints: dict[str, dict]) -> dict[str, dict]:
    return {n: j for n, j in joints.items() if j["type"] != "fixed"}


def _independent_of(joint: str, movable: dict[str, dict]) -> tuple[str, float, float]:
    """The independent joint ``joint`` follows, with the composed multiplier and offset (the
    joint itself, x1 +0, when it is independent or its tag names no movable joint)."""
    mult, off = 1.0, 0.0
    while (m := movable[joint]["mimic"]) is not None and m.leader in movable:
        mult, off = mult * m.multiplier, mult * m.offset + off
        joint = m.leader
    return joint, mult, off


def _samples(hand: sk.Hand, rng: np.random.Generator) -> np.ndarray:
    """Configurations in [lower, upper]: both ends, corners (all of them for a few joints, else
    a random subset) and uniform random points."""
    lo, hi = hand.lower, hand.upper
    if hand.nq <= 10:
        bits = (np.arange(2**hand.nq)[:, None] >> np.arange(hand.nq)) & 1
    else:
        bits = rng.integers(0, 2, size=(256, hand.nq))
    corners = lo + bits * (hi - lo)
    return np.vstack([lo, hi, corners, rng.uniform(lo, hi, size=(200, hand.nq))])


def _interior(hand: sk.Hand, rng: np.random.Generator) -> np.ndarray:
    return hand.lower + (hand.upper - hand.lower) * rng.uniform(0.15, 0.85, hand.nq)


def _point_index(hand: sk.Hand, frame: str) -> int:
    matches = [i for i, r in enumerate(hand.reference_points) if r.frame == frame]
    assert len(matches) == 1, f"{frame}: reference points {hand.reference_points}"
    return matches[0]


def _numbers(text: str) -> list[float]:
    return [float(v) for v in re.findall(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?", text)]


def _angle_deg(u: np.ndarray, v: np.ndarray) -> float:
    c = float(u @ v / (np.linalg.norm(u) * np.linalg.norm(v)))
    return float(np.degrees(np.arccos(np.clip(c, -1.0, 1.0))))


@pytest.fixture(scope="module")
def human() -> sk.Hand:
    return sk.load_hand("paradigmatic")


# -------------------------------------------------------------------------- the corpus itself


@pytest.mark.parametrize("name", [*PATTERNS, "mimic_cycle"])
def test_pattern_urdf_is_valid_for_yourdfpy_and_pinocchio(name, tmp_path):
    """The corpus is sound: a test below that fails does so because of the library."""
    path = _write(name, tmp_path)
    xml = path.read_text()
    urdf = yourdfpy.URDF.load(io.BytesIO(xml.encode()), load_meshes=False, build_scene_graph=False)
    model = pin.buildModelFromXML(xml, mimic=False)
    movable = _movable(_urdf_joints(xml))
    assert model.nq == len(movable)
    for jname, joint in movable.items():
        assert joint["limits"] is not None and joint["limits"][0] < joint["limits"][1], jname
        assert urdf.joint_map[jname].axis is not None
    if name in DESIGNS:
        design = DESIGNS[name]
        for tip, chain in design.fingers.items():
            assert tip in urdf.link_map
            assert all(j in movable for j in chain), (tip, chain)
        for mesh in re.findall(r'filename="([^"]+)"', xml):
            assert (path.parent / mesh).is_file(), mesh


# ----------------------------------------------------------------------------- coupling


@pytest.mark.parametrize("name", PATTERNS)
def test_joint_names_are_the_independent_joints_in_file_order(name, tmp_path):
    hand, path = _load(name, tmp_path)
    movable = _movable(_urdf_joints(path.read_text(), DESIGNS[name].root_link))
    expected = [n for n in movable if _independent_of(n, movable)[0] == n]
    assert list(hand.joint_names) == expected


@pytest.mark.parametrize("name", COUPLED)
def test_declared_and_resolved_couplings_match_the_mimic_tags(name, tmp_path):
    hand, _ = _load(name, tmp_path)

    def close(a: dict, b: dict) -> bool:
        return a.keys() == b.keys() and all(
            a[k].leader == b[k].leader
            and a[k].multiplier == pytest.approx(b[k].multiplier, abs=1e-12)
            and a[k].offset == pytest.approx(b[k].offset, abs=1e-12)
            for k in a
        )

    assert close(dict(hand.coupling.declared), DECLARED[name]), hand.coupling.declared
    assert close(dict(hand.coupling.resolved), RESOLVED[name]), hand.coupling.resolved


def test_missing_mimic_leader_warns_naming_the_joint_and_frees_the_follower(tmp_path):
    path = _write("missing_mimic_leader", tmp_path)
    with pytest.warns(sk.HandWarning, match="Right_index_q2") as record:
        hand = sk.load_hand(path)
    assert any("index_q1" in str(w.message) for w in record)
    assert "Right_index_q2" in hand.joint_names
    assert "Right_index_q2" not in hand.coupling.declared
    k = hand.joint_names.index("Right_index_q2")
    assert (hand.lower[k], hand.upper[k]) == pytest.approx((0.0, 2.6586))  # its own limits


def test_mimic_cycle_raises_hand_error_naming_the_cycle(tmp_path):
    path = _write("mimic_cycle", tmp_path)
    with pytest.raises(sk.HandError, match="cycle") as info:
        sk.load_hand(path)
    assert "index_j3" in str(info.value) and "index_j4" in str(info.value)


@pytest.mark.parametrize("name", PATTERNS)
def test_leader_ranges_are_cut_just_enough_to_keep_followers_in_their_limits(name, tmp_path):
    hand, path = _load(name, tmp_path)
    movable = _movable(_urdf_joints(path.read_text(), DESIGNS[name].root_link))
    lo = {n: movable[n]["limits"][0] for n in hand.joint_names}
    hi = {n: movable[n]["limits"][1] for n in hand.joint_names}
    for follower, joint in movable.items():
        leader, m, o = _independent_of(follower, movable)
        if leader == follower:
            continue
        flo, fhi = joint["limits"]
        a, c = sorted(((flo - o) / m, (fhi - o) / m))
        lo[leader], hi[leader] = max(lo[leader], a), min(hi[leader], c)
    assert hand.lower == pytest.approx([lo[n] for n in hand.joint_names], abs=1e-12)
    assert hand.upper == pytest.approx([hi[n] for n in hand.joint_names], abs=1e-12)
    for leader, bounds in CUT.get(name, {}).items():  # the corpus does cut these
        k = hand.joint_names.index(leader)
        assert (hand.lower[k], hand.upper[k]) == pytest.approx(bounds, abs=1e-9)


@pytest.mark.parametrize("name", PATTERNS)
def test_every_joint_stays_in_its_urdf_limits_over_the_hand_limits(name, tmp_path, rng):
    hand, path = _load(name, tmp_path)
    movable = _movable(_urdf_joints(path.read_text(), DESIGNS[name].root_link))
    idx = {n: hand.model.joints[hand.model.getJointId(n)].idx_q for n in movable}
    for q in _samples(hand, rng):
        qp = hand.to_pinocchio(q)
        for jname, k in idx.items():
            lo, hi = movable[jname]["limits"]
            assert lo - 1e-9 <= qp[k] <= hi + 1e-9, (jname, qp[k], (lo, hi), q)
        for follower, mimic in RESOLVED.get(name, {}).items():  # and follows its leader
            lead = qp[idx[mimic.leader]]
            assert qp[idx[follower]] == pytest.approx(mimic.multiplier * lead + mimic.offset)


@pytest.mark.parametrize("name", PATTERNS)
def test_jacobian_matches_central_finite_differences(name, tmp_path, rng):
    hand, _ = _load(name, tmp_path)
    h = 1e-6
    for _ in range(3):
        q = _interior(hand, rng)
        pos, J = hand.kinematics(q)
        assert np.allclose(pos, hand.positions(q), atol=0)
        fd = np.column_stack(
            [
                (hand.positions(q + h * e) - hand.positions(q - h * e)).ravel() / (2 * h)
                for e in np.eye(hand.nq)
            ]
        )
        assert J.shape == (3 * hand.n_points, hand.nq)
        assert np.linalg.norm(J - fd) <= 1e-6 * np.linalg.norm(J)


# --------------------------------------------------------------------------------- tips


@pytest.mark.parametrize("name", PATTERNS)
def test_tip_frames_are_the_finger_ends_one_per_finger(name, tmp_path):
    """No ee_link, imu, palm_camera or arm flange: only the fingers' ends."""
    hand, _ = _load(name, tmp_path)
    assert len(hand.tip_frames) == len(set(hand.tip_frames))
    assert set(hand.tip_frames) == set(DESIGNS[name].fingers)
    assert {r.frame for r in hand.reference_points} == set(DESIGNS[name].fingers)


@pytest.mark.parametrize("name", [n for n in PATTERNS if n not in TIPLESS])
def test_fixed_tip_frames_are_used_at_their_origin(name, tmp_path):
    hand, _ = _load(name, tmp_path)
    for tip in DESIGNS[name].fingers:
        ref = hand.reference_points[_point_index(hand, tip)]
        assert ref.offset == pytest.approx((0.0, 0.0, 0.0), abs=1e-12), ref


@pytest.mark.parametrize("name", TIPLESS_WITH_GEOMETRY)
def test_tipless_distal_point_is_at_the_far_end_of_its_geometry(name, tmp_path):
    hand, _ = _load(name, tmp_path)
    for frame, length in DESIGNS[name].tip_reach.items():
        offset = np.asarray(hand.reference_points[_point_index(hand, frame)].offset)
        # the distal links are built with +y along the finger, their far end at (0, length, 0)
        assert offset[1] > 0.8 * length, (frame, offset)
        assert np.linalg.norm(offset - [0.0, length, 0.0]) < 2e-3, (frame, offset)


def test_tipless_distal_without_geometry_keeps_the_link_origin(tmp_path):
    hand, _ = _load("tipless_distal_none", tmp_path)
    for frame in DESIGNS["tipless_distal_none"].tip_reach:
        ref = hand.reference_points[_point_index(hand, frame)]
        assert ref.offset == pytest.approx((0.0, 0.0, 0.0), abs=1e-12), ref


@pytest.mark.parametrize("name", [n for n in PATTERNS if n != "tipless_distal_none"])
def test_last_joint_of_each_finger_moves_its_point(name, tmp_path, rng):
    """Also a coupled last joint (loaded free, to see its own column); without geometry the point
    is on the last joint's axis by construction, so that hand is left out."""
    hand, _ = _load(name, tmp_path, mimic=False)
    J = hand.jacobian(_interior(hand, rng))
    for tip, chain in DESIGNS[name].fingers.items():
        i, k = _point_index(hand, tip), hand.joint_names.index(chain[-1])
        assert np.linalg.norm(J[3 * i : 3 * i + 3, k]) > 1e-3, (tip, chain[-1])


@pytest.mark.parametrize("name", PATTERNS)
def test_notes_explain_each_tip_choice(name, tmp_path):
    hand, _ = _load(name, tmp_path)
    for tip in DESIGNS[name].fingers:
        if tip in DESIGNS[name].tip_reach:  # a point placed for the user: say from what
            assert any(tip in n and "geometry" in n for n in hand.notes), (tip, hand.notes)
        else:
            assert any(tip in n for n in hand.notes), (tip, hand.notes)


@pytest.mark.parametrize("name", [n for n in PATTERNS if n != "missing_mimic_leader"])
def test_pattern_loads_without_hand_warnings(name, tmp_path):
    """Meshes referenced relative to the URDF are found; nothing else is wrong."""
    path = _write(name, tmp_path)
    with warnings.catch_warnings():
        warnings.simplefilter("error", sk.HandWarning)
        sk.load_hand(path, root_link=DESIGNS[name].root_link)


# ---------------------------------------------------------------------------- structure


@pytest.mark.parametrize("name", PATTERNS)
def test_generic_rank_is_full(name, tmp_path):
    """min(nq, 3 x fingers); without distal geometry each finger's last joint cannot move its
    point (on that joint's axis), so that hand loses one direction per finger."""
    hand, _ = _load(name, tmp_path)
    n_fingers = len(DESIGNS[name].fingers)
    expected = min(hand.nq, 3 * n_fingers)
    if name == "tipless_distal_none":
        expected = hand.nq - n_fingers
    assert hand.generic_rank == expected


def test_hand_cut_from_arm_has_only_hand_joints_in_the_palm_frame(tmp_path):
    hand, _ = _load("hand_in_arm", tmp_path)
    assert not {"shoulder_pan_joint", "elbow_joint", "wrist_joint"} & set(hand.joint_names)
    assert "tool0" not in hand.tip_frames
    q_open = np.clip(np.zeros(hand.nq), hand.lower, hand.upper)
    # in hand_palm_link's frame the straight index ends 9 cm (palm) + 9.5 cm (finger) along +y
    tip = hand.positions(q_open)[_point_index(hand, "index_tip")]
    assert tip == pytest.approx([-0.015, 0.185, 0.0], abs=1e-9)


@pytest.mark.parametrize("name", PATTERNS)
def test_hand_frame_is_estimated_within_10_degrees(name, tmp_path):
    hand, _ = _load(name, tmp_path)
    R, truth = np.asarray(hand.hand_frame), DESIGNS[name].hand_frame
    assert R.shape == (3, 3)
    assert np.allclose(R @ R.T, np.eye(3), atol=1e-9) and np.linalg.det(R) > 0
    source = getattr(hand, "hand_frame_source", None)
    for axis, est, true in zip("xyz", R, truth, strict=True):
        assert _angle_deg(est, true) <= 10.0, (axis, est, true, source)


@pytest.mark.parametrize("name", PATTERNS)
def test_hand_frame_source_says_how_it_was_found(name, tmp_path):
    hand, _ = _load(name, tmp_path)
    assert isinstance(hand.hand_frame_source, str) and hand.hand_frame_source.strip()


# ------------------------------------------------------------------------------- mapping


@pytest.mark.parametrize("name", PATTERNS)
def test_synergy_matrix_is_finite_with_one_row_per_joint(name, tmp_path, human):
    hand, _ = _load(name, tmp_path)
    S = sk.Mapper(human, hand, "ellipsoid", "dls").synergy_matrix()
    assert S.shape == (hand.nq, 20)
    assert np.isfinite(S).all()


@pytest.mark.parametrize("name", PATTERNS)
def test_dls_run_stays_finite(name, tmp_path, human):
    hand, _ = _load(name, tmp_path)
    traj = sk.Mapper(human, hand, "ellipsoid", "dls").run(ZDOT, duration=0.1, dt=0.01)
    assert len(traj) == 11
    assert np.isfinite(traj.q_r).all() and np.isfinite(traj.p_r).all()


@pytest.mark.parametrize("name", PATTERNS)
def test_qp_run_stays_within_the_joint_limits(name, tmp_path, human):
    hand, _ = _load(name, tmp_path)
    traj = sk.Mapper(human, hand, "ellipsoid", "qp").run(ZDOT, duration=0.1, dt=0.01)
    assert np.isfinite(traj.q_r).all()
    assert (traj.q_r >= hand.lower - 1e-9).all() and (traj.q_r <= hand.upper + 1e-9).all()


# -------------------------------------------------------------------------- command line


def _root_args(name: str) -> list[str]:
    root = DESIGNS[name].root_link
    return ["--root-link", root] if root else []


@pytest.mark.parametrize("name", PATTERNS)
def test_cli_inspect_lists_couplings_and_tip_choices(name, tmp_path, capsys):
    path = _write(name, tmp_path)
    assert main(["inspect", str(path), *_root_args(name)]) == 0
    lines = capsys.readouterr().out.splitlines()
    for follower, mimic in DECLARED.get(name, {}).items():
        found = False
        for line in (ln for ln in lines if follower in ln and mimic.leader in ln):
            values = _numbers(line.replace(follower, " ").replace(mimic.leader, " "))
            has_mult = any(v == pytest.approx(mimic.multiplier, rel=1e-3) for v in values)
            has_off = mimic.offset == 0 or any(
                v == pytest.approx(mimic.offset, abs=1e-3) for v in values
            )
            found = found or (has_mult and has_off)
        assert found, f"no line gives {follower} = {mimic} in:\n" + "\n".join(lines)
    for tip in DESIGNS[name].fingers:
        if tip in DESIGNS[name].tip_reach:
            assert any(tip in ln and "geometry" in ln for ln in lines), (tip, lines)
        else:
            assert any(tip in ln for ln in lines), (tip, lines)


@pytest.mark.parametrize("name", PATTERNS)
def test_cli_map_runs_on_the_file(name, tmp_path):
    path = _write(name, tmp_path)
    out = tmp_path / "run"
    argv = ["map", "--robot", str(path), "--out", str(out), "--quiet", "--duration", "0.05"]
    assert main([*argv, *_root_args(name)]) == 0
    assert (out / "mapping.json").is_file()


def test_cli_reports_a_mimic_cycle_as_one_error(tmp_path, capsys):
    path = _write("mimic_cycle", tmp_path)
    assert main(["inspect", str(path)]) == 2
    err = capsys.readouterr().err
    assert "cycle" in err and "Traceback" not in err
