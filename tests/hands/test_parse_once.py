"""A URDF is parsed once per process: every hand of it, every point set on it and a
Retargeter's every use of the paradigmatic hand share one parse; a hand is immutable and holds
no Pinocchio data."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

import synergy_kin as sk
from synergy_kin.hands import loading, model
from synergy_kin.human.landmarks import PARADIGMATIC_FRAMES


def test_a_retargeter_parses_each_urdf_once(monkeypatch):
    loading._load.cache_clear()
    model.parsed.cache_clear()
    calls: list[int] = []
    build = pin.buildModelFromXML

    def counted(xml, *args, **kwargs):  # noqa: ANN001
        calls.append(hash(xml))
        return build(xml, *args, **kwargs)

    monkeypatch.setattr(model.pin, "buildModelFromXML", counted)
    sk.Retargeter("allegro_right", "synergies", feed_forward=True)
    sk.Retargeter("allegro_right")
    assert len(calls) == len(set(calls)) == 2  # the paradigmatic hand's URDF and the Allegro's


def test_other_points_share_the_model_and_hands_hold_no_data():
    hand = sk.load_hand("paradigmatic")
    assert sk.load_hand("paradigmatic") is hand
    landmarks = hand.with_reference_points(PARADIGMATIC_FRAMES)
    assert landmarks.model is hand.model and landmarks.n_points == 21 and hand.n_points == 5
    assert not any(isinstance(v, pin.Data) for v in vars(hand).values())
    # the model gains no frame for a point set (points at an offset included)
    frames = hand.model.nframes
    offset = hand.point_set([("index_tip", (0.01, 0.0, 0.0))])
    assert hand.model.nframes == frames
    # and the point at an offset is where Pinocchio puts an operational frame there
    data = hand.model.createData()
    pin.computeJointJacobians(hand.model, data, hand.to_pinocchio(hand.start))
    placed = pin.updateFramePlacement(hand.model, data, hand.model.getFrameId("index_tip"))
    expected = placed.act(np.array([0.01, 0.0, 0.0]))
    np.testing.assert_allclose(offset.world(hand.model, data)[0], expected, rtol=0, atol=1e-15)
