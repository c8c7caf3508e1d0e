"""The scene of a closed grasp, loaded into a meshcat viewer: the hand at its closed ``q`` (its
visual geometry), the object (translucent), the contact points and their friction cones.

A friction cone is the set of forces a contact can push with: at most ``atan(mu)`` from the
inward normal. Each is drawn as a cone whose apex is the contact point and whose axis runs
along the inward normal (into the object, which is translucent so that they show), of half-angle
``atan(mu)``. meshcat has no cone primitive in all its versions, so the cone is a triangle mesh.
The hand is turned as in the mapping view (fingers up, palm towards the default camera) about
the object's centre.

Scene tree (meshcat paths)::

    /meshcat/synergy_kin                        the whole scene, centred on the origin
    /meshcat/synergy_kin/hand                   the hand's model frame, placed in the scene
    /meshcat/synergy_kin/hand/visuals/<geom>    link geometry at the closed q
    /meshcat/synergy_kin/grasp                  the hand's base frame, placed in the scene
    /meshcat/synergy_kin/grasp/object           the object
    /meshcat/synergy_kin/grasp/contacts/<i>     contact i (a small sphere), i from 0
    /meshcat/synergy_kin/grasp/cones/<i>        its friction cone

Positions are in metres, as everywhere in synergy_kin.
"""

from __future__ import annotations

import html
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import meshcat
import meshcat.geometry as mg
import numpy as np

from synergy_kin.errors import ConfigurationError
from synergy_kin.viz._transforms import transform_matrix, translation_matrix
from synergy_kin.viz.camera import aim_camera, camera_view
from synergy_kin.viz.hand_drawing import HandDrawing
from synergy_kin.viz.scene_parts import placed_rotation, pose_geometry
from synergy_kin.viz.style import ROBOT_COLOR, SCENE_ROOT, checked_color, rgb_int

if TYPE_CHECKING:
    from synergy_kin.grasp.closing import Closure
    from synergy_kin.grasp.objects import GraspObject
    from synergy_kin.hands import Hand

__all__ = ["GraspSceneInfo", "build_grasp_scene", "export_grasp_html", "friction_cone_mesh"]

_HAND = f"{SCENE_ROOT}/hand"
_GRASP = f"{SCENE_ROOT}/grasp"
_OBJECT_COLOR = (0.95, 0.78, 0.20)  # amber: apart from the robot's blue and the contacts' red
_OBJECT_OPACITY = 0.35
_CONTACT_COLOR = (0.85, 0.10, 0.10)
_CONE_COLOR = (0.95, 0.35, 0.25)
_CONE_OPACITY = 0.55
_CONE_SEGMENTS = 24
# three.js's cylinder runs along its y axis, coal's along z: turned +90 deg about x (y -> z)
_Y_TO_Z = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])


@dataclass(frozen=True)
class GraspSceneInfo:
    """What :func:`build_grasp_scene` put into the viewer.

    Attributes
    ----------
    paths
        Every meshcat node created, as absolute paths (``/meshcat/synergy_kin/...``).
    object_node
        The object's node.
    contact_nodes, cone_nodes
        One node per contact: its sphere and its friction cone, in the contacts' order.
    placement
        4 x 4 transform of the hand's base frame in the scene root's frame [m].
    half_angle
        The cones' half-angle ``atan(mu)`` [rad].
    cone_length
        The cones' length along the normal [m].
    """

    paths: tuple[str, ...]
    object_node: str
    contact_nodes: tuple[str, ...]
    cone_nodes: tuple[str, ...]
    placement: np.ndarray
    half_angle: float
    cone_length: float


def friction_cone_mesh(
    mu: float, length: float, segments: int = _CONE_SEGMENTS
) -> tuple[np.ndarray, np.ndarray]:
    """A friction cone as a triangle mesh: apex at the origin, axis +z, half-angle ``atan(mu)``.

    Parameters
    ----------
    mu
        Coulomb friction coefficient (> 0).
    length
        The cone's height along its axis [m]; its base's radius is ``mu * length``.
    segments
        Sides of the polygon that stands for its circular base (>= 3).

    Returns
    -------
    vertices : ndarray, (segments + 2, 3)
        The apex, the base's rim, the base's centre [m].
    faces : ndarray of int, (2 * segments, 3)
        The sides, then the base's fan, wound outwards.
    """
    t = np.linspace(0.0, 2.0 * np.pi, segments, endpoint=False)
    rim = np.stack([mu * length * np.cos(t), mu * length * np.sin(t), np.full(segments, length)], 1)
    vertices = np.vstack([np.zeros(3), rim, [0.0, 0.0, length]])
    i = np.arange(segments)
    j = (i + 1) % segments
    sides = np.stack([np.zeros(segments, dtype=int), j + 1, i + 1], 1)
    base = np.stack([np.full(segments, segments + 1), i + 1, j + 1], 1)
    return vertices, np.vstack([sides, base]).astype(np.int64)


def _rotation_z_to(n: np.ndarray) -> np.ndarray:
    """A rotation that takes +z to the unit vector ``n`` (any one of them: a cone is round)."""
    n = np.asarray(n, dtype=float) / np.linalg.norm(n)
    helper = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(helper, n)
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(n, x), n])


def _object_geometry(obj: GraspObject) -> tuple[mg.Geometry, np.ndarray]:
    """meshcat's geometry of ``obj`` and the 4 x 4 transform that places it in the hand's base
    frame (a mesh: its convex hull, as the closing saw it)."""
    pose = np.asarray(obj.pose, dtype=float)
    if obj.kind == "sphere":
        return mg.Sphere(obj.size[0]), pose
    if obj.kind == "box":
        return mg.Box(list(obj.size)), pose
    if obj.kind == "cylinder":
        turn = transform_matrix(_Y_TO_Z, np.zeros(3))
        return mg.Cylinder(obj.size[1], obj.size[0]), pose @ turn
    from scipy.spatial import ConvexHull

    from synergy_kin.grasp.objects import convex_points

    points = convex_points(obj.coal_geometry())
    hull = ConvexHull(points)
    return mg.TriangularMeshGeometry(points, hull.simplices.astype(np.int64)), pose


def _object_extent(obj: GraspObject) -> np.ndarray:
    """Points (k, 3) that bound ``obj`` [m, hand base frame]: its bounding sphere's 6 poles."""
    offsets = obj.radius * np.vstack([np.eye(3), -np.eye(3)])
    return obj.center + offsets


def _check_inputs(
    hand: Hand, closure: Closure, mu: float, cone_length: float | None, contact_radius: float
) -> None:
    """Raise ConfigurationError for a closure that is not the hand's or an option out of range
    (before a meshcat server is started for nothing)."""
    if np.shape(closure.q) != (hand.nq,) or tuple(closure.joints) != tuple(hand.joint_names):
        raise ConfigurationError(
            f"the closure has {np.size(closure.q)} joints, {hand.name} has {hand.nq}; pass the "
            "hand the closure was made with"
        )
    if not (math.isfinite(mu) and mu > 0):
        raise ConfigurationError(f"mu must be a finite friction coefficient > 0, got {mu!r}")
    if cone_length is not None and not (math.isfinite(cone_length) and cone_length > 0):
        raise ConfigurationError(f"cone_length must be positive [m], got {cone_length!r}")
    if not (math.isfinite(contact_radius) and contact_radius > 0):
        raise ConfigurationError(f"contact_radius must be positive [m], got {contact_radius!r}")


def build_grasp_scene(
    vis: meshcat.Visualizer,
    hand: Hand,
    closure: Closure,
    obj: GraspObject,
    mu: float = 0.5,
    *,
    cone_length: float | None = None,
    contact_radius: float = 0.002,
    hand_color: Sequence[float] | None = ROBOT_COLOR,
    camera: bool = True,
) -> GraspSceneInfo:
    """Load a closed grasp into a meshcat viewer: the hand, the object, the contacts, the cones.

    Parameters
    ----------
    vis
        The viewer (``meshcat.Visualizer``, root path ``/meshcat``). Nodes under
        ``/meshcat/synergy_kin`` are replaced.
    hand
        The hand that closed.
    closure
        Its closure (:func:`synergy_kin.close_hand`): the closed ``q`` and the contacts (points
        and inward normals in the hand's base frame).
    obj
        The object, posed in the hand's base frame (normally ``closure.object``).
    mu
        Friction coefficient of the cones (half-angle ``atan(mu)``).
    cone_length
        The cones' length along the normal [m]; default three quarters of the object's radius,
        within 1 to 3 cm (inside a small object, long enough to see on a large one).
    contact_radius
        Radius of the contact spheres [m].
    hand_color
        RGB in [0, 1] of the hand's geometry, lighter or darker per link as its URDF colour is;
        ``None`` keeps the URDF colours.
    camera
        Aim meshcat's default camera at the scene; also hide meshcat's axes, shrink its grid to a
        floor under the scene and make the background a neutral grey.

    Returns
    -------
    GraspSceneInfo

    Raises
    ------
    HandError
        The hand's meshes cannot be found or drawn.
    ConfigurationError
        The closure is not of ``hand``, or an option is out of range.
    """
    _check_inputs(hand, closure, mu, cone_length, contact_radius)
    length = float(np.clip(0.75 * obj.radius, 0.01, 0.03)) if cone_length is None else cone_length
    vis[SCENE_ROOT].delete()
    drawing = HandDrawing(vis, "hand", hand, checked_color(hand_color, "hand_color"))

    # The hand turned by hand_frame (then the display turn) about the object's centre. Its
    # geometry is placed in the model's frame, the contacts in the base frame: the base pose
    # (identity unless the hand was cut out of a larger model) relates the two.
    R = placed_rotation(hand.hand_frame)
    placement = transform_matrix(R, -R @ obj.center)
    base_rot, base_pos = hand.base_pose
    model_in_base = transform_matrix(base_rot.T, -base_rot.T @ base_pos)
    c = closure.contacts
    local = [
        (drawing.corners(closure.q) - base_pos) @ base_rot,  # model frame -> base frame
        _object_extent(obj),
        c.points + length * c.normals,
    ]
    scene_pts = np.vstack(local) @ placement[:3, :3].T + placement[:3, 3]
    center, eye = camera_view(scene_pts)

    vis[SCENE_ROOT].set_transform(translation_matrix(-center))
    vis[_HAND].set_transform(placement @ model_in_base)
    paths = [SCENE_ROOT, *pose_geometry(vis, drawing, closure.q), _GRASP]
    vis[_GRASP].set_transform(placement)

    object_node = f"{_GRASP}/object"
    geometry, pose = _object_geometry(obj)
    vis[object_node].set_object(
        geometry,
        mg.MeshPhongMaterial(color=rgb_int(_OBJECT_COLOR), opacity=_OBJECT_OPACITY,
                             transparent=True, depthWrite=False),
    )  # fmt: skip
    vis[object_node].set_transform(pose)

    # Contacts lie on the hand's surface: drawn without depth test, so that they show through
    # the links like markers.
    point_mat = mg.MeshPhongMaterial(
        color=rgb_int(_CONTACT_COLOR), transparent=True, opacity=1.0, depthTest=False
    )
    cone_mat = mg.MeshPhongMaterial(
        color=rgb_int(_CONE_COLOR), opacity=_CONE_OPACITY, transparent=True, depthWrite=False
    )
    vertices, faces = friction_cone_mesh(mu, length)
    cone = mg.TriangularMeshGeometry(vertices, faces)
    contact_nodes, cone_nodes = [], []
    for i, (p, n) in enumerate(zip(c.points, c.normals, strict=True)):
        point_node, cone_node = f"{_GRASP}/contacts/{i}", f"{_GRASP}/cones/{i}"
        vis[point_node].set_object(mg.Sphere(contact_radius), point_mat)
        vis[point_node].set_transform(translation_matrix(p))
        vis[cone_node].set_object(cone, cone_mat)
        vis[cone_node].set_transform(transform_matrix(_rotation_z_to(n), p))
        contact_nodes.append(point_node)
        cone_nodes.append(cone_node)
    paths += [object_node, *contact_nodes, *cone_nodes]

    if camera:
        aim_camera(vis, eye, float(scene_pts[:, 2].min() - center[2]) - 0.01)
    prefix = str(vis.path.lower()).rstrip("/")
    return GraspSceneInfo(
        paths=tuple(f"{prefix}/{p}" for p in paths),
        object_node=f"{prefix}/{object_node}",
        contact_nodes=tuple(f"{prefix}/{p}" for p in contact_nodes),
        cone_nodes=tuple(f"{prefix}/{p}" for p in cone_nodes),
        placement=placement,
        half_angle=math.atan(mu),
        cone_length=length,
    )


def _overlay(text: str) -> str:
    """A line over the scene that says what the grasp is."""
    style = (
        "position: fixed; top: 8px; left: 8px; z-index: 10; padding: 6px 10px; "
        "background: rgba(255, 255, 255, 0.85); border-radius: 4px; "
        "font: 13px/1.35 system-ui, sans-serif; color: #222; pointer-events: none;"
    )
    return f'<div id="synergy-kin-overlay" style="{style}">{html.escape(text)}</div>'


def export_grasp_html(
    hand: Hand,
    closure: Closure,
    path: str | Path,
    *,
    mu: float = 0.5,
    epsilon: float | None = None,
    force: bool = False,
    **options: Any,
) -> Path:
    """Write the scene of a closed grasp as one self-contained HTML file.

    As :func:`~synergy_kin.viz.export_html`: the page embeds meshcat's viewer and the whole
    scene, needs no server and no network, and opens from ``file://``; it is assembled by a
    temporary meshcat server on 127.0.0.1 and written through a temporary sibling renamed onto
    ``path``, so a failure leaves no partial file. The inputs are checked before the server
    starts. A line over the scene names the hand and the object, the number of contacts, ``mu``
    and, given, ε.

    Parameters
    ----------
    hand, closure
        As :func:`build_grasp_scene`; the object is ``closure.object``.
    path
        The HTML file to write; missing parent directories are created. An existing file is
        replaced only when it is an earlier view (:data:`~synergy_kin.viz.html_export.HTML_VIEW`),
        or with ``force``.
    mu
        Friction coefficient of the cones.
    epsilon
        The grasp's Ferrari–Canny ε, for the line over the scene.
    force
        Overwrite an existing file that is not an earlier view.
    **options
        Keyword arguments of :func:`build_grasp_scene` (``cone_length``, ``contact_radius``,
        ``hand_color``, ``camera``).

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    OutputError
        ``path`` is a directory, a file that is not an earlier view (without ``force``), or its
        directory cannot be created or written.
    HandError, ConfigurationError
        As :func:`build_grasp_scene`.
    """
    from synergy_kin.io import prepare_output_file
    from synergy_kin.viz.html_export import HTML_VIEW, write_page

    path = prepare_output_file(path, HTML_VIEW, force=force)
    _check_inputs(hand, closure, mu, options.get("cone_length"),
                  options.get("contact_radius", 0.002))  # fmt: skip
    obj = closure.object
    n = closure.contacts.n
    text = f"{hand.name} on a {obj.kind}: {n} contact{'s' if n != 1 else ''}"
    if epsilon is not None:
        text += f", epsilon = {epsilon:.3g}"
    text += f"; friction cones at mu = {mu:g}" + ("" if closure.formed else "; no grasp formed")

    def overlay(_: GraspSceneInfo) -> str:
        return _overlay(text)

    title = f"synergy_kin: {hand.name} grasps a {obj.kind}"
    return write_page(
        path, title, force, build_grasp_scene, hand, closure, obj, mu, overlay=overlay, **options
    )
