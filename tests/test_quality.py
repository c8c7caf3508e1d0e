"""Grasp quality (Tables I-II) and the rigid-body experiment (Fig. 4): set-ups, tables, writer.

The tests assert invariants only (valid set-ups, consistency with analyse_grasp, the table's
shape and its "-" cells, a rigid zdot, the VE invariant, atomic output), not table values: those
depend on the synergy basis. They use the Santello synergies from ../shared when present, else a
seeded orthonormal basis (then the human starts at its configured start posture).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import SYNGRASP

import synergy_kin as sk
from synergy_kin.mapping import Mapper
from synergy_kin.objects.enclosing import min_enclosing_sphere
from synergy_kin.objects.virtual_object import object_matrix, object_pinv
from synergy_kin.paper import quality as ql

ROBOTS = ("modular", "dlr_hit2")


@pytest.fixture(scope="module")
def basis() -> tuple[np.ndarray, np.ndarray | None]:
    """(S, mean): Santello's when available, else a random orthonormal 20 x 15 basis."""
    s_path = SYNGRASP / "santello_synergies.csv"
    m_path = SYNGRASP / "santello_mean_posture.csv"
    if s_path.is_file() and m_path.is_file():
        S = np.loadtxt(s_path, delimiter=",", comments="#")
        return S, np.loadtxt(m_path, delimiter=",", comments="#")
    q, _ = np.linalg.qr(np.random.default_rng(11).normal(size=(20, 15)))
    return q, None


@pytest.fixture(scope="module")
def setups(basis) -> dict[tuple[str, str], ql.GraspSetup]:
    return {
        (robot, kind): ql.grasp_setup(robot, kind, synergies=basis, synergy_name="test basis")
        for robot in ROBOTS
        for kind in ql.OBJECT_KINDS
    }


@pytest.fixture(scope="module")
def rigid(basis) -> ql.RigidBodyResults:
    return ql.rigid_body_experiment(synergies=basis, synergy_name="test basis", duration=0.05)


# ------------------------------------------------------------------------------ set-ups
SURFACE_TOL = 1e-6  # m: contacts on the object surface


@pytest.mark.parametrize("kind", ql.OBJECT_KINDS)
@pytest.mark.parametrize("robot", ROBOTS)
@pytest.mark.parametrize("side", ["human", "robot"])
def test_setup_contacts_lie_on_the_object_within_limits_with_inward_normals(
    setups, robot, kind, side
):
    setup = setups[robot, kind]
    grasp = getattr(setup, side)
    hand = setup.human_hand if side == "human" else setup.robot_hand
    obj = grasp.object
    assert grasp.points == hand.point_names
    p = hand.positions(grasp.q)
    assert np.allclose(p, grasp.contacts, atol=1e-15)
    assert grasp.residual < SURFACE_TOL
    assert np.abs(obj.signed_distance(p)).max() < SURFACE_TOL
    assert np.all(grasp.q >= hand.lower) and np.all(grasp.q <= hand.upper)
    assert grasp.limit_margin >= 0.0
    n = grasp.normals
    assert np.allclose(np.linalg.norm(n, axis=1), 1.0, atol=1e-12)
    if kind == "sphere":
        radial = obj.center - p
        radial /= np.linalg.norm(radial, axis=1)[:, None]
        assert np.allclose(n, radial, atol=1e-9)  # towards the centre: into the object
    else:
        # the nearest face is the assigned one, the contact well inside its edges, and the
        # normal is minus that face's outward normal
        assert obj.nearest_faces(p) == grasp.faces
        loc = obj.local(p)
        inner = obj.half * (1.0 - obj.face_margin) + SURFACE_TOL
        for i, f in enumerate(grasp.faces):
            lateral = np.delete(loc[i], f // 2)
            assert np.abs(lateral).max() <= inner
            assert np.allclose(n[i], -obj.outward_normal(f), atol=1e-12)
            assert n[i] @ (obj.center - p[i]) > 0  # into the object
        thumb = [i for i, f in enumerate(grasp.faces) if f == 1]
        assert thumb and len(thumb) < len(grasp.faces)  # opposing faces


@pytest.mark.parametrize("kind", ql.OBJECT_KINDS)
@pytest.mark.parametrize("robot", ROBOTS)
def test_robot_object_is_the_human_object_scaled_by_k_sc(setups, robot, kind):
    setup = setups[robot, kind]
    h, r = setup.human_hand, setup.robot_hand
    r_h = min_enclosing_sphere(h.positions(setup.human.q_start))[1]
    r_r = min_enclosing_sphere(r.positions(setup.robot.q_start))[1]
    assert setup.k_sc == pytest.approx(r_r / r_h, rel=1e-12)
    assert setup.robot.object.size == pytest.approx(setup.k_sc * setup.human.object.size, 1e-12)
    assert setup.human.object.kind == setup.robot.object.kind == kind
    assert np.allclose(setup.robot.q_start, r.start)
    assert setup.human.points == ql.HUMAN_CONTACTS
    assert setup.robot.points == ql.ROBOT_CONTACTS[robot]
    # the thumb face holds exactly the robot contacts paired with the human thumb
    if kind == "cube":
        paired_thumb = tuple(1 if setup.pairs[i] == 0 else 0 for i in range(r.n_points))
        assert setup.robot.faces == paired_thumb


def test_placement_moves_only_the_joints_when_the_object_is_fixed(setups):
    setup = setups["dlr_hit2", "sphere"]
    hand, obj = setup.robot_hand, setup.robot.object.moved([0.002, 0.0, 0.0])
    placed = ql.place_points_on_object(hand, hand.start, obj, move_object=False)
    assert placed.object is obj
    assert placed.residual < SURFACE_TOL
    assert np.abs(obj.signed_distance(hand.positions(placed.q))).max() < SURFACE_TOL


def test_object_target_derivatives_match_finite_differences():
    rng = np.random.default_rng(5)
    axes = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    axes[:, 2] *= np.sign(np.linalg.det(axes))
    cube = ql.GraspObject("cube", [0.01, -0.02, 0.03], 0.05, axes, face_margin=0.1)
    sphere = ql.GraspObject("sphere", [0.01, -0.02, 0.03], 0.03, np.eye(3))
    pts = cube.center + 0.02 * rng.normal(size=(4, 3))
    faces = [0, 1, 2, 5]
    h = 1e-7
    for obj, fc in ((cube, faces), (sphere, None)):
        tgt, d_pt, d_c, d_w = obj.targets(pts, fc)
        for k in range(3):
            e = np.zeros(3)
            e[k] = h
            assert np.allclose((obj.targets(pts + e, fc)[0] - tgt) / h, d_pt[:, :, k], atol=1e-4)
            moved = obj.moved(e)
            assert np.allclose((moved.targets(pts, fc)[0] - tgt) / h, d_c[:, :, k], atol=1e-4)
            turned = obj.moved(np.zeros(3), e)
            assert np.allclose((turned.targets(pts, fc)[0] - tgt) / h, d_w[:, :, k], atol=1e-4)


# ------------------------------------------------------------------------------- tables
def _direct(setup: ql.GraspSetup, S: np.ndarray, cols: list[int], params: ql.QualityParameters):
    """analyse_grasp of the human grasp, built here from the set-up's geometry."""
    hand, grasp = setup.human_hand, setup.human
    p, jac = hand.kinematics(grasp.q)
    obj = grasp.object
    if obj.kind == "sphere":
        normals = (obj.center - p) / np.linalg.norm(obj.center - p, axis=1)[:, None]
    else:
        normals = np.array([-obj.outward_normal(f) for f in obj.nearest_faces(p)])
    return sk.analyse_grasp(
        sk.contact_jacobian(jac),
        p,
        obj.center,
        normals,
        S,
        cols,
        Ks=1e3,
        Kq=1e-3,
        Kz=1e-3,
        mu=params.mu,
        fmin=params.fmin,
        fmax=params.fmax,
        k=params.k,
    )


@pytest.mark.parametrize("kind", ql.OBJECT_KINDS)
def test_P_column_equals_analyse_grasp_for_synergies_1_to_7(setups, basis, kind):
    setup = setups["dlr_hit2", kind]
    assert len(setup.human.points) == 4
    params = ql.QualityParameters()
    assert (params.Ks, params.Kq, params.Kz) == (1e3, 1e-3, 1e-3)  # SynGrasp's unit, in SI
    S = basis[0]
    table = ql.quality_table(setup, S, params, rows=[("Syn [1-7]", range(7))], columns=["P"])
    cell = table.cell("Syn [1-7]", "P")
    ref = _direct(setup, S, list(range(7)), params)
    assert cell.synergies == tuple(range(1, 8))
    assert cell.force_closure == ref.force_closure
    assert cell.cost == pytest.approx(ref.cost, rel=1e-9)
    assert cell.internal_forces == ref.E.shape[1] == 6  # 7 synergies span null(G) of 4 contacts
    assert np.array_equal(table.synergy_matrices["P"], S)


def test_table_layout_and_dashes_exactly_where_force_closure_fails(setups, basis):
    setup = setups["modular", "cube"]
    table = ql.quality_table(setup, basis[0])
    assert table.rows == ("Syn 1", "Syn 2", "Syn 3", "Syn [1-2]", "Syn [1-3]")
    assert table.columns == ("P", "VE", "VS", "JtJ", "F")
    assert len(table.cells) == 5 and all(len(r) == 5 for r in table.cells)
    lines = table.markdown().splitlines()
    assert lines[0] == "| Synergies | P | VE | VS | JtJ | F |"
    for i, (label, subset) in enumerate(ql.ROWS):
        texts = [c.text for c in table.cells[i]]
        assert lines[2 + i] == f"| {label} | " + " | ".join(texts) + " |"
        for j, c in enumerate(table.cells[i]):
            assert (c.row, c.column) == (label, table.columns[j])
            assert c.synergies == tuple(k + 1 for k in subset)
            assert (c.text == "-") == (not c.force_closure)
            assert (c.value is None) == (not c.force_closure)
            if c.force_closure:
                assert c.text == f"{c.cost:.3g}" and c.cost < 1e3
            else:
                assert c.cost > 1.0 / (2.0 * 0.01**2)  # SGVcost: a constraint within k of failing
    # mapped columns are robot matrices, P the human's
    r, h = setup.robot_hand, setup.human_hand
    for col, mat in table.synergy_matrices.items():
        assert mat.shape == ((h if col == "P" else r).nq, basis[0].shape[1])
    C = Mapper(h, r, "joint_to_joint", "pinv", basis[0]).C
    assert np.allclose(table.synergy_matrices["JtJ"], C @ basis[0])


def test_mapped_columns_use_the_mapper_at_the_grasp_configurations(setups, basis):
    setup = setups["dlr_hit2", "sphere"]
    S = basis[0][:, :3]
    mats = ql.mapped_synergy_matrices(setup, S, solver="pinv", methods=["VE"])
    mapper = Mapper(
        setup.human_hand,
        setup.robot_hand,
        "ellipsoid",
        "pinv",
        S,
        human_q0=setup.human.q,
        robot_q0=setup.robot.q,
        k_sc=setup.k_sc,
    )
    assert np.allclose(mats["VE"], mapper.synergy_matrix(), rtol=0, atol=1e-12)
    res = ql.analyse_hand_grasp(setup.robot, setup.robot_hand, mats["VE"], [0, 1])
    table = ql.quality_table(setup, S, rows=[("Syn [1-2]", (0, 1))], columns=["VE"])
    assert table.cell("Syn [1-2]", "VE").cost == pytest.approx(res.cost, rel=1e-9)


# ---------------------------------------------------------------------- rigid-body motion
@pytest.mark.parametrize("robot, n_contacts, n_syn", [("modular", 3, 4), ("dlr_hit2", 4, 7)])
def test_rigid_body_zdot_moves_the_human_object_rigidly(rigid, basis, robot, n_contacts, n_syn):
    run = rigid.run(robot)
    assert len(run.human_contacts) == n_contacts and run.synergy_indices == tuple(range(n_syn))
    assert run.null_dim >= 1
    setup = run.setup
    used = [setup.human.points.index(c) for c in run.human_contacts]
    params = ql.QualityParameters()
    ana = ql.analyse_hand_grasp(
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


# ------------------------------------------------------------------------------- report
@pytest.fixture(scope="module")
def small_results(basis) -> ql.QualityResults:
    return ql.quality_tables(
        robots=("modular",), objects=("sphere",), synergies=basis, synergy_name="test basis"
    )


def test_write_quality_report_writes_tables_figure_and_parameters(tmp_path, small_results, rigid):
    out = ql.write_quality_report(tmp_path / "q", results=small_results, rigid=rigid)
    names = {p.name for p in out.iterdir()}
    assert {
        "quality_report.md",
        "table_i_sphere.csv",
        "quality_cells.csv",
        "fig4_rigid_body.png",
        "fig4_rms.csv",
        "fig4_paths.csv",
        "parameters.json",
    } <= names
    md = (out / "quality_report.md").read_text()
    assert "## Table I" in md and "### modular hand" in md and "## Fig. 4" in md
    for key, value in small_results.params.as_dict().items():
        assert f"- {key} = {value!r}" in md
    table = small_results.tables[0]
    assert table.markdown() in md
    assert f"k_sc = {table.setup.k_sc:.4f}" in md and "test basis" in md
    csv_lines = (out / "table_i_sphere.csv").read_text().splitlines()
    assert csv_lines[0] == "hand,synergies,P,VE,VS,JtJ,F"
    assert len(csv_lines) == 1 + len(ql.ROWS)
    assert (out / "fig4_rigid_body.png").read_bytes()[:4] == b"\x89PNG"
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".q.")]


def test_write_quality_report_is_atomic(tmp_path, small_results, rigid, monkeypatch):
    def broken(*_args, **_kwargs):
        raise RuntimeError("plot failed")

    monkeypatch.setattr(ql, "plot_rigid_body", broken)
    with pytest.raises(RuntimeError, match="plot failed"):
        ql.write_quality_report(tmp_path / "new", results=small_results, rigid=rigid)
    assert list(tmp_path.iterdir()) == []  # neither the directory nor a temporary one
    old = tmp_path / "old"
    old.mkdir()
    (old / "keep.txt").write_text("previous run")
    with pytest.raises(RuntimeError, match="plot failed"):
        ql.write_quality_report(old, results=small_results, rigid=rigid)
    assert [p.name for p in tmp_path.iterdir()] == ["old"]
    assert (old / "keep.txt").read_text() == "previous run"


def test_bad_inputs_raise(basis):
    with pytest.raises(sk.MappingError, match="unknown object"):
        ql.grasp_setup("modular", "cylinder", synergies=basis)
    with pytest.raises(sk.MappingError, match="fmax"):
        ql.QualityParameters(fmin=5.0, fmax=2.0)
    with pytest.raises(sk.SynergyError, match="shape"):
        ql.grasp_setup("modular", "sphere", synergies=basis[0][:10])
    with pytest.raises(sk.GeometryError, match="opposing"):
        # no modular contact is paired with the human thumb: nothing opposes the fingers
        ql.grasp_setup("modular", "cube", synergies=basis, robot_contacts=["f1_tip", "f3_tip"])
