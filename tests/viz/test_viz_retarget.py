"""The view of a retargeting run: the human keypoints as a skeleton beside the robot hand.

Trajectories are built by hand (no Retargeter): the paradigmatic hand's 21 landmarks at a few
postures, in the keypoint frame, with lost (NaN) frames at the start and in the middle; the robot
moving between two configurations; both objects fitted with the ellipsoid.
"""

from __future__ import annotations

import base64
import functools
import json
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
from synergy_kin.hands.ranges import open_configuration
from synergy_kin.human.hand_fit import HandFit
from synergy_kin.human.landmarks import BONES, LANDMARKS, TIPS
from synergy_kin.mapping import Trajectory
from synergy_kin.objects import fit_virtual_object
from synergy_kin.viz import retarget_scene

N_SAMPLES = 16
LOST = (0, 1, 7, 8)  # lost frames: before the first tracked one, and in the middle
ROOT = f"/meshcat/{viz.SCENE_ROOT}"
LABELS = f"{ROOT}/labels"


def _objects(points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    objs = [fit_virtual_object("ellipsoid", p) for p in points]
    return (
        np.array([o.center for o in objs]),
        np.array([o.axes for o in objs]),
        np.array([o.semi_axes for o in objs]),
    )


@functools.cache
def _run(robot_name: str, route: str = "object", n: int = N_SAMPLES) -> Trajectory:
    """A retargeting run onto ``robot_name`` as the Retargeter records it (never mutated): n
    samples, 20 a second, lost at LOST; the synergies route with 5 synergies."""
    robot = sk.load_hand(robot_name)
    fit = HandFit()
    s = np.linspace(0.0, 1.0, n)[:, None]
    # from the open hand towards a grasp: every joint up to 60 % of the way to its upper limit
    q_h = np.clip(fit.q + s * 0.6 * (fit.hand.upper - fit.q), fit.hand.lower, fit.hand.upper)
    landmarks = np.array([fit.hand.positions(q) @ fit.frame.T for q in q_h])
    center_h, axes_h, semi_h = _objects(landmarks[:, TIPS])
    q_r = np.clip(robot.start + s * 0.5 * (robot.upper - robot.start), robot.lower, robot.upper)
    p_r = np.array([robot.positions(q) for q in q_r])
    center_r, axes_r, semi_r = _objects(p_r)
    for arr in (landmarks, center_h, axes_h, semi_h):
        arr[list(LOST)] = np.nan
    arrays = {
        "t": 0.05 * np.arange(n), "q_r": q_r, "p_r": p_r, "landmarks": landmarks,
        "center_h": center_h, "axes_h": axes_h, "semi_axes_h": semi_h,
        "center_r": center_r, "axes_r": axes_r, "semi_axes_r": semi_r,
    }  # fmt: skip
    if route == "synergies":
        arrays["z"] = np.zeros((n, 5))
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


def _track(clips, transforms, node: str, name: str, n: int) -> np.ndarray:
    """A node's values (n x k) at every frame: its track, or (a still node, whose track is left
    out) its loaded transform's position or scale at every frame."""
    if name in clips.get(node, {}):
        times, values = clips[node][name]
        assert times.size == n
        return values
    T = transforms[node]
    still = T[:3, 3] if name == ".position" else np.linalg.norm(T[:3, :3], axis=0)
    return np.tile(still, (n, 1))


def _html_commands(text: str) -> list[dict]:
    """The meshcat commands embedded in a static page (base64 msgpack blobs)."""
    blobs = re.findall(r'fetch\("data:application/octet-binary;base64,([A-Za-z0-9+/=]+)"\)', text)
    return [umsgpack.unpackb(base64.b64decode(b)) for b in blobs]


def _page_data(text: str) -> dict:
    """The overlay's data (times, lost frames, samples) embedded in a page."""
    m = re.search(r'<script id="synergy-kin-data" type="application/json">(.*?)</script>', text)
    assert m, "the page has no overlay data"
    return json.loads(m.group(1))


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

    clips = cases.clips_of(window.commands)
    loaded = cases.last_transforms(window.commands)
    assert set(clips) == set(info.animated) and set(info.animated) <= set(info.paths)
    assert info.n_frames == N_SAMPLES and info.duration == pytest.approx(traj.t[-1])
    n = info.n_frames
    # Lost frames show the last tracked landmarks (the first tracked ones before any); a still
    # node (the wrist, at the keypoint frame's origin) keeps its loaded transform.
    expected = _held_by_hand(traj.landmarks)[info.frame_indices]
    for i, node in enumerate(landmark_nodes):
        assert np.allclose(_track(clips, loaded, node, ".position", n), expected[:, i], atol=1e-6)
    assert np.allclose(expected[0], traj.landmarks[2]) and np.allclose(expected[8], expected[6])
    # a track for each landmark that moves (the fingers' joints), none for a still one
    moves = [np.ptp(expected[:, i], axis=0).max() > 1e-6 for i in range(len(LANDMARKS))]
    assert [node in clips for node in landmark_nodes] == moves and sum(moves) >= 10
    # A bone spans its two landmarks: its y scale is their distance, its centre their midpoint.
    for node, (a, b) in zip(bone_nodes, BONES, strict=True):
        length = np.linalg.norm(expected[:, b] - expected[:, a], axis=1)
        assert np.allclose(_track(clips, loaded, node, ".scale", n)[:, 1], length, atol=1e-6)
        mid = 0.5 * (expected[:, a] + expected[:, b])
        assert np.allclose(_track(clips, loaded, node, ".position", n), mid, atol=1e-6)
    # The human object strains with the held frames; the robot's follows its record.
    semi_h = _held_by_hand(traj.semi_axes_h)
    big = semi_h > 0.05 * semi_h.max()
    assert np.allclose(clips[f"{ROOT}/human/object"][".scale"][1][big], semi_h[big], rtol=1e-6)
    assert np.allclose(clips[f"{ROOT}/robot/object"][".position"][1], traj.center_r, atol=1e-6)
    # The robot's reference points follow p_r; its links move.
    for i, label in enumerate(robot.point_names):
        node = f"{ROOT}/robot/points/{label}"
        assert np.allclose(_track(clips, loaded, node, ".position", n), traj.p_r[:, i], atol=1e-6)
    assert any("/robot/visuals/" in node for node in clips)


def test_every_frame_is_an_animation_frame():
    robot = sk.load_hand("modular")
    traj = _run("modular", n=621)  # as long as the shared video, three times the old 200 cap
    vis, window = cases.recording_visualizer()
    info = viz.build_retarget_scene(vis, traj, robot)
    assert info.every_frame and info.n_frames == 621
    assert info.frame_indices.tolist() == list(range(621))
    clips = cases.clips_of(window.commands)
    for node, tracks in clips.items():
        for name, (times, _) in tracks.items():
            # every clip ends at the last frame (each node's clip loops on its own)
            assert times[0] == 0.0 and times[-1] == pytest.approx(30.0 * traj.t[-1]), node
            if name != ".visible":  # a switch has keys only where it changes
                assert times.size == 621, (node, name)
                assert np.allclose(times, 30.0 * traj.t)  # frame k plays at t[k] - t[0]
    # The clock counts the frames: its x is the frame's number at the frame's time.
    times, values = clips[info.clock][".position"]
    assert np.array_equal(values[:, 0], np.arange(621)) and np.allclose(values[:, 1:], 0.0)


def test_a_run_longer_than_the_cap_keeps_the_cap_and_says_so(monkeypatch, tmp_path):
    robot = sk.load_hand("modular")
    traj = _run("modular", n=301)
    monkeypatch.setattr(retarget_scene, "MAX_FRAMES", 100)
    vis, window = cases.recording_visualizer()
    info = viz.build_retarget_scene(vis, traj, robot)
    assert info.n_frames == 100 and info.n_samples == 301 and not info.every_frame
    assert info.frame_indices[0] == 0 and info.frame_indices[-1] == 300
    assert info.duration == pytest.approx(traj.t[-1])  # the whole run, not its first 100 frames
    times, _ = cases.clips_of(window.commands)[info.clock][".position"]
    assert np.allclose(times, 30.0 * traj.t[info.frame_indices])
    # max_frames given: that many, whatever the cap
    assert viz.build_retarget_scene(vis, traj, robot, max_frames=250).n_frames == 250
    # The page says so, and its clock maps frames back to the run's samples.
    page = viz.export_retarget_html(traj, robot, tmp_path / "capped.html").read_text()
    assert "100 of the recording&#x27;s 301 frames, about one in 3.03" in page
    data = _page_data(page)
    assert data["samples"] == info.frame_indices.tolist() and data["n"] == 301
    assert np.allclose(data["t"], traj.t[info.frame_indices])
    full = viz.export_retarget_html(_run("modular"), robot, tmp_path / "full.html").read_text()
    assert "every frame of the recording (16)" in full and _page_data(full)["samples"] is None


@pytest.mark.parametrize(
    ("route", "human"),
    [("object", "human: tracked keypoints"), ("synergies", "human: 5-synergy fit")],
)
def test_labels_name_the_hands_and_their_objects(route, human):
    robot = sk.load_hand("allegro_right")
    traj = _run("allegro_right", route)
    vis, window = cases.recording_visualizer()
    info = viz.build_retarget_scene(vis, traj, robot)
    texts = cases.texts_of(window.commands)
    expected = {
        "human": human, "robot": "robot: allegro_right", "human_object": "human object",
        "robot_object": "robot object", "lost": "hand lost",
    }  # fmt: skip
    assert info.labels == expected
    assert {f"{LABELS}/{name}": text for name, text in expected.items()} == texts
    loaded = cases.last_transforms(window.commands)
    clips = cases.clips_of(window.commands)
    # Each hand's label under it: below all its points, between its sides.
    held = _in_scene(info.placements["human"], _held_by_hand(traj.landmarks).reshape(-1, 3))
    robot_pts = _in_scene(info.placements["robot"], traj.p_r.reshape(-1, 3))
    for name, pts in (("human", held), ("robot", robot_pts)):
        spot = loaded[f"{LABELS}/{name}"][:3, 3]
        assert spot[2] < pts[:, 2].min() and pts[:, 0].min() < spot[0] < pts[:, 0].max()
    # Each object's label above its object at every frame, moving with it.
    for name, side in (("human_object", "h"), ("robot_object", "r")):
        spots = clips[f"{LABELS}/{name}"][".position"][1]
        suffix = "human" if side == "h" else "robot"
        centre = _in_scene(info.placements[suffix], _held_by_hand(traj.arrays[f"center_{side}"]))
        top = centre[:, 2] + _held_by_hand(traj.arrays[f"semi_axes_{side}"]).min(axis=1)
        assert np.all(spots[:, 2] > top) and np.allclose(spots[:, :2], centre[:, :2], atol=1e-6)
    # "hand lost" shows while the hand is lost.
    times, values = clips[f"{LABELS}/lost"][".visible"]
    shown = np.zeros(N_SAMPLES, dtype=bool)
    for frame, value in zip(times, values[:, 0], strict=True):
        shown[int(round(frame / 30.0 / 0.05)) :] = bool(value)
    assert shown.tolist() == info.held.tolist()


def _angle(u: np.ndarray, v: np.ndarray) -> float:
    cos = u @ v / np.linalg.norm(u) / np.linalg.norm(v)
    return float(np.degrees(np.arccos(np.clip(cos, -1.0, 1.0))))


@pytest.mark.parametrize("robot_name", ["modular", "allegro_right"])
def test_skeleton_and_robot_stand_the_same_way(robot_name):
    """Both hands in the common frame: in the scene, the skeleton's wrist -> middle MCP (as drawn,
    at every frame) runs along the robot's common y (fingers), both up; the back of the hand
    (the skeleton's -x, out of the back of a right hand) along the robot's common z, away from
    the camera (+y)."""
    robot = sk.load_hand(robot_name)
    traj = _run(robot_name)
    vis, window = cases.recording_visualizer()
    info = viz.build_retarget_scene(vis, traj, robot)
    clips, loaded = cases.clips_of(window.commands), cases.last_transforms(window.commands)
    n = info.n_frames
    wrist = _track(clips, loaded, f"{ROOT}/human/landmarks/wrist", ".position", n)
    mcp = _track(clips, loaded, f"{ROOT}/human/landmarks/middle_mcp", ".position", n)
    up_h = (mcp - wrist) @ info.placements["human"][:3, :3].T  # in the scene, every frame
    R_r = info.placements["robot"][:3, :3] @ robot.hand_frame.T  # robot common -> scene
    fingers_r, back_r = R_r @ [0.0, 1.0, 0.0], R_r @ [0.0, 0.0, 1.0]
    # the paradigmatic hand's own keypoint frame is 6.3 deg off its common y
    assert max(_angle(u, fingers_r) for u in up_h) < 7.0
    assert _angle(fingers_r, np.array([0.0, 0.0, 1.0])) < 1e-6  # fingers up
    back_h = info.placements["human"][:3, :3] @ [-1.0, 0.0, 0.0]
    assert _angle(back_h, back_r) < 7.0 and _angle(back_r, np.array([0.0, 1.0, 0.0])) < 1e-6
    if robot_name == "allegro_right":  # an anthropomorphic hand (modular's are radial)
        # its own fingers, base to tips when open, point up in the scene too
        tips = robot.positions(open_configuration(robot.lower, robot.upper)).mean(axis=0)
        up = info.placements["robot"][:3, :3] @ tips
        assert up[2] / np.linalg.norm(up) > 0.85
    # As build_scene places the paradigmatic hand beside the same robot.
    human, _ = cases.hands()
    vis2, _ = cases.recording_visualizer()
    mapping = viz.build_scene(vis2, cases.trajectory(), human, sk.load_hand("allegro_right"))
    fit = HandFit()
    to_common_h = info.placements["human"][:3, :3] @ fit.frame @ fit.hand.hand_frame.T
    assert np.allclose(to_common_h, mapping.placements["human"][:3, :3] @ human.hand_frame.T)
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

    monkeypatch.setattr("synergy_kin.viz.html_export.start_server", no_server)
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
    # The page carries the skeleton, its animation (the nodes that move), labels, the overlay.
    commands = _html_commands(text)
    drawn = {c["path"] for c in commands if c["type"] == "set_object"}
    (anim,) = [c for c in commands if c["type"] == "set_animation"]
    animated = {a["path"] for a in anim["animations"]}
    skeleton = {f"{ROOT}/human/landmarks/{n}" for n in LANDMARKS}
    skeleton |= {f"{ROOT}/human/bones/{LANDMARKS[a]}-{LANDMARKS[b]}" for a, b in BONES}
    assert len(skeleton) == len(LANDMARKS) + len(BONES)
    assert skeleton <= drawn and len(skeleton & animated) >= 30
    assert {f"{ROOT}/human/object", f"{ROOT}/robot/object", f"{ROOT}/clock"} <= animated
    assert anim["options"]["play"] is True
    assert set(cases.texts_of(commands).values()) == {
        "human: tracked keypoints", "robot: modular", "human object", "robot object",
        "hand lost",
    }  # fmt: skip
    for legend in ("skeleton: the tracked keypoints (what the robot follows)", "robot: modular",
                   "human virtual object", "robot virtual object"):  # fmt: skip
        assert legend in text
    data = _page_data(text)
    assert data["clock"] == ["meshcat", "synergy_kin", "clock"] and data["n"] == N_SAMPLES
    assert np.allclose(data["t"], _run("modular").t)
    assert data["lost"] == "".join("1" if k in LOST else "0" for k in range(N_SAMPLES))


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


_HIDE_OVERLAY = "document.getElementById('synergy-kin-overlay').style.visibility = 'hidden';"


@needs_chromium
def test_browser_shows_the_skeleton_beside_the_robot(html_file):
    traj = _run("modular")
    n_meshes = len(LANDMARKS) + len(BONES) + sk.load_hand("modular").geometry_model("visual").ngeoms
    ready = meshcat_ready_js(n_meshes)
    url = html_file.resolve().as_uri()
    with Chromium(CHROMIUM, timeout=BROWSER_TIMEOUT) as browser:
        # the overlay's colour swatches hidden: the colour families must come from the scene
        start = browser.screenshot(url, **SIZE, ready_js=ready, script=_HIDE_OVERLAY + _seek(0.0))
        t_end = float(traj.t[-1])
        end = browser.screenshot(url, **SIZE, ready_js=ready, script=_HIDE_OVERLAY + _seek(t_end))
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


# Seeks meshcat's animation to each time, lets the page draw two frames, and reads the overlay.
_READ_TIMES = """
(async () => {
  const frame = () => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)));
  const out = [];
  for (const tau of %s) {
    viewer.animator.pause(); viewer.animator.seek(tau); viewer.set_dirty();
    await frame();
    out.push(Object.assign({}, window.synergyKinView, {
      shown: document.getElementById("synergy-kin-time").textContent,
      lostShown: !document.getElementById("synergy-kin-lost").hidden}));
  }
  viewer.animator.play();  // and while it plays: the clock and the overlay read in one frame
  await new Promise(r => setTimeout(r, 300));
  await frame();
  const action = Math.max(...viewer.animator.actions.map(a => a.time));
  out.push(Object.assign({}, window.synergyKinView,
                         {action: action, playing: viewer.animator.playing}));
  return out;
})()
"""


@needs_chromium
def test_page_shows_the_time_of_the_frame_shown(tmp_path):
    """The overlay follows meshcat's animation clock: seeked (as the scrubber does) and while it
    plays, it shows the recording's time of the frame shown, its number, and "hand lost"."""
    traj = _run("modular")
    robot = sk.load_hand("modular")
    speed = 0.5  # the page plays at half speed: the recording's time is twice the clock's
    page = viz.export_retarget_html(traj, robot, tmp_path / "slow.html", speed=speed)
    samples = [3, 7, 12, 15]
    taus = [float(traj.t[k] - traj.t[0]) / speed for k in samples]
    taus.append(taus[1] + 0.2 * 0.05 / speed)  # a fifth of a frame on: still frame 7
    n_meshes = len(LANDMARKS) + len(BONES)
    with Chromium(CHROMIUM, timeout=BROWSER_TIMEOUT) as browser:
        shot = browser.screenshot(
            page.resolve().as_uri(), **SIZE, ready_js=meshcat_ready_js(n_meshes),
            script=_seek(taus[1]), read_js=_READ_TIMES % json.dumps(taus),
        )  # fmt: skip
    _keep(shot.png, "retarget_time.png")
    assert not shot.exceptions, shot.exceptions
    *seeked, playing = shot.value
    for k, state in zip([*samples, 7], seeked, strict=True):
        assert state["frame"] == k and state["time"] == pytest.approx(traj.t[k], abs=1e-9)
        assert state["shown"] == f"t = {traj.t[k]:.2f} s   frame {k + 1:2d} of {N_SAMPLES}"
        assert state["lost"] is state["lostShown"] is (k in LOST)
    # Playing (looped): the frame shown is the one at the animation's clock, in the recording's
    # time (the software-rendered page may draw few frames a second: any time will do).
    assert playing["playing"] is True
    clock = playing["action"] * speed  # recording seconds since the first frame
    assert abs(playing["time"] - (traj.t[0] + clock)) <= 0.5 * 0.05 + 1e-6
    assert playing["text"].startswith(f"t = {playing['time']:.2f} s   frame ")
