"""The simulated grasp corpus and the committed default synergies built from it."""

from __future__ import annotations

import importlib.util

import coal
import numpy as np
import pinocchio as pin
import posture_corpus as pc
import pytest
from conftest import ROOT

import synergy_kin as sk
from synergy_kin.errors import SynergyError
from synergy_kin.synergies import (
    DEFAULT_SYNERGIES_PATH,
    SynergyBasis,
    default_synergies,
    npz_bytes,
)

TOL = 1e-5  # [m] contact and penetration tolerance of the checks (the simulation's is 1e-7)
# [m] how well the corpus search places an object: a bisection of its height halving a 1 mm bracket
# 30 times, on clearances that coal's GJK/EPA computes to 1e-9 m (posture_corpus._place, _Scene)
PLACEMENT_TOL = 1e-3 * 2.0**-30 + 1e-9


@pytest.fixture(scope="module")
def hand() -> sk.Hand:
    return sk.load_hand("paradigmatic")


@pytest.fixture(scope="module")
def stored() -> dict[str, np.ndarray]:
    with np.load(DEFAULT_SYNERGIES_PATH, allow_pickle=False) as npz:
        return {k: npz[k] for k in npz.files}


@pytest.fixture(scope="module")
def build_script():
    spec = importlib.util.spec_from_file_location(
        "build_default_synergies", ROOT / "scripts" / "build_default_synergies.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def stored_object(stored, i: int) -> pc.CorpusObject:
    kind = str(stored["object_kind"][i])
    n = {"sphere": 1, "cylinder": 2, "box": 3}[kind]
    return pc.CorpusObject(
        kind,
        tuple(float(v) for v in stored["object_size"][i][:n]),
        tuple(float(v) for v in stored["object_center"][i]),
        tuple(float(v) for v in stored["object_rpy"][i]),
        label=str(stored["object_label"][i]),
    )


def frame_positions(hand, q) -> np.ndarray:
    """The position of every frame of the hand model at ``q`` (hand joint order) [m], one a row."""
    data = hand.model.createData()
    pin.framesForwardKinematics(hand.model, data, hand.to_pinocchio(q))
    return np.array([frame.translation for frame in data.oMf])


def finger_distances(hand, q, obj: pc.CorpusObject) -> np.ndarray:
    """Each finger's smallest signed distance to ``obj``, straight from coal (no corpus code)."""
    gm = hand.geometry_model("collision")
    gd = pin.GeometryData(gm)
    pin.updateGeometryPlacements(hand.model, hand.model.createData(), gm, gd, hand.to_pinocchio(q))
    shape = obj.shape.coal_geometry()
    target = coal.Transform3s(obj.shape.rotation, obj.shape.center)
    out = np.full(len(pc.FINGERS), np.inf)
    for i, geom in enumerate(gm.geometryObjects):
        finger = geom.name.split("_")[0]
        if finger not in pc.FINGERS:
            continue
        req, res = coal.DistanceRequest(), coal.DistanceResult()
        pose = coal.Transform3s(gd.oMg[i].rotation, gd.oMg[i].translation)
        d = coal.distance(geom.geometry, pose, shape, target, req, res)
        k = pc.FINGERS.index(finger)
        out[k] = min(out[k], d)
    return out


def test_stored_corpus_is_large_within_limits_and_in_contact(hand, stored):
    q = stored["postures"]
    contacts = stored["contacts"]
    assert q.shape[0] >= 60 and q.shape[1] == hand.nq
    assert list(stored["fingers"]) == list(pc.FINGERS)
    assert np.all(q >= hand.lower) and np.all(q <= hand.upper)
    assert contacts[:, 0].all(), "the thumb opposes the fingers in every grasp"
    assert np.all(contacts[:, 1:].sum(axis=1) >= pc.MIN_FINGERS)
    kinds = set(stored["object_kind"])
    assert kinds == {"sphere", "cylinder", "box"}
    for i in range(len(q)):
        d = finger_distances(hand, q[i], stored_object(stored, i))
        assert np.all(d > -TOL), f"grasp {i} penetrates the object: {d}"
        assert np.all(np.abs(d[contacts[i]]) < TOL), f"grasp {i}: contacts not touching: {d}"
        assert np.all(d[~contacts[i]] >= TOL), f"grasp {i}: a finger off the list touches: {d}"


def test_abduction_varies_with_object_size(stored):
    # the basis must not be degenerate in abduction: the spread grows with the sphere's radius
    q, kind = stored["postures"], stored["object_kind"]
    spheres = kind == "sphere"
    radius = stored["object_size"][spheres, 0]
    spread = q[spheres, 4] - q[spheres, 16]  # index_j1 - little_j1
    assert np.corrcoef(radius, spread)[0, 1] > 0.5
    assert np.ptp(q[:, [4, 8, 12, 16]], axis=0).min() > 0.1


def test_stored_objects_are_the_corpus_objects(stored):
    objects = {o.label: o for o in pc.corpus_objects()}
    kept = [str(s) for s in stored["object_label"]]
    dropped = [str(s).split(": ")[0] for s in stored["dropped"]]
    assert sorted(kept + dropped) == sorted(objects), "the object list changed: rebuild the file"
    for i, label in enumerate(kept):
        obj = objects[label]
        placed = stored_object(stored, i)
        assert (placed.kind, placed.size, placed.rpy) == (obj.kind, obj.size, obj.rpy)
        assert placed.center[:2] == obj.center[:2]


def test_stored_basis_is_the_pca_of_the_stored_postures(hand, stored):
    pca = SynergyBasis.from_postures(stored["postures"], hand.joint_names)
    default = default_synergies()
    assert default.joint_names == hand.joint_names
    assert default.nz == pca.nz == hand.nq
    np.testing.assert_allclose(default.mean, pca.mean, atol=1e-12)
    np.testing.assert_allclose(default.explained_variance_ratio, pca.explained_variance_ratio)
    # the well-separated leading components are reproduced exactly, sign included
    np.testing.assert_allclose(default.S[:, :10], pca.S[:, :10], atol=1e-9)


def test_corpus_regenerates_identically(hand, stored, build_script):
    """A reduced corpus (every 12th stored grasp and the dropped objects) regenerates the stored
    grasps to the search's contact resolution on any CPU; on one machine the script's archive bytes
    are deterministic."""
    by_label = {o.label: o for o in pc.corpus_objects()}
    rows = list(range(0, len(stored["postures"]), 12))
    dropped = [str(s).split(": ")[0] for s in stored["dropped"]]
    objects = [by_label[str(stored["object_label"][i])] for i in rows] + [
        by_label[d] for d in dropped
    ]
    arrays = build_script.build(objects)
    # The search is reproducible to its contact resolution, not to its bisection step: the thumb
    # closes along the line through a least-squares goal that SciPy stops at its default tolerances
    # (up to 8e-5 rad from the optimum on this corpus, so 1e-7 to 3e-5 rad apart between BLAS
    # kernels), and a finger resting on the thumb follows it. What the search fixes is where the
    # hand is: every frame of a regenerated grasp lies within CONTACT_TOL, the distance at which the
    # search itself calls a finger touching, of the stored grasp's (the thumb's 5 cm reach times
    # 8e-5 rad is 4e-6 m; the kernels measure up to 4e-7 m). Another grasp (a changed constant, a
    # posture of another row or joint order) moves some frame by millimetres.
    for i, (got, want) in enumerate(zip(arrays["postures"], stored["postures"][rows], strict=True)):
        moved = np.linalg.norm(frame_positions(hand, got) - frame_positions(hand, want), axis=1)
        assert moved.max() < pc.CONTACT_TOL, f"grasp {rows[i]}: a frame moved {moved.max():.3g} m"
    # which fingers touch is decided with CONTACT_TOL: touching fingers are within 1e-7 m of the
    # object and the others beyond 5e-4 m, decades from the threshold either way
    np.testing.assert_array_equal(arrays["contacts"], stored["contacts"][rows])
    # the object's height is bisected 30 times in a 1 mm bracket on distances from GJK/EPA at 1e-9 m
    np.testing.assert_allclose(
        arrays["object_center"], stored["object_center"][rows], rtol=0, atol=PLACEMENT_TOL
    )
    assert len(arrays["dropped"]) == len(dropped)
    assert npz_bytes(arrays) == npz_bytes(build_script.build(objects))


def test_default_synergies(hand):
    basis = default_synergies()
    assert basis is default_synergies()  # cached
    assert basis.S.shape == (20, 20) and basis.joint_names == hand.joint_names
    assert np.all(basis.mean >= hand.lower) and np.all(basis.mean <= hand.upper)
    np.testing.assert_allclose(basis.S.T @ basis.S, np.eye(basis.nz), atol=1e-10)
    ratio = basis.explained_variance_ratio
    assert np.all(np.diff(ratio) <= 0) and ratio.sum() == pytest.approx(1.0)
    # synergy 1 closes the hand: the long fingers' flexion joints (j2-j4) increase on average
    flexion = [i for i, n in enumerate(hand.joint_names) if n[-1] in "234" and "thumb" not in n]
    assert basis.S[flexion, 0].mean() > 0.1
    with pytest.raises(ValueError):
        basis.S[0, 0] = 1.0  # read-only


def test_one_grasp(hand):
    sphere = pc.CorpusObject("sphere", (0.025,), (-0.005, 0.08, 0.0), label="ball")
    grasp, why = pc.grasp_object(hand, sphere)
    assert why == "" and grasp is not None
    assert "thumb" in grasp.contacts and len(grasp.contacts) >= 3
    assert np.all(grasp.q >= hand.lower) and np.all(grasp.q <= hand.upper)
    d = finger_distances(hand, grasp.q, grasp.object)
    np.testing.assert_allclose(d, grasp.distances, atol=1e-6)
    assert grasp.object.center[2] < -0.025  # placed below the palm
    # the fingers wrap: a long finger in contact is flexed
    assert grasp.q[hand.joint_names.index("middle_j3")] > 0.3


def test_objects_out_of_reach_are_dropped(hand):
    far = pc.CorpusObject("sphere", (0.01,), (0.0, 0.25, 0.0), label="far away")
    corpus = pc.generate_corpus(hand, [far])
    assert len(corpus) == 0 and corpus.postures.shape == (0, hand.nq)
    assert corpus.dropped[0][0] == "far away" and corpus.dropped[0][1]


@pytest.mark.parametrize(
    ("kind", "size", "center", "match"),
    [
        ("cone", (0.01,), (0, 0.08, 0), "unknown"),
        ("mesh", (), (0, 0.08, 0), "unknown"),
        ("box", (0.01, 0.02), (0, 0.08, 0), "3 finite size"),
        ("sphere", (-0.01,), (0, 0.08, 0), "> 0"),
        ("cylinder", (0.01, np.nan), (0, 0.08, 0), "finite size"),
        ("sphere", (0.01,), (0, np.inf, 0), "finite"),
    ],
)
def test_bad_objects(kind, size, center, match):
    with pytest.raises(sk.SynergyKinError, match=match) as exc:
        pc.CorpusObject(kind, size, center)
    assert "\n" not in str(exc.value)


def test_corpus_needs_the_paradigmatic_hand():
    with pytest.raises(SynergyError, match="paradigmatic"):
        pc.generate_corpus(sk.load_hand("modular"), [])
