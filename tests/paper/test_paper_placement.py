"""Placing the contacts on an object with the joints only."""

from __future__ import annotations

import numpy as np
import paper_cases as cases
import pytest

from synergy_kin.grasp.surface import signed_distance
from synergy_kin.paper import GraspSetup, place_points_on_object


@pytest.fixture(scope="module")
def setups() -> dict[tuple[str, str], GraspSetup]:
    return cases.setups()


def test_placement_moves_only_the_joints_when_the_object_is_fixed(setups):
    setup = setups["dlr_hit2", "sphere"]
    hand, obj = setup.robot_hand, setup.robot.object.displaced([0.002, 0.0, 0.0])
    placed = place_points_on_object(hand, hand.start, obj, move_object=False)
    assert placed.object is obj
    assert placed.residual < cases.SURFACE_TOL
    assert np.abs(signed_distance(obj, hand.positions(placed.q))).max() < cases.SURFACE_TOL
