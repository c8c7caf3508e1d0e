"""The grasp set-ups: contacts on the objects, the k_sc scaling, and bad inputs."""

from __future__ import annotations

import numpy as np
import paper_cases as cases
import pytest

import synergy_kin as sk
from synergy_kin.grasp.surface import nearest_faces, signed_distance
from synergy_kin.objects import min_enclosing_sphere
from synergy_kin.paper import (
    HUMAN_CONTACTS,
    ROBOT_CONTACTS,
    TABLE_OBJECTS,
    GraspSetup,
    QualityParameters,
    grasp_setup,
)


@pytest.fixture(scope="module")
def basis() -> tuple[np.ndarray, np.ndarray | None]:
    return cases.basis()


@pytest.fixture(scope="module")
def setups() -> dict[tuple[str, str], GraspSetup]:
    return cases.setups()


@pytest.mark.parametrize("kind", TABLE_OBJECTS)
@pytest.mark.parametrize("robot", cases.ROBOTS)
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
    assert grasp.residual < cases.SURFACE_TOL
    assert np.abs(signed_distance(obj, p)).max() < cases.SURFACE_TOL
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
        assert obj.kind == "box" and len(set(obj.size)) == 1  # a cube
        assert nearest_faces(obj, p) == grasp.faces
        loc = (p - obj.center) @ obj.rotation
        inner = 0.5 * obj.size[0] * (1.0 - QualityParameters().face_margin) + cases.SURFACE_TOL
        for i, f in enumerate(grasp.faces):
            lateral = np.delete(loc[i], f // 2)
            assert np.abs(lateral).max() <= inner
            outward = (1.0 if f % 2 == 0 else -1.0) * obj.rotation[:, f // 2]
            assert np.allclose(n[i], -outward, atol=1e-12)
            assert n[i] @ (obj.center - p[i]) > 0  # into the object
        thumb = [i for i, f in enumerate(grasp.faces) if f == 1]
        assert thumb and len(thumb) < len(grasp.faces)  # opposing faces


@pytest.mark.parametrize("kind", TABLE_OBJECTS)
@pytest.mark.parametrize("robot", cases.ROBOTS)
def test_robot_object_is_the_human_object_scaled_by_k_sc(setups, robot, kind):
    setup = setups[robot, kind]
    h, r = setup.human_hand, setup.robot_hand
    r_h = min_enclosing_sphere(h.positions(setup.human.q_start))[1]
    r_r = min_enclosing_sphere(r.positions(setup.robot.q_start))[1]
    assert setup.k_sc == pytest.approx(r_r / r_h, rel=1e-12)
    assert setup.robot.object.size == pytest.approx(
        tuple(setup.k_sc * v for v in setup.human.object.size), 1e-12
    )
    assert setup.human.object.kind == setup.robot.object.kind == (
        "sphere" if kind == "sphere" else "box"
    )
    assert np.allclose(setup.robot.q_start, r.start)
    assert setup.human.points == HUMAN_CONTACTS
    assert setup.robot.points == ROBOT_CONTACTS[robot]
    # the thumb face holds exactly the robot contacts paired with the human thumb
    if kind == "cube":
        paired_thumb = tuple(1 if setup.pairs[i] == 0 else 0 for i in range(r.n_points))
        assert setup.robot.faces == paired_thumb


def test_bad_inputs_raise(basis):
    with pytest.raises(sk.MappingError, match="unknown object"):
        grasp_setup("modular", "cylinder", synergies=basis)
    with pytest.raises(sk.MappingError, match="fmax"):
        QualityParameters(fmin=5.0, fmax=2.0)
    with pytest.raises(sk.SynergyError, match="shape"):
        grasp_setup("modular", "sphere", synergies=basis[0][:10])
    with pytest.raises(sk.GeometryError, match="opposing"):
        # no modular contact is paired with the human thumb: nothing opposes the fingers
        grasp_setup("modular", "cube", synergies=basis, robot_contacts=["f1_tip", "f3_tip"])
