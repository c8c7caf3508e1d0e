"""Tables I-II: the P column against analyse_grasp, the layout and "-" cells, mapped columns."""

from __future__ import annotations

import numpy as np
import paper_cases as cases
import pytest

import synergy_kin as sk
from synergy_kin.mapping import Mapper
from synergy_kin.paper import (
    ROWS,
    TABLE_OBJECTS,
    GraspSetup,
    QualityParameters,
    analyse_hand_grasp,
    mapped_synergy_matrices,
    quality_table,
)


@pytest.fixture(scope="module")
def basis() -> tuple[np.ndarray, np.ndarray | None]:
    return cases.basis()


@pytest.fixture(scope="module")
def setups() -> dict[tuple[str, str], GraspSetup]:
    return cases.setups()


def _direct(setup: GraspSetup, S: np.ndarray, cols: list[int], params: QualityParameters):
    """analyse_grasp of the human grasp, built here from the set-up's geometry."""
    hand, grasp = setup.human_hand, setup.human
    p, jac = hand.kinematics(grasp.q)
    obj = grasp.object
    if obj.kind == "sphere":
        normals = (obj.center - p) / np.linalg.norm(obj.center - p, axis=1)[:, None]
    else:
        # the face each contact is nearest, by its largest coordinate along the cube's axes
        loc = (p - obj.center) @ obj.rotation
        axis = np.argmax(np.abs(loc), axis=1)
        outward = obj.rotation[:, axis].T * np.sign(loc[np.arange(len(p)), axis])[:, None]
        normals = -outward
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


@pytest.mark.parametrize("kind", TABLE_OBJECTS)
def test_P_column_equals_analyse_grasp_for_synergies_1_to_7(setups, basis, kind):
    setup = setups["dlr_hit2", kind]
    assert len(setup.human.points) == 4
    params = QualityParameters()
    assert (params.Ks, params.Kq, params.Kz) == (1e3, 1e-3, 1e-3)  # SynGrasp's unit, in SI
    S = basis[0]
    table = quality_table(setup, S, params, rows=[("Syn [1-7]", range(7))], columns=["P"])
    cell = table.cell("Syn [1-7]", "P")
    ref = _direct(setup, S, list(range(7)), params)
    assert cell.synergies == tuple(range(1, 8))
    assert cell.force_closure == ref.force_closure
    assert cell.cost == pytest.approx(ref.cost, rel=1e-9)
    assert cell.internal_forces == ref.E.shape[1] == 6  # 7 synergies span null(G) of 4 contacts
    assert np.array_equal(table.synergy_matrices["P"], S)


def test_table_layout_and_dashes_exactly_where_force_closure_fails(setups, basis):
    setup = setups["modular", "cube"]
    table = quality_table(setup, basis[0])
    assert table.rows == ("Syn 1", "Syn 2", "Syn 3", "Syn [1-2]", "Syn [1-3]")
    assert table.columns == ("P", "VE", "VS", "JtJ", "F")
    assert len(table.cells) == 5 and all(len(r) == 5 for r in table.cells)
    lines = table.markdown().splitlines()
    assert lines[0] == "| Synergies | P | VE | VS | JtJ | F |"
    for i, (label, subset) in enumerate(ROWS):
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
    C = Mapper(h, r, "joint_to_joint", "pinv", basis[0]).method.C
    assert np.allclose(table.synergy_matrices["JtJ"], C @ basis[0])


def test_mapped_columns_use_the_mapper_at_the_grasp_configurations(setups, basis):
    setup = setups["dlr_hit2", "sphere"]
    S = basis[0][:, :3]
    mats = mapped_synergy_matrices(setup, S, solver="pinv", methods=["VE"])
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
    res = analyse_hand_grasp(setup.robot, setup.robot_hand, mats["VE"], [0, 1])
    table = quality_table(setup, S, rows=[("Syn [1-2]", (0, 1))], columns=["VE"])
    assert table.cell("Syn [1-2]", "VE").cost == pytest.approx(res.cost, rel=1e-9)
