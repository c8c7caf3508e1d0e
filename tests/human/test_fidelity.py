"""Fidelity measures of a retargeting run (synergy_kin.human.fidelity) on arrays whose answers
are known by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

import synergy_kin as sk
from synergy_kin.human import fidelity as fd
from synergy_kin.human.landmarks import INDEX_TIP, THUMB_TIP, TIPS


def test_aperture_is_the_distance_between_two_points():
    pts = np.zeros((3, 4, 3))
    pts[:, 2] = [[3.0, 4.0, 0.0], [0.0, 0.0, 2.0], [1.0, 1.0, 1.0]]
    pts[:, 0] = [[0.0, 0.0, 0.0], [0.0, 0.0, -1.0], [1.0, 1.0, 1.0]]
    assert np.allclose(fd.aperture(pts, 0, 2), [5.0, 3.0, 0.0])
    assert np.allclose(fd.aperture(pts, 2, 0), [5.0, 3.0, 0.0])


def test_spread_is_the_mean_distance_from_the_centroid():
    # a square of side 2 about (1, 1, 5): every corner sqrt(2) from the centre
    square = np.array([[0.0, 0.0, 5.0], [2.0, 0.0, 5.0], [2.0, 2.0, 5.0], [0.0, 2.0, 5.0]])
    # two points 6 apart: each 3 from the middle; a point set of one repeated point: 0
    pair = np.array([[0.0, 0.0, 0.0], [0.0, 6.0, 0.0], [0.0, 6.0, 0.0], [0.0, 0.0, 0.0]])
    same = np.full((4, 3), 0.7)
    out = fd.spread(np.stack([square, pair, same]))
    assert np.allclose(out, [math.sqrt(2.0), 3.0, 0.0])


def test_spread_does_not_depend_on_rotation_or_translation(rng):
    pts = rng.normal(size=(5, 6, 3))
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    assert np.allclose(fd.spread(pts @ q.T + [1.0, 2.0, 3.0]), fd.spread(pts))
    assert np.allclose(fd.spread(2.5 * pts), 2.5 * fd.spread(pts))


def test_jerk_of_a_quadratic_is_zero_and_of_a_cubic_is_its_third_difference():
    t = np.arange(20, dtype=float)
    quadratic = np.column_stack([1.0 + 0.2 * t - 0.03 * t**2, 0.5 * t])
    assert fd.jerk(quadratic) == pytest.approx(0.0, abs=1e-10)
    # the third difference of a t^3 (unit steps) is 6 a: RMS over both joints
    cubic = np.column_stack([0.01 * t**3, -0.02 * t**3 + t])
    assert fd.jerk(cubic) == pytest.approx(math.sqrt((0.06**2 + 0.12**2) / 2.0), rel=1e-9)


def test_jerk_of_an_alternating_step():
    """(-1)^t: the third difference is 8 (-1)^(t+3) in size, RMS 8 * amplitude."""
    q = (0.1 * (-1.0) ** np.arange(10))[:, None]
    assert fd.jerk(q) == pytest.approx(0.8)


def test_jerk_needs_four_frames_and_skips_nan():
    assert math.isnan(fd.jerk(np.zeros((3, 2))))
    t = np.arange(12, dtype=float)
    q = np.column_stack([0.01 * t**3, 0.01 * t**3])
    q[6, 1] = np.nan  # the differences through it are left out, the rest are 0.06
    assert fd.jerk(q) == pytest.approx(0.06, rel=1e-9)


def test_pearson_of_linear_relations(rng):
    a = rng.normal(size=50)
    assert fd.pearson(a, 3.0 * a + 2.0) == pytest.approx(1.0)
    assert fd.pearson(a, -0.5 * a + 1.0) == pytest.approx(-1.0)
    b = rng.normal(size=50)
    assert fd.pearson(a, b) == pytest.approx(np.corrcoef(a, b)[0, 1])
    # a known value: x against x^2 on a symmetric grid is uncorrelated
    x = np.linspace(-1.0, 1.0, 21)
    assert fd.pearson(x, x**2) == pytest.approx(0.0, abs=1e-12)


def test_pearson_skips_nan_and_is_nan_for_a_constant_or_too_few():
    a = np.array([1.0, 2.0, np.nan, 4.0, 5.0, 6.0])
    b = np.array([2.0, 4.0, 6.0, np.nan, 10.0, 12.0])
    assert fd.pearson(a, b) == pytest.approx(1.0)
    assert math.isnan(fd.pearson(np.arange(5.0), np.full(5, 2.0)))
    assert math.isnan(fd.pearson(np.array([1.0, 2.0]), np.array([2.0, 1.0])))
    assert math.isnan(fd.pearson(np.array([1.0, np.nan, 3.0, 4.0]),
                                 np.array([1.0, 2.0, np.nan, 4.0])))  # fmt: skip


def test_fidelity_of_a_robot_that_copies_the_human_is_perfect(rng):
    """The robot's points the human's tips (scaled, turned): aperture and spread r = 1."""
    T = 30
    t = np.linspace(0.0, 1.0, T)
    landmarks = rng.normal(scale=0.02, size=(1, 21, 3)) + np.zeros((T, 1, 1))
    opening = 0.03 * np.sin(2 * np.pi * t)
    landmarks[:, THUMB_TIP, 0] += opening
    landmarks[:, INDEX_TIP, 1] -= opening
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    robot = 1.7 * landmarks[:, list(TIPS)] @ q.T + 0.2
    q_r = np.column_stack([np.sin(t), t**2])
    out = fd.fidelity(landmarks, robot, q_r, thumb=0, index=1)
    assert out["aperture_r"] == pytest.approx(1.0)
    assert out["spread_r"] == pytest.approx(1.0)
    assert out["jerk"] == pytest.approx(fd.jerk(q_r))
    # a robot that closes as the human opens: its thumb-index distance 0.2 - the human's
    human_aperture = fd.aperture(landmarks, THUMB_TIP, INDEX_TIP)
    closing = np.zeros((T, 2, 3))
    closing[:, 1, 2] = 0.2 - human_aperture
    assert fd.fidelity(landmarks, closing, q_r, 0, 1)["aperture_r"] == pytest.approx(-1.0)


def test_thumb_and_index_of_robot_hands():
    # Allegro: joints 0-3 are the index, 12-15 the thumb; no point is named after the thumb
    allegro = sk.load_hand("allegro_right")
    names = allegro.point_names
    thumb, index = names.index("link_15.0_tip"), names.index("link_3.0_tip")
    assert fd.thumb_and_index(allegro) == (thumb, index)
    # the paradigmatic hand names its thumb, and its points in another order
    human = sk.load_hand("paradigmatic", reference_points=["little_tip", "thumb_tip", "ring_tip",
                                                           "index_tip", "middle_tip"])  # fmt: skip
    assert fd.thumb_and_index(human) == (1, 3)
    with pytest.raises(sk.ConfigurationError, match="need two"):
        fd.thumb_and_index(sk.load_hand("allegro_right", reference_points=["link_3.0_tip"]))
