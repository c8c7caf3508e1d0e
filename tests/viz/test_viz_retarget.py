"""The view of a retargeting run: the human keypoints as a skeleton beside the robot hand.

Trajectories are built by hand (no Retargeter): the paradigmatic hand's 21 landmarks at a few
postures, in the keypoint frame, with lost (NaN) frames at the start and in the middle; the robot
moving between two configurations; both objects fitted with the ellipsoid.
"""

from __future__ import annotations

import base64
import functools
import re
from pathlib import Path

import numpy as np
import pytest
import umsgpack  # meshcat's own message format
import viz_cases as cases  # tests/viz/viz_cases.py
from browser import Chromium, meshcat_ready_js  # tests/viz/browser.py
from test_viz_browser import (  # the browser tests' pixel checks, shared
    BROWSER_TIMEOUT,
    CHROMIUM,
    SIZE,
    _changed_fraction,
    _families,
    _keep,
    _seek,
    needs_chromium,
)

import synergy_kin as sk
from synergy_kin import viz
from synergy_kin.errors import ConfigurationError
from synergy_kin.human.hand_fit import HandFit
from synergy_kin.human.landmarks import BONES, LANDMARKS, TIPS
from synergy_kin.mapping import Trajectory
from synergy_kin.objects import fit_virtual_object
from synergy_kin.viz import retarget_scene

N_SAMPLES = 16
LOST = (0, 1, 7, 8)  # lost frames: before the first tracked one, and in the middle
ROOT = f"/meshcat/{viz.SCENE_ROOT}"


def _objects(points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    objs = [fit_virtual_object("ellipsoid", p) for p in points]
    return (
        np.array([o.center for o in objs]),
        np.array([o.axes for o in objs]),
        np.array([o.semi_axes for o in objs]),
    )


@functools.cache
def _run(robot_name: str, route: str = "object") -> Trajectory:
    """A retargeting run onto ``robot_name`` as the Retargeter records it (never mutated)."""
    robot = sk.load_hand(robot_name)
    fit = HandFit()
    s = np.linspace(0.0, 1.0, N_SAMPLES)[:, None]
    # from the open hand towards a grasp: every joint 60 % of the way to its upper limit
    q_h = np.clip(fit.q + s * 0.6 * (fit.hand.upper - fit.q), fit.hand.lower, fit.hand.upper)
    landmarks = np.array([fit.hand.positions(q) @ fit.frame.T for q in q_h])
    center_h, axes_h, semi_h = _objects(landmarks[:, TIPS])
    q_r = np.clip(robot.start + s * 0.5 * (robot.upper - robot.start), robot.lower, robot.upper)
    p_r = np.array([robot.positions(q) for q in q_r])
    center_r, axes_r, semi_r = _objects(p_r)
    for arr in (landmarks, center_h, axes_h, semi_h):
        arr[list(LOST)] = np.nan
    arrays = {
        "t": 0.05 * np.arange(N_SAMPLES), "q_r": q_r, "p_r": p_r, "landmarks": landmarks,
        "center_h": center_h, "axes_h": axes_h, "semi_axes_h": semi_h,
        "center_r": center_r, "axes_r": axes_r, "semi_axes_r": semi_r,
    }  # fmt: skip
    return Trajectory(
        arrays,
        robot_joints=robot.joint_names,
        robot_points=robot.point_names,
        meta={"route": route, "robot": robot.name},
    )


def _altered(traj: Trajectory, **changes: np.ndarray | None) -> Trajectory:
    """A copy of ``traj`` with arrays replaced (``None`` drops one)."""
    arrays = {k: v.copy() for k, v in traj.arrays.items()}
    for key, value in changes.items():
        if value is None:
            del arrays[key]
        else:
            arrays[key] = value
    return Trajectory(
        arrays,
        robot_joints=traj.robot_joints,
        robot_points=traj.robot_points,
        meta=dict(traj.meta),
    )


def _held_by_hand(arr: np.ndarray) -> np.ndarray:
    """What each frame must show, worked out frame by frame: the last finite frame before it,
    else the first finite one."""
    finite = [k for k in range(len(arr)) if np.isfinite(arr[k]).all()]
    return np.array(
        [arr[max([j for j in finite if j <= k], default=finite[0])] for k in range(len(arr))]
    )


def _in_scene(T: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Points (..., 3) of a placed frame in the scene root's frame."""
    return p @ T[:3, :3].T + T[:3, 3]


def _clips(window: cases.RecordingWindow) -> dict[str, dict[str, np.ndarray]]:
    """{node: {track name: values (frames x n)}} of the one animation sent."""
    (cmd,) = [c for c in window.commands if c["type"] == "set_animation"]
    return {
        a["path"]: {
            t["name"]: np.array([k["value"] for k in t["keys"]]) for t in a["clip"]["tracks"]
        }
        for a in cmd["animations"]
    }


def _html_commands(text: str) -> list[dict]:
    """The meshcat commands embedded in a static page (base64 msgpack blobs)."""
    blobs = re.findall(r'fetch\("data:application/octet-binary;base64,([A-Za-z0-9+/=]+)"\)', text)
    return [umsgpack.unpackb(base64.b64decode(b)) for b in blobs]


# ------------------------------------------------------------------------------- holding frames
def test_hold_fills_lost_frames_with_the_last_finite_one():
    a = np.arange(7 * 2, dtype=float).reshape(7, 2)
    a[[0, 1, 4]] = np.nan
    a[6, 1] = np.nan  # one NaN value loses the whole frame
    b = 10.0 * np.arange(7, dtype=float)
    b[3] = np.nan  # the arrays are held together: a NaN in either loses the frame
    (held_a, held_b), lost = retarget_scene._hold_last_finite(a, b)
    source = [2, 2, 2, 2, 2, 5, 5]
    assert lost.tolist() == [True, True, False, True, True, False, True]
    assert np.array_equal(held_a, a[source]) and np.array_equal(held_b, b[source])
    assert np.array_equal(held_a, _held_by_hand(np.where(np.isnan(b)[:, None], np.nan, a)))
    with pytest.raises(ConfigurationError, match="no frame is finite"):
        retarget_scene._hold_last_finite(np.full((3, 21, 3), np.nan))


# ------------------------------------------------------------------------ scene and animation
def test_bone_cylinder_turns_onto_its_bone():
    rng = np.random.default_rng(3)
    for u in [*rng.normal(size=(20, 3)), [0, 1, 0], [0, -1, 0], [0, -1, 1e-12]]:
        u = np.asarray(u, dtype=float) / np.linalg.norm(u)
        R = retarget_scene._y_to(u)
        assert np.allclose(R @ R.T, np.eye(3)) and np.linalg.det(R) == pytest.approx(1.0)
        assert np.allclose(R @ [0, 1, 0], u)
    R, mid, length = retarget_scene._bone(np.zeros(3), np.array([0.0, 0.0, 0.02]))
    assert np.allclose(R @ [0, 1, 0], [0, 0, 1]) and np.allclose(mid, [0, 0, 0.01])
    assert length == pytest.approx(0.02)
    assert retarget_scene._bone(np.ones(3), np.ones(3))[2] > 0  # a zero-length bone stays drawable


@pytest.mark.parametrize("robot_name", ["modular", "allegro_right"])
def test_scene_draws_the_skeleton_and_the_robot(robot_name):
    robot = sk.load_hand(robot_name)
    traj = _run(robot_name)
    vis, window = cases.recording_visualizer()
    info = viz.build_retarget_scene(vis, traj, robot)
    objects = {c["path"]: c["object"] for c in window.commands if c["type"] == "set_object"}
    landmark_nodes = [f"{ROOT}/human/landmarks/{name}" for name in LANDMARKS]
    bone_nodes = [f"{ROOT}/human/bones/{LANDMARKS[a]}-{LANDMARKS[b]}" for a, b in BONES]
    for node in [*landmark_nodes, *bone_nodes, f"{ROOT}/human/object", f"{ROOT}/human/path"]:
        assert node in objects and node in info.paths
    assert {objects[n]["geometries"][0]["type"] for n in landmark_nodes} == {"SphereGeometry"}
    assert {objects[n]["geometries"][0]["type"] for n in bone_nodes} == {"CylinderGeometry"}
    for geom in robot.geometry_model("visual").geometryObjects:
        assert f"{ROOT}/robot/visuals/{geom.name}" in objects
    for label in robot.point_names:
        assert f"{ROOT}/robot/points/{label}" in objects
    assert info.held.tolist() == [k in LOST for k in range(N_SAMPLES)]

    clips = _clips(window)
    assert set(clips) == set(info.animated) and set(info.animated) <= set(info.paths)
    assert set(landmark_nodes) | set(bone_nodes) <= set(clips)
    assert info.n_frames == N_SAMPLES and info.duration == pytest.approx(traj.t[-1])
    # Lost frames show the last tracked landmarks (the first tracked ones before any).
    expected = _held_by_hand(traj.landmarks)[info.frame_indices]
    for i, node in enumerate(landmark_nodes):
        assert np.allclose(clips[node][".position"], expected[:, i])
    assert np.allclose(expected[0], traj.landmarks[2]) and np.allclose(expected[8], expected[6])
    # A bone spans its two landmarks: its y scale is their distance, its centre their midpoint.
    for node, (a, b) in zip(bone_nodes, BONES, strict=True):
        assert np.allclose(
            clips[node][".scale"][:, 1], np.linalg.norm(expected[:, b] - expected[:, a], axis=1)
        )
        assert np.allclose(clips[node][".position"], 0.5 * (expected[:, a] + expected[:, b]))
    # The human object strains with the held frames; the robot's follows its record.
    semi_h = _held_by_hand(traj.semi_axes_h)
    big = semi_h > 0.05 * semi_h.max()
    assert np.allclose(clips[f"{ROOT}/human/object"][".scale"][big], semi_h[big])
    assert np.allclose(clips[f"{ROOT}/robot/object"][".position"], traj.center_r)


@pytest.mark.parametrize("robot_name", ["modular", "allegro_right"])
def test_skeleton_and_robot_share_the_display_orientation(robot_name):
    robot = sk.load_hand(robot_name)
    traj = _run(robot_name)
    vis, _ = cases.recording_visualizer()
    info = viz.build_retarget_scene(vis, traj, robot)
    fit = HandFit()
    R_h, R_r = info.placements["human"][:3, :3], info.placements["robot"][:3, :3]
    # The keypoint frame placed as the paradigmatic hand's base would be in build_scene:
    # through the model's keypoint frame, then the hands' common frame.
    to_common_h = R_h @ fit.frame @ fit.hand.hand_frame.T
    assert np.allclose(to_common_h, R_r @ robot.hand_frame.T)
    human, _ = cases.hands()
    vis2, _ = cases.recording_visualizer()
    mapping = viz.build_scene(vis2, cases.trajectory(), human, sk.load_hand("allegro_right"))
    assert np.allclose(to_common_h, mapping.placements["human"][:3, :3] @ human.hand_frame.T)
    assert (R_h @ [0, 0, 1])[2] > 0.98  # wrist -> middle MCP: up
    assert (R_h @ [1, 0, 0])[1] < -0.98  # out of the palm: towards the camera (-y)
    # Side by side, the robot to the right of every landmark at every frame.
    held = _held_by_hand(traj.landmarks).reshape(-1, 3)
    human_x = _in_scene(info.placements["human"], held)[:, 0].max()
    robot_x = _in_scene(info.placements["robot"], traj.p_r.reshape(-1, 3))[:, 0].min()
    assert robot_x - human_x > 0.02


def test_options_are_checked():
    robot = sk.load_hand("modular")
    vis, _ = cases.recording_visualizer()
    info = viz.build_retarget_scene(vis, _run("modular"), robot, max_frames=5, spacing=0.5)
    assert info.n_frames == 5
    start_h = _in_scene(info.placements["human"], _held_by_hand(_run("modular").center_h)[0])
    start_r = _in_scene(info.placements["robot"], _run("modular").center_r[0])
    assert start_r[0] - start_h[0] == pytest.approx(0.5)  # spacing: between the start centres
    for bad, match in (
        ({"speed": 0.0}, "speed"),
        ({"point_radius": -1.0}, "point_radius"),
        ({"spacing": np.inf}, "spacing"),
        ({"robot_color": (2, 0, 0)}, "robot_color"),
        ({"max_frames": 1}, "max_frames"),
    ):
        with pytest.raises(ConfigurationError, match=match):
            viz.build_retarget_scene(vis, _run("modular"), robot, **bad)


# ---------------------------------------------------------------------------------- bad input
def _bad_runs() -> list[tuple[str, Trajectory, str]]:
    run = _run("modular")
    nan = np.full_like(run.landmarks, np.nan)
    inf = run.landmarks.copy()
    inf[3, 4, 0] = np.inf
    q_nan = run.q_r.copy()
    q_nan[5, 0] = np.nan
    return [
        ("missing landmarks", _altered(run, landmarks=None), "landmarks is missing"),
        ("missing t", _altered(run, t=None), "t is missing"),
        ("landmarks shape", _altered(run, landmarks=run.landmarks[:, :20]), r"landmarks is shape"),
        ("other robot", _run("allegro_right"), r"q_r is shape \(16, 16\), expected \(16, 9\)"),
        ("all lost", _altered(run, landmarks=nan), "landmarks has no finite frame"),
        ("inf landmark", _altered(run, landmarks=inf), "landmarks contains inf"),
        ("robot NaN", _altered(run, q_r=q_nan), "q_r contains NaN"),
        ("no human object", _altered(run, center_h=np.full_like(run.center_h, np.nan)),
         "center_h, axes_h, semi_axes_h have no finite frame"),
    ]  # fmt: skip


@pytest.mark.parametrize("case", _bad_runs(), ids=lambda c: c[0])
def test_bad_runs_raise_one_line_errors(case, tmp_path, monkeypatch):
    _, traj, match = case
    robot = sk.load_hand("modular")
    vis, _ = cases.recording_visualizer()
    with pytest.raises(ConfigurationError, match=match) as err:
        viz.build_retarget_scene(vis, traj, robot)
    assert "\n" not in str(err.value)

    # The export checks before it starts a server, and leaves the file as it was.
    def no_server():
        raise AssertionError("a server was started for a bad trajectory")

    monkeypatch.setattr("synergy_kin.viz.html_export._start_server", no_server)
    out = tmp_path / "view.html"
    with pytest.raises(ConfigurationError, match=match):
        viz.export_retarget_html(traj, robot, out)
    assert not out.exists()
    out.write_text(cases.EARLIER_VIEW)
    with pytest.raises(ConfigurationError, match=match):
        viz.export_retarget_html(traj, robot, out)
    assert out.read_text() == cases.EARLIER_VIEW
    assert [p.name for p in tmp_path.iterdir()] == ["view.html"]


# --------------------------------------------------------------------------------- HTML export
@pytest.fixture(scope="module")
def html_file(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("retarget") / "retarget.html"
    return viz.export_retarget_html(_run("modular"), sk.load_hand("modular"), out)


def test_export_is_one_self_contained_page(html_file):
    text = html_file.read_text(encoding="utf-8")
    assert text.lstrip().lower().startswith("<!doctype html>") and "<html" in text.lower()
    assert "<title>synergy_kin: human keypoints -&gt; modular (object)</title>" in text
    assert not re.search(r"<script[^>]*\bsrc\s*=", text, re.I)
    assert not re.search(r"<link\b", text, re.I)
    assert set(re.findall(r"https?://[^\s\"'()<>]+", text)) <= {"http://www.w3.org/1999/xhtml"}
    assert [p.name for p in html_file.parent.iterdir()] == ["retarget.html"]  # written atomically
    # The page carries the skeleton and its animation.
    commands = _html_commands(text)
    drawn = {c["path"] for c in commands if c["type"] == "set_object"}
    (anim,) = [c for c in commands if c["type"] == "set_animation"]
    animated = {a["path"] for a in anim["animations"]}
    skeleton = {f"{ROOT}/human/landmarks/{n}" for n in LANDMARKS}
    skeleton |= {f"{ROOT}/human/bones/{LANDMARKS[a]}-{LANDMARKS[b]}" for a, b in BONES}
    assert len(skeleton) == len(LANDMARKS) + len(BONES)
    assert skeleton <= drawn and skeleton <= animated
    assert {f"{ROOT}/human/object", f"{ROOT}/robot/object"} <= animated
    assert anim["options"]["play"] is True


def test_export_title_names_the_route_and_replaces_the_file(tmp_path):
    robot = sk.load_hand("allegro_right")
    out = tmp_path / "view.html"
    out.write_text(cases.EARLIER_VIEW)
    viz.export_retarget_html(_run("allegro_right", "synergies"), robot, out, max_frames=4)
    text = out.read_text(encoding="utf-8")
    assert "<title>synergy_kin: human keypoints -&gt; allegro_right (synergies)</title>" in text
    assert [p.name for p in tmp_path.iterdir()] == ["view.html"]


def test_export_failing_in_the_server_leaves_no_file(tmp_path):
    robot = sk.load_hand("modular")
    out = tmp_path / "view.html"
    out.write_text(cases.EARLIER_VIEW)
    with pytest.raises(ConfigurationError, match="speed"):
        viz.export_retarget_html(_run("modular"), robot, out, speed=-1.0)
    assert out.read_text() == cases.EARLIER_VIEW
    assert [p.name for p in tmp_path.iterdir()] == ["view.html"]


@needs_chromium
def test_browser_shows_the_skeleton_beside_the_robot(html_file):
    traj = _run("modular")
    n_meshes = len(LANDMARKS) + len(BONES) + sk.load_hand("modular").geometry_model("visual").ngeoms
    ready = meshcat_ready_js(n_meshes)
    url = html_file.resolve().as_uri()
    with Chromium(CHROMIUM, timeout=BROWSER_TIMEOUT) as browser:
        start = browser.screenshot(url, **SIZE, ready_js=ready, script=_seek(0.0))
        end = browser.screenshot(url, **SIZE, ready_js=ready, script=_seek(float(traj.t[-1])))
    for shot, name in ((start, "retarget_start.png"), (end, "retarget_end.png")):
        _keep(shot.png, name)
        assert not shot.exceptions, shot.exceptions
        assert not [u for u in shot.requests if not u.startswith(("file:", "data:"))]
        masks = _families(shot.png)
        counts = {side: int(m.sum()) for side, m in masks.items()}
        assert counts["human"] > 300 and counts["robot"] > 3000, counts  # thin bones, a hand
        cols = {side: np.nonzero(m)[1].mean() for side, m in masks.items()}
        assert cols["human"] < cols["robot"], "the skeleton should be left of the robot"
    assert _changed_fraction(start.png, end.png) > 0.005, "the animation does not move the scene"
