"""Minimum-volume enclosing ellipsoids along a motion: warm starts (``previous``) and axes that keep
their order and signs (synergy_kin._kernels.mvee_axes)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from objects_cases import assert_valid_fit, rng, rot_x, rot_z

from synergy_kin.objects import EllipsoidFit, mvee


def body_frame_sequence(steps: int) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Points whose MVEE is known at every step: o + R diag(s) (unit-ball shell + interior).

    The first semi-axis shrinks from 0.09 through the second (0.06) to 0.04 while the body
    rotates; crossings fall between samples, never exactly on one.
    """
    gen = rng(16)
    shell = np.vstack([np.eye(3), -np.eye(3)])
    inner = gen.normal(size=(4, 3))
    inner *= 0.8 / np.linalg.norm(inner, axis=1, keepdims=True)
    unit = np.vstack([shell, inner])
    out = []
    for k in range(steps):
        t = (k + 0.5) / steps
        semi = np.array([0.09 - 0.05 * t, 0.06, 0.025 + 0.01 * t])
        rot = rot_z(1.2 * t) @ rot_x(0.7 * t)
        centre = np.array([0.1 * t, 0.05, -0.02 * t])
        out.append((unit @ (rot * semi).T + centre, rot, semi))
    return out


def test_mvee_warm_start_along_a_motion_of_five_points_matches_cold_fits() -> None:
    sequence = body_frame_sequence(40)
    gen = rng(42)
    tips, noise = gen.permutation(10)[:5], 0.003 * gen.normal(size=(5, 3))
    previous = None
    for pts, _, _ in sequence:
        hand = pts[tips] + noise
        warm = mvee(hand, previous=previous)
        cold = mvee(hand)
        assert_valid_fit(warm, hand)
        assert warm.volume == pytest.approx(cold.volume, rel=1e-6)
        np.testing.assert_allclose(np.sort(warm.semi_axes), np.sort(cold.semi_axes), rtol=1e-6)
        if previous is not None:
            assert np.all(np.einsum("ij,ij->j", warm.axes, previous.axes) > 0)
        previous = warm


def test_continuity_follows_the_body_axes_through_a_semi_axis_crossing() -> None:
    sequence = body_frame_sequence(60)
    previous = None
    label = None
    for pts, rot, semi in sequence:
        fit = mvee(pts, tol=1e-9, previous=previous)
        assert_valid_fit(fit, pts)
        # Which body axis each returned axis is: must never change along the motion.
        alignment = np.abs(rot.T @ fit.axes)
        assignment = tuple(int(i) for i in np.argmax(alignment, axis=0))
        assert np.all(alignment.max(axis=0) > 0.999)
        if label is None:
            label = assignment
        assert assignment == label
        np.testing.assert_allclose(fit.semi_axes, semi[list(label)], rtol=1e-5)
        if previous is not None:
            assert np.all(np.einsum("ij,ij->j", fit.axes, previous.axes) > 0.9)
        previous = fit
    # The crossing really happened: the axis that started longest ended shorter than another.
    first, last = sequence[0][2][list(label)], sequence[-1][2][list(label)]
    assert np.argmax(first) != np.argmax(last)


def test_without_previous_axes_are_sorted_and_would_swap() -> None:
    sequence = body_frame_sequence(20)
    labels = set()
    for pts, rot, _ in sequence:
        fit = mvee(pts)
        assert np.all(np.diff(fit.semi_axes) <= 0)
        labels.add(int(np.argmax(np.abs(rot.T @ fit.axes[:, 0]))))
    assert len(labels) == 2  # the largest axis switched body axes: why `previous` exists


def test_continuity_on_a_random_smooth_deformation() -> None:
    gen = rng(17)
    base = 0.05 * gen.normal(size=(5, 3))
    velocity = 0.02 * gen.normal(size=(5, 3))
    previous = None
    for k in range(100):
        t = k / 100
        pts = (base + velocity * math.sin(3 * t)) @ rot_z(0.8 * t).T
        fit = mvee(pts, previous=previous)
        assert_valid_fit(fit, pts)
        if previous is not None:
            assert np.all(np.einsum("ij,ij->j", fit.axes, previous.axes) > 0)
        previous = fit


def test_warm_start_gives_the_same_fit_in_fewer_iterations() -> None:
    gen = rng(18)
    base = 0.05 * gen.normal(size=(8, 3))
    drift = 0.001 * gen.normal(size=(8, 3))
    previous = mvee(base)
    warm_iterations = cold_iterations = 0
    for k in range(1, 20):
        pts = base + k * drift
        warm = mvee(pts, tol=1e-8, previous=previous)
        cold = mvee(pts, tol=1e-8)
        warm_iterations += warm.iterations
        cold_iterations += cold.iterations
        assert warm.volume == pytest.approx(cold.volume, rel=1e-7)
        np.testing.assert_allclose(warm.center, cold.center, atol=1e-7)
        np.testing.assert_allclose(np.sort(warm.semi_axes), np.sort(cold.semi_axes), rtol=1e-5)
        previous = warm
    assert warm_iterations < cold_iterations


def test_previous_with_other_rank_or_size_is_only_used_for_axes() -> None:
    flat = 0.05 * rng(19).normal(size=(5, 3))
    flat[:, 2] = 0.0
    prev = mvee(flat)
    solid = flat.copy()
    solid[0, 2] = 0.01
    fit = mvee(solid, previous=prev)
    assert_valid_fit(fit, solid)
    assert np.all(np.einsum("ij,ij->j", fit.axes, prev.axes) > 0)
    fewer = mvee(solid[:4], previous=prev)
    assert_valid_fit(fewer, solid[:4])


def test_left_handed_or_flipped_previous_still_gives_a_rotation() -> None:
    pts = 0.05 * rng(20).normal(size=(6, 3))
    base = mvee(pts)
    for flips in ([1, 1, -1], [-1, 1, 1], [-1, -1, -1]):
        weird = EllipsoidFit(
            base.center,
            base.semi_axes,
            base.axes * flips,
            base.rank,
            0,
            base.weights,
            0.0,
            True,
        )
        fit = mvee(pts, previous=weird)
        assert np.linalg.det(fit.axes) == pytest.approx(1.0)
        assert np.sum(np.einsum("ij,ij->j", fit.axes, weird.axes) > 0) >= 2
