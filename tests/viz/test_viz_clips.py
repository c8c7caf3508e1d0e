"""The pieces of the retargeting views: quaternions, typed-array clips, bone frames, text
labels."""

from __future__ import annotations

import numpy as np
import pytest
import umsgpack
import viz_cases as cases  # tests/viz/viz_cases.py
from scipy.spatial.transform import Rotation

from synergy_kin.viz._transforms import quaternion_rotations, rotation_quaternions
from synergy_kin.viz.clips import Clips
from synergy_kin.viz.labels import TextSprite
from synergy_kin.viz.skeleton import bone_frames


def test_quaternions_of_rotations_and_back():
    R = Rotation.random(500, random_state=2).as_matrix()
    q = rotation_quaternions(R)
    # scipy's quaternions are x, y, z, w too: the same rotation, up to sign
    assert np.allclose(np.abs(np.sum(q * Rotation.from_matrix(R).as_quat(), axis=1)), 1.0)
    assert np.allclose(quaternion_rotations(q), R, atol=1e-12)
    # half-turns (w = 0) and the identity, where a naive formula divides by zero
    for M in (np.diag([1.0, -1, -1]), np.diag([-1.0, 1, -1]), np.diag([-1.0, -1, 1]), np.eye(3)):
        assert np.allclose(quaternion_rotations(rotation_quaternions(M)), M)


def test_quaternion_tracks_keep_their_sign():
    # a slow turn through a half-turn: q and -q alternate in a naive conversion
    angles = np.linspace(0.0, 2.0 * np.pi, 50)
    R = Rotation.from_rotvec(angles[:, None] * np.array([0.0, 0.6, 0.8])).as_matrix()
    q = rotation_quaternions(R)
    assert np.all(np.sum(q[1:] * q[:-1], axis=1) > 0)
    assert np.allclose(quaternion_rotations(q), R, atol=1e-12)
    # frames by bones: each bone's track continuous on its own
    qq = rotation_quaternions(np.stack([R, R[::-1]], axis=1))
    assert np.all(np.sum(qq[1:] * qq[:-1], axis=-1) > 0)


def test_clips_send_typed_arrays_and_leave_still_tracks_out():
    frames = np.arange(5) * 2.0
    clips = Clips(frames, fps=30.0)
    moving = np.c_[np.arange(5), np.zeros((5, 2))] * 0.01
    clips.vectors("a", "position", moving)
    clips.vectors("b", "position", np.ones((5, 3)))  # still: left out
    clips.vectors("c", "position", np.ones((5, 3)), keep=True)
    clips.switch("d", "visible", [False, False, True, True, False])
    R = Rotation.from_rotvec(np.linspace(0, 1, 5)[:, None] * [0.0, 0.0, 1.0]).as_matrix()
    clips.poses("e", R, np.zeros((5, 3)))  # turns in place: no position track
    assert clips.paths == ("/meshcat/a", "/meshcat/c", "/meshcat/d", "/meshcat/e")
    cmd = clips.command(play=False, loop=True).lower()
    assert cmd["type"] == "set_animation" and cmd["options"] == {
        "play": False,
        "repetitions": 1_000_000,
    }
    packed = umsgpack.unpackb(umsgpack.packb(cmd))  # as meshcat's window sends it
    got = cases.clips_of([packed])
    times, values = got["/meshcat/a"][".position"]
    assert np.array_equal(times, frames) and np.allclose(values, moving)
    assert np.allclose(got["/meshcat/c"][".position"][1], 1.0)
    # keys at the first frame, each change and the last frame (every clip as long as the rest)
    times, values = got["/meshcat/d"][".visible"]
    assert times.tolist() == [0.0, 4.0, 8.0] and values[:, 0].tolist() == [0.0, 1.0, 0.0]
    (track,) = [t for t in cmd["animations"][2]["clip"]["tracks"]]
    assert track["values"] == [False, True, False]  # booleans, not numbers
    clips.switch("f", "visible", [True, False, False, False, False])
    times, values = cases.clips_of([clips.command(play=True, loop=True).lower()])["/meshcat/f"][
        ".visible"
    ]
    assert times.tolist() == [0.0, 2.0, 8.0] and values[:, 0].tolist() == [1.0, 0.0, 0.0]
    assert set(got["/meshcat/e"]) == {".quaternion"}
    assert np.allclose(quaternion_rotations(got["/meshcat/e"][".quaternion"][1]), R, atol=1e-6)


def test_bone_frames_turn_the_cylinder_onto_its_bone():
    rng = np.random.default_rng(3)
    landmarks = rng.normal(scale=0.05, size=(7, 21, 3))
    landmarks[1, 1] = landmarks[1, 0] + [0.0, -0.03, 0.0]  # wrist -> thumb CMC along -y
    landmarks[2, 2] = landmarks[2, 1] + [0.0, -0.03, 1e-13]  # nearly so
    landmarks[3, 3] = landmarks[3, 2]  # a zero-length bone
    q, mid, length = bone_frames(landmarks)
    R = quaternion_rotations(q)
    from synergy_kin.human.landmarks import BONES

    for i, (a, b) in enumerate(BONES):
        d = landmarks[:, b] - landmarks[:, a]
        n = np.linalg.norm(d, axis=1)
        assert np.allclose(length[:, i], np.maximum(n, 1e-6))
        assert np.allclose(mid[:, i], 0.5 * (landmarks[:, a] + landmarks[:, b]))
        ok = n > 1e-9
        y = R[:, i] @ np.array([0.0, 1.0, 0.0])
        assert np.allclose(y[ok], (d[ok] / n[ok, None]), atol=1e-9)
    assert np.allclose(np.linalg.det(R), 1.0) and np.allclose(np.linalg.norm(q, axis=-1), 1.0)
    assert length[3, 2] == pytest.approx(1e-6)  # a zero scale would be a singular matrix


def test_text_labels_fit_and_keep_their_letter_size():
    short, long = TextSprite("robot object"), TextSprite("human: tracked keypoints, again")
    assert short.font_px == 30 and long.font_px < 30
    # a longer text is drawn smaller on the canvas and its sprite made larger by as much
    assert long.size * long.font_px == pytest.approx(short.size * short.font_px)
    data = long.lower()
    (tex,) = data["textures"]
    (mat,) = data["materials"]
    assert tex["type"] == "_text" and tex["text"] == "human: tracked keypoints, again"
    assert data["object"]["type"] == "Sprite" and data["object"]["material"] == mat["uuid"]
    assert mat["map"] == tex["uuid"] and mat["depthTest"] is False
