"""The Retargeter (synergy_kin.human.retargeter): a robot hand driven frame by frame from a human
hand's keypoints or joint angles, by the object route and the synergies route.

Short synthetic recordings of the paradigmatic hand (synergy_kin.human.synthetic) drive two
robots of other kinematics (the three-finger modular hand and the Allegro)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import synergy_kin as sk
from synergy_kin.human import ROUTES, Retargeter, synthetic_recording
from synergy_kin.human import fidelity as fd
from synergy_kin.human.hand_fit import HandFit
from synergy_kin.human.landmarks import TIPS, mirror_left
from synergy_kin.mapping import Trajectory
from synergy_kin.objects import fit_virtual_object
from synergy_kin.synergies import default_synergies

ROBOTS = ("modular", "allegro_right")
#: (route, input) pairs: both routes on keypoints, the synergies route on joint angles
CASES = [("object", "keypoints"), ("synergies", "keypoints"), ("synergies", "angles")]
#: A solver damping [m] low enough that the robot settles on its target within a few frames
#: (the tracking default, TRACKING_DAMPING, follows slowly on purpose).
SETTLE_DAMPING = 0.01
# the object tracking alone: no pinch pulling the thumb and index together, no collision rows
# (the invariants of the tracking: tests/human/test_pinch.py and test_retarget_collisions.py
# check those)
TRACKING_ONLY = {"pinch": False, "collisions": False}


@pytest.fixture(scope="module")
def robots() -> dict[str, sk.Hand]:
    return {name: sk.load_hand(name) for name in ROBOTS}


@pytest.fixture(scope="module")
def model() -> HandFit:
    return HandFit()


@pytest.fixture(scope="module")
def recording():
    """45 frames (1.5 s) of the synergy motion with noise, no frame lost: (keypoints, angles)."""
    kp, angles = synthetic_recording("synergies", seconds=1.5, fps=30.0, dropped=0.0, seed=1)
    return kp, angles


@pytest.fixture(scope="module")
def clean():
    """The same motion without noise."""
    return synthetic_recording("synergies", seconds=1.5, fps=30.0, noise=0.0, dropped=0.0)


@pytest.fixture(scope="module")
def basis(model):
    b = default_synergies().for_hand(model.hand)
    assert b.mean is not None
    mean = np.clip(b.mean, model.hand.lower, model.hand.upper)
    return b.S, mean


def _frames(recording, kind: str) -> np.ndarray:
    kp, angles = recording
    return (kp if kind == "keypoints" else angles).frames


def _in_limits(robot: sk.Hand, q: np.ndarray) -> bool:
    return bool(np.all(q >= robot.lower - 1e-9) and np.all(q <= robot.upper + 1e-9))


def _keypoints_of(model: HandFit, q: np.ndarray, scale: float = 1.05) -> np.ndarray:
    """The paradigmatic hand's landmarks at ``q`` in the keypoint frame, ``scale`` times its
    size (a person's keypoints)."""
    return scale * (model.hand.positions(q) @ model.frame.T)


def _shape_misfit(robot: sk.Hand, q: np.ndarray, targets: np.ndarray) -> float:
    """RMS distance [m] of the robot's points at q from ``targets``, up to a translation."""
    d = robot.positions(q) - targets
    return float(np.sqrt(np.mean(np.sum((d - d.mean(axis=0)) ** 2, axis=1))))


def _raises(error, match: str, fn, *args, **kwargs) -> None:
    with pytest.raises(error, match=match) as info:
        fn(*args, **kwargs)
    assert "\n" not in str(info.value)


# ---------------------------------------------------------------------------- basic runs


@pytest.mark.parametrize("robot_name", ROBOTS)
@pytest.mark.parametrize(("route", "kind"), CASES)
def test_run_is_finite_inside_the_limits_and_moves(robots, recording, robot_name, route, kind):
    robot = robots[robot_name]
    frames = _frames(recording, kind)
    traj = Retargeter(robot, route).run(frames)
    q = traj.q_r
    assert q.shape == (len(frames), robot.nq)
    assert np.isfinite(q).all()
    assert _in_limits(robot, q)
    # it follows the hand: the reference points travel (several mm)
    assert np.ptp(traj.p_r, axis=0).max() > 0.005


@pytest.mark.parametrize(("route", "kind"), CASES)
def test_runs_are_deterministic(robots, recording, route, kind):
    robot = robots["allegro_right"]
    frames = _frames(recording, kind)
    r = Retargeter(robot, route)
    first = r.run(frames).q_r
    again = r.run(frames).q_r  # run() starts from the start
    other = Retargeter(robot, route).run(frames).q_r
    assert np.array_equal(first, again)
    assert np.array_equal(first, other)


@pytest.mark.parametrize(("route", "kind"), CASES)
def test_step_by_step_is_the_run(robots, recording, route, kind):
    robot = robots["modular"]
    frames = _frames(recording, kind)[:15]
    r = Retargeter(robot, route)
    stepped = np.array([r.step(f) for f in frames])
    assert np.allclose(stepped, Retargeter(robot, route).run(frames).q_r, atol=1e-12)


def test_step_returns_a_copy(robots, recording):
    r = Retargeter(robots["modular"])
    q = r.step(_frames(recording, "keypoints")[0])
    q[:] = 99.0
    assert not np.any(r.q_r == 99.0)


# --------------------------------------------------------------------------- lost frames


@pytest.mark.parametrize(("route", "kind"), CASES)
def test_a_lost_frame_holds_the_last_target_and_is_counted(robots, recording, route, kind):
    """NaN frames after frame 9: the robot goes on toward frame 9's target; each is counted."""
    robot = robots["allegro_right"]
    frames = _frames(recording, kind)[:10]
    lost = np.full_like(frames[0], np.nan)
    r = Retargeter(robot, route)
    for f in frames:
        r.step(f)
    assert r.human_points is not None
    target = r.tracker.targets(r.human_points)  # frame 9's
    for i in range(5):
        q_before = r.q_r.copy()
        q = r.step(lost)
        assert r.held == i + 1
        assert np.allclose(q, r.tracker.step(target, q_before, 1.0 / r.fps), atol=1e-12)
        assert not np.allclose(q, q_before)  # still moving toward it
    # and it goes on tracking afterwards
    q_before = r.q_r.copy()
    r.step(_frames(recording, kind)[20])
    assert r.held == 5 and not np.allclose(r.q_r, q_before)


@pytest.mark.parametrize(("route", "kind"), [("object", "keypoints"), ("synergies", "angles")])
def test_a_lost_frame_is_a_repetition_of_the_last(robots, recording, route, kind):
    """Without a posture fit to go on converging, holding is repeating the last frame."""
    robot = robots["modular"]
    frames = _frames(recording, kind)[:10]
    held, repeated = Retargeter(robot, route), Retargeter(robot, route)
    for f in frames:
        held.step(f)
        repeated.step(f)
    for _ in range(4):
        assert np.allclose(held.step(np.full_like(f, np.nan)), repeated.step(f), atol=1e-9)
    assert held.held == 4 and repeated.held == 0


@pytest.mark.parametrize(("route", "kind"), CASES)
def test_a_nan_frame_in_a_run_is_held(robots, recording, route, kind):
    robot = robots["modular"]
    frames = _frames(recording, kind).copy()
    frames[12] = np.nan
    frames[13].flat[12] = np.nan  # one value lost (thumb tip x, or a joint) is a lost frame too
    r = Retargeter(robot, route)
    traj = r.run(frames)
    assert np.flatnonzero(traj.held).tolist() == [12, 13]
    assert r.held == 2
    assert np.isfinite(traj.q_r).all() and _in_limits(robot, traj.q_r)
    assert np.isnan(traj.center_h[12]).all() and np.isfinite(traj.center_h[11]).all()
    if route == "synergies":
        assert np.isnan(traj.z[12]).all() and np.isnan(traj.q_h[13]).all()
        assert np.isfinite(traj.z[14]).all()


@pytest.mark.parametrize(("route", "kind"), CASES)
@pytest.mark.parametrize("calibration", ["reference", "first"])
def test_a_nan_first_frame_does_not_crash(robots, recording, route, kind, calibration):
    robot = robots["allegro_right"]
    frames = _frames(recording, kind).copy()
    frames[0] = np.nan
    r = Retargeter(robot, route, calibration=calibration)
    traj = r.run(frames)
    assert traj.held[0] and traj.held.sum() == 1
    assert np.array_equal(traj.q_r[0], robot.start)  # not calibrated yet: the robot waits
    assert np.isfinite(traj.q_r).all() and _in_limits(robot, traj.q_r)
    assert not np.allclose(traj.q_r[-1], r.robot_q0)


def test_object_route_needs_only_the_tracked_landmarks(robots, recording):
    """A NaN at a landmark the object does not use (the thumb's MCP) is no lost frame."""
    frames = _frames(recording, "keypoints").copy()
    frames[8:12, 2] = np.nan
    r = Retargeter(robots["modular"], "object")
    traj = r.run(frames)
    assert not traj.held.any()
    reference = Retargeter(robots["modular"], "object").run(_frames(recording, "keypoints"))
    assert np.allclose(traj.q_r, reference.q_r, atol=1e-12)
    # a NaN at a tip is
    frames[20, TIPS[2]] = np.nan
    assert np.flatnonzero(Retargeter(robots["modular"], "object").run(frames).held).tolist() == [20]


@pytest.mark.parametrize("calibration", ["reference", "first", "open"])
def test_object_route_first_frame_with_an_untracked_landmark_lost(robots, recording, calibration):
    frame = _frames(recording, "keypoints")[0].copy()
    frame[2] = np.nan  # thumb MCP: not one of the tips the object is made of
    r = Retargeter(robots["modular"], "object", calibration=calibration, **TRACKING_ONLY)
    q = r.step(frame)
    assert r.held == 0 and r.tracker.calibration is not None
    assert np.isfinite(q).all()
    if calibration == "first":
        assert np.allclose(q, r.robot_q0, atol=1e-9)


# ----------------------------------------------------------------------------- reset


@pytest.mark.parametrize(("route", "kind"), CASES)
def test_reset_restores_the_start(robots, recording, route, kind):
    robot = robots["allegro_right"]
    frames = _frames(recording, kind)
    r = Retargeter(robot, route)
    fresh = np.array([r.step(x) for x in frames[:12]])
    r = Retargeter(robot, route)
    for f in frames[20:35]:
        r.step(f)
    r.step(np.full_like(frames[0], np.nan))
    assert r.held == 1 and r.tracker.calibration is not None
    r.reset()
    assert np.array_equal(r.q_r, r.robot_q0)
    assert r.held == 0 and r.tracker.calibration is None
    assert r.z is None and r.q_h is None and r.human_points is None
    assert np.isnan(r.reconstruction_error)
    again = np.array([r.step(x) for x in frames[:12]])
    assert np.array_equal(again, fresh)


# ----------------------------------------------------------------------------- no drift


@pytest.mark.parametrize("robot_name", ROBOTS)
@pytest.mark.parametrize(("route", "kind"), CASES)
def test_no_drift_from_a_to_b_and_back(robots, clean, robot_name, route, kind):
    """Hold posture A, go to B through the motion's frames, come back to A: the robot's points
    come back where they were (the target depends on the human's state only)."""
    robot = robots[robot_name]
    frames = _frames(clean, kind)
    a, path = frames[5], frames[6:30]
    seq = np.concatenate([np.repeat(a[None], 25, axis=0), path, path[::-1],
                          np.repeat(a[None], 25, axis=0)])  # fmt: skip
    traj = Retargeter(robot, route, damping=SETTLE_DAMPING, **TRACKING_ONLY).run(seq)
    p = traj.p_r
    excursion = np.abs(p[25 + len(path)] - p[24]).max()
    assert excursion > 0.005  # it did go somewhere
    assert np.abs(p[-1] - p[24]).max() < 1e-4
    # the targets themselves are the same at A, before and after, with the default tracking
    r = Retargeter(robot, route)
    targets = []
    # (A held long enough for the synergies route's posture fit to converge, both times)
    for block in (np.repeat(a[None], 25, axis=0), path, path[::-1],
                  np.repeat(a[None], 25, axis=0)):  # fmt: skip
        for f in block:
            r.step(f)
        assert r.human_points is not None
        targets.append(r.tracker.targets(r.human_points))
    assert np.allclose(targets[-1], targets[0], atol=1e-9)
    assert not np.allclose(targets[1], targets[0], atol=1e-3)


# ------------------------------------------------------------------ frames: mirror, rotation


@pytest.mark.parametrize("route", ROUTES)
@pytest.mark.parametrize("calibration", ["reference", "first"])
def test_a_left_hand_mirrored_gives_the_right_hands_motion(robots, recording, route, calibration):
    robot = robots["allegro_right"]
    right = _frames(recording, "keypoints")
    left = mirror_left(right)
    q_right = Retargeter(robot, route, calibration=calibration).run(right).q_r
    q_left = Retargeter(robot, route, calibration=calibration, left=True).run(left).q_r
    assert np.allclose(q_left, q_right, atol=1e-9)
    # the mirror image taken for a right hand is another motion
    q_wrong = Retargeter(robot, route, calibration=calibration).run(left).q_r
    assert not np.allclose(q_wrong, q_right, atol=1e-2)


@pytest.mark.parametrize("route", ROUTES)
def test_a_rotated_input_frame_gives_the_same_motion(robots, recording, route):
    """``rotation=R`` maps the input frame to the keypoint frame (``kp = R x``): input points
    ``x = R^T kp`` (rows: ``kp @ R``) give the same robot motion."""
    robot = robots["allegro_right"]
    kp = _frames(recording, "keypoints")
    R = Rotation.from_euler("xyz", [30.0, -50.0, 110.0], degrees=True).as_matrix()
    q_ref = Retargeter(robot, route).run(kp).q_r
    q_rot = Retargeter(robot, route, rotation=R).run(kp @ R).q_r
    assert np.allclose(q_rot, q_ref, atol=1e-9)
    # rotation and mirror together: rotated first, then mirrored, in the keypoint frame
    q_both = Retargeter(robot, route, rotation=R, left=True).run(mirror_left(kp) @ R).q_r
    assert np.allclose(q_both, q_ref, atol=1e-9)
    # the other convention is another motion
    q_wrong = Retargeter(robot, route, rotation=R).run(kp @ R.T).q_r
    assert not np.allclose(q_wrong, q_ref, atol=1e-2)


def test_a_rotated_calibration_frame_is_rotated_like_the_frames(robots, recording):
    robot = robots["modular"]
    kp = _frames(recording, "keypoints")
    R = Rotation.from_euler("zyx", [80.0, 20.0, -40.0], degrees=True).as_matrix()
    q_ref = Retargeter(robot, calibration=kp[10]).run(kp).q_r
    q_rot = Retargeter(robot, calibration=kp[10] @ R, rotation=R).run(kp @ R).q_r
    assert np.allclose(q_rot, q_ref, atol=1e-9)


# ------------------------------------------------------------------------- synergies route


@pytest.mark.parametrize("k", [1, 3, 5])
def test_z_is_the_projection_of_the_posture_on_k_synergies(robots, recording, basis, model, k):
    S, mean = basis
    angles = _frames(recording, "angles")
    r = Retargeter(robots["modular"], "synergies", synergies_k=k)
    lo, hi = model.hand.lower, model.hand.upper
    for q_h in angles[::7]:
        r.step(q_h)
        z = np.linalg.lstsq(S[:, :k], q_h - mean, rcond=None)[0]
        assert r.q_h is not None and r.z is not None
        assert np.array_equal(r.q_h, q_h)
        assert r.z.shape == (k,)
        assert np.allclose(r.z, z, atol=1e-12)
        rebuilt = np.clip(mean + S[:, :k] @ z, lo, hi)
        assert r.reconstruction_error == pytest.approx(
            np.sqrt(np.mean((rebuilt - q_h) ** 2)), rel=1e-9, abs=1e-15
        )
    traj = r.run(angles)
    assert traj.z.shape == (len(angles), k)
    assert np.allclose(traj.z, (angles - mean) @ np.linalg.pinv(S[:, :k]).T, atol=1e-12)


def test_more_synergies_rebuild_the_posture_better(robots, recording):
    angles = _frames(recording, "angles")
    errors = [Retargeter(robots["modular"], "synergies", synergies_k=k).run(angles)
              .reconstruction_error.mean() for k in (1, 2, 5, 20)]  # fmt: skip
    assert errors[0] > errors[1] > errors[2] > 0.0
    assert errors[3] == pytest.approx(0.0, abs=1e-12)  # all 20: the posture itself


def test_postures_in_the_span_of_k_synergies_are_rebuilt_exactly(robots, basis, model, rng):
    S, mean = basis
    k = 4
    r = Retargeter(robots["allegro_right"], "synergies", synergies_k=k)
    lo, hi = model.hand.lower, model.hand.upper
    done = 0
    while done < 5:
        z0 = rng.normal(scale=0.4, size=k)
        q = mean + S[:, :k] @ z0
        if not (np.all(q > lo) and np.all(q < hi)):
            continue
        r.step(q)
        assert r.reconstruction_error == pytest.approx(0.0, abs=1e-12)
        assert r.z is not None and np.allclose(r.z, z0, atol=1e-12)
        done += 1


def test_synergies_route_on_keypoints_fits_the_posture(robots, clean, basis, model):
    """Keypoints of the paradigmatic hand: the fitted q_h follows the true angles, and z is
    fitted to the keypoints inside the joint limits: off the synergies' span (single fingers
    moving), once converged (each frame held a few frames), the hand it rebuilds is nearer the
    true hand than the projection of the fitted posture onto the same synergies."""
    S, mean = basis
    kp, angles = clean
    traj = Retargeter(robots["modular"], "synergies", synergies_k=3).run(kp.frames)
    assert np.abs(traj.q_h[10:] - angles.frames[10:]).max() < 0.05
    kp, angles = synthetic_recording("fingers", seconds=1.5, fps=30.0, noise=0.0, dropped=0.0)
    held = 6
    frames, truth = kp.frames[::5].repeat(held, axis=0), angles.frames[::5]
    traj = Retargeter(robots["modular"], "synergies", synergies_k=3).run(frames, fps=30.0)
    hand, S3 = model.hand, S[:, :3]
    z, q_h = traj.z[held - 1 :: held], traj.q_h[held - 1 :: held]
    inside = mean + z @ S3.T  # within daqp's primal feasibility tolerance (1e-6) of the limits
    assert np.all(inside >= hand.lower - 2e-6) and np.all(inside <= hand.upper + 2e-6)
    projected = np.clip(mean + (q_h - mean) @ S3 @ S3.T, hand.lower, hand.upper)

    def distance(postures):  # mean landmark distance from the true hand's [m]
        pairs = zip(postures, truth, strict=True)
        return np.mean(
            [np.linalg.norm(hand.positions(q) - hand.positions(a), axis=1).mean() for q, a in pairs]
        )

    assert distance(inside) < distance(projected)


def test_a_given_synergy_matrix_acts_about_the_models_start(robots, model, rng):
    S = np.linalg.qr(rng.normal(size=(20, 3)))[0]
    r = Retargeter(robots["modular"], "synergies", synergies=S, synergies_k=2)
    q = np.clip(model.hand.start + S[:, :2] @ [0.2, -0.1], model.hand.lower, model.hand.upper)
    r.step(q)
    assert r.z is not None
    assert np.allclose(r.z, S[:, :2].T @ (q - model.hand.start), atol=1e-12)


def test_feed_forward_runs(robots, recording):
    robot = robots["allegro_right"]
    angles = _frames(recording, "angles")[:20]
    traj = Retargeter(robot, "synergies", feed_forward=True).run(angles)
    assert np.isfinite(traj.q_r).all() and _in_limits(robot, traj.q_r)
    plain = Retargeter(robot, "synergies").run(angles)
    assert not np.allclose(traj.q_r, plain.q_r)


# ------------------------------------------------------------------------------ calibration


@pytest.mark.parametrize("robot_name", ROBOTS)
@pytest.mark.parametrize(("route", "kind"), CASES)
@pytest.mark.parametrize("calibration", ["reference", "first", "open", "frame"])
def test_every_calibration_runs(robots, recording, robot_name, route, kind, calibration):
    robot = robots[robot_name]
    frames = _frames(recording, kind)[:20]
    cal = frames[7] if calibration == "frame" else calibration
    r = Retargeter(robot, route, calibration=cal)
    traj = r.run(frames)
    assert np.isfinite(traj.q_r).all() and _in_limits(robot, traj.q_r)
    expected_name = "given frame" if calibration == "frame" else calibration
    assert traj.meta["calibration"] == expected_name
    if calibration == "open":
        assert np.array_equal(r.robot_q0, np.clip(0.0, robot.lower, robot.upper))
    else:  # the posture whose points best match the human's calibration points, scaled
        human = r.tracker.calibration.human_points[r.pairs] * r.scale @ robot.hand_frame
        assert _shape_misfit(robot, r.robot_q0, human) <= _shape_misfit(robot, robot.start, human)


def test_calibrations_differ(robots, recording):
    frames = _frames(recording, "keypoints")[:20]
    robot = robots["allegro_right"]
    runs = {cal: Retargeter(robot, calibration=cal).run(frames).q_r[-1]
            for cal in ("reference", "first", "open")}  # fmt: skip
    assert not np.allclose(runs["reference"], runs["first"], atol=1e-3)
    assert not np.allclose(runs["reference"], runs["open"], atol=1e-3)


@pytest.mark.parametrize("robot_name", ROBOTS)
@pytest.mark.parametrize("calibration", ["reference", "open", "first", "frame"])
def test_object_route_at_the_calibration_posture_the_robot_stays(
    robots, model, basis, robot_name, calibration
):
    """The human holding the calibration's posture: the objects coincide, the robot stays at its
    calibration configuration."""
    robot = robots[robot_name]
    _, mean = basis
    posture = {"reference": mean, "open": np.clip(0.0, model.hand.lower, model.hand.upper),
               "first": model.hand.start, "frame": model.hand.start}[calibration]  # fmt: skip
    frame = _keypoints_of(model, posture)
    cal = frame if calibration == "frame" else calibration
    r = Retargeter(robot, "object", calibration=cal, **TRACKING_ONLY)
    for _ in range(10):
        q = r.step(frame)
    assert np.allclose(q, r.robot_q0, atol=1e-6)


@pytest.mark.parametrize("robot_name", ROBOTS)
@pytest.mark.parametrize("calibration", ["reference", "first", "frame"])
def test_synergies_route_at_a_calibration_posture_in_the_span_the_robot_stays(
    robots, basis, model, robot_name, calibration
):
    """Joint angles in the span of the K synergies, the calibration on them: the robot stays."""
    robot = robots[robot_name]
    S, mean = basis
    posture = mean if calibration == "reference" else mean + S[:, :5] @ [0.8, -0.5, 0.3, 0.2, -0.1]
    assert np.all(posture >= model.hand.lower) and np.all(posture <= model.hand.upper)
    cal = posture if calibration == "frame" else calibration
    r = Retargeter(robot, "synergies", calibration=cal, **TRACKING_ONLY)
    for _ in range(10):
        q = r.step(posture)
    assert np.allclose(q, r.robot_q0, atol=1e-6)


@pytest.mark.parametrize("robot_name", ROBOTS)
@pytest.mark.parametrize("calibration", ["first", "frame"])
def test_synergies_route_at_a_keypoint_calibration_the_robot_stays(
    robots, basis, model, robot_name, calibration
):
    robot = robots[robot_name]
    S, mean = basis
    posture = mean + S[:, :5] @ [0.8, -0.5, 0.3, 0.2, -0.1]  # in the span: rebuilt exactly
    frame = _keypoints_of(model, posture)
    cal = frame if calibration == "frame" else calibration
    r = Retargeter(robot, "synergies", calibration=cal, **TRACKING_ONLY)
    for _ in range(30):
        q = r.step(frame)
    assert np.abs(robot.positions(q) - robot.positions(r.robot_q0)).max() < 1e-3


@pytest.mark.parametrize("robot_name", ROBOTS)
@pytest.mark.parametrize("calibration", ["open", "frame"])
def test_synergies_route_at_an_angle_calibration_outside_the_span_the_robot_stays(
    robots, model, robot_name, calibration
):
    robot = robots[robot_name]
    hand = model.hand
    posture = (
        np.clip(0.0, hand.lower, hand.upper)
        if calibration == "open"
        else hand.lower + 0.4 * (hand.upper - hand.lower)
    )
    cal = posture if calibration == "frame" else calibration
    r = Retargeter(robot, "synergies", calibration=cal, **TRACKING_ONLY)
    for _ in range(30):
        q = r.step(posture)
    assert r.reconstruction_error > 0.1  # the posture is far from the span
    assert np.abs(robot.positions(q) - robot.positions(r.robot_q0)).max() < 1e-3


def test_a_given_robot_q0(robots, recording):
    robot = robots["allegro_right"]
    q0 = robot.lower + 0.3 * (robot.upper - robot.lower)
    r = Retargeter(robot, robot_q0=q0, calibration="first", **TRACKING_ONLY)
    assert np.array_equal(r.robot_q0, q0)
    frame = _frames(recording, "keypoints")[0]
    assert np.allclose(r.step(frame), q0, atol=1e-9)


# ------------------------------------------------------------------------------ bad inputs


def test_bad_set_up_raises_with_clear_messages(robots, model):
    robot = robots["modular"]
    _raises(sk.MappingError, "unknown route 'joints'", Retargeter, robot, "joints")
    for keypoints in ([4], [4, 21], [-1, 4], "tips", [[4, 8]]):
        _raises(sk.MappingError, "two or more landmark indices 0-20", Retargeter, robot,
                human_keypoints=keypoints)  # fmt: skip
    _raises(sk.MappingError, "repeat a landmark", Retargeter, robot, human_keypoints=[4, 8, 4])
    for rotation in (
        np.diag([-1.0, 1.0, 1.0]),
        2.0 * np.eye(3),
        np.eye(2),
        np.full((3, 3), np.nan),
        [[1.0, 0.1, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
    ):
        _raises(sk.MappingError, "rotation matrix", Retargeter, robot, rotation=rotation)
    for k in (0, 21, True, 2.5, "3"):
        _raises(sk.MappingError, "synergies_k must be an integer 1..20", Retargeter, robot,
                "synergies", synergies_k=k)  # fmt: skip
    _raises(sk.SynergyError, r"synergy matrix has shape \(19, 3\), expected \(20, nz\)",
            Retargeter, robot, "synergies", synergies=np.zeros((19, 3)))  # fmt: skip
    _raises(sk.SynergyError, "NaN or inf", Retargeter, robot, "synergies",
            synergies=np.full((20, 3), np.nan))  # fmt: skip
    _raises(sk.MappingError, "unknown calibration 'middle'", Retargeter, robot,
            calibration="middle")  # fmt: skip
    _raises(sk.MappingError, "calibration frame has shape", Retargeter, robot,
            calibration=np.zeros(3))  # fmt: skip
    _raises(sk.ConfigurationError, "millimetres", Retargeter, robot,
            calibration=_keypoints_of(model, model.hand.start, 1000.0))  # fmt: skip
    _raises(sk.ConfigurationError, "fps must be a positive", Retargeter, robot, fps=0.0)
    _raises(sk.SolverError, "unknown solver", Retargeter, robot, solver="newton")
    _raises(sk.MappingError, "unknown virtual object", Retargeter, robot, method="cube")
    _raises(sk.ConfigurationError, "outside the joint limits", Retargeter, robot,
            robot_q0=robot.upper + 1.0)  # fmt: skip


def test_a_correct_rotation_is_taken(robots):
    R = Rotation.from_euler("x", 90.0, degrees=True).as_matrix()
    taken = Retargeter(robots["modular"], rotation=R.tolist()).rotation
    assert taken is not None and np.array_equal(taken, R)


def test_bad_frames_raise_with_clear_messages(robots, recording):
    robot = robots["modular"]
    kp, angles = recording
    r = Retargeter(robot)
    _raises(sk.ConfigurationError, r"a frame has shape \(20, 3\)", r.step, np.zeros((20, 3)))
    _raises(sk.ConfigurationError, r"a frame has shape \(19,\)", r.step, np.zeros(19))
    for dt in (0.0, -0.1, float("nan"), float("inf")):
        _raises(sk.MappingError, "dt must be a positive", r.step, kp.frames[0], dt)
    _raises(sk.MappingError, "joint angles take the synergies route",
            Retargeter(robot).step, angles.frames[0])  # fmt: skip
    _raises(sk.MappingError, "joint angles take the synergies route",
            Retargeter(robot).run, angles.frames)  # fmt: skip
    _raises(sk.MappingError, "calibrates on keypoints", Retargeter, robot,
            calibration=angles.frames[0])  # fmt: skip
    _raises(sk.ConfigurationError, "millimetres", Retargeter(robot).run, kp.frames * 1000.0)
    # one frame in millimetres among frames in metres: named, before any frame is retargeted
    mixed = kp.frames.copy()
    sized = np.flatnonzero(np.isfinite(mixed[:, [0, 9]]).all(axis=(1, 2)))
    mixed[sized[3]] *= 1000.0
    _raises(sk.ConfigurationError, rf"keypoint frame {sized[3]}: .*millimetres",
            Retargeter(robot).run, mixed)  # fmt: skip
    _raises(sk.ConfigurationError, "strictly increasing", Retargeter(robot).run, kp.frames,
            t=np.zeros(len(kp)))  # fmt: skip
    _raises(sk.ConfigurationError, r"have shape \(45, 19\)",
            Retargeter(robot, "synergies").run, angles.frames[:, :19])  # fmt: skip


# ---------------------------------------------------------------------------- fidelity floor


@pytest.mark.parametrize("seed", [0, 1])
def test_object_route_fidelity_floor(robots, seed):
    """The synthetic synergy motion (noise, lost frames) retargeted to the Allegro by the object
    route: the aperture and spread follow the human's (measured r 0.975-0.99; the same run played
    backward scores about -0.7, shuffled about 0)."""
    robot = robots["allegro_right"]
    kp, _ = synthetic_recording("synergies", seconds=3.0, fps=30.0, seed=seed)
    assert np.isnan(kp.frames).any()  # some frames are lost
    traj = Retargeter(robot, "object").run(kp.frames, t=kp.t)
    thumb, index = fd.thumb_and_index(robot)
    scores = fd.fidelity(kp.frames, traj.p_r, traj.q_r, thumb, index)
    assert scores["aperture_r"] > 0.93
    assert scores["spread_r"] > 0.93
    assert np.isfinite(scores["jerk"])
    # the floor tells a robot that does not follow the hand
    backward = fd.fidelity(kp.frames, traj.p_r[::-1], traj.q_r[::-1], thumb, index)
    assert backward["aperture_r"] < 0.5 and backward["spread_r"] < 0.5
    late = fd.fidelity(kp.frames[:-15], traj.p_r[15:], traj.q_r[15:], thumb, index)
    assert late["aperture_r"] < 0.93 or late["spread_r"] < 0.93


# ------------------------------------------------------------------------------- trajectory


@pytest.mark.parametrize(("route", "kind"), CASES)
def test_trajectory_arrays_and_shapes(robots, recording, route, kind):
    robot = robots["allegro_right"]
    frames = _frames(recording, kind).copy()
    frames[9] = np.nan
    T = len(frames)
    t = np.cumsum(np.full(T, 0.04)) + 1.0
    calls = []
    r = Retargeter(robot, route)
    traj = r.run(frames, t=t, progress=lambda done, n: calls.append((done, n)))
    shapes = {
        "t": (T,), "q_r": (T, robot.nq), "p_r": (T, robot.n_points, 3), "held": (T,),
        "ns": (T,), kind: frames.shape, "landmarks": (T, 21, 3),
        "center_h": (T, 3), "axes_h": (T, 3, 3), "semi_axes_h": (T, 3),
        "center_r": (T, 3), "axes_r": (T, 3, 3), "semi_axes_r": (T, 3),
    }  # fmt: skip
    if route == "synergies":
        shapes.update(q_h=(T, 20), z=(T, 5), reconstruction_error=(T,))
    assert {k: v.shape for k, v in traj.arrays.items()} == shapes
    assert len(traj) == T
    assert np.array_equal(traj.t, t)
    assert traj.held.dtype == bool and traj.held.tolist() == [i == 9 for i in range(T)]
    assert traj.ns.dtype == np.int64 and np.all(traj.ns > 0)
    assert np.array_equal(np.nan_to_num(traj.arrays[kind], nan=-1.0),
                          np.nan_to_num(frames, nan=-1.0))  # fmt: skip
    assert calls[-1] == (T, T)
    assert traj.robot_joints == robot.joint_names and traj.robot_points == robot.point_names
    assert traj.human_joints == r.fit.hand.joint_names
    assert traj.meta["route"] == route and traj.meta["robot"] == robot.name
    assert np.allclose(traj.meta["hand_frame_r"], robot.hand_frame)
    # the robot's points and object are those of q_r
    for i in (0, 20, T - 1):
        assert np.allclose(traj.p_r[i], robot.positions(traj.q_r[i]), atol=1e-12)
        obj = fit_virtual_object("ellipsoid", traj.p_r[i])
        assert np.allclose(traj.center_r[i], obj.center, atol=1e-9)
        assert np.allclose(traj.semi_axes_r[i], obj.semi_axes, atol=1e-9)
    # the human object is that of the landmarks tracked (the robot's fingers' tips), keypoint frame
    for i in (0, 20, T - 1):
        obj = fit_virtual_object("ellipsoid", traj.landmarks[i, r.human_keypoints])
        assert np.allclose(traj.center_h[i], obj.center, atol=1e-6)
        assert np.allclose(traj.semi_axes_h[i], obj.semi_axes, atol=1e-6)
    if route == "object":
        assert np.array_equal(np.nan_to_num(traj.landmarks, nan=-1.0),
                              np.nan_to_num(frames, nan=-1.0))  # fmt: skip
    else:
        assert np.isnan(traj.landmarks[9]).all() and np.isfinite(traj.landmarks[10]).all()
        assert np.isnan(traj.reconstruction_error[9])
        assert np.all(traj.reconstruction_error[10:] >= 0.0)


def test_trajectory_times_from_fps(robots, recording):
    kp = _frames(recording, "keypoints")[:10]
    r = Retargeter(robots["modular"], fps=50.0)
    assert np.allclose(r.run(kp).t, np.arange(10) / 50.0)
    assert np.allclose(r.run(kp, fps=20.0).t, np.arange(10) / 20.0)


def test_trajectory_saves_and_loads(robots, recording, tmp_path):
    traj = Retargeter(robots["modular"], "synergies").run(_frames(recording, "angles")[:10])
    traj.save_npz(tmp_path / "run.npz")
    back = Trajectory.load_npz(tmp_path / "run.npz")
    assert set(back.arrays) == set(traj.arrays)
    for key, value in traj.arrays.items():
        assert np.array_equal(value, back.arrays[key], equal_nan=value.dtype.kind == "f")
    assert back.meta == traj.meta


def test_object_route_holds_a_frame_whose_points_coincide(robots, recording):
    """A tracker's glitch that puts every tip at one place gives no object: the frame is held
    as a lost one is, and tracking resumes after it."""
    frames = _frames(recording, "keypoints").copy()
    glitch = frames[10].copy()
    glitch[list(TIPS)] = glitch[TIPS[0]]
    frames[10] = glitch
    traj = Retargeter(robots["allegro_right"], "object").run(frames)
    assert traj.held[10] and traj.held.sum() == 1 + np.isnan(frames).any(axis=(1, 2)).sum()
    lost = frames.copy()
    lost[10] = np.nan  # the same as a frame the tracker lost
    assert np.array_equal(traj.q_r, Retargeter(robots["allegro_right"], "object").run(lost).q_r)
    assert np.isfinite(traj.q_r).all()
