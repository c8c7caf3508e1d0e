"""The scene tree and animation build_scene sends to meshcat (recorded, no server needed)."""

from __future__ import annotations

import numpy as np
import pytest
import viz_cases as cases  # tests/viz/viz_cases.py
from viz_cases import N_STEPS, recording_visualizer

import synergy_kin as sk
from synergy_kin import viz
from synergy_kin.errors import ConfigurationError


@pytest.fixture(scope="module")
def hands() -> tuple[sk.Hand, sk.Hand]:
    return cases.hands()


@pytest.fixture(scope="module")
def traj() -> sk.Trajectory:
    return cases.trajectory()


# --------------------------------------------------------------------------------- scene tree
def test_scene_has_both_hands_points_objects_and_paths(traj, hands):
    human, robot = hands
    vis, window = recording_visualizer()
    info = viz.build_scene(vis, traj, human, robot)
    root = f"/meshcat/{viz.SCENE_ROOT}"
    objects = {c["path"]: c for c in window.commands if c["type"] == "set_object"}
    for side, hand in (("human", human), ("robot", robot)):
        geoms = [g.name for g in hand.geometry_model("visual").geometryObjects]
        assert geoms
        for name in geoms:
            assert f"{root}/{side}/visuals/{name}" in info.paths
            assert f"{root}/{side}/visuals/{name}" in objects
        for label in hand.point_names:
            assert f"{root}/{side}/points/{label}" in objects
        for node in ("object", "path"):
            assert f"{root}/{side}/{node}" in objects
    assert set(info.paths) >= set(info.animated)
    # The project's hand is drawn with primitives, Allegro with its own STL meshes.
    human_geoms = [
        objects[p]["object"]["geometries"][0]["type"] for p in objects if "/human/visuals/" in p
    ]
    assert set(human_geoms) <= {"BoxGeometry", "SphereGeometry", "CylinderGeometry"}
    robot_geoms = [objects[p]["object"]["geometries"][0] for p in objects if "/robot/visuals/" in p]
    assert robot_geoms and all(g.get("format") == "stl" for g in robot_geoms)
    # The objects are translucent; the hands sit side by side, the robot to the right (+x).
    for side in ("human", "robot"):
        material = objects[f"{root}/{side}/object"]["object"]["materials"][0]
        assert material["transparent"] and 0 < material["opacity"] < 1
    centre_h = info.placements["human"][:3, :3] @ traj.center_h[0] + info.placements["human"][:3, 3]
    centre_r = info.placements["robot"][:3, :3] @ traj.center_r[0] + info.placements["robot"][:3, 3]
    assert centre_r[0] - centre_h[0] > 0.1 and np.allclose(centre_r[1:], centre_h[1:])


def test_hands_share_the_anatomical_orientation(traj, hands):
    """hand_frame turns both hands alike: the common frame maps to the same scene axes."""
    human, robot = hands
    vis, _ = recording_visualizer()
    info = viz.build_scene(vis, traj, human, robot)
    to_common_h = info.placements["human"][:3, :3] @ human.hand_frame.T
    to_common_r = info.placements["robot"][:3, :3] @ robot.hand_frame.T
    assert np.allclose(to_common_h, to_common_r)
    assert np.allclose(to_common_h @ [0, 1, 0], [0, 0, 1])  # fingers up in the scene


def test_animation_frames_and_strain(traj, hands):
    human, robot = hands
    vis, window = recording_visualizer()
    info = viz.build_scene(vis, traj, human, robot, max_frames=200)
    assert len(traj) == N_STEPS + 1
    assert info.n_frames == 200
    assert info.frame_indices[0] == 0 and info.frame_indices[-1] == len(traj) - 1
    assert np.all(np.diff(info.frame_indices) > 0)
    assert info.duration == pytest.approx(traj.t[-1] - traj.t[0])
    (anim_cmd,) = [c for c in window.commands if c["type"] == "set_animation"]
    clips = {a["path"]: a["clip"] for a in anim_cmd["animations"]}
    assert set(clips) == set(info.animated)
    for clip in clips.values():
        for track in clip["tracks"]:
            assert len(track["keys"]) == info.n_frames
    # The robot's object strains: its scale track follows the recorded semi-axes.
    obj = clips[f"/meshcat/{viz.SCENE_ROOT}/robot/object"]
    scale = {t["name"]: t for t in obj["tracks"]}[".scale"]
    values = np.array([k["value"] for k in scale["keys"]])
    expected = traj.semi_axes_r[info.frame_indices]
    big = expected > 0.05 * expected.max()
    assert np.allclose(values[big], expected[big])
    assert np.ptp(values[:, 0]) > 1e-4  # it does change
    # A hand link moves.
    link = next(p for p in clips if "/robot/visuals/" in p and "link_3" in p)
    pos = np.array(
        [k["value"] for k in {t["name"]: t for t in clips[link]["tracks"]}[".position"]["keys"]]
    )
    assert np.ptp(pos, axis=0).max() > 1e-3


def test_frame_indices():
    assert viz.frame_indices(5, 200).tolist() == [0, 1, 2, 3, 4]
    idx = viz.frame_indices(1001, 200)
    assert idx.size == 200 and idx[0] == 0 and idx[-1] == 1000
    with pytest.raises(ConfigurationError):
        viz.frame_indices(10, 1)


def test_sphere_method_draws_spheres(hands):
    human, robot = hands
    S = np.linalg.qr(np.random.default_rng(1).normal(size=(human.nq, 1)))[0]
    traj = sk.Mapper(human, robot, method="sphere", synergies=S).run([0.5], duration=0.2, dt=0.01)
    vis, window = recording_visualizer()
    info = viz.build_scene(vis, traj, human, robot)
    (anim_cmd,) = [c for c in window.commands if c["type"] == "set_animation"]
    clip = {a["path"]: a["clip"] for a in anim_cmd["animations"]}[
        f"/meshcat/{viz.SCENE_ROOT}/human/object"
    ]
    scale = np.array([k["value"] for k in {t["name"]: t for t in clip["tracks"]}[".scale"]["keys"]])
    assert np.allclose(scale, scale[:, :1])  # equal semi-axes: a sphere
    assert np.allclose(scale[:, 0], traj.semi_axes_h[info.frame_indices, 0])


def test_trajectory_must_fit_the_hands(traj, hands):
    human, robot = hands
    vis, _ = recording_visualizer()
    with pytest.raises(ConfigurationError, match="pass the hands the trajectory was made with"):
        viz.build_scene(vis, traj, robot, human)
