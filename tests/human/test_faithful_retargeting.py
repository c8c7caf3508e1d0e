"""What makes the object route follow a real hand: the calibration pair (the hands' scale, the
robot's posture matched to the human's), each tip's own motion, the pinch, the fingers kept apart;
the settings as one TOML-able config; the fidelity on the shared real recording (a floor)."""

from __future__ import annotations

import numpy as np
import pytest
from video_cases import need_video, tracked_run

import synergy_kin as sk
from synergy_kin.errors import MappingError
from synergy_kin.human import Retargeter, synthetic_recording
from synergy_kin.human import fidelity as fd
from synergy_kin.human.calibration import (
    fit_posture,
    hand_scale,
    human_finger_lengths,
    robot_finger_lengths,
)
from synergy_kin.human.config import RetargetConfig


@pytest.fixture(scope="module")
def allegro() -> sk.Hand:
    return sk.load_hand("allegro_right")


# ------------------------------------------------------------------------------ calibration


def test_fit_posture_recovers_a_posture_from_its_points_anywhere(allegro):
    """The points of a posture, moved by an offset: the fit finds a posture with the same
    shape (its points at the targets up to an offset: joints can move every point alike, so the
    offset itself is not unique)."""
    rng = np.random.default_rng(3)
    q_true = allegro.lower + rng.uniform(0.2, 0.8, allegro.nq) * (allegro.upper - allegro.lower)
    targets = allegro.positions(q_true) - np.array([0.01, -0.02, 0.03])
    q, t, rms = fit_posture(allegro, targets, iterations=400)
    # the fit's weak pull toward mid-range (POSTURE_WEIGHT, 1e-6 m²/rad²) leaves a misfit of
    # about that weight over the points' sensitivity (J^T J ~ 1e-2 m²/rad²) times the distance to
    # mid-range: 1e-4 m at the most
    assert rms < 1e-4
    np.testing.assert_allclose(allegro.positions(q) - t, targets, atol=1e-4)
    assert np.all(q >= allegro.lower) and np.all(q <= allegro.upper)


def test_finger_lengths_and_the_scale(allegro):
    lengths = robot_finger_lengths(allegro)
    # Allegro: 4 fingers, the thumb longest; the chain from the finger's first joint to its tip
    assert lengths.shape == (4,) and np.all(lengths > 0.1) and np.all(lengths < 0.2)
    kp, _ = synthetic_recording("synergies", seconds=0.2, noise=0.0, dropped=0.0)
    human = human_finger_lengths(kp.frames, ["thumb", "index", "middle", "ring"])
    twice = human_finger_lengths(2.0 * kp.frames, ["thumb", "index", "middle", "ring"])
    np.testing.assert_allclose(twice, 2.0 * human, rtol=1e-12)
    assert hand_scale(lengths, human) == pytest.approx(2.0 * hand_scale(lengths, twice))
    with pytest.raises(MappingError, match="no finger"):
        hand_scale(lengths, np.full(4, np.nan))


def test_the_calibration_posture_matches_the_human_shape_and_the_robot_starts_there(allegro):
    kp, _ = synthetic_recording("synergies", seconds=1.0, noise=0.0, dropped=0.0)
    r = Retargeter(allegro, "object", calibration="first", pinch=False, collisions=False)
    q = r.step(kp.frames[0])
    human = r.tracker.calibration.human_points[r.pairs] * r.scale @ allegro.hand_frame
    misfit = allegro.positions(r.robot_q0) - human
    start_misfit = allegro.positions(allegro.start) - human
    spread = lambda d: np.sqrt(np.mean(np.sum((d - d.mean(0)) ** 2, axis=1)))  # noqa: E731
    assert spread(misfit) < 0.5 * spread(start_misfit)
    np.testing.assert_allclose(q, r.robot_q0, atol=1e-9)  # the first frame is the calibration


# ---------------------------------------------------------------------------- the tip term


def test_tip_weight_one_follows_a_pinch_the_object_cannot_hold(allegro):
    """A pinch moves two tips of five: with each tip's own motion the robot's aperture follows
    the human's; the paper's object alone (tip_weight 0) follows it far less."""
    kp, _ = synthetic_recording("pinch", seconds=3.0, seed=2)
    thumb, index = fd.thumb_and_index(allegro)
    scores = {}
    for w in (0.0, 1.0):
        r = Retargeter(allegro, "object", tip_weight=w, pinch=False, collisions=False)
        traj = r.run(kp)
        scores[w] = fd.fidelity(kp.frames, traj.p_r, traj.q_r, thumb, index)["aperture_r"]
    assert scores[1.0] > 0.9 and scores[1.0] > scores[0.0] + 0.1, scores


# ---------------------------------------------------------------------- pinch, collisions


def _pinching(seconds: float = 4.0, fps: float = 30.0) -> sk.Recording:
    """Keypoints of the paradigmatic hand (at 1.1 times its size) whose thumb and index tips
    close from apart to 15 mm and open again: each posture solved for the tips' distance."""
    from synergy_kin.human.hand_fit import HandFit
    from synergy_kin.solvers import DlsSolver

    fit = HandFit()
    model = fit.hand
    tips = sk.load_hand("paradigmatic", reference_points=["thumb_tip", "index_tip"])
    solver = DlsSolver(damping=1e-3, singular_threshold=0.0)
    n = int(seconds * fps)
    wanted = 0.015 + 0.05 * (0.5 + 0.5 * np.cos(np.linspace(0.0, 2.0 * np.pi, n)))
    q = np.clip(0.3 * model.upper, model.lower, model.upper)
    frames = []
    for gap in wanted:
        for _ in range(30):  # the tips to the wanted distance about their midpoint
            p, J = tips.kinematics(q)
            u = (p[0] - p[1]) / np.linalg.norm(p[0] - p[1])
            mid = p.mean(axis=0)
            target = np.vstack([mid + 0.5 * gap * u, mid - 0.5 * gap * u])
            step = solver.problem(J, (target - p).reshape(-1)).solve()
            q = np.clip(q + step, model.lower, model.upper)
        frames.append(1.1 * (model.positions(q) @ fit.frame.T))
    return sk.Recording("keypoints", np.array(frames), np.arange(n) / fps, "pinching")


def test_a_pinch_closes_the_robot_s_pinch_and_nothing_goes_through(allegro):
    """The human's thumb and index tips meeting: in the frames where they are within 30 mm,
    the robot's fingertips close within 5 mm, without one link of a finger entering another's;
    without the pinch task they stay further apart."""
    kp = _pinching()
    human = np.linalg.norm(kp.frames[:, 4] - kp.frames[:, 8], axis=1)
    assert (human < fd.PINCH_APERTURE).sum() >= 10  # the recording has pinch frames
    thumb, index = fd.thumb_and_index(allegro)
    closed = {}
    for pinch in (True, False):
        traj = Retargeter(allegro, "object", pinch=pinch).run(kp)
        measure = fd.pinch_closure(allegro, traj.q_r, kp.frames, thumb, index)
        closed[pinch] = measure["closed"]
        assert fd.penetration(allegro, traj.q_r) == 0.0
    assert closed[True] >= 0.9 and closed[True] > closed[False] + 0.3, closed


def test_the_fingers_never_go_through_each_other_with_the_limit_and_do_without(allegro):
    """Power grasps and synergy motions driven hard (a scale that asks for more than the hand
    has): with the self-collision limit no link of a finger ends inside another's."""
    kp, _ = synthetic_recording("power", seconds=3.0, seed=4)
    deepest = {}
    for collisions in (True, False):
        r = Retargeter(allegro, "object", scale=2.5, collisions=collisions, pinch=False)
        deepest[collisions] = fd.penetration(allegro, r.run(kp).q_r)
    assert deepest[True] == 0.0
    assert deepest[False] > 1e-3, deepest  # the same drive without it does go through


# --------------------------------------------------------------------------------- settings


def test_the_settings_round_trip_through_toml_and_drive_the_same_run(tmp_path, allegro):
    config = RetargetConfig(tip_weight=0.5, scale=1.5, calibration="first", pinch=False,
                            rotation=tuple(np.eye(3).ravel()))  # fmt: skip
    path = tmp_path / "settings.toml"
    path.write_text(config.to_toml())
    assert RetargetConfig.from_toml(path) == config
    kp, _ = synthetic_recording("synergies", seconds=0.5)
    a = Retargeter(allegro, config=config).run(kp).q_r
    b = Retargeter(allegro, tip_weight=0.5, scale=1.5, calibration="first", pinch=False).run(kp)
    np.testing.assert_array_equal(a, b.q_r)
    with pytest.raises(MappingError, match="unknown retargeting settings"):
        RetargetConfig.from_options(tip_wieght=0.5)
    with pytest.raises(MappingError, match="tip_weight"):
        RetargetConfig(tip_weight=1.5)


def test_velocity_limits_scale_and_drop(allegro):
    kp, _ = synthetic_recording("synergies", seconds=1.0)
    steps = {}
    for scale in (0.05, 1.0, 0.0):
        r = Retargeter(allegro, "object", velocity_scale=scale, pinch=False, collisions=False)
        q = r.run(kp).q_r
        steps[scale] = np.abs(np.diff(q, axis=0)).max() * 30.0  # [rad/s]
    assert steps[0.05] <= 0.05 * allegro.velocity_limit.max() + 1e-9
    assert steps[0.0] >= steps[1.0] - 1e-9


# ------------------------------------------------------------------------ the real recording


@pytest.fixture(scope="module")
def real_recording():
    """The shared real video, tracked with the detector's default settings (skips without
    ../shared/video or the video extra; the detection shared with the other video tests)."""
    need_video()
    return tracked_run().as_recording()


def test_the_real_recording_s_fidelity_floor_on_allegro(real_recording, allegro):
    """The shared real video onto Allegro, default settings: the floors below the benchmark's
    measured 0.958 / 0.959, 93 % pinch closure and no penetration (a quality floor, no timing);
    the same run played backward falls far below them."""
    kp = real_recording
    traj = Retargeter(allegro).run(kp)
    thumb, index = fd.thumb_and_index(allegro)
    scores = fd.fidelity(kp.frames, traj.p_r, traj.q_r, thumb, index)
    assert scores["aperture_r"] > 0.92 and scores["spread_r"] > 0.94
    assert fd.pinch_closure(allegro, traj.q_r, kp.frames, thumb, index)["closed"] >= 0.85
    assert fd.penetration(allegro, traj.q_r) == 0.0
    backward = fd.fidelity(kp.frames, traj.p_r[::-1], traj.q_r[::-1], thumb, index)
    assert backward["aperture_r"] < 0.5 and backward["spread_r"] < 0.5
