"""The meshcat view of a closed grasp: the scene's nodes (object, contacts, friction cones) where
the closure puts them, and its static page (self-contained, written atomically, path checked)."""

from __future__ import annotations

import base64
import importlib.util
import math
import re
import sys
from pathlib import Path

import numpy as np
import pytest
import umsgpack
import viz_cases as cases  # tests/viz/viz_cases.py

import synergy_kin as sk
from synergy_kin import viz
from synergy_kin.errors import ConfigurationError, OutputError
from synergy_kin.grasp.closing import close_hand
from synergy_kin.grasp.object_pose import default_object_pose
from synergy_kin.grasp.objects import GraspObject
from synergy_kin.synergies import default_synergies
from synergy_kin.viz.grasp_scene import friction_cone_mesh

ROOT = Path(__file__).resolve().parents[2]
MU = 0.5


def _close(hand: sk.Hand, S: np.ndarray, obj: GraspObject):
    placed, _ = default_object_pose(hand, obj, S, 1.0)
    return close_hand(hand, placed, S, 1.0)


@pytest.fixture(scope="module")
def grasp():
    hand = sk.load_hand("paradigmatic")
    S = default_synergies().for_hand(hand).S[:, :1]
    closure = _close(hand, S, GraspObject("sphere", (0.02,)))
    assert closure.contacts.n >= 3  # the premise: a grasp with contacts to draw
    return hand, S, closure


def _set_objects(commands: list[dict]) -> dict[str, dict]:
    return {c["path"]: c["object"] for c in commands if c["type"] == "set_object"}


def _transforms(commands: list[dict]) -> dict[str, np.ndarray]:
    # meshcat sends column-major 4 x 4 matrices; the last command of a node wins
    return {
        c["path"]: np.asarray(c["matrix"], dtype=float).reshape(4, 4).T
        for c in commands
        if c["type"] == "set_transform"
    }


def _vertices(obj: dict) -> np.ndarray:
    data = obj["geometries"][0]["data"]["attributes"]["position"]["array"]
    if isinstance(data, umsgpack.Ext):
        return np.frombuffer(data.data, dtype="<f4").reshape(-1, 3).astype(float)
    return np.asarray(data, dtype=float).reshape(-1, 3)


def test_friction_cone_mesh_has_the_half_angle_of_mu():
    vertices, faces = friction_cone_mesh(0.4, 0.03, segments=16)
    apex, rim, centre = vertices[0], vertices[1:-1], vertices[-1]
    np.testing.assert_allclose(apex, 0.0)
    np.testing.assert_allclose(centre, [0.0, 0.0, 0.03])
    angles = np.arctan2(np.linalg.norm(rim[:, :2], axis=1), rim[:, 2])
    np.testing.assert_allclose(angles, math.atan(0.4), rtol=1e-12)
    assert faces.shape == (32, 3) and faces.min() == 0 and faces.max() == 17
    # closed: every edge is shared by exactly two triangles
    edges = np.sort(np.vstack([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]), axis=1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    assert np.all(counts == 2)


def test_the_scene_puts_contacts_and_cones_on_the_closure(grasp):
    hand, _, closure = grasp
    vis, window = cases.recording_visualizer()
    info = viz.build_grasp_scene(vis, hand, closure, closure.object, MU, cone_length=0.015)
    c = closure.contacts
    assert len(info.contact_nodes) == len(info.cone_nodes) == c.n
    objects, transforms = _set_objects(window.commands), _transforms(window.commands)
    assert set(info.paths) <= set(objects) | set(transforms)
    assert objects[info.object_node]["geometries"][0]["type"] == "SphereGeometry"
    assert objects[info.object_node]["materials"][0]["transparent"] is True
    assert any("/visuals/" in p for p in objects)  # the hand's own geometry is drawn
    assert info.half_angle == pytest.approx(math.atan(MU)) and info.cone_length == 0.015
    for i, (p, n) in enumerate(zip(c.points, c.normals, strict=True)):
        np.testing.assert_allclose(transforms[info.contact_nodes[i]][:3, 3], p)
        T = transforms[info.cone_nodes[i]]
        np.testing.assert_allclose(T[:3, 3], p)  # the apex at the contact
        np.testing.assert_allclose(T[:3, 2], n, atol=1e-12)  # the axis along the inward normal
        np.testing.assert_allclose(T[:3, :3].T @ T[:3, :3], np.eye(3), atol=1e-12)
        rim = _vertices(objects[info.cone_nodes[i]])[1:-1]
        np.testing.assert_allclose(rim[:, 2], 0.015, rtol=1e-6)
        np.testing.assert_allclose(np.linalg.norm(rim[:, :2], axis=1), MU * 0.015, rtol=1e-6)


@pytest.mark.parametrize(
    "obj, geometry",
    [
        (GraspObject("box", (0.03, 0.03, 0.03)), "BoxGeometry"),
        (GraspObject("cylinder", (0.015, 0.06)), "CylinderGeometry"),
    ],
)
def test_each_object_kind_is_drawn_in_its_pose(grasp, obj, geometry):
    hand, S, _ = grasp
    closure = _close(hand, S, obj)
    vis, window = cases.recording_visualizer()
    info = viz.build_grasp_scene(vis, hand, closure, closure.object)
    drawn = _set_objects(window.commands)[info.object_node]["geometries"][0]
    assert drawn["type"] == geometry
    T = _transforms(window.commands)[info.object_node]
    np.testing.assert_allclose(T[:3, 3], closure.object.center)
    if geometry == "CylinderGeometry":  # three.js's axis (y) turned onto coal's (z)
        assert drawn["height"] == 0.06 and drawn["radiusTop"] == 0.015
        np.testing.assert_allclose(T[:3, 1], closure.object.rotation[:, 2], atol=1e-12)


def test_a_mesh_object_is_its_convex_hull(grasp, tmp_path):
    trimesh = pytest.importorskip("trimesh")
    hand, S, _ = grasp
    path = tmp_path / "box.stl"
    trimesh.creation.box((0.03, 0.03, 0.03)).export(path)
    closure = _close(hand, S, GraspObject("mesh", (), None, str(path)))
    vis, window = cases.recording_visualizer()
    info = viz.build_grasp_scene(vis, hand, closure, closure.object)
    vertices = _vertices(_set_objects(window.commands)[info.object_node])
    np.testing.assert_allclose(np.abs(vertices), 0.015, rtol=1e-6)  # the box's 8 corners


def test_a_hand_cut_out_of_an_arm_shows_its_contacts_on_its_links(tmp_path, monkeypatch):
    # the base frame is far from the model's world: the hand's node must undo the base pose,
    # or the links would be drawn 0.7 m away from their contacts
    spec = importlib.util.spec_from_file_location(
        "hand_patterns", ROOT / "tests" / "hands" / "hand_patterns.py"
    )
    assert spec is not None and spec.loader is not None
    patterns = importlib.util.module_from_spec(spec)
    monkeypatch.setitem(sys.modules, spec.name, patterns)  # its dataclasses look it up there
    spec.loader.exec_module(patterns)
    hand = sk.load_hand(str(patterns.write_pattern("hand_in_arm", tmp_path)),
                        root_link="hand_palm_link")  # fmt: skip
    R, o = hand.base_pose
    assert np.linalg.norm(o) > 0.5  # the premise
    closure = _close(hand, (hand.upper - hand.start)[:, None], GraspObject("sphere", (0.01,)))
    vis, window = cases.recording_visualizer()
    info = viz.build_grasp_scene(vis, hand, closure, closure.object)
    transforms = _transforms(window.commands)
    hand_node = next(p for p in transforms if p.endswith("/synergy_kin/hand"))
    grasp_node = next(p for p in transforms if p.endswith("/synergy_kin/grasp"))
    np.testing.assert_allclose(transforms[grasp_node], info.placement)
    for p in closure.contacts.points:  # one point through both nodes: the same place
        world = np.append(R @ p + o, 1.0)
        np.testing.assert_allclose(
            transforms[hand_node] @ world, info.placement @ np.append(p, 1.0), atol=1e-12
        )


def test_bad_inputs_are_refused(grasp):
    hand, _, closure = grasp
    vis, _ = cases.recording_visualizer()
    with pytest.raises(ConfigurationError, match="mu"):
        viz.build_grasp_scene(vis, hand, closure, closure.object, 0.0)
    with pytest.raises(ConfigurationError, match="cone_length"):
        viz.build_grasp_scene(vis, hand, closure, closure.object, cone_length=-1.0)
    other = sk.load_hand("allegro_right")
    with pytest.raises(ConfigurationError, match="the hand the closure was made with"):
        viz.build_grasp_scene(vis, other, closure, closure.object)


_DATA = re.compile(r'fetch\("data:application/octet-binary;base64,([A-Za-z0-9+/=]+)"\)')


@pytest.fixture(scope="module")
def page(grasp, tmp_path_factory) -> Path:
    hand, _, closure = grasp
    return viz.export_grasp_html(
        hand, closure, tmp_path_factory.mktemp("html") / "grasp.html", mu=MU, epsilon=0.0123
    )


def test_the_page_is_self_contained_and_holds_the_grasp(grasp, page):
    _, _, closure = grasp
    text = page.read_text(encoding="utf-8")
    assert text.lstrip().lower().startswith("<!doctype html>")
    assert "<title>synergy_kin: paradigmatic grasps a sphere</title>" in text
    assert f'<meta name="generator" content="synergy_kin {sk.__version__}">' in text
    assert not re.search(r"<script[^>]*\bsrc\s*=", text, re.I)
    assert not re.search(r"<link\b", text, re.I)
    urls = set(re.findall(r"https?://[^\s\"'()<>]+", text))
    assert urls <= {"http://www.w3.org/1999/xhtml"}, urls
    n = closure.contacts.n
    assert f"paradigmatic on a sphere: {n} contacts, epsilon = 0.0123" in text
    assert "mu = 0.5" in text
    # the scene's commands, embedded as msgpack data URLs
    commands = [umsgpack.unpackb(base64.b64decode(b)) for b in _DATA.findall(text)]
    paths = {c["path"] for c in commands if c["type"] == "set_object"}
    base = "/meshcat/synergy_kin/grasp"
    assert f"{base}/object" in paths
    assert {f"{base}/contacts/{i}" for i in range(n)} <= paths
    assert {f"{base}/cones/{i}" for i in range(n)} <= paths
    assert any(p.startswith("/meshcat/synergy_kin/hand/visuals/") for p in paths)
    assert [p.name for p in page.parent.iterdir()] == ["grasp.html"]  # written atomically


def test_the_page_path_is_checked_before_the_scene(grasp, tmp_path):
    hand, _, closure = grasp
    mine = tmp_path / "mine.html"
    mine.write_text("<html>the user's page</html>")
    with pytest.raises(OutputError, match="not one synergy_kin wrote"):
        viz.export_grasp_html(hand, closure, mine)
    assert mine.read_text() == "<html>the user's page</html>"
    with pytest.raises(OutputError, match="is a directory"):
        viz.export_grasp_html(hand, closure, tmp_path)
    with pytest.raises(ConfigurationError, match="mu"):
        viz.export_grasp_html(hand, closure, tmp_path / "view.html", mu=-1.0)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mine.html"]


CHROMIUM = None
try:  # tests/viz/browser.py: headless Chromium, when installed
    from browser import Chromium, chromium_path

    CHROMIUM = chromium_path()
except ImportError:  # pragma: no cover
    pass


@pytest.mark.skipif(CHROMIUM is None, reason="chromium is not installed")
def test_the_page_shows_the_hand_the_object_and_the_cones(page):
    import io

    from PIL import Image

    ready = (
        "(() => { if (typeof viewer === 'undefined' || !viewer.scene) return false;"
        " let n = 0; viewer.scene.traverse(o => { if (o.isMesh) n++; }); return n >= 20; })()"
    )
    with Chromium(CHROMIUM, timeout=60.0) as browser:
        shot = browser.screenshot(page.as_uri(), width=800, height=560, ready_js=ready)
    assert not shot.exceptions, shot.exceptions
    assert not [u for u in shot.requests if not u.startswith(("file:", "data:"))]
    hsv = np.asarray(Image.open(io.BytesIO(shot.png)).convert("RGB").convert("HSV"), dtype=float)
    hue, sat, val = hsv[..., 0] * 360 / 255, hsv[..., 1] / 255, hsv[..., 2] / 255
    lit = (sat > 0.3) & (val > 0.3)
    blue = lit & (hue > 200) & (hue < 235)  # the hand (robot colour family)
    amber = lit & (hue > 40) & (hue < 60)  # the translucent object
    red = lit & ((hue < 15) | (hue > 345))  # contacts and cones
    assert blue.sum() > 5000 and amber.sum() > 2000 and red.sum() > 500, (
        blue.sum(), amber.sum(), red.sum()
    )  # fmt: skip


def test_a_closure_without_contacts_is_drawn_without_cones(grasp, tmp_path):
    from synergy_kin.outputs.grasp_plot import plot_grasp

    hand, S, _ = grasp
    far = GraspObject("sphere", (0.02,), (np.eye(3), [0.0, 0.3, 0.3]))  # out of the hand's reach
    closure = close_hand(hand, far, S, 1.0)
    assert closure.contacts.n == 0 and not closure.formed
    vis, window = cases.recording_visualizer()
    info = viz.build_grasp_scene(vis, hand, closure, closure.object)
    assert info.contact_nodes == info.cone_nodes == ()
    assert info.object_node in _set_objects(window.commands)
    png = plot_grasp(hand, closure, tmp_path / "grasp.png")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
