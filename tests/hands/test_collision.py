"""A hand's self-collision model: the fingers' geometry, the pairs, the distance Jacobian (finite
differences), and the capsules fitted where a URDF has no collision geometry."""

from __future__ import annotations

import numpy as np
import pytest

import synergy_kin as sk
from synergy_kin.hands.capsules import fitted_capsule
from synergy_kin.hands.state import HandState

HANDS = ("allegro_right", "modular", "dlr_hit2", "paradigmatic")
# central differences at h [rad] of a distance between convex shapes: its witness points are
# GJK's to 1e-9 m (1e-5 m/rad of noise at this h) and its second-order terms give the rest;
# measured at most 2e-5 m/rad on these hands, against rows of 0.01-0.1 m/rad that a wrong term
# (a lost rotation part, a sign, a column) changes by their own size
H = 1e-4
FD_TOL = 1e-4


def test_each_geometry_belongs_to_the_finger_that_moves_it():
    hand = sk.load_hand("allegro_right")
    model = hand.collision_model()
    names = dict(zip(model.names, model.finger.tolist(), strict=True))
    tips = list(hand.tip_frames)  # thumb link_15.0_tip, index link_3.0_tip, ...
    assert names["palm_link_0"] == -1
    for tip in tips:
        assert names[f"{tip}_0"] == tips.index(tip)
    assert names["link_13.0_0"] == tips.index("link_15.0_tip")  # the thumb's own chain
    # every pair joins two fingers; none joins a finger to itself or to the palm
    for a, b in model.pairs:
        assert model.finger[a] >= 0 and model.finger[b] >= 0 and model.finger[a] != model.finger[b]
    sizes = np.bincount(model.finger[model.finger >= 0])
    assert len(model.pairs) == (sizes.sum() ** 2 - (sizes**2).sum()) // 2


@pytest.mark.parametrize("name", HANDS)
def test_the_distance_jacobian_matches_finite_differences(name):
    hand = sk.load_hand(name)
    rng = np.random.default_rng(1)
    state = HandState(hand, hand.start, collisions=True)
    errors, wrong = [], []
    for _ in range(8):
        q = rng.uniform(hand.lower + H, hand.upper - H)
        state.update(q)
        for pd in state.distances(1.0):
            if pd.distance < 1e-3:  # a contact: its witness points are not unique
                continue
            row = state.distance_jacobian(pd)
            step = rng.normal(size=hand.nq)
            step /= np.linalg.norm(step)
            moved = []
            for sign in (1.0, -1.0):
                state.update(q + sign * H * step)
                # this pair's distance alone (coal's, as distances() computes each pair's)
                moved.append(state.distance_values([pd.pair])[0])
            state.update(q)
            fd = (moved[0] - moved[1]) / (2 * H)
            errors.append(abs(fd - row @ step))
            # the same row without the rotation part (v only, as if the points sat at the
            # joints' origins): a defect the test must see
            J6 = state.data.J.reshape(6, -1)
            a, b = state.collision.pairs[pd.pair]
            v = np.zeros(J6.shape[1])
            for g, s in ((b, 1.0), (a, -1.0)):
                mask = state.collision.supports[g]
                v[mask] += s * (pd.normal @ J6[:3, mask])
            wrong.append(abs(fd - (v @ hand.velocity_coupling) @ step))
    assert errors, "no pair within reach: the test checks nothing"
    assert max(errors) < FD_TOL
    assert np.median(wrong) > FD_TOL  # the bound tells a wrong Jacobian


def test_a_fitted_capsule_follows_a_cylinder_and_a_box():
    angles = np.linspace(0, 2 * np.pi, 40, endpoint=False)
    ring = np.column_stack([0.01 * np.cos(angles), 0.01 * np.sin(angles), np.zeros(40)])
    cylinder = np.vstack([ring + [0, 0, z] for z in np.linspace(-0.02, 0.02, 9)])
    capsule, placement = fitted_capsule(cylinder @ np.array([[0, 0, 1], [0, 1, 0], [1, 0, 0]]))
    assert capsule.radius == pytest.approx(0.01, rel=1e-9)
    assert capsule.halfLength == pytest.approx(0.01, rel=1e-9)  # 40 mm less the two caps
    assert abs(placement.rotation[:, 2] @ [1, 0, 0]) == pytest.approx(1.0)  # along x
    assert fitted_capsule(np.zeros((1, 3))) is None


def test_links_without_collision_geometry_get_capsules_from_their_visuals(tmp_path):
    """A URDF with visual geometry only: every finger link gets a fitted capsule, and the
    fingers' capsules are apart at the open hand."""
    text = (sk.load_hand("modular").source).read_text()
    import re

    urdf = tmp_path / "visual_only.urdf"
    urdf.write_text(re.sub(r"<collision>.*?</collision>", "", text, flags=re.S))
    hand = sk.load_hand(urdf)
    model = hand.collision_model()
    assert model.names and all(n.endswith("_capsule") for n in model.names)
    assert (model.finger >= 0).sum() >= 3 and model.pairs
    state = HandState(hand, hand.start, collisions=True)
    assert all(pd.distance > 0 for pd in state.distances(1.0))


@pytest.mark.parametrize("name", HANDS)
def test_the_sweep_bounds_how_far_every_geometry_moves(name):
    """No point within a geometry's bounding sphere moves farther than ``sweep @ |Δq|``, for
    small and large changes of the joints."""
    hand = sk.load_hand(name)
    model = hand.collision_model()
    rng = np.random.default_rng(2)
    directions = rng.normal(size=(24, 3))
    directions /= np.linalg.norm(directions, axis=1, keepdims=True)
    worst = 0.0
    for size in (1e-3, 0.05, 1.0):
        for _ in range(6):
            q1 = rng.uniform(hand.lower, hand.upper)
            q2 = np.clip(q1 + size * rng.normal(size=hand.nq), hand.lower, hand.upper)
            placements = []
            for q in (q1, q2):
                state = HandState(hand, q, collisions=True)
                placements.append(list(state.geometry_data.oMg))
            bound = model.sweep @ np.abs(q2 - q1)
            for g in range(len(model.names)):
                local = np.vstack([np.zeros(3), model.radius[g] * directions])
                a = np.array([placements[0][g].act(p) for p in local])
                b = np.array([placements[1][g].act(p) for p in local])
                moved = np.linalg.norm(b - a, axis=1).max()
                # 1e-12 m: rounding of placements of order 0.1 m
                assert moved <= bound[g] + 1e-12, (g, moved, bound[g])
                worst = max(worst, moved / bound[g] if bound[g] > 0 else 0.0)
    assert worst > 0.1, "the bound is never approached: the test checks nothing"


@pytest.mark.parametrize("name", HANDS)
def test_the_broad_phase_leaves_out_no_pair_within_reach(name):
    """Along a motion, the pairs :meth:`HandState.distances` returns are exactly those that
    computing every pair finds within reach, at the same distances."""
    hand = sk.load_hand(name)
    rng = np.random.default_rng(3)
    state = HandState(hand, hand.start, collisions=True)
    model = state.collision
    everything = list(range(len(model.pairs)))
    reach, found, q = 0.02, 0, hand.start.copy()
    for _ in range(60):
        q = np.clip(q + 0.08 * rng.normal(size=hand.nq), hand.lower, hand.upper)
        state.update(q)
        near = {pd.pair: pd.distance for pd in state.distances(reach)}
        fresh = HandState(hand, q, collisions=True)
        full = {pd.pair: pd.distance for pd in fresh.pair_distances(everything)}
        # a pair within 1e-6 m of the reach may fall either side (GJK's own tolerance and
        # warm start)
        sure = {k for k, d in full.items() if d < reach - 1e-6}
        assert sure <= set(near), sorted(sure - set(near))
        assert all(full[k] < reach + 1e-6 for k in near)
        for k, d in near.items():
            assert abs(d - full[k]) < 1e-6
        found += len(sure)
    assert found, "no pair ever came within reach: the test checks nothing"
