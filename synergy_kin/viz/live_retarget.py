"""The live view of a camera's retargeting: each frame's robot pose and tracked hand, shown in
meshcat as they arrive.

:class:`LiveRetargetView` starts a meshcat server on 127.0.0.1 (or draws into a given viewer),
loads the robot's geometry and a skeleton, and :meth:`~LiveRetargetView.update` poses them: the
robot at its joints, the skeleton at the frame's 21 keypoints, both virtual objects fitted to
what is drawn, and the time of the frame as text over the scene. It draws what the view of a
recording draws (:func:`~synergy_kin.viz.build_retarget_scene`), under the same node names and
with the same labels: both hands stand in the common hand frame (the skeleton turned by
``HandFit().keypoint_to_common``, the robot by its ``hand_frame``), fingers up, palms towards the
default camera, the robot to the right. A frame without a hand (a NaN keypoint) leaves the
skeleton and its object greyed at the last tracked frame, under the label "hand lost".

An update packs its commands and returns; the server works through them in its own process
(:mod:`._pipeline`). An update that comes while the server is still busy with the last one, or
sooner than ``1 / max_rate`` after it, is skipped (it returns False): the view drops frames
rather than fall behind the camera.
"""

from __future__ import annotations

import time
import webbrowser
from collections.abc import Sequence
from typing import Any

import meshcat
import numpy as np
from meshcat.commands import Delete, SetObject, SetTransform

from synergy_kin.errors import ConfigurationError, SynergyKinError
from synergy_kin.hands import Hand
from synergy_kin.hands.state import HandState
from synergy_kin.human.landmarks import N_LANDMARKS, TIPS
from synergy_kin.objects import VirtualObject, fit_virtual_object
from synergy_kin.viz._meshcat_server import server_call, start_server, stop_server
from synergy_kin.viz._pipeline import sender_for
from synergy_kin.viz._transforms import transform_matrix, translation_matrix
from synergy_kin.viz.camera import aim_camera
from synergy_kin.viz.hand_drawing import HandDrawing
from synergy_kin.viz.labels import TextSprite
from synergy_kin.viz.live_layout import live_layout, model_landmarks
from synergy_kin.viz.retarget_labels import hand_labels, object_label_heights
from synergy_kin.viz.scene_parts import object_transform
from synergy_kin.viz.skeleton import LOST_GREY, Skeleton
from synergy_kin.viz.style import (
    OBJECT_COLOR,
    OBJECT_OPACITY,
    POINT_COLOR,
    ROBOT_COLOR,
    SCENE_ROOT,
    checked_color,
    rgb_int,
)

__all__ = ["LiveRetargetView"]

_HUMAN = f"{SCENE_ROOT}/human"
_LABELS = f"{SCENE_ROOT}/labels"


def _object_material(side: str, grey: bool = False) -> Any:
    """The translucent material of a side's object (grey: a lost hand's)."""
    import meshcat.geometry as mg

    color = LOST_GREY if grey else OBJECT_COLOR[side]
    return mg.MeshPhongMaterial(
        color=rgb_int(color),
        opacity=0.5 * OBJECT_OPACITY if grey else OBJECT_OPACITY,
        transparent=True,
        depthWrite=False,
    )


class LiveRetargetView:
    """A meshcat view that shows each camera frame's retargeting as it comes.

    Parameters
    ----------
    robot
        The robot hand driven.
    route
        ``"object"`` or ``"synergies"``: what the human label says the skeleton is (the tracked
        keypoints, or the hand rebuilt from ``synergies_k`` synergies).
    synergies_k
        The synergies of the synergies route, for its label.
    method
        The virtual objects drawn: ``"ellipsoid"`` or ``"sphere"``, fitted to the robot's
        reference points and to the keypoints ``human_keypoints`` (what the object route tracks).
    human_keypoints
        The landmarks whose object is drawn (default the five tips).
    max_rate
        At most this many updates a second are drawn [1/s]; ``None``: every one the server keeps
        up with.
    robot_color
        RGB in [0, 1] of the robot's geometry (``None``: the URDF colours).
    point_radius
        Radius of the landmark and reference-point spheres [m].
    open_browser
        Also open the URL in the default web browser.
    visualizer
        Draw into this ``meshcat.Visualizer`` instead of starting a server (its server is left
        running by :meth:`close`); a window without a server (a test's) takes the commands one
        by one.

    Attributes
    ----------
    url
        The viewer's address (``http://127.0.0.1:PORT/static/``; empty for a visualizer whose
        window has none).
    visualizer
        The ``meshcat.Visualizer`` drawn into.
    placements
        ``{"human": T, "robot": T}``: 4 x 4 transforms of the keypoint frame and of the robot's
        base frame in the scene root's frame [m].
    labels
        ``{name: text}`` of the labels, as :attr:`RetargetSceneInfo.labels
        <synergy_kin.viz.retarget_info.RetargetSceneInfo.labels>`; the time is ``labels/time``.
    drawn, skipped
        Updates drawn and skipped so far.

    Raises
    ------
    HandError
        The robot's meshes cannot be found or drawn.
    SynergyKinError
        The meshcat server cannot be started or does not answer.

    Examples
    --------
    A camera's frames retargeted and shown as they come (``frames()`` stands for the camera:
    time [s] and keypoints (21, 3) [m] in the keypoint frame, NaN where no hand was found):

    >>> import synergy_kin as sk
    >>> from synergy_kin.viz import LiveRetargetView
    >>> robot = sk.load_hand("allegro_right")
    >>> retargeter = sk.Retargeter(robot, route="object")
    >>> with LiveRetargetView(robot, route="object") as view:  # doctest: +SKIP
    ...     print("open", view.url)
    ...     for t, keypoints in frames():
    ...         q_r = retargeter.step(keypoints)
    ...         view.update(q_r, keypoints, t)
    """

    def __init__(
        self,
        robot: Hand,
        *,
        route: str = "object",
        synergies_k: int | None = None,
        method: str = "ellipsoid",
        human_keypoints: Sequence[int] = TIPS,
        max_rate: float | None = 30.0,
        robot_color: Sequence[float] | None = ROBOT_COLOR,
        point_radius: float = 0.003,
        open_browser: bool = False,
        visualizer: meshcat.Visualizer | None = None,
    ) -> None:
        if max_rate is not None and not (np.isfinite(max_rate) and max_rate > 0):
            raise ConfigurationError(
                f"max_rate must be a positive rate [1/s] or None, got {max_rate!r}"
            )
        if not (np.isfinite(point_radius) and point_radius > 0):
            raise ConfigurationError(f"point_radius must be positive [m], got {point_radius!r}")
        tracked = [int(k) for k in human_keypoints]
        if not tracked or min(tracked) < 0 or max(tracked) >= N_LANDMARKS:
            raise ConfigurationError(
                f"human_keypoints must be landmark numbers 0-{N_LANDMARKS - 1}, got {tracked}"
            )
        color = checked_color(robot_color, "robot_color")
        self.robot, self.method, self._tracked = robot, method, tracked
        self._state = HandState(robot, jacobians=False)  # the robot's points, frame by frame
        self._radius = float(point_radius)
        self._interval = 0.0 if max_rate is None else 1.0 / float(max_rate)
        self.labels = {**hand_labels(robot.name, route, synergies_k), "time": "waiting for frames"}
        self.drawn = self.skipped = 0
        self._last = -np.inf
        self._lost = True  # as loaded: no hand yet
        self._objects: dict[str, VirtualObject | None] = {"human": None, "robot": None}
        self._closed = False
        self._own = visualizer is None
        vis = start_server() if visualizer is None else visualizer
        self.visualizer = vis
        self.url = str(getattr(vis.window, "web_url", "") or "")
        try:
            server_call("loading the live view", self._load, color)
        except BaseException:
            self.close()
            raise
        self._sender = sender_for(vis)
        if open_browser and self.url:
            webbrowser.open(self.url, new=2)

    # ------------------------------------------------------------------------------ loading
    def _load(self, color: np.ndarray | None) -> None:
        """The robot at its start, the skeleton of an open hand greyed (no hand yet), the still
        labels and the camera. The objects and their labels come with their first fit."""
        vis, robot = self.visualizer, self.robot
        vis[SCENE_ROOT].delete()
        drawing = HandDrawing(vis, "robot", robot, color)
        layout = live_layout(drawing, robot, self.method, self._tracked)
        self._drawing, self.placements = drawing, layout.placements
        self._spots = layout.spots
        vis[SCENE_ROOT].set_transform(translation_matrix(-layout.center))
        self._skeleton = Skeleton(_HUMAN)
        vis[_HUMAN].set_transform(self.placements["human"])
        self._skeleton.load(vis, model_landmarks(), self._radius, grey=True)
        vis[drawing.root].set_transform(self.placements["robot"])
        for node, M, s in zip(
            drawing.geom_nodes, drawing.geometry_placements(robot.start), drawing.scales,
            strict=True,
        ):  # fmt: skip
            vis[node].set_transform(transform_matrix(M.rotation, M.translation, s))
        import meshcat.geometry as mg

        # reference points drawn last and without depth test, as in build_scene
        point_mat = mg.MeshPhongMaterial(
            color=rgb_int(POINT_COLOR["robot"]), transparent=True, opacity=1.0, depthTest=False
        )
        for node, p in zip(drawing.point_nodes, robot.positions(robot.start), strict=True):
            vis[node].set_object(mg.Sphere(self._radius), point_mat)
            vis[node].set_transform(translation_matrix(p))
        self._label_nodes = {name: f"{_LABELS}/{name}" for name in self.labels}
        for name in ("human", "robot", "lost", "time"):
            vis[self._label_nodes[name]].set_object(TextSprite(self.labels[name]))
            vis[self._label_nodes[name]].set_transform(translation_matrix(layout.spots[name]))
        aim_camera(vis, layout.eye, layout.floor)

        # the nodes an update moves, as meshcat paths (built once: an update is a hot loop)
        def path(node: str) -> Any:
            return vis[node].path

        self._object_nodes = {"human": f"{_HUMAN}/object", "robot": drawing.object_node}
        self._paths: dict[str, Any] = {
            "geoms": [path(n) for n in drawing.geom_nodes],
            "points": [path(n) for n in drawing.point_nodes],
            "skeleton": [path(n) for n in self._skeleton.nodes],
            "objects": {side: path(n) for side, n in self._object_nodes.items()},
            "labels": {name: path(node) for name, node in self._label_nodes.items()},
        }

    # ------------------------------------------------------------------------------ updates
    def _check(self, q_r: Any, keypoints: Any, t: Any) -> tuple[np.ndarray, np.ndarray, float]:
        q = np.asarray(q_r, dtype=float)
        if q.shape != (self.robot.nq,) or not np.all(np.isfinite(q)):
            raise ConfigurationError(
                f"q_r must be {self.robot.nq} finite joint values [rad] of {self.robot.name}, "
                f"got shape {q.shape}"
            )
        kp = np.asarray(keypoints, dtype=float)
        if kp.shape != (N_LANDMARKS, 3):
            raise ConfigurationError(f"keypoints must be (21, 3) [m], got shape {kp.shape}")
        if np.any(np.isinf(kp)):
            raise ConfigurationError("keypoints contain inf; only NaN marks a lost frame")
        if not np.isfinite(float(t)):
            raise ConfigurationError(f"t must be a finite time [s], got {t!r}")
        return q, kp, float(t)

    def _restyle(self, lost: bool) -> list[Any]:
        """Commands that grey the skeleton and its object (``lost``) or give them back their
        colours, and show or remove the "hand lost" label. New objects, not ``set_property``:
        the server keeps every property it was sent, and replays them to a browser that connects
        later before the objects they colour."""
        cmds: list[Any] = [
            SetObject(geometry, material, self.visualizer[node].path)
            for node, geometry, material in self._skeleton.objects(self._radius, grey=lost)
        ]
        if self._objects["human"] is not None:
            import meshcat.geometry as mg

            cmds.append(
                SetObject(mg.Sphere(1.0), _object_material("human", lost),
                          self._paths["objects"]["human"])
            )  # fmt: skip
        label = self._paths["labels"]["lost"]
        if lost:  # a deleted node has lost its transform too
            cmds.append(SetObject(TextSprite(self.labels["lost"]), path=label))
            cmds.append(SetTransform(translation_matrix(self._spots["lost"]), label))
        else:
            cmds.append(Delete(label))
        return cmds

    def _object(self, side: str, points: np.ndarray) -> tuple[list[Any], list[tuple[Any, Any]]]:
        """The object of ``points`` (its first: created, with its label) as commands and
        transforms."""
        import meshcat.geometry as mg

        first = self._objects[side] is None
        obj = fit_virtual_object(self.method, points, self._objects[side], check=False)
        self._objects[side] = obj
        node, label = self._paths["objects"][side], self._paths["labels"][f"{side}_object"]
        cmds: list[Any] = []
        if first:
            cmds.append(SetObject(mg.Sphere(1.0), _object_material(side), node))
            cmds.append(SetObject(TextSprite(self.labels[f"{side}_object"]), path=label))
        spot = object_label_heights(
            self.placements[side], obj.center[None], obj.axes[None], obj.semi_axes[None]
        )[0]
        moves = [
            (node, object_transform(obj.center, obj.axes, obj.semi_axes)),
            (label, translation_matrix(spot)),
        ]
        return cmds, moves

    def _frame(self, q: np.ndarray, kp: np.ndarray, t: float) -> tuple[list[Any], list[Any]]:
        """The commands (new objects) and transforms ((path, 4 x 4)) that draw one frame."""
        paths, drawing = self._paths, self._drawing
        moves: list[tuple[Any, Any]] = [
            (p, transform_matrix(M.rotation, M.translation, s))
            for p, M, s in zip(
                paths["geoms"], drawing.geometry_placements(q), drawing.scales, strict=True
            )
        ]
        self._state.update(np.asarray(q, dtype=float))
        p_r = self._state.points
        moves += [(p, translation_matrix(x)) for p, x in zip(paths["points"], p_r, strict=True)]
        cmds, obj_moves = self._object("robot", p_r)
        moves += obj_moves
        lost = not np.all(np.isfinite(kp))
        if not lost:
            poses = self._skeleton.transforms(kp)
            moves += [(p, T) for p, (_, T) in zip(paths["skeleton"], poses, strict=True)]
            more, obj_moves = self._object("human", kp[self._tracked])
            cmds += more
            moves += obj_moves
        if lost != self._lost:
            cmds += self._restyle(lost)
            self._lost = lost
        text = f"t = {t:.2f} s" + ("  (hand lost)" if lost else "")
        cmds.append(SetObject(TextSprite(text), path=paths["labels"]["time"]))
        return cmds, moves

    def update(self, q_r: Any, keypoints: Any, t: float) -> bool:
        """Show one frame: the robot at ``q_r``, the skeleton at ``keypoints``, the time ``t``.

        Parameters
        ----------
        q_r
            (nq,) the robot's joints [rad], in its joint order (what
            :meth:`Retargeter.step <synergy_kin.human.Retargeter.step>` returns).
        keypoints
            (21, 3) the frame's keypoints [m] in the keypoint frame (after the Retargeter's
            rotation and left-hand mirroring); any NaN: the hand is lost, and the skeleton and
            its object stay greyed at the last tracked frame.
        t
            The frame's time [s], shown over the scene.

        Returns
        -------
        bool
            Whether the frame was drawn: False when it came sooner than ``1 / max_rate`` after
            the last one drawn, or while the server was still drawing that one (a frame is
            skipped, never queued).

        Raises
        ------
        ConfigurationError
            A shape is wrong, ``q_r`` or ``t`` is not finite, or a keypoint is infinite.
        SynergyKinError
            The view is closed, or its server stopped or stopped answering.
        """
        q, kp, t = self._check(q_r, keypoints, t)
        if self._closed:
            raise SynergyKinError("the live view is closed; start a new LiveRetargetView")
        proc = getattr(self.visualizer.window, "server_proc", None)
        if proc is not None and proc.poll() is not None:
            raise SynergyKinError(
                f"the meshcat server of the live view stopped (exit code {proc.returncode}); "
                "start a new LiveRetargetView"
            )
        now = time.monotonic()
        if now - self._last < self._interval or self._sender.outstanding():
            self.skipped += 1
            return False
        self._last = now
        cmds, moves = self._frame(q, kp, t)
        for path, matrix in moves:
            self._sender.transform(path, matrix)
        for cmd in cmds:  # after the moves: a first object's label is placed before it shows
            self._sender.send(cmd)
        self.drawn += 1
        return True

    def flush(self) -> None:
        """Wait until the server has taken every command sent (a script's or a test's last
        frame)."""
        if not self._closed:
            self._sender.flush()

    # ----------------------------------------------------------------------------- lifetime
    def close(self) -> None:
        """Stop the server this view started (idempotent); a given visualizer is left as is."""
        if self._closed:
            return
        self._closed = True
        sender = getattr(self, "_sender", None)
        if sender is not None:
            sender.close()
        if self._own:
            stop_server(self.visualizer)

    @property
    def closed(self) -> bool:
        """Whether :meth:`close` was called."""
        return self._closed

    def __enter__(self) -> LiveRetargetView:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
