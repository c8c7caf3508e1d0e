"""A new route is one class, registered by name: the Retargeter, the settings and the command
line's ``--route`` take it; an input kind a route does not take is refused once."""

from __future__ import annotations

import numpy as np
import pytest

import synergy_kin as sk
from synergy_kin.human import route_names, synthetic_recording
from synergy_kin.human.routes.object import ObjectRoute
from synergy_kin.human.routes.route import register_route


@register_route
class Recorded(ObjectRoute):
    """The object route that also records the human's thumb-index aperture of every frame."""

    name = "test_recorded"

    def points(self, frame):  # noqa: ANN001
        self.last = frame
        return super().points(frame)

    def fields(self, n):  # noqa: ANN001
        return {"human_aperture": np.full(n, np.nan)}

    def store(self, fields, i):  # noqa: ANN001
        fields["human_aperture"][i] = self.aperture(self.last, None)


def test_a_registered_route_drives_the_robot():
    assert "test_recorded" in route_names()
    kp, _ = synthetic_recording("pinch", seconds=0.5, dropped=0.1, seed=2)
    robot = sk.load_hand("modular")
    recorded = sk.Retargeter(robot, "test_recorded").run(kp)
    plain = sk.Retargeter(robot, "object").run(kp)
    assert recorded.meta["route"] == "test_recorded"
    np.testing.assert_array_equal(recorded.q_r, plain.q_r)
    seen = ~recorded.held
    expected = np.linalg.norm(kp.frames[:, 4] - kp.frames[:, 8], axis=1)
    # math.dist against numpy's norm: the last bit
    np.testing.assert_allclose(recorded.human_aperture[seen], expected[seen], rtol=1e-15, atol=0)
    assert np.isnan(recorded.human_aperture[~seen]).all() and (~seen).any()
    assert sk.RetargetConfig(route="test_recorded").route == "test_recorded"


def test_angles_on_a_keypoint_route_are_refused_once():
    _, angles = synthetic_recording("synergies", seconds=0.2, dropped=0.0)
    r = sk.Retargeter("modular", "object")
    with pytest.raises(sk.MappingError, match="joint angles take the synergies route"):
        r.run(angles)
    r.step(np.zeros((21, 3)) + np.arange(21)[:, None] * [0.004, 0.003, 0.002])
    with pytest.raises(sk.ConfigurationError, match="one kind of frame"):
        r.step(angles.frames[0])
