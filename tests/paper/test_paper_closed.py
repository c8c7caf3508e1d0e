"""Tables I-II from closed grasps: no link inside the object, the cells against analyse_closure and
ferrari_canny on the contacts, the objects scaled by k_sc, the tables' layout.

Run on Santello's synergies (../shared); skipped without them. Table values are not asserted:
they are the experiment's outcome, reported in the README.
"""

from __future__ import annotations

import math

import coal
import numpy as np
import paper_cases as cases
import pinocchio as pin
import pytest
from conftest import SYNGRASP

from synergy_kin.errors import MappingError
from synergy_kin.grasp import analyse_closure, ferrari_canny
from synergy_kin.hands.collision import GJK_TOLERANCE
from synergy_kin.paper import (
    COLUMNS,
    ROWS,
    QualityParameters,
    QualityResults,
    closing_object,
    quality_table,
)
from synergy_kin.paper.closed_grasps import EPSILON_EDGES, ClosedGrasp, ClosedGrasps, closing_sign
from synergy_kin.paper.closed_objects import closing_path


@pytest.fixture(scope="module")
def results() -> QualityResults[ClosedGrasp]:
    if not (SYNGRASP / "santello_synergies.csv").is_file():
        pytest.skip(f"Santello synergies not found in {SYNGRASP}")
    return cases.closed_results()


def _grasps(results: QualityResults[ClosedGrasp]) -> list[tuple[str, str, ClosedGrasp]]:
    return [(t.robot, t.kind, g) for t in results.tables for g in t.grasps.values()]


def _signed_distances(hand, q: np.ndarray, obj) -> np.ndarray:
    """Every collision geometry's signed distance to ``obj`` at ``q``, by coal here."""
    model = hand.collision_model().geometry
    data, gdata = hand.model.createData(), pin.GeometryData(model)
    pin.updateGeometryPlacements(hand.model, data, model, gdata, hand.to_pinocchio(q))
    R, p = hand.base_pose
    placement = pin.SE3(R @ obj.rotation, R @ obj.center + p)
    request = coal.DistanceRequest()
    request.enable_signed_distance = True
    request.gjk_tolerance = GJK_TOLERANCE
    out = []
    for i, geometry in enumerate(model.geometryObjects):
        result = coal.DistanceResult()
        out.append(
            coal.distance(geometry.geometry, gdata.oMg[i], obj.coal_geometry(), placement,
                          request, result)
        )  # fmt: skip
    return np.array(out)


def test_tables_have_the_papers_rows_and_columns(results):
    assert [(t.robot, t.kind) for t in results.tables] == [
        (r, k) for r in cases.ROBOTS for k in ("sphere", "cube")
    ]
    for t in results.tables:
        assert t.rows == tuple(label for label, _ in ROWS) == (
            "Syn 1", "Syn 2", "Syn 3", "Syn [1-2]", "Syn [1-3]"
        )  # fmt: skip
        assert t.columns == COLUMNS == ("P", "VE", "VS", "JtJ", "F")
        assert set(t.grasps) == set(COLUMNS)
        md = t.markdown().splitlines()
        assert len(md) == 2 + len(ROWS) + 2  # header, rule, rows, epsilon, contacts
        assert md[-1].startswith("| contacts |") and md[-2].startswith("| epsilon |")


def test_no_link_ends_inside_the_object(results):
    for robot, kind, g in _grasps(results):
        d = _signed_distances(g.hand, g.closure.q, g.closure.object)
        assert d.min() >= -g.closure.tolerance, (robot, kind, g.column, d.min())
        assert np.all(g.closure.q >= g.hand.lower - 1e-12)
        assert np.all(g.closure.q <= g.hand.upper + 1e-12)


def test_contacts_lie_on_the_objects_surface(results):
    for _, _, g in _grasps(results):
        obj, c = g.closure.object, g.closure.contacts
        if obj.kind == "sphere" and c.n:
            r = np.linalg.norm(c.points - obj.center, axis=1)
            assert np.allclose(r, obj.size[0], atol=1e-6)
            radial = (obj.center - c.points) / r[:, None]
            assert np.allclose(c.normals, radial, atol=1e-4)  # inward, radial
        elif c.n:  # a box: each point on a face, |local coordinate| = half side on one axis
            local = (c.points - obj.center) @ obj.rotation
            assert np.allclose(np.abs(local).max(axis=1), 0.5 * obj.size[0], atol=1e-6)


def test_every_cell_is_analyse_closure_on_the_closures_contacts(results):
    params = QualityParameters()
    for t in results.tables:
        for (label, subset), row in zip(ROWS, t.cells, strict=True):
            for col, cell in zip(t.columns, row, strict=True):
                g = t.grasps[col]
                assert cell.synergies == tuple(i + 1 for i in subset)
                if g.n_contacts < 3:
                    assert cell.text == "-" and not cell.force_closure
                    continue
                ref = analyse_closure(
                    g.hand, g.closure, t.synergy_matrices[col], list(subset),
                    **params.grasp_kwargs(),
                )  # fmt: skip
                assert cell.force_closure == ref.force_closure, (t.robot, t.kind, label, col)
                assert cell.cost == pytest.approx(ref.cost, rel=1e-9)
                assert cell.text == (f"{ref.cost:.3g}" if ref.force_closure else "-")


def test_epsilon_is_ferrari_canny_of_the_contacts(results):
    for _, _, g in _grasps(results):
        c, obj = g.closure.contacts, g.closure.object
        if not c.n:
            assert g.epsilon == 0.0
            continue
        ref = ferrari_canny(c.points, c.normals, obj.center, mu=0.8, edges=EPSILON_EDGES,
                            length=obj.radius)  # fmt: skip
        assert g.epsilon == pytest.approx(ref.epsilon, rel=1e-12, abs=1e-15)


def test_robot_objects_are_the_humans_scaled_by_k_sc(results):
    for t in results.tables:
        human = t.grasps["P"].closure.object
        for col in COLUMNS[1:]:
            obj = t.grasps[col].closure.object
            assert obj.kind == human.kind == ("sphere" if t.kind == "sphere" else "box")
            assert np.allclose(np.asarray(obj.size) / np.asarray(human.size), t.k_sc)
            assert t.grasps[col].direction == t.grasps["P"].direction


def test_the_human_closes_along_synergy_1_and_the_sign_closes_it(results):
    setup = cases.setups()["modular", "sphere"]
    hand, q0 = setup.human_hand, setup.human.q_start
    s = cases.basis()[0][:, 0]
    sign = closing_sign(hand, q0, s)
    assert closing_sign(hand, q0, -s) == -sign

    def spread(q: np.ndarray) -> float:
        p = hand.positions(q)
        return float(np.sum((p - p.mean(axis=0)) ** 2))

    assert spread(q0 + 1e-4 * sign * s) < spread(q0)
    g = results.table("modular", "sphere").grasps["P"]
    moved = g.closure.q - hand.clip(q0)
    assert g.direction == sign and np.linalg.norm(moved) > 0
    assert math.isclose(abs(sign), 1.0)


def test_columns_must_start_with_the_human(results):
    setup = cases.setups()["modular", "sphere"]
    with pytest.raises(MappingError, match="start with P"):
        quality_table(setup, cases.basis()[0], source=ClosedGrasps(), columns=["VE", "P"])
    with pytest.raises(MappingError, match="no closed-grasp table"):
        results.table("allegro", "sphere")


def test_the_objects_clear_the_hands_at_their_starts_and_follow_the_rule(results):
    setup = cases.setups()["modular", "sphere"]
    hand, q0 = setup.human_hand, setup.human.q_start
    qdot = closing_sign(hand, q0, cases.basis()[0][:, 0]) * cases.basis()[0][:, 0]
    path = closing_path(hand, q0, qdot)
    thumb = [True, False, False, False]
    obj, reach = closing_object(hand, "sphere", q0, qdot, thumb=thumb, tolerance=1e-3)
    assert reach == pytest.approx(0.5 * (path.radii[0] + path.radii.min()))
    assert obj.size[0] <= reach + 1e-15  # shrunk, never grown
    assert path.radii[0] > reach > path.radii.min()
    assert _signed_distances(hand, q0, obj).min() > 1e-3
    for t in results.tables:  # every robot's object clears its start as well
        for col in COLUMNS[1:]:
            g = t.grasps[col]
            assert _signed_distances(g.hand, g.hand.start, g.closure.object).min() > 1e-3


def test_a_field_s_path_follows_its_motion():
    """The free path of a fixed synergy runs on the clipped straight line until every moving
    joint is at its limit; a remapped synergy's bends away from it."""
    import synergy_kin as sk
    from synergy_kin.grasp.remapped import RemappedSynergies
    from synergy_kin.grasp.synergy_field import FixedSynergies
    from synergy_kin.paper.closed_objects import PATH_STEP, field_path
    from synergy_kin.synergies import default_synergies

    human, robot = sk.load_hand("paradigmatic"), sk.load_hand("modular")
    basis = default_synergies().for_hand(human)
    mapper = sk.Mapper(human, robot, "ellipsoid", "pinv", basis.S[:, :1], human_q0=basis.mean)
    S = np.asarray(mapper.synergy_matrix())
    sign = closing_sign(robot, robot.start, S[:, 0])
    fixed = field_path(robot, FixedSynergies(S), robot.start, np.array([sign]))
    qdot = sign * S[:, 0]
    end = np.where(qdot > 0, robot.upper, robot.lower)
    moving = np.abs(qdot) > 1e-9 * np.abs(qdot).max()
    np.testing.assert_array_equal(fixed.q[-1][moving], end[moving])
    # every sample lies on the clipped line: q = clip(q0 + t qdot) for the t of a joint that
    # is still moving
    for q in fixed.q[1:]:
        free = (q > robot.lower) & (q < robot.upper) & (np.abs(qdot) > 1e-9)
        if free.any():
            i = int(np.flatnonzero(free)[0])
            t = (q[i] - robot.start[i]) / qdot[i]
            np.testing.assert_allclose(q, robot.clip(robot.start + t * qdot), atol=1e-12)
    steps = np.abs(np.diff(fixed.q, axis=0)).max(axis=1)
    assert np.all(steps <= PATH_STEP * (1 + 1e-12))
    remapped = RemappedSynergies(mapper)
    bent = field_path(robot, remapped, robot.start, np.array([sign]))
    again = field_path(robot, remapped, robot.start, np.array([sign]))
    np.testing.assert_array_equal(bent.q, again.q)  # the field is reset: the same path
    assert np.abs(bent.q[-1] - fixed.q[-1]).max() > 1e-3  # the remapped motion ends elsewhere
