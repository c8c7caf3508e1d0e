"""The grasp analysis of a closure: its Jacobian is the reference points' at the contacts, and
its force-closure cost the one :func:`synergy_kin.grasp.analyse_grasp` gives those contacts."""

from __future__ import annotations

import dataclasses

import numpy as np
import pinocchio as pin
import pytest

import synergy_kin as sk
from synergy_kin.grasp.closing import GeometricContacts, close_hand
from synergy_kin.grasp.closure_analysis import (
    SYNGRASP_PARAMETERS,
    analyse_closure,
    closure_jacobian,
)
from synergy_kin.grasp.object_pose import default_object_pose
from synergy_kin.grasp.objects import GraspObject
from synergy_kin.paper.parameters import QualityParameters
from synergy_kin.synergies import default_synergies


@pytest.fixture(scope="module")
def closed():
    hand = sk.load_hand("paradigmatic")
    S = default_synergies().for_hand(hand).S[:, :2]
    obj, _ = default_object_pose(hand, GraspObject("sphere", (0.02,)), S, [1.0, 0.0])
    closure = close_hand(hand, obj, S, [1.0, 0.0])
    assert closure.contacts.n >= 3
    return hand, S, closure


def _reference_point_jacobian(hand, closure):
    """The contacts as the hand's reference points (link frame + offset): Hand.kinematics."""
    data = hand.model.createData()
    pin.framesForwardKinematics(hand.model, data, hand.to_pinocchio(closure.q))
    points = []
    for link, p in zip(closure.contacts.links, closure.contacts.points, strict=True):
        frame = data.oMf[hand.model.getFrameId(link)]
        points.append((link, tuple(frame.actInv(np.asarray(p)))))
    return hand.with_reference_points(points).kinematics(closure.q)


def test_the_jacobian_is_the_reference_points(closed):
    hand, _, closure = closed
    positions, J = _reference_point_jacobian(hand, closure)
    np.testing.assert_allclose(positions, closure.contacts.points, atol=1e-12)
    np.testing.assert_allclose(closure_jacobian(hand, closure), J, atol=1e-12)


def test_the_cost_is_the_analysis_of_the_same_contacts(closed):
    hand, S, closure = closed
    _, J = _reference_point_jacobian(hand, closure)
    c = closure.contacts
    expected = sk.analyse_grasp(
        J, c.points, closure.object.center, c.normals, S, [0], **QualityParameters().grasp_kwargs()
    )
    got = analyse_closure(hand, closure, S, [0])
    assert got.force_closure == expected.force_closure
    assert got.cost == pytest.approx(expected.cost, rel=1e-9)
    assert got.E.shape == expected.E.shape


def test_the_defaults_are_the_tables_parameters():
    assert QualityParameters().grasp_kwargs() == SYNGRASP_PARAMETERS


def test_too_few_contacts_are_refused(closed):
    hand, S, closure = closed
    c = closure.contacts
    two = GeometricContacts(c.points[:2], c.normals[:2], c.links[:2], c.geometries[:2],
                            c.fingers[:2], c.distances[:2])  # fmt: skip
    with pytest.raises(sk.GeometryError, match="at least 3"):
        analyse_closure(hand, dataclasses.replace(closure, contacts=two), S)
