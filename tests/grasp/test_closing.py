"""Closing hands on objects along a synergy: the contacts lie on the object, their normals are
the object's, no link ends inside it, joint limits hold; directions that open, objects that
start inside the hand, and the object's spelling."""

from __future__ import annotations

import importlib.util
import sys

import coal
import numpy as np
import pinocchio as pin
import pytest
from conftest import ROOT

import synergy_kin as sk
from synergy_kin.errors import ConfigurationError, UsageError
from synergy_kin.grasp.closing import close_hand
from synergy_kin.grasp.object_pose import default_object_pose
from synergy_kin.grasp.objects import GraspObject, parse_object
from synergy_kin.hands.collision import GJK_TOLERANCE
from synergy_kin.synergies import default_synergies

TOL = 1e-3  # contact tolerance of the closures [m]
# coal's GJK stops at a duality gap of GJK_TOLERANCE (1e-9) relative to the shapes' size (at
# most ~0.1 m here), which bounds the error of a witness point, a normal's direction and a
# distance; three more orders cover the round-off of the placements (a witness point on a
# sphere is coal's centre + radius * direction, on the surface to machine precision)
COAL_PRECISION = 1e3 * GJK_TOLERANCE


@pytest.fixture(scope="module")
def paradigmatic():
    hand = sk.load_hand("paradigmatic")
    return hand, default_synergies().for_hand(hand).S[:, :1]


@pytest.fixture(scope="module")
def allegro(paradigmatic):
    human, _ = paradigmatic
    robot = sk.load_hand("allegro_right")
    mapper = sk.Mapper(human, robot, "ellipsoid", "pinv", default_synergies(), synergy_indices=[0])
    return robot, mapper.synergy_matrix()


def _sphere_closure(hand, S, radius):
    obj, _ = default_object_pose(hand, GraspObject("sphere", (radius,)), S, 1.0, tolerance=TOL)
    return obj, close_hand(hand, obj, S, 1.0, tolerance=TOL)


def _all_distances(hand, obj, q):
    """Every collision geometry's signed distance to the object at q, computed afresh."""
    model = hand.collision_model().geometry
    data, gdata = hand.model.createData(), pin.GeometryData(model)
    pin.updateGeometryPlacements(hand.model, data, model, gdata, hand.to_pinocchio(q))
    request = coal.DistanceRequest()
    request.enable_signed_distance = True
    shape, placement = obj.coal_geometry(), pin.SE3(obj.rotation, obj.center)
    out = []
    for g, go in enumerate(model.geometryObjects):
        result = coal.DistanceResult()
        out.append(coal.distance(go.geometry, gdata.oMg[g], shape, placement, request, result))
    return np.array(out)


@pytest.mark.parametrize("which", ["paradigmatic", "allegro"])
@pytest.mark.parametrize("radius", [0.02, 0.035])
def test_contacts_lie_on_the_sphere_with_radial_normals(which, radius, request):
    hand, S = request.getfixturevalue(which)
    obj, closure = _sphere_closure(hand, S, radius)
    c = closure.contacts
    assert closure.formed and c.n >= 2 and sum(closure.touched) >= 2
    rel = c.points - obj.center
    dist = np.linalg.norm(rel, axis=1)
    # the witness points are on the object itself
    np.testing.assert_array_less(np.abs(dist - radius), COAL_PRECISION)
    radial_in = -rel / dist[:, None]
    np.testing.assert_array_less(np.linalg.norm(c.normals - radial_in, axis=1), COAL_PRECISION)
    # every contact was made within the tolerance, none inside the object
    assert np.all(c.distances >= 0.0) and np.all(c.distances <= TOL)
    assert len(c.links) == c.n and all(isinstance(n, str) for n in c.links)


@pytest.mark.parametrize("which", ["paradigmatic", "allegro"])
def test_no_link_penetrates_and_the_limits_hold(which, request):
    hand, S = request.getfixturevalue(which)
    obj, closure = _sphere_closure(hand, S, 0.03)
    assert np.all(closure.q >= hand.lower) and np.all(closure.q <= hand.upper)
    d = _all_distances(hand, obj, closure.q)
    assert d.min() >= -TOL
    # the accepted steps keep every distance >= 0: only coal's precision below
    assert d.min() >= -COAL_PRECISION
    assert closure.joints == hand.joint_names


def test_a_touching_link_freezes_the_joints_that_move_it(paradigmatic):
    hand, S = paradigmatic
    obj, closure = _sphere_closure(hand, S, 0.03)
    moving = S[:, 0] != 0
    d = _all_distances(hand, obj, closure.q)
    names = hand.collision_model().names
    # a link that touched did not move afterwards: its distance at the end is its contact's
    contacts = closure.contacts
    for geometry, at_touch in zip(contacts.geometries, contacts.distances, strict=True):
        assert d[names.index(geometry)] == pytest.approx(at_touch, abs=COAL_PRECISION)
    # a finger that has not touched ran its joints to their limits
    for k, touched in enumerate(closure.touched):
        if touched:
            continue
        own = [i for i, n in enumerate(hand.joint_names) if n.startswith(hand.tip_frames[k][:4])]
        at_limit = np.isclose(closure.q[own], hand.upper[own]) | np.isclose(
            closure.q[own], hand.lower[own]
        )
        assert np.all(at_limit | ~moving[own])


def test_a_direction_that_opens_the_hand_forms_no_grasp(paradigmatic):
    hand, S = paradigmatic
    obj, _ = default_object_pose(hand, GraspObject("sphere", (0.03,)), S, 1.0, tolerance=TOL)
    # the paradigmatic hand's synergy 1 flexes every finger: reversed, it opens them all
    closure = close_hand(hand, obj, S, -1.0, tolerance=TOL)
    assert not closure.formed
    assert closure.contacts.n <= 1


def test_opening_toward_the_lower_limits_forms_no_grasp(allegro):
    hand, S = allegro
    obj, _ = default_object_pose(hand, GraspObject("sphere", (0.03,)), S, 1.0, tolerance=TOL)
    # the mapped synergy 1 mixes signs (reversed, it flexes some joints): open every joint instead
    opening = (hand.lower - hand.start)[:, None]
    closure = close_hand(hand, obj, opening, 1.0, tolerance=TOL)
    assert not closure.formed and closure.contacts.n == 0
    np.testing.assert_allclose(closure.q, hand.lower)


def test_an_object_inside_the_hand_at_the_start_is_refused(paradigmatic):
    hand, S = paradigmatic
    palm = hand.frame_position("palm", hand.start)
    with pytest.raises(ConfigurationError, match="starts inside the hand at link .*--object-pose"):
        close_hand(hand, GraspObject("sphere", (0.03,), (np.eye(3), palm)), S, 1.0)


def test_a_direction_of_the_wrong_length_is_refused(paradigmatic):
    hand, S = paradigmatic
    obj, _ = default_object_pose(hand, GraspObject("sphere", (0.03,)), S, 1.0)
    with pytest.raises(sk.SynergyError, match="direction"):
        close_hand(hand, obj, S, [1.0, 0.3])


def test_a_box_closure_keeps_out_of_the_box(allegro):
    hand, S = allegro
    obj, _ = default_object_pose(hand, GraspObject("box", (0.04, 0.04, 0.04)), S, 1.0)
    closure = close_hand(hand, obj, S, 1.0, tolerance=TOL)
    assert _all_distances(hand, obj, closure.q).min() >= -COAL_PRECISION
    # the witness points are on the box's surface: one coordinate at a half side
    local = (closure.contacts.points - obj.center) @ obj.rotation
    np.testing.assert_array_less(np.abs(np.abs(local).max(axis=1) - 0.02), COAL_PRECISION)


@pytest.mark.parametrize(
    ("text", "kind", "size"),
    [
        ("sphere:0.03", "sphere", (0.03,)),
        ("box:0.04,0.05,0.06", "box", (0.04, 0.05, 0.06)),
        ("cylinder:0.02,0.1", "cylinder", (0.02, 0.1)),
    ],
)
def test_parse_object(text, kind, size):
    obj = parse_object(text)
    assert obj.kind == kind and obj.size == size
    assert isinstance(obj.coal_geometry(), coal.ShapeBase)


@pytest.mark.parametrize(
    "text", ["sphere:-0.03", "sphere:nan", "box:0.04,0.04", "cone:0.1", "sphere", "box:a,b,c"]
)
def test_bad_object_spellings_are_usage_errors(text):
    with pytest.raises(UsageError, match="sphere:R"):
        parse_object(text)


def test_meshes(tmp_path):
    trimesh = pytest.importorskip("trimesh")
    path = tmp_path / "box.stl"
    trimesh.creation.box((0.02, 0.04, 0.06)).export(path)
    obj = parse_object(f"mesh:{path}")
    assert obj.radius == pytest.approx(0.5 * np.linalg.norm([0.02, 0.04, 0.06]))
    (tmp_path / "bad.stl").write_text("not a mesh")
    for bad in (tmp_path / "bad.stl", tmp_path / "missing.stl"):
        with pytest.raises(ConfigurationError, match="mesh"):
            parse_object(f"mesh:{bad}")


def test_a_mesh_closes_like_the_primitive_it_describes(allegro, tmp_path):
    trimesh = pytest.importorskip("trimesh")
    hand, S = allegro
    path = tmp_path / "box.stl"
    trimesh.creation.box((0.04, 0.04, 0.04)).export(path)
    box, _ = default_object_pose(hand, GraspObject("box", (0.04, 0.04, 0.04)), S, 1.0)
    mesh = parse_object(f"mesh:{path}", box.pose)
    a = close_hand(hand, box, S, 1.0, tolerance=TOL)
    b = close_hand(hand, mesh, S, 1.0, tolerance=TOL)
    # the same convex solid: GJK on the hull's vertices agrees with the box's to its precision,
    # so every step and bisection decides alike and the contacts coincide
    assert a.contacts.links == b.contacts.links and a.steps == b.steps
    np.testing.assert_allclose(b.contacts.points, a.contacts.points, atol=COAL_PRECISION)
    np.testing.assert_allclose(b.q, a.q, atol=1e-12)


def test_cylinder_contacts_lie_on_its_surface(paradigmatic):
    hand, S = paradigmatic
    radius, length = 0.02, 0.1
    # lying across the fingers: its axis (local z) along the hand's x
    across = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])
    start = GraspObject("cylinder", (radius, length), (across, np.zeros(3)))
    obj, _ = default_object_pose(hand, start, S, 1.0, tolerance=TOL)
    closure = close_hand(hand, obj, S, 1.0, tolerance=TOL)
    assert closure.contacts.n >= 1
    local = (closure.contacts.points - obj.center) @ obj.rotation
    on_side = np.abs(np.hypot(local[:, 0], local[:, 1]) - radius) <= COAL_PRECISION
    on_cap = np.abs(np.abs(local[:, 2]) - 0.5 * length) <= COAL_PRECISION
    assert np.all(on_side | on_cap)
    assert _all_distances(hand, obj, closure.q).min() >= -COAL_PRECISION


def test_a_hand_cut_out_of_an_arm_closes_in_its_base_frame(tmp_path, monkeypatch):
    # the arm's joints put the hand's base frame far from Pinocchio's world (turned, 0.7 m up):
    # the object's pose and the contacts are in the base frame all the same
    spec = importlib.util.spec_from_file_location(
        "hand_patterns", ROOT / "tests" / "hands" / "hand_patterns.py"
    )
    assert spec is not None and spec.loader is not None
    patterns = importlib.util.module_from_spec(spec)
    monkeypatch.setitem(sys.modules, spec.name, patterns)  # its dataclasses look it up there
    spec.loader.exec_module(patterns)
    path = patterns.write_pattern("hand_in_arm", tmp_path)
    hand = sk.load_hand(str(path), root_link="hand_palm_link")
    assert np.linalg.norm(hand._base_pos) > 0.5  # the premise: the base is not the world
    S = (hand.upper - hand.start)[:, None]  # every joint toward its upper limit: a fist
    obj, _ = default_object_pose(hand, GraspObject("sphere", (0.01,)), S, 1.0, tolerance=TOL)
    closure = close_hand(hand, obj, S, 1.0, tolerance=TOL)
    assert closure.formed
    rel = closure.contacts.points - obj.center
    dist = np.linalg.norm(rel, axis=1)
    np.testing.assert_array_less(np.abs(dist - 0.01), COAL_PRECISION)
    np.testing.assert_array_less(
        np.linalg.norm(closure.contacts.normals + rel / dist[:, None], axis=1), COAL_PRECISION
    )


def test_a_rate_at_round_off_level_does_not_move_its_joint(allegro):
    hand, _ = allegro
    obj = GraspObject("sphere", (0.01,), (np.eye(3), np.array([0.0, 0.0, 0.5])))  # out of reach
    S = np.zeros((hand.nq, 1))
    S[1] = 1.0  # one flexion joint closes (to its limit: nothing to touch)
    S[5] = 1e-14  # another's rate is a numerical zero
    closure = close_hand(hand, obj, S, 1.0)
    assert closure.q[1] == hand.upper[1] and closure.q[5] == hand.start[5]
    assert not closure.formed and closure.contacts.n == 0


def test_a_hand_without_collision_geometry_closes_with_capsules_of_its_visuals(tmp_path):
    """A URDF with visual geometry only: the closure stops its links on the object with the
    capsules fitted to their visuals, the contacts on the object, none inside it."""
    import re

    text = sk.load_hand("modular").source.read_text()
    urdf = tmp_path / "visual_only.urdf"
    urdf.write_text(re.sub(r"<collision>.*?</collision>", "", text, flags=re.S))
    hand = sk.load_hand(urdf)
    names = hand.collision_model().names
    assert names and all(n.endswith("_capsule") for n in names)
    human = sk.load_hand("paradigmatic")
    mapper = sk.Mapper(human, hand, "ellipsoid", "pinv", default_synergies(), synergy_indices=[0])
    obj, closure = _sphere_closure(hand, mapper.synergy_matrix(), 0.03)
    c = closure.contacts
    assert c.n >= 1 and sum(closure.touched) >= 1
    assert set(c.links) <= set(hand.model.names[1:]) | {f.name for f in hand.model.frames}
    rel = np.linalg.norm(c.points - obj.center, axis=1)
    np.testing.assert_array_less(np.abs(rel - 0.03), COAL_PRECISION)
    assert np.all(c.distances >= 0.0) and np.all(c.distances <= TOL)
    assert _all_distances(hand, obj, closure.q).min() >= -COAL_PRECISION


def test_a_remapped_closure_integrates_the_papers_map_along_the_motion():
    """Away from the object and the limits, closing along the synergies mapped anew at every
    step is the Mapper's own integration of eq. 19 (Euler, the closure's step sizes): the
    robot's path and the human's are the Mapper's."""
    from synergy_kin.grasp.closing import STEP
    from synergy_kin.grasp.remapped import RemappedSynergies

    human, robot = sk.load_hand("paradigmatic"), sk.load_hand("allegro_right")
    basis = default_synergies()

    def mapper():  # the virtual sphere: an exact fit, no iteration tolerance in the comparison
        return sk.Mapper(human, robot, "sphere", "pinv", basis, synergy_indices=[0])

    field = RemappedSynergies(mapper())
    far = GraspObject("sphere", (0.01,)).moved((np.eye(3), np.array([1.0, 1.0, 1.0])))
    n = 8
    closure = close_hand(robot, far, field, 1.0, start=mapper().q_r, max_steps=n)
    assert closure.steps == n and closure.contacts.n == 0
    reference = mapper()
    for _ in range(n):
        rates = reference.synergy_matrix()[:, 0]
        reference.step([1.0], STEP / np.abs(rates).max())
    # the same Euler steps, computed in another order (the map times S_h d against the solve
    # of its target): round-off of 1e-16 relative per step, times the map's conditioning and
    # 8 steps, far below 1e-12 rad
    np.testing.assert_allclose(closure.q, reference.q_r, rtol=0, atol=1e-12)
    np.testing.assert_allclose(field.q_h, reference.q_h, rtol=0, atol=1e-12)
    # and not the fixed matrix's path: the map changes along the motion
    fixed = close_hand(robot, far, mapper().synergy_matrix(), 1.0, start=mapper().q_r,
                       max_steps=n)  # fmt: skip
    assert np.abs(fixed.q - closure.q).max() > 1e-6


def test_a_remapped_closure_ends_when_the_human_hand_has_stopped():
    """Nothing touched: the human hand closes to the limits it moves toward, and there the
    robot's rates, its map, are nil: the closure ends without its step cap."""
    from synergy_kin.grasp.remapped import RemappedSynergies

    human, robot = sk.load_hand("paradigmatic"), sk.load_hand("allegro_right")
    mapper = sk.Mapper(human, robot, "sphere", "pinv", default_synergies(), synergy_indices=[0])
    field = RemappedSynergies(mapper)
    far = GraspObject("sphere", (0.01,)).moved((np.eye(3), np.array([1.0, 1.0, 1.0])))
    closure = close_hand(robot, far, field, 1.0, start=mapper.q_r, max_steps=5000)
    assert closure.steps < 5000 and closure.contacts.n == 0
    np.testing.assert_array_equal(field.human_rates(np.array([1.0])), 0.0)
    rates = mapper.S_h[:, 0]
    moving = rates != 0
    at_limit = np.where(rates > 0, field.q_h >= human.upper, field.q_h <= human.lower)
    assert at_limit[moving].all()


def _geometries(hand, prefix):
    return [i for i, n in enumerate(hand.collision_model().names) if n.startswith(prefix)]


def _pair_distance(hand, q, a, b):
    """The signed distance of two of the hand's collision geometries at q, computed afresh."""
    model = hand.collision_model().geometry
    data, gdata = hand.model.createData(), pin.GeometryData(model)
    pin.updateGeometryPlacements(hand.model, data, model, gdata, hand.to_pinocchio(q))
    request = coal.DistanceRequest()
    request.enable_signed_distance = True
    ga, gb = model.geometryObjects[a], model.geometryObjects[b]
    return coal.distance(ga.geometry, gdata.oMg[a], gb.geometry, gdata.oMg[b], request,
                         coal.DistanceResult())  # fmt: skip


@pytest.fixture(scope="module")
def index_sweep(paradigmatic):
    """The paradigmatic index finger closing and abducting toward the thumb, in joint space, with
    nothing to grasp in reach: without its pairs it ends 4 mm into the thumb."""
    hand, _ = paradigmatic
    far = GraspObject("sphere", (0.01,), (np.eye(3), [0.0, 0.5, 0.5]))
    rate = np.zeros(hand.nq)
    rate[[hand.joint_names.index(f"index_j{j}") for j in (1, 2, 3, 4)]] = 1.0
    return hand, far, rate


def test_a_closure_toward_a_posture_ends_at_its_stops(index_sweep):
    hand, far, rate = index_sweep
    moving = rate != 0
    goal = hand.start + 0.5 * rate * (hand.upper - hand.start)
    lower, upper = hand.start.copy(), np.where(moving, goal, hand.start)
    closure = close_hand(hand, far, np.eye(hand.nq), rate, stops=(lower, upper), tolerance=TOL)
    assert closure.contacts.n == 0 and not closure.formed
    np.testing.assert_array_equal(closure.q, upper)  # each joint stops exactly at its stop


def test_pairs_of_the_hand_stop_the_fingers_they_join(index_sweep):
    hand, far, rate = index_sweep
    index, thumb = _geometries(hand, "index_link"), _geometries(hand, "thumb_")
    pairs = [(a, b) for a in index for b in thumb]
    free = close_hand(hand, far, np.eye(hand.nq), rate, tolerance=TOL)
    depth = min(_pair_distance(hand, free.q, a, b) for a, b in pairs)
    assert depth < -1e-3  # the case has something to stop
    held = close_hand(hand, far, np.eye(hand.nq), rate, tolerance=TOL, between=pairs)
    d = np.array([_pair_distance(hand, held.q, a, b) for a, b in pairs])
    assert d.min() >= -COAL_PRECISION and d.min() <= TOL  # touching, not through
    assert held.contacts.n == 0  # a touch of the hand's own shapes is no contact
    # a pair already overlapping at the start (the knuckle sunk in the palm) is not watched:
    # adding the index's pairs with the palm changes nothing
    palm = _geometries(hand, "palm")
    assert min(_pair_distance(hand, hand.start, a, b) for a in index for b in palm) < 0
    more = close_hand(hand, far, np.eye(hand.nq), rate, tolerance=TOL,
                      between=pairs + [(a, b) for a in index for b in palm])  # fmt: skip
    np.testing.assert_array_equal(more.q, held.q)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"stops": ([0.0], [1.0])}, "stops must be two arrays"),
        ({"stops": "lower"}, "stops must be two arrays"),
        ({"stops": "swap"}, "lower <= upper"),
        ({"between": [(0, 10_000)]}, "collision geometries"),
        ({"between": [(3, 3)]}, "collision geometries"),
        ({"between": [(1, 2, 3)]}, "collision geometries"),
        ({"between": "palm"}, "collision geometries"),
    ],
)
def test_bad_stops_and_pairs(index_sweep, kwargs, match):
    hand, far, rate = index_sweep
    if kwargs.get("stops") == "swap":
        kwargs = {"stops": (hand.upper, hand.lower)}
    with pytest.raises(ConfigurationError, match=match) as exc:
        close_hand(hand, far, np.eye(hand.nq), rate, **kwargs)
    assert "\n" not in str(exc.value)
