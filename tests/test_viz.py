"""The meshcat view of a mapping run: scene, animation, static HTML, live server, real browser.

The browser tests open the exported HTML (file://) and a live meshcat server (http://127.0.0.1)
in headless Chromium and look at the screenshots: both hands' colour families must be present,
the human left of the robot, and the animation must move the scene. They skip only where no
Chromium is installed (``.ci/run`` installs it). Set ``SYNERGY_KIN_SCREENSHOTS=DIR`` to keep the
screenshots.
"""

from __future__ import annotations

import io
import os
import re
import time
from pathlib import Path

import meshcat
import numpy as np
import pytest
from browser import Chromium, chromium_path, meshcat_ready_js  # tests/browser.py
from PIL import Image

import synergy_kin as sk
from synergy_kin import viz
from synergy_kin.errors import ConfigurationError, HandError, OutputError

CHROMIUM = chromium_path()
needs_chromium = pytest.mark.skipif(CHROMIUM is None, reason="chromium is not installed")
BROWSER_TIMEOUT = 60.0  # seconds per Chromium session

N_STEPS = 300  # 301 samples: more than the 200-frame cap of the animation


class _RecordingWindow:
    """Stands in for meshcat's ViewerWindow: keeps the lowered commands, needs no server."""

    def __init__(self) -> None:
        self.commands: list[dict] = []

    def send(self, command) -> None:
        self.commands.append(command.lower())


def _recording_visualizer() -> tuple[meshcat.Visualizer, _RecordingWindow]:
    window = _RecordingWindow()
    return meshcat.Visualizer(window=window), window


@pytest.fixture(scope="module")
def hands() -> tuple[sk.Hand, sk.Hand]:
    return sk.load_hand("paradigmatic"), sk.load_hand("allegro_right")


@pytest.fixture(scope="module")
def traj(hands) -> sk.Trajectory:
    human, robot = hands
    S = np.linalg.qr(np.random.default_rng(0).normal(size=(human.nq, 2)))[0]
    mapper = sk.Mapper(human, robot, method="ellipsoid", solver="dls", synergies=S)
    return mapper.run(np.array([0.6, 0.4]), duration=N_STEPS * 0.01, dt=0.01)


@pytest.fixture(scope="module")
def html_file(tmp_path_factory, traj, hands) -> Path:
    human, robot = hands
    return viz.export_html(traj, human, robot, tmp_path_factory.mktemp("html") / "scene.html")


# --------------------------------------------------------------------------------- scene tree
def test_scene_has_both_hands_points_objects_and_paths(traj, hands):
    human, robot = hands
    vis, window = _recording_visualizer()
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
    vis, _ = _recording_visualizer()
    info = viz.build_scene(vis, traj, human, robot)
    to_common_h = info.placements["human"][:3, :3] @ human.hand_frame.T
    to_common_r = info.placements["robot"][:3, :3] @ robot.hand_frame.T
    assert np.allclose(to_common_h, to_common_r)
    assert np.allclose(to_common_h @ [0, 1, 0], [0, 0, 1])  # fingers up in the scene


def test_animation_frames_and_strain(traj, hands):
    human, robot = hands
    vis, window = _recording_visualizer()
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
    vis, window = _recording_visualizer()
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
    vis, _ = _recording_visualizer()
    with pytest.raises(ConfigurationError, match="pass the hands the trajectory was made with"):
        viz.build_scene(vis, traj, robot, human)


# ------------------------------------------------------------------------------ missing mesh
MISSING_MESH_URDF = """<robot name="meshless">
  <link name="base"><visual><geometry>
    <mesh filename="package://no_such_package/meshes/palm.stl"/></geometry></visual></link>
  <link name="f1"><visual><geometry><sphere radius="0.01"/></geometry></visual></link>
  <link name="f2"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="f1"/>
    <origin xyz="0 0.05 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="base"/><child link="f2"/>
    <origin xyz="0.02 0.05 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="1" effort="1" velocity="1"/></joint>
</robot>"""


def test_missing_mesh_is_a_one_line_hand_error(hands, tmp_path):
    human, _ = hands
    robot = sk.Hand(MISSING_MESH_URDF, name="meshless")
    S = np.linalg.qr(np.random.default_rng(2).normal(size=(human.nq, 2)))[0]
    traj = sk.Mapper(human, robot, synergies=S).run([0.3, 0.2], duration=0.05, dt=0.01)
    vis, _ = _recording_visualizer()
    with pytest.raises(HandError) as err:
        viz.build_scene(vis, traj, human, robot)
    msg = str(err.value)
    assert "\n" not in msg
    assert "no_such_package" in msg and "package_dirs" in msg
    out = tmp_path / "scene.html"
    with pytest.raises(HandError):
        viz.export_html(traj, human, robot, out)
    assert list(tmp_path.iterdir()) == []  # nothing written, no temporary left


def test_hand_without_visuals_gets_a_skeleton(hands):
    human, _ = hands
    urdf = re.sub(r"<visual>.*?</visual>", "", MISSING_MESH_URDF, flags=re.S)
    robot = sk.Hand(urdf, name="bare")
    S = np.linalg.qr(np.random.default_rng(3).normal(size=(human.nq, 2)))[0]
    traj = sk.Mapper(human, robot, synergies=S).run([0.3, 0.2], duration=0.05, dt=0.01)
    vis, window = _recording_visualizer()
    info = viz.build_scene(vis, traj, human, robot)
    assert any("/robot/visuals/link_" in p for p in info.paths)


# ------------------------------------------------------------------------------- static HTML
def test_export_html_is_self_contained(html_file, tmp_path_factory):
    text = html_file.read_text(encoding="utf-8")
    assert text.lstrip().lower().startswith("<!doctype html>")
    assert "<title>synergy_kin: paradigmatic -&gt; allegro_right (ellipsoid)</title>" in text
    # No external script, stylesheet, image or fetch: everything is inline or a data: URL.
    assert not re.search(r"<script[^>]*\bsrc\s*=", text, re.I)
    assert not re.search(r"<link\b", text, re.I)
    assert not re.search(r"""\b(?:src|href)\s*=\s*["']?\s*(?:https?:)?//""", text, re.I)
    assert not re.search(r"""url\(\s*["']?\s*(?:https?:)?//""", text, re.I)
    assert not re.search(r"""fetch\(\s*["'](?!data:)""", text)
    # The only absolute http(s) URLs are XML namespace names in the bundled viewer code.
    urls = set(re.findall(r"https?://[^\s\"'()<>]+", text))
    assert urls <= {"http://www.w3.org/1999/xhtml"}, urls
    assert text.count('fetch("data:application/octet-binary;base64,') > 100
    # Written atomically: only the file itself in its directory.
    assert [p.name for p in html_file.parent.iterdir()] == ["scene.html"]


def test_export_html_replaces_and_checks_its_path(traj, hands, tmp_path):
    human, robot = hands
    out = tmp_path / "view.html"
    out.write_text("old")
    viz.export_html(traj, human, robot, out, max_frames=10)
    assert out.read_text(encoding="utf-8") != "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["view.html"]
    viz.export_html(traj, human, robot, tmp_path / "new" / "view.html", max_frames=10)
    assert (tmp_path / "new" / "view.html").is_file()  # missing parents are created
    (tmp_path / "plain").write_text("a file, not a directory")
    with pytest.raises(OutputError, match="cannot create the directory"):
        viz.export_html(traj, human, robot, tmp_path / "plain" / "view.html")
    with pytest.raises(OutputError, match="is a directory"):
        viz.export_html(traj, human, robot, tmp_path)


# ----------------------------------------------------------------------------------- browser
HUMAN_HUE = (10.0, 40.0)  # degrees: skin tone
ROBOT_HUE = (205.0, 235.0)  # degrees: steel blue
WIDTH, HEIGHT = 960, 640  # software WebGL: its cost grows with the pixels
MIN_PIXELS = 3000  # of WIDTH x HEIGHT, for each hand


SIZE = {"width": WIDTH, "height": HEIGHT}


def _families(png: bytes) -> dict[str, np.ndarray]:
    """Masks of the pixels in each hand's colour family (by hue, saturated enough)."""
    hsv = np.asarray(Image.open(io.BytesIO(png)).convert("RGB").convert("HSV"), dtype=float)
    hue, sat, val = hsv[..., 0] * 360.0 / 255.0, hsv[..., 1] / 255.0, hsv[..., 2] / 255.0
    lit = (val > 0.25) & (sat > 0.25)
    return {
        "human": lit & (hue >= HUMAN_HUE[0]) & (hue <= HUMAN_HUE[1]),
        "robot": lit & (hue >= ROBOT_HUE[0]) & (hue <= ROBOT_HUE[1]) & (sat > 0.35),
    }


def _check_two_hands(png: bytes, name: str) -> dict[str, int]:
    _keep(png, name)
    masks = _families(png)
    counts = {side: int(m.sum()) for side, m in masks.items()}
    assert counts["human"] > MIN_PIXELS, f"{name}: too few human-coloured pixels {counts}"
    assert counts["robot"] > MIN_PIXELS, f"{name}: too few robot-coloured pixels {counts}"
    cols = {side: np.nonzero(m)[1].mean() for side, m in masks.items()}
    assert cols["human"] < cols["robot"], f"{name}: the human hand should be left of the robot"
    grey = np.asarray(Image.open(io.BytesIO(png)).convert("L"), dtype=float)
    assert grey.std() > 10, f"{name}: the canvas looks blank"
    return counts


def _keep(png: bytes, name: str) -> None:
    out = os.environ.get("SYNERGY_KIN_SCREENSHOTS")
    if out:
        Path(out).mkdir(parents=True, exist_ok=True)
        (Path(out) / name).write_bytes(png)


def _changed_fraction(a: bytes, b: bytes) -> float:
    ia = np.asarray(Image.open(io.BytesIO(a)).convert("RGB"), dtype=int)
    ib = np.asarray(Image.open(io.BytesIO(b)).convert("RGB"), dtype=int)
    return float((np.abs(ia - ib).sum(axis=2) > 30).mean())


def _seek(t: float) -> str:
    return f"viewer.animator.pause(); viewer.animator.seek({t}); viewer.set_dirty(); true"


def _min_meshes(traj, hands) -> int:
    human, robot = hands
    return sum(h.geometry_model("visual").ngeoms + h.n_points + 1 for h in (human, robot))


@needs_chromium
def test_browser_opens_the_static_html_offline(html_file, traj, hands):
    ready = meshcat_ready_js(_min_meshes(traj, hands))
    url = html_file.resolve().as_uri()
    duration = float(traj.t[-1] - traj.t[0])
    t0 = time.monotonic()
    with Chromium(CHROMIUM, timeout=BROWSER_TIMEOUT) as browser:
        start = browser.screenshot(url, **SIZE, ready_js=ready, script=_seek(0.0))
        end = browser.screenshot(url, **SIZE, ready_js=ready, script=_seek(duration))
    elapsed = time.monotonic() - t0
    for shot in (start, end):
        assert not shot.exceptions, shot.exceptions
        external = [u for u in shot.requests if not u.startswith(("file:", "data:"))]
        assert not external, f"the static HTML requested {external}"
    _check_two_hands(start.png, "static_start.png")
    _check_two_hands(end.png, "static_end.png")
    assert _changed_fraction(start.png, end.png) > 0.005, "the animation does not move the scene"
    assert elapsed < BROWSER_TIMEOUT


@needs_chromium
def test_browser_shows_the_live_meshcat_server(traj, hands):
    human, robot = hands
    with viz.show(traj, human, robot) as view:
        assert view.url.startswith("http://127.0.0.1:")
        proc = view.visualizer.window.server_proc
        with Chromium(CHROMIUM, timeout=BROWSER_TIMEOUT) as browser:
            shot = browser.screenshot(
                view.url,
                **SIZE,
                ready_js=meshcat_ready_js(_min_meshes(traj, hands)),
                script=_seek(0.5 * float(traj.t[-1] - traj.t[0])),
            )
        assert not shot.exceptions, shot.exceptions
        origin = view.url.split("/static/", 1)[0]  # http://127.0.0.1:PORT
        elsewhere = [u for u in shot.requests if not u.startswith((origin, "data:"))]
        assert not elsewhere, f"the live page requested {elsewhere}"
        _check_two_hands(shot.png, "live.png")
    assert view.closed and proc.poll() is not None  # the server is gone
