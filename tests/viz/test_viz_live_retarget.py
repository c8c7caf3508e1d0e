"""The live camera view: each update poses the robot and the skeleton, a lost hand greys it.

Most tests draw into a visualizer that records its commands (no server); one reads back the
scene a real meshcat server was sent, and one looks at it in headless Chromium.
"""

from __future__ import annotations

import functools

import numpy as np
import pinocchio as pin
import pytest
import umsgpack
import viz_cases as cases  # tests/viz/viz_cases.py
from browser import Chromium  # tests/viz/browser.py
from meshcat.commands import SetTransform
from meshcat.path import Path
from test_viz_browser import BROWSER_TIMEOUT, CHROMIUM, SIZE, _families, _keep, needs_chromium
from test_viz_retarget import _html_commands

import synergy_kin as sk
from synergy_kin import viz
from synergy_kin.errors import ConfigurationError, SynergyKinError
from synergy_kin.human.landmarks import BONES, LANDMARKS, TIPS
from synergy_kin.objects import fit_virtual_object
from synergy_kin.viz._pipeline import transform_message
from synergy_kin.viz.skeleton import LOST_GREY
from synergy_kin.viz.style import HUMAN_COLOR, POINT_COLOR, rgb_int

ROOT = f"/meshcat/{viz.SCENE_ROOT}"
LABELS = f"{ROOT}/labels"
LANDMARK_NODES = [f"{ROOT}/human/landmarks/{name}" for name in LANDMARKS]
BONE_NODES = [f"{ROOT}/human/bones/{LANDMARKS[a]}-{LANDMARKS[b]}" for a, b in BONES]


@functools.cache
def _robot() -> sk.Hand:
    return sk.load_hand("allegro_right")


def _frames(n: int = 5) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """n frames of a hand closing (the paradigmatic hand's landmarks, 1.1 times its size, in the
    keypoint frame) and a robot moving from its start: (t, q_r, keypoints)."""
    from synergy_kin.viz.live_layout import model_landmarks

    robot = _robot()
    s = np.linspace(0.0, 1.0, n)
    keypoints = np.array([1.1 * model_landmarks(0.5 * v) for v in s])
    q_r = np.array([robot.clip(robot.start + v * 0.5 * (robot.upper - robot.start)) for v in s])
    return 0.1 + s / 3.0, q_r, keypoints


def _view(**options) -> tuple[viz.LiveRetargetView, cases.RecordingWindow]:
    vis, window = cases.recording_visualizer()
    return viz.LiveRetargetView(_robot(), visualizer=vis, max_rate=None, **options), window


def _geometry_placements(robot: sk.Hand, q: np.ndarray) -> dict[str, np.ndarray]:
    """{geometry name: 4 x 4 placement in the base frame, mesh scale included} at ``q``,
    worked out with Pinocchio alone."""
    gm = robot.geometry_model("visual")
    data, gdata = robot.model.createData(), pin.GeometryData(gm)
    pin.forwardKinematics(robot.model, data, robot.to_pinocchio(q))
    pin.updateGeometryPlacements(robot.model, data, gm, gdata)
    out = {}
    for i, obj in enumerate(gm.geometryObjects):
        T = gdata.oMg[i].homogeneous.copy()
        T[:3, :3] = T[:3, :3] * np.asarray(obj.meshScale)[None, :]
        out[obj.name] = T
    return out


def _colour_of(commands: list[dict], node: str) -> int:
    """The material colour of the last object set at ``node``."""
    objects = [c["object"] for c in commands if c["type"] == "set_object" and c["path"] == node]
    assert objects, f"no object set at {node}"
    return int(objects[-1]["materials"][0]["color"])


def test_update_poses_the_robot_the_skeleton_and_the_objects():
    view, window = _view()
    robot = _robot()
    t, q_r, keypoints = _frames()
    assert view.url == "" and not view.closed  # no server: a recording window
    loaded = len(window.commands)
    texts = cases.texts_of(window.commands)
    assert texts[f"{LABELS}/human"] == "human: tracked keypoints"
    assert texts[f"{LABELS}/robot"] == "robot: allegro_right"
    assert texts[f"{LABELS}/time"] == "waiting for frames"
    for k in range(len(t)):
        assert view.update(q_r[k], keypoints[k], t[k]) is True
    assert view.drawn == len(t) and view.skipped == 0
    sent = window.commands[loaded:]
    last = cases.last_transforms(sent)
    # The robot's links where Pinocchio puts them at the last q_r, in its placed base frame.
    for name, T in _geometry_placements(robot, q_r[-1]).items():
        assert np.allclose(last[f"{ROOT}/robot/visuals/{name}"], T, atol=1e-6), name
    for label, p in zip(robot.point_names, robot.positions(q_r[-1]), strict=True):
        assert np.allclose(last[f"{ROOT}/robot/points/{label}"][:3, 3], p, atol=1e-6)
    # The skeleton at the last keypoints: landmarks at them, each bone from one to the other.
    kp = keypoints[-1]
    for node, p in zip(LANDMARK_NODES, kp, strict=True):
        assert np.allclose(last[node][:3, 3], p, atol=1e-6)
    for node, (a, b) in zip(BONE_NODES, BONES, strict=True):
        T = last[node]
        assert np.allclose(T[:3, 3], 0.5 * (kp[a] + kp[b]), atol=1e-6)
        assert np.allclose(T[:3, 1], kp[b] - kp[a], atol=1e-6)  # the cylinder's y, scaled
    # Both objects fitted to what is drawn: the robot's points, the five tips.
    for side, pts in (("robot", robot.positions(q_r[-1])), ("human", kp[list(TIPS)])):
        obj = fit_virtual_object("ellipsoid", pts)
        T = last[f"{ROOT}/{side}/object"]
        assert np.allclose(T[:3, 3], obj.center, atol=1e-6)
        assert np.allclose(np.sort(np.linalg.norm(T[:3, :3], axis=0)), np.sort(obj.semi_axes),
                           atol=1e-5)  # fmt: skip
        label = last[f"{LABELS}/{side}_object"][:3, 3]
        centre = view.placements[side][:3, :3] @ obj.center + view.placements[side][:3, 3]
        assert label[2] > centre[2] + obj.semi_axes.min()  # above its object
    texts = cases.texts_of(sent)
    assert texts[f"{LABELS}/time"] == f"t = {t[-1]:.2f} s"
    assert texts[f"{LABELS}/human_object"] == "human object"
    assert texts[f"{LABELS}/robot_object"] == "robot object"
    assert _colour_of(sent, f"{ROOT}/human/landmarks/index_tip") == rgb_int(POINT_COLOR["human"])
    assert {"type": "delete", "path": f"{LABELS}/lost"} in sent  # tracked: "hand lost" removed


def test_a_lost_hand_greys_the_skeleton_at_its_last_frame():
    view, window = _view()
    t, q_r, keypoints = _frames(3)
    view.update(q_r[0], keypoints[0], t[0])
    view.update(q_r[1], keypoints[1], t[1])
    before = len(window.commands)
    lost = keypoints[2].copy()
    lost[8] = np.nan  # one landmark lost: the hand is lost
    assert view.update(q_r[2], lost, t[2]) is True
    sent = window.commands[before:]
    moved = cases.last_transforms(sent)
    assert not [n for n in [*LANDMARK_NODES, *BONE_NODES] if n in moved]  # left where it was
    assert f"{ROOT}/human/object" not in moved
    assert f"{ROOT}/robot/visuals/link_1.0_0" in moved  # the robot still follows q_r
    grey = rgb_int(LOST_GREY)
    for node in [*LANDMARK_NODES, *BONE_NODES, f"{ROOT}/human/object"]:
        assert _colour_of(sent, node) == grey, node
    texts = cases.texts_of(sent)
    assert texts[f"{LABELS}/lost"] == "hand lost"
    assert texts[f"{LABELS}/time"] == f"t = {t[2]:.2f} s  (hand lost)"
    # Still lost: nothing restyled again. Found: the colours back, the label gone.
    before = len(window.commands)
    view.update(q_r[2], np.full((21, 3), np.nan), t[2] + 0.1)
    assert f"{ROOT}/human/landmarks/wrist" not in {c["path"] for c in window.commands[before:]}
    before = len(window.commands)
    view.update(q_r[2], keypoints[2], t[2] + 0.2)
    sent = window.commands[before:]
    assert _colour_of(sent, f"{ROOT}/human/bones/wrist-index_mcp") == rgb_int(HUMAN_COLOR)
    assert {"type": "delete", "path": f"{LABELS}/lost"} in sent
    assert np.allclose(cases.last_transforms(sent)[LANDMARK_NODES[8]][:3, 3], keypoints[2][8])


def test_the_view_starts_with_a_grey_hand_and_no_objects():
    view, window = _view(route="synergies", synergies_k=4)
    drawn = {c["path"] for c in window.commands if c["type"] == "set_object"}
    assert set(LANDMARK_NODES) | set(BONE_NODES) <= drawn
    assert _colour_of(window.commands, LANDMARK_NODES[0]) == rgb_int(LOST_GREY)
    assert not {f"{ROOT}/human/object", f"{ROOT}/robot/object"} & drawn  # none fitted yet
    texts = cases.texts_of(window.commands)
    assert texts[f"{LABELS}/human"] == "human: 4-synergy fit"
    assert texts[f"{LABELS}/lost"] == "hand lost"
    assert view.labels["human"] == "human: 4-synergy fit"


def test_both_hands_stand_the_same_way():
    """As in the recording's view: the skeleton's wrist -> middle MCP along the robot's common y
    (up), its back of the hand along the robot's common z (away from the camera, +y)."""
    view, _ = _view()
    robot = _robot()
    _, _, keypoints = _frames(1)
    R_h, R_r = view.placements["human"][:3, :3], view.placements["robot"][:3, :3]
    up = R_h @ (keypoints[0][9] - keypoints[0][0])
    fingers, back = R_r @ robot.hand_frame.T @ [0, 1, 0], R_r @ robot.hand_frame.T @ [0, 0, 1]
    cos = up @ fingers / np.linalg.norm(up)
    assert cos > np.cos(np.radians(7.0)) and np.allclose(fingers, [0, 0, 1])
    assert (R_h @ [-1.0, 0.0, 0.0]) @ back > np.cos(np.radians(7.0))
    assert np.allclose(back, [0, 1, 0])
    # side by side: the robot's base to the right of the hand's landmarks
    human_x = (keypoints[0] @ R_h.T + view.placements["human"][:3, 3])[:, 0].max()
    assert view.placements["robot"][0, 3] > human_x


def test_updates_are_skipped_rather_than_queued():
    vis, window = cases.recording_visualizer()
    view = viz.LiveRetargetView(_robot(), visualizer=vis, max_rate=1.0)
    t, q_r, keypoints = _frames(2)
    assert view.update(q_r[0], keypoints[0], t[0]) is True
    before = len(window.commands)
    assert view.update(q_r[1], keypoints[1], t[1]) is False  # sooner than 1 s after the last
    assert len(window.commands) == before and (view.drawn, view.skipped) == (1, 1)

    class Busy:  # a server that has not answered the last frame's commands yet
        def outstanding(self) -> int:
            return 3

    unlimited, window = _view()
    unlimited._sender = Busy()  # type: ignore[assignment]
    assert unlimited.update(q_r[0], keypoints[0], t[0]) is False and unlimited.skipped == 1


def test_bad_frames_and_options_raise_one_line_errors():
    view, _ = _view()
    t, q_r, keypoints = _frames(1)
    inf = keypoints[0].copy()
    inf[3, 1] = np.inf
    nan_q = q_r[0].copy()
    nan_q[2] = np.nan
    for args, match in (
        ((q_r[0][:-1], keypoints[0], 0.0), r"q_r must be 16 finite joint values"),
        ((nan_q, keypoints[0], 0.0), r"q_r must be 16 finite"),
        ((q_r[0], keypoints[0][:20], 0.0), r"keypoints must be \(21, 3\)"),
        ((q_r[0], inf, 0.0), "only NaN marks a lost frame"),
        ((q_r[0], keypoints[0], np.nan), "t must be a finite time"),
    ):
        with pytest.raises(ConfigurationError, match=match) as err:
            view.update(*args)
        assert "\n" not in str(err.value)
    vis, _ = cases.recording_visualizer()
    for bad, match in (
        ({"max_rate": 0.0}, "max_rate"),
        ({"point_radius": -1.0}, "point_radius"),
        ({"human_keypoints": [4, 21]}, "human_keypoints"),
        ({"robot_color": (2, 0, 0)}, "robot_color"),
    ):
        with pytest.raises(ConfigurationError, match=match):
            viz.LiveRetargetView(_robot(), visualizer=vis, **bad)
    view.close()
    assert view.closed
    with pytest.raises(SynergyKinError, match="the live view is closed"):
        view.update(q_r[0], keypoints[0], t[0])


def test_a_live_server_holds_the_last_frame():
    """Through the pipelined socket to a real meshcat server: the scene it would give a browser
    that connects now holds the last frame."""
    t, q_r, keypoints = _frames(8)
    with viz.LiveRetargetView(_robot(), max_rate=None) as view:
        assert view.url.startswith("http://127.0.0.1:")
        proc = view.visualizer.window.server_proc
        drawn = [view.update(q_r[k], keypoints[k], t[k]) for k in range(len(t))]
        view.flush()
        assert drawn[0] and view.drawn == sum(drawn) and view.drawn + view.skipped == len(t)
        if not drawn[-1]:  # skipped while the server was busy: draw the last frame for sure
            assert view.update(q_r[-1], keypoints[-1], t[-1])
            view.flush()
        commands = _html_commands(view.visualizer.static_html())
    assert proc.poll() is not None  # the server is gone with the view
    last = cases.last_transforms(commands)
    for node, p in zip(LANDMARK_NODES, keypoints[-1], strict=True):
        assert np.allclose(last[node][:3, 3], p, atol=1e-6)  # float32 on the wire
    for name, T in _geometry_placements(_robot(), q_r[-1]).items():
        assert np.allclose(last[f"{ROOT}/robot/visuals/{name}"], T, atol=1e-5), name
    assert cases.texts_of(commands)[f"{LABELS}/time"] == f"t = {t[-1]:.2f} s"


def test_transform_message_is_what_meshcat_sends():
    rng = np.random.default_rng(4)
    for name in ("x", "a" * 40, "b" * 300):
        path = Path(("meshcat", "synergy_kin", name))
        M = rng.normal(size=(4, 4))
        ours = umsgpack.unpackb(transform_message(path.lower(), M))
        theirs = SetTransform(M, path).lower()
        assert ours.keys() == theirs.keys() and ours["type"] == theirs["type"]
        assert ours["path"] == theirs["path"]
        assert np.allclose(ours["matrix"], theirs["matrix"], rtol=1e-6, atol=1e-7)


_SPRITES = (
    "(() => { let n = 0; viewer.scene.traverse(o => { if (o.isSprite) n++; }); return n; })()"
)


@needs_chromium
def test_browser_shows_the_live_view():
    t, q_r, keypoints = _frames(4)
    robot = _robot()
    n_meshes = len(LANDMARKS) + len(BONES) + robot.geometry_model("visual").ngeoms
    ready = (
        "(() => { if (typeof viewer === 'undefined' || !viewer.scene) return false;"
        f" let n = 0; viewer.scene.traverse(o => {{ if (o.isMesh) n++; }}); return n >= {n_meshes};"
        " })()"
    )
    with viz.LiveRetargetView(robot) as view, Chromium(CHROMIUM, timeout=BROWSER_TIMEOUT) as b:
        for k in range(len(t)):
            view.update(q_r[k], keypoints[k], t[k])
            view.flush()
        tracked = b.screenshot(view.url, **SIZE, ready_js=ready, settle=1.0, read_js=_SPRITES)
        lost = np.full((21, 3), np.nan)
        time_lost = t[-1] + 1.0
        while not view.update(q_r[-1], lost, time_lost):  # past the rate limit
            time_lost += 0.01
        view.flush()
        greyed = b.screenshot(view.url, **SIZE, ready_js=ready, settle=1.0, read_js=_SPRITES)
    for shot, name in ((tracked, "live_tracked.png"), (greyed, "live_lost.png")):
        _keep(shot.png, name)
        assert not shot.exceptions, shot.exceptions
        origin = view.url.split("/static/", 1)[0]
        assert not [u for u in shot.requests if not u.startswith((origin, "data:"))]
    masks = {name: _families(shot.png) for name, shot in (("tracked", tracked), ("lost", greyed))}
    counts = {name: {side: int(m.sum()) for side, m in ms.items()} for name, ms in masks.items()}
    assert counts["tracked"]["human"] > 300 and counts["tracked"]["robot"] > 3000, counts
    cols = {side: np.nonzero(m)[1].mean() for side, m in masks["tracked"].items()}
    assert cols["human"] < cols["robot"], "the skeleton should be left of the robot"
    # lost: the skeleton grey (its skin-tone pixels gone), the robot as it was
    assert counts["lost"]["human"] < 0.2 * counts["tracked"]["human"], counts
    assert counts["lost"]["robot"] > 3000
    # the labels: human, robot, both objects, time; and "hand lost" once lost
    assert tracked.value == 5 and greyed.value == 6
