"""Grasp quality of the mapped synergies: Tables I-II and the rigid-body experiment of Fig. 4.

Section IV of Gioioso et al. compares, on a sphere and a cube, the grasp the paradigmatic hand
makes with its own synergies (column P) against the grasps two robot hands make with the synergies
mapped onto them: the virtual ellipsoid (VE, the paper's method), the virtual sphere (VS, the
T-RO 2013 / SynGrasp variant), joint-to-joint (JtJ) and fingertip (F) mappings. Each cell is the
minimum of SynGrasp's force-closure cost (:func:`synergy_kin.grasp.analyse_grasp`) over the
internal forces the synergy subset can control, or "-" when force closure is not achievable.
Fig. 4 drives the paradigmatic hand along a rigid-body motion of its grasp (a constant synergy rate
in the null space of the contact-force map) and compares the object-centre paths the mappings
produce on the robots.

Grasp set-ups (all reproducible, no randomness). Units are SI throughout (m, rad, N).

* Hands and contacts: the paradigmatic hand touches the object with the thumb, index, middle and
  ring tips (:data:`HUMAN_CONTACTS`); the modular hand with its three tips, the DLR/HIT II hand with
  thumb, index, middle and ring tips (:data:`ROBOT_CONTACTS`). The contacts are the mapping's
  reference points on both hands.
* Start configurations: the human starts at the synergy basis's mean posture (clipped to the
  joint limits), the robot at its configured start (``Hand.start``).
* Scale: ``k_sc = r_r / r_h``, the ratio of the minimum enclosing spheres of the two hands'
  contact points at their start configurations (the paper's virtual-object scaling factor). It
  sizes the robot's object and is the fixed ``k_sc`` of the mapping (Tables; Fig. 4 uses 1).
* Sphere: each hand's sphere starts as the minimum enclosing sphere of its contact points at its
  start configuration (the robot's radius is then ``k_sc`` times the human's, by the definition of
  ``k_sc``). Each object is the same construction on that hand's own contacts, so it sits in
  front of the palm where the fingertips are.
* Cube: the digit opposing the others (the thumb; on the robot, the contacts paired with the human
  thumb by the fingertip baseline's point pairs) touches one face, the other contacts the opposite
  face. Axes: ``d`` from the thumb to the mean of the other contacts, ``u`` along the spread of the
  other contacts (first to last, orthogonalised), ``v = d x u``. The human side length is the
  thumb-to-fingers distance ``|mean(F) - T|``, the robot's ``k_sc`` times the human's. The finger
  face passes through the mean of the finger contacts, the thumb face one side length away, and
  the cube is centred on the contacts' extent across the faces. The robot's cube is oriented by
  its own thumb axis; :attr:`GraspSetup.axis_angle` is the angle between the two cubes' thumb axes
  in the common hand frame (``Hand.hand_frame``), a check of the hands' frames.
* Placement (:func:`place_points_on_object`): from the start configuration and that initial
  object, Gauss-Newton steps solved by the library's DLS solver drive every contact onto its
  surface target (sphere: radial projection; cube: its assigned face, kept
  :attr:`QualityParameters.face_margin` of the half side inside the edges), joints clipped to
  their limits, until ``max |p* - p| <= ik_tol``. The object's pose (position; for the cube also
  orientation; never its size) is solved for together with the joints
  (:attr:`QualityParameters.move_object`): the grasp of that object nearest to the start. This
  keeps the DLR/HIT II hand, whose start is a thumb-index pinch, away from straight (singular)
  fingers. The residual is recorded.
* Normals: from the object's geometry, pointing into the object (sphere: towards the centre; cube:
  minus the outward normal of the contact's face).

Grasp parameters (:class:`QualityParameters`) are SynGrasp's, not tuned: ``mu = 0.8``,
``fmin = 1 N``, ``fmax = 30 N``, ``k = 0.01 N``, no external wrench, and SynGrasp's unit stiffnesses
in its millimetre units expressed in SI: ``Ks = 1e3 N/m``, ``Kq = Kz = 1e-3 N m/rad`` (see
:mod:`synergy_kin.grasp`). The mapping's inverse ``J_r^#`` is the paper's pseudo-inverse by
default (``solver = "pinv"``).

The set-ups are kinematic: contacts are points, and the hands' links are not checked for collision
with the object.
"""

from __future__ import annotations

import csv
import json
import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from synergy_kin.errors import GeometryError, MappingError, SynergyError
from synergy_kin.grasp import GraspAnalysis, analyse_grasp, contact_jacobian, rigid_body_motions
from synergy_kin.hands.config import load_hand
from synergy_kin.hands.hand import Hand
from synergy_kin.io.atomic import atomic_directory, prepare_output_dir
from synergy_kin.mapping import Mapper
from synergy_kin.objects.enclosing import min_enclosing_sphere
from synergy_kin.objects.virtual_object import fit_ellipsoid
from synergy_kin.solvers import SOLVERS, Solver, make_solver

__all__ = [
    "HUMAN_HAND",
    "HUMAN_CONTACTS",
    "ROBOT_CONTACTS",
    "OBJECT_KINDS",
    "COLUMNS",
    "COLUMN_METHODS",
    "ROWS",
    "TABLE_NAMES",
    "QualityParameters",
    "GraspObject",
    "Placement",
    "HandGrasp",
    "GraspSetup",
    "QualityCell",
    "QualityTable",
    "QualityResults",
    "RigidBodyRun",
    "RigidBodyResults",
    "resolve_synergies",
    "place_points_on_object",
    "grasp_setup",
    "analyse_hand_grasp",
    "mapped_synergy_matrices",
    "quality_table",
    "quality_tables",
    "rigid_body_experiment",
    "plot_rigid_body",
    "write_quality_report",
]

FloatArray = NDArray[np.float64]

#: The human(-like) hand of the comparison.
HUMAN_HAND = "paradigmatic"
#: Human contacts (and reference points): thumb, index, middle and ring tips; the first opposes.
HUMAN_CONTACTS: tuple[str, ...] = ("thumb_tip", "index_tip", "middle_tip", "ring_tip")
#: Robot contacts (and reference points) of the built-in robots of the paper.
ROBOT_CONTACTS: dict[str, tuple[str, ...]] = {
    "modular": ("f1_tip", "f2_tip", "f3_tip"),
    "dlr_hit2": ("thumb_tip", "index_tip", "middle_tip", "ring_tip"),
}
#: Objects of the tables.
OBJECT_KINDS: tuple[str, ...] = ("sphere", "cube")
#: Table columns: the paradigmatic hand, then the mappings.
COLUMNS: tuple[str, ...] = ("P", "VE", "VS", "JtJ", "F")
#: The :class:`synergy_kin.Mapper` method of each mapped column.
COLUMN_METHODS: dict[str, str] = {
    "VE": "ellipsoid",
    "VS": "sphere",
    "JtJ": "joint_to_joint",
    "F": "fingertip",
}
#: Table rows: label and synergy subset (0-based columns of the basis).
ROWS: tuple[tuple[str, tuple[int, ...]], ...] = (
    ("Syn 1", (0,)),
    ("Syn 2", (1,)),
    ("Syn 3", (2,)),
    ("Syn [1-2]", (0, 1)),
    ("Syn [1-3]", (0, 1, 2)),
)
#: The paper's table of each object.
TABLE_NAMES: dict[str, str] = {"sphere": "Table I", "cube": "Table II"}

_COLUMN_LEGEND = (
    "P: paradigmatic hand with its own synergies, VE: virtual ellipsoid, VS: virtual sphere, "
    "JtJ: joint to joint, F: fingertip. Cells: minimum force-closure cost [1/N^2] (lower is "
    "better); -: no force closure with those synergies."
)
_FIG4_COLOURS = {
    "P": "tab:red",
    "VE": "tab:blue",
    "VS": "tab:orange",
    "JtJ": "tab:green",
    "F": "tab:purple",
}


# --------------------------------------------------------------------------------------------
# Parameters
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class QualityParameters:
    """Every parameter of the grasp-quality evaluation (SI units).

    Attributes
    ----------
    mu : float
        Friction coefficient (SynGrasp's 0.8).
    fmin, fmax : float
        Minimum normal and maximum contact force [N] (SynGrasp's 1 and 30).
    k : float
        Penalty margin of SGVcost [N] (SynGrasp's 0.01).
    Ks : float
        Contact stiffness [N/m]: SynGrasp's unit stiffness in mm, 1 N/mm = 1e3 N/m.
    Kq : float
        Joint stiffness [N m/rad]: SynGrasp's 1 N mm/rad = 1e-3 N m/rad.
    Kz : float
        Synergy stiffness [N m per synergy unit], as ``Kq``.
    solver : str
        Solver of the mapping's ``J_r^#`` (``pinv``, the paper's pseudo-inverse; ``dls``; ``qp``,
        whose synergy matrix is the DLS one).
    ik_solver : str
        Solver that places the contacts on the objects (``dls`` or ``pinv``).
    ik_tol : float
        Placement tolerance [m] on ``max |p* - p|``.
    ik_max_iter : int
        Placement iteration cap.
    face_margin : float
        Cube contacts are kept this fraction of the half side inside the face edges.
    move_object : bool
        Placement solves for the object's pose with the joints (the grasp nearest the start).
    length_scale : float
        Placement: object translation [m] that weighs like one radian of joint motion.
    """

    mu: float = 0.8
    fmin: float = 1.0
    fmax: float = 30.0
    k: float = 0.01
    Ks: float = 1e3
    Kq: float = 1e-3
    Kz: float = 1e-3
    solver: str = "pinv"
    ik_solver: str = "dls"
    ik_tol: float = 1e-9
    ik_max_iter: int = 500
    face_margin: float = 0.1
    move_object: bool = True
    length_scale: float = 0.05

    def __post_init__(self) -> None:
        for name in ("mu", "fmin", "fmax", "k", "Ks", "Kq", "Kz", "ik_tol", "length_scale"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise MappingError(f"quality parameter {name} must be a number > 0, got {value!r}")
        if self.fmax <= self.fmin:
            raise MappingError(f"fmax = {self.fmax:g} must exceed fmin = {self.fmin:g}")
        if not 0.0 <= self.face_margin < 1.0:
            raise MappingError(f"face_margin must be in [0, 1), got {self.face_margin!r}")
        if self.solver not in SOLVERS:
            raise MappingError(f"unknown solver {self.solver!r}; choose one of {SOLVERS}")
        if self.ik_solver not in ("dls", "pinv"):
            raise MappingError(f"ik_solver must be 'dls' or 'pinv', got {self.ik_solver!r}")
        if int(self.ik_max_iter) < 1:
            raise MappingError(f"ik_max_iter must be >= 1, got {self.ik_max_iter!r}")

    def grasp_kwargs(self) -> dict[str, float]:
        """Keyword arguments of :func:`synergy_kin.grasp.analyse_grasp`."""
        return {
            "Ks": self.Ks,
            "Kq": self.Kq,
            "Kz": self.Kz,
            "mu": self.mu,
            "fmin": self.fmin,
            "fmax": self.fmax,
            "k": self.k,
        }

    def as_dict(self) -> dict[str, Any]:
        """The parameters as a JSON-ready dictionary."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


_PARAMETER_DOC = {
    "mu": "friction coefficient",
    "fmin": "minimum normal contact force [N]",
    "fmax": "maximum contact force [N]",
    "k": "SGVcost penalty margin [N]",
    "Ks": "contact stiffness [N/m] (SynGrasp's 1 N/mm)",
    "Kq": "joint stiffness [N m/rad] (SynGrasp's 1 N mm/rad)",
    "Kz": "synergy stiffness [N m/unit] (SynGrasp's 1 N mm/unit)",
    "solver": "inverse J_r^# of the mapping",
    "ik_solver": "solver placing the contacts on the objects",
    "ik_tol": "placement tolerance [m]",
    "ik_max_iter": "placement iteration cap",
    "face_margin": "cube contacts kept this fraction of the half side inside the face edges",
    "move_object": "placement also solves for the object's pose (not its size)",
    "length_scale": "placement: object translation [m] weighing like 1 rad of joint motion",
}


# --------------------------------------------------------------------------------------------
# Synergies
# --------------------------------------------------------------------------------------------


def resolve_synergies(
    synergies: Any, hand: Hand, name: str | None = None
) -> tuple[FloatArray, FloatArray | None, str]:
    """The synergy matrix and mean posture of a basis for ``hand``, and a label for the report.

    Parameters
    ----------
    synergies
        ``None`` for :func:`synergy_kin.synergies.default_synergies`; a basis with ``for_hand``
        (whose result has ``S`` and ``mean``); a pair ``(S, mean)``; or a matrix ``S``
        (``hand.nq`` x nz, no mean posture).
    hand
        The human hand (rows of S in its joint order).
    name
        Label of the basis; default: the basis's ``name`` attribute, else a description.

    Returns
    -------
    S : ndarray, shape (nq, nz)
    mean : ndarray, shape (nq,), or None
    name : str
    """
    label = name
    if synergies is None:
        try:
            from synergy_kin.synergies import default_synergies
        except ImportError as exc:  # the module is optional at this layer
            raise SynergyError(
                f"the default synergy basis is unavailable ({exc}); pass synergies= a basis, "
                "a matrix or an (S, mean) pair"
            ) from None
        synergies = default_synergies()
        label = label or f"default_synergies() ({getattr(synergies, 'name', 'default')})"
    mean: Any = None
    if hasattr(synergies, "for_hand"):
        basis = synergies.for_hand(hand)
        S, mean = basis.S, basis.mean
        label = label or str(getattr(synergies, "name", type(synergies).__name__))
    elif isinstance(synergies, tuple) and len(synergies) == 2:
        S, mean = synergies
    else:
        S = synergies
    S = np.asarray(S, dtype=float)
    if S.ndim != 2 or S.shape[0] != hand.nq or S.shape[1] < 1 or not np.isfinite(S).all():
        raise SynergyError(
            f"synergy matrix has shape {S.shape}, expected finite ({hand.nq}, nz): one row per "
            f"joint of {hand.name}"
        )
    mean_arr = None
    if mean is not None:
        mean_arr = np.asarray(mean, dtype=float).reshape(-1)
        if mean_arr.shape != (hand.nq,) or not np.isfinite(mean_arr).all():
            raise SynergyError(
                f"mean posture has shape {mean_arr.shape}, expected finite ({hand.nq},)"
            )
    label = label or f"synergy matrix {S.shape[0]} x {S.shape[1]}"
    return S, mean_arr, label


# --------------------------------------------------------------------------------------------
# Objects
# --------------------------------------------------------------------------------------------


def _skew(v: FloatArray) -> FloatArray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def _rotation_matrix(w: FloatArray) -> FloatArray:
    """Rodrigues: the rotation by ``|w|`` [rad] about ``w``."""
    theta = float(np.linalg.norm(w))
    if theta < 1e-15:
        return np.eye(3)
    k = _skew(w / theta)
    return np.eye(3) + math.sin(theta) * k + (1.0 - math.cos(theta)) * (k @ k)


def _unit(v: FloatArray, what: str) -> FloatArray:
    n = float(np.linalg.norm(v))
    if not n > 1e-12:
        raise GeometryError(f"{what} has zero length; the contacts are degenerate")
    return v / n


@dataclass(frozen=True, eq=False)
class GraspObject:
    """A grasped sphere or cube. Arrays are read-only.

    Attributes
    ----------
    kind : str
        ``"sphere"`` or ``"cube"``.
    center : ndarray, (3,)
        Centre [m] in the hand's base frame.
    size : float
        Sphere radius or cube side [m].
    axes : ndarray, (3, 3)
        Cube axes ``d, u, v`` as columns (identity for a sphere). Face ``f`` has the outward
        normal ``+axes[:, f // 2]`` for even ``f`` and ``-axes[:, f // 2]`` for odd ``f``: face 0
        is the finger face, face 1 the thumb face.
    face_margin : float
        Fraction of the half side that face targets keep inside the edges.
    """

    kind: str
    center: FloatArray
    size: float
    axes: FloatArray
    face_margin: float = 0.0

    def __post_init__(self) -> None:
        if self.kind not in OBJECT_KINDS:
            raise GeometryError(f"unknown object {self.kind!r}; use one of {OBJECT_KINDS}")
        for name in ("center", "axes"):
            arr = np.array(getattr(self, name), dtype=float)
            arr.flags.writeable = False
            object.__setattr__(self, name, arr)
        if not (math.isfinite(self.size) and self.size > 0):
            raise GeometryError(f"object size must be > 0 m, got {self.size!r}")

    @property
    def half(self) -> float:
        """Half side of the cube, or radius of the sphere [m]."""
        return 0.5 * self.size if self.kind == "cube" else self.size

    def local(self, points: ArrayLike) -> FloatArray:
        """Coordinates of points (n, 3) along the object's axes, relative to its centre [m]."""
        return (np.asarray(points, dtype=float).reshape(-1, 3) - self.center) @ self.axes

    def outward_normal(self, face: int) -> FloatArray:
        """Outward unit normal of a cube face."""
        sign = 1.0 if face % 2 == 0 else -1.0
        return sign * self.axes[:, face // 2]

    def nearest_faces(self, points: ArrayLike) -> tuple[int, ...]:
        """The cube face nearest to each point (largest relative coordinate); -1 for a sphere."""
        loc = self.local(points)
        if self.kind == "sphere":
            return tuple(-1 for _ in loc)
        axis = np.argmax(np.abs(loc), axis=1)
        neg = loc[np.arange(len(loc)), axis] < 0
        return tuple(int(2 * a + n) for a, n in zip(axis, neg, strict=True))

    def surface_points(self, points: ArrayLike, faces: Sequence[int] | None = None) -> FloatArray:
        """The target of each point on the surface [m].

        Sphere: the radial projection. Cube: the projection on the point's face (``faces``,
        default the nearest), its other two coordinates kept ``face_margin`` of the half side
        inside the edges.
        """
        return self.targets(points, faces)[0]

    def targets(
        self, points: ArrayLike, faces: Sequence[int] | None = None
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """Surface targets (:meth:`surface_points`) and their derivatives.

        Returns
        -------
        targets : ndarray, (n, 3)
        d_point : ndarray, (n, 3, 3)
            d target_i / d p_i.
        d_center : ndarray, (n, 3, 3)
            d target_i / d centre (the object translated).
        d_rotation : ndarray, (n, 3, 3)
            d target_i / d omega for the object rotated by ``omega`` about its centre (zero for
            a sphere).
        """
        pts = np.asarray(points, dtype=float).reshape(-1, 3)
        n = pts.shape[0]
        eye = np.eye(3)
        d_rot = np.zeros((n, 3, 3))
        if self.kind == "sphere":
            rel = pts - self.center
            dist = np.linalg.norm(rel, axis=1)
            if np.any(dist <= 1e-12):
                raise GeometryError("a contact sits at the sphere's centre; no radial direction")
            u = rel / dist[:, None]
            d_pt = (self.size / dist)[:, None, None] * (eye - u[:, :, None] * u[:, None, :])
            return self.center + self.size * u, d_pt, eye - d_pt, d_rot
        faces = self.nearest_faces(pts) if faces is None else tuple(int(f) for f in faces)
        if len(faces) != n or any(not 0 <= f < 6 for f in faces):
            raise GeometryError(f"give one cube face (0..5) per point, got {faces}")
        loc = self.local(pts)
        inner = self.half * (1.0 - self.face_margin)
        m = np.clip(loc, -inner, inner)
        free = (np.abs(loc) < inner).astype(float)
        for i, f in enumerate(faces):
            m[i, f // 2] = self.half if f % 2 == 0 else -self.half
            free[i, f // 2] = 0.0
        tgt = self.center + m @ self.axes.T
        d_pt = np.einsum("ak,ik,bk->iab", self.axes, free, self.axes)
        for i in range(n):
            d_rot[i] = -_skew(self.axes @ m[i]) + d_pt[i] @ _skew(pts[i] - self.center)
        return tgt, d_pt, eye - d_pt, d_rot

    def moved(self, translation: ArrayLike, rotation: ArrayLike | None = None) -> GraspObject:
        """The object translated [m] and rotated by a rotation vector [rad] about its centre."""
        axes = self.axes
        if rotation is not None and self.kind == "cube":
            axes = _rotation_matrix(np.asarray(rotation, dtype=float)) @ axes
        return GraspObject(
            self.kind,
            self.center + np.asarray(translation, dtype=float),
            self.size,
            axes,
            self.face_margin,
        )

    def inward_normals(self, points: ArrayLike, faces: Sequence[int] | None = None) -> FloatArray:
        """Unit contact normals into the object at surface points (n, 3)."""
        pts = np.asarray(points, dtype=float).reshape(-1, 3)
        if self.kind == "sphere":
            rel = self.center - pts
            return rel / np.linalg.norm(rel, axis=1)[:, None]
        faces = self.nearest_faces(pts) if faces is None else faces
        return np.array([-self.outward_normal(f) for f in faces])

    def signed_distance(self, points: ArrayLike) -> FloatArray:
        """Signed distance of points to the surface [m] (negative inside)."""
        pts = np.asarray(points, dtype=float).reshape(-1, 3)
        if self.kind == "sphere":
            return np.linalg.norm(pts - self.center, axis=1) - self.size
        q = np.abs(self.local(pts)) - self.half
        outside = np.linalg.norm(np.maximum(q, 0.0), axis=1)
        return outside + np.minimum(q.max(axis=1), 0.0)

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready description."""
        out: dict[str, Any] = {"kind": self.kind, "center_m": self.center.tolist()}
        if self.kind == "sphere":
            out["radius_m"] = self.size
        else:
            out["side_m"] = self.size
            out["axes_columns_d_u_v"] = self.axes.tolist()
        return out


def _sphere_object(points: FloatArray, radius: float | None = None) -> GraspObject:
    centre, r = min_enclosing_sphere(points)
    return GraspObject("sphere", centre, float(r if radius is None else radius), np.eye(3))


def _cube_object(
    points: FloatArray, thumb: Sequence[bool], side: float | None, margin: float
) -> tuple[GraspObject, tuple[int, ...]]:
    """The cube recipe of the module docstring on one hand's contacts."""
    thumb_mask = np.asarray(thumb, dtype=bool)
    if thumb_mask.all() or not thumb_mask.any():
        raise GeometryError(
            "a cube grasp needs opposing contacts: at least one thumb contact and one other"
        )
    t = points[thumb_mask].mean(axis=0)
    fingers = points[~thumb_mask]
    f = fingers.mean(axis=0)
    d = _unit(f - t, "thumb-to-fingers axis")
    spread = fingers[-1] - fingers[0] if len(fingers) > 1 else np.cross(d, [0.0, 0.0, 1.0])
    if np.linalg.norm(spread - (spread @ d) * d) < 1e-9:
        spread = np.cross(d, [1.0, 0.0, 0.0])
    u = _unit(spread - (spread @ d) * d, "finger spread axis")
    v = np.cross(d, u)
    axes = np.column_stack([d, u, v])
    s = float(np.linalg.norm(f - t)) if side is None else float(side)
    loc = (points - f) @ axes
    lateral = 0.5 * (loc[:, 1:].min(axis=0) + loc[:, 1:].max(axis=0))
    centre = f + axes @ np.array([-0.5 * s, lateral[0], lateral[1]])
    faces = tuple(1 if is_thumb else 0 for is_thumb in thumb_mask)
    return GraspObject("cube", centre, s, axes, margin), faces


# --------------------------------------------------------------------------------------------
# Placing contacts on an object
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class Placement:
    """Result of :func:`place_points_on_object`.

    Attributes
    ----------
    q : ndarray, (nq,)
        Configuration reached [rad], within the joint limits.
    object : GraspObject
        The object at its final pose (moved only with ``move_object``).
    residual : float
        ``max_i |p*_i - p_i|`` at ``q`` [m].
    iterations : int
        Solver steps taken.
    """

    q: FloatArray
    object: GraspObject
    residual: float
    iterations: int


def place_points_on_object(
    hand: Hand,
    q0: ArrayLike,
    obj: GraspObject,
    faces: Sequence[int] | None = None,
    *,
    solver: str | Solver = "dls",
    tol: float = 1e-9,
    max_iter: int = 500,
    move_object: bool = True,
    length_scale: float = 0.05,
) -> Placement:
    """Drive the hand's reference points onto the object's surface with a library solver.

    Gauss-Newton on the residuals ``e_i = p*_i - p_i`` (``p*_i`` the surface target of point i,
    :meth:`GraspObject.targets`, recomputed at every step): each step solves
    ``[de/dq, de/dpose] dx = -e`` with the solver (damped least squares by default, rank-aware)
    and clips ``q`` to the joint limits. With ``move_object`` the object's pose (translation, and
    rotation for a cube; never its size) is solved for together with the joints, translations
    measured in units of ``length_scale`` so that moving the object by that length weighs like
    one radian of joint motion: the grasp of the object nearest to the start. Without it only the
    joints move.

    Parameters
    ----------
    hand : Hand
        The hand; its reference points are the contacts.
    q0 : array_like, shape (nq,)
        Start configuration [rad] (clipped to the limits).
    obj : GraspObject
        The object at its initial pose.
    faces : sequence of int, optional
        Cube face of each point; default the nearest face at each step.
    solver : str or Solver
        A :mod:`synergy_kin.solvers` solver (default DLS).
    tol : float
        Stop when ``max_i |p*_i - p_i| <= tol`` [m].
    max_iter : int
        Iteration cap.
    move_object : bool
        Solve for the object's pose too (default).
    length_scale : float
        Translation unit of the object's pose [m].

    Returns
    -------
    Placement
    """
    slv = make_solver(solver)
    q = hand.clip(hand.as_configuration(q0, what="placement start"))
    nq, n = hand.nq, hand.n_points
    n_pose = (6 if obj.kind == "cube" else 3) if move_object else 0
    eye = np.eye(3)
    residual, it = math.inf, 0
    for it in range(int(max_iter) + 1):
        p, J = hand.kinematics(q, check=False)
        tgt, d_pt, d_c, d_w = obj.targets(p, faces)
        err = tgt - p
        residual = float(np.linalg.norm(err, axis=1).max())
        if residual <= tol or it == max_iter:
            break
        jac = np.zeros((3 * n, nq + n_pose))
        for i in range(n):
            rows = slice(3 * i, 3 * i + 3)
            jac[rows, :nq] = (d_pt[i] - eye) @ J[rows]
            if n_pose:
                jac[rows, nq : nq + 3] = length_scale * d_c[i]
            if n_pose == 6:
                jac[rows, nq + 3 :] = d_w[i]
        rank = int(np.linalg.matrix_rank(jac))
        # the residual is linear in the step to first order: e + jac dx = 0
        dx = slv.solve(jac, -err.reshape(-1), None, None, None, rank)
        q = hand.clip(q + dx[:nq])
        if n_pose:
            obj = obj.moved(length_scale * dx[nq : nq + 3], dx[nq + 3 :] if n_pose == 6 else None)
    return Placement(q, obj, residual, it)


# --------------------------------------------------------------------------------------------
# Set-ups
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class HandGrasp:
    """One hand grasping its object. Arrays are read-only.

    Attributes
    ----------
    hand : str
        Hand name.
    points : tuple of str
        Contact frames (the hand's reference points), in contact order.
    joint_names : tuple of str
    q_start : ndarray, (nq,)
        Configuration before placement [rad].
    q : ndarray, (nq,)
        Grasp configuration [rad].
    contacts : ndarray, (n, 3)
        Contact points at ``q`` [m], hand base frame.
    normals : ndarray, (n, 3)
        Inward unit contact normals.
    faces : tuple of int
        Cube face of each contact (-1 on a sphere).
    object : GraspObject
    residual : float
        Placement residual ``max |p* - p|`` [m].
    surface_distance : float
        ``max |signed distance|`` of the contacts to the object surface [m].
    iterations : int
        Placement solver steps.
    limit_margin : float
        Smallest distance of ``q`` to a joint limit [rad] (>= 0: within the limits).
    """

    hand: str
    points: tuple[str, ...]
    joint_names: tuple[str, ...]
    q_start: FloatArray
    q: FloatArray
    contacts: FloatArray
    normals: FloatArray
    faces: tuple[int, ...]
    object: GraspObject
    residual: float
    surface_distance: float
    iterations: int
    limit_margin: float

    def __post_init__(self) -> None:
        for name in ("q_start", "q", "contacts", "normals"):
            arr = np.array(getattr(self, name), dtype=float)
            arr.flags.writeable = False
            object.__setattr__(self, name, arr)

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready description (configurations in the hand's joint order)."""
        return {
            "hand": self.hand,
            "contacts": list(self.points),
            "joint_names": list(self.joint_names),
            "q_start_rad": self.q_start.tolist(),
            "q_grasp_rad": self.q.tolist(),
            "contact_points_m": self.contacts.tolist(),
            "inward_normals": self.normals.tolist(),
            "faces": list(self.faces),
            "object": self.object.as_dict(),
            "placement_residual_m": self.residual,
            "surface_distance_m": self.surface_distance,
            "placement_iterations": self.iterations,
            "joint_limit_margin_rad": self.limit_margin,
        }


@dataclass(frozen=True, eq=False)
class GraspSetup:
    """The paradigmatic hand and a robot hand grasping the same kind of object.

    Attributes
    ----------
    kind : str
        ``"sphere"`` or ``"cube"``.
    human, robot : HandGrasp
    k_sc : float
        ``r_r / r_h`` of the contacts' minimum enclosing spheres at the start configurations;
        the robot object is the human one scaled by it, and the mapping uses it.
    k_sc_grasp : float
        The same ratio at the grasp configurations (for reference).
    pairs : tuple of int
        Human contact index of each robot contact (the fingertip baseline's pairing).
    axis_angle : float
        Cube: angle [deg] between the human and robot thumb axes in the common hand frame;
        NaN for a sphere.
    synergy_name : str
        Label of the synergy basis whose mean posture started the human hand.
    human_hand, robot_hand : Hand
        The hands, their reference points set to the contacts.
    """

    kind: str
    human: HandGrasp
    robot: HandGrasp
    k_sc: float
    k_sc_grasp: float
    pairs: tuple[int, ...]
    axis_angle: float
    synergy_name: str
    human_hand: Hand = field(repr=False)
    robot_hand: Hand = field(repr=False)

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready description."""
        return {
            "object": self.kind,
            "k_sc": self.k_sc,
            "k_sc_at_grasp": self.k_sc_grasp,
            "robot_to_human_contact_pairs": [
                [self.robot.points[i], self.human.points[j]] for i, j in enumerate(self.pairs)
            ],
            "thumb_axis_angle_deg": None if math.isnan(self.axis_angle) else self.axis_angle,
            "synergies": self.synergy_name,
            "human": self.human.as_dict(),
            "robot": self.robot.as_dict(),
        }


def _load(hand: str | Hand, points: Sequence[str]) -> Hand:
    if isinstance(hand, Hand):
        hand.set_reference_points(list(points))
        return hand
    return load_hand(hand, reference_points=list(points))


def _hand_grasp(
    hand: Hand,
    q_start: FloatArray,
    obj: GraspObject,
    faces: tuple[int, ...],
    params: QualityParameters,
) -> HandGrasp:
    cube_faces = faces if obj.kind == "cube" else None
    placed = place_points_on_object(
        hand,
        q_start,
        obj,
        cube_faces,
        solver=params.ik_solver,
        tol=params.ik_tol,
        max_iter=params.ik_max_iter,
        move_object=params.move_object,
        length_scale=params.length_scale,
    )
    q, obj = placed.q, placed.object
    residual, iterations = placed.residual, placed.iterations
    p = hand.positions(q)
    margin = float(np.min(np.minimum(q - hand.lower, hand.upper - q)))
    return HandGrasp(
        hand=hand.name,
        points=hand.point_names,
        joint_names=hand.joint_names,
        q_start=q_start,
        q=q,
        contacts=p,
        normals=obj.inward_normals(p, cube_faces),
        faces=faces,
        object=obj,
        residual=residual,
        surface_distance=float(np.abs(obj.signed_distance(p)).max()),
        iterations=iterations,
        limit_margin=margin,
    )


def _pairs(human: Hand, robot: Hand, S: FloatArray) -> tuple[int, ...]:
    """The fingertip baseline's pairing (robot contact -> human contact), from the Mapper."""
    mapper = Mapper(human, robot, "fingertip", "pinv", S[:, :1], human_q0=human.start)
    assert mapper.point_pairs is not None
    return tuple(int(i) for i in mapper.point_pairs)


def grasp_setup(
    robot: str | Hand,
    kind: str,
    *,
    synergies: Any = None,
    synergy_name: str | None = None,
    params: QualityParameters | None = None,
    human: str | Hand = HUMAN_HAND,
    human_contacts: Sequence[str] = HUMAN_CONTACTS,
    robot_contacts: Sequence[str] | None = None,
    human_q0: ArrayLike | None = None,
    robot_q0: ArrayLike | None = None,
) -> GraspSetup:
    """Build the grasp of a sphere or a cube by the paradigmatic hand and a robot hand.

    See the module docstring for the construction.

    Parameters
    ----------
    robot : str or Hand
        Robot hand (built-in name or Hand; a Hand's reference points are replaced).
    kind : str
        ``"sphere"`` or ``"cube"``.
    synergies
        Synergy basis (see :func:`resolve_synergies`); its mean posture starts the human hand.
    synergy_name : str, optional
        Label of the basis.
    params : QualityParameters, optional
        Placement options (``ik_*``, ``face_margin``).
    human : str or Hand
        The human hand (default the paradigmatic hand).
    human_contacts : sequence of str
        Human contact frames; the first is the thumb (opposing digit).
    robot_contacts : sequence of str, optional
        Robot contact frames; default :data:`ROBOT_CONTACTS`, else the robot's reference points.
    human_q0, robot_q0 : array_like, optional
        Start configurations [rad]; default the basis mean posture (else the human's start) and
        the robot's start.

    Returns
    -------
    GraspSetup
    """
    if kind not in OBJECT_KINDS:
        raise MappingError(f"unknown object {kind!r}; choose one of {', '.join(OBJECT_KINDS)}")
    params = params or QualityParameters()
    h = _load(human, human_contacts)
    if robot_contacts is None:
        name = robot.name if isinstance(robot, Hand) else str(robot)
        robot_contacts = ROBOT_CONTACTS.get(name) or (
            robot.point_names if isinstance(robot, Hand) else load_hand(name).point_names
        )
    r = _load(robot, robot_contacts)
    S, mean, label = resolve_synergies(synergies, h, synergy_name)
    if human_q0 is None:
        human_q0 = mean if mean is not None else h.start
    qh0 = h.clip(h.as_configuration(human_q0, what="human start"))
    qr0 = r.clip(r.as_configuration(r.start if robot_q0 is None else robot_q0, what="robot start"))
    ph0, pr0 = h.positions(qh0), r.positions(qr0)
    r_h = min_enclosing_sphere(ph0)[1]
    r_r = min_enclosing_sphere(pr0)[1]
    k_sc = r_r / r_h
    pairs = _pairs(h, r, S)
    human_thumb = [i == 0 for i in range(h.n_points)]
    robot_thumb = [human_thumb[j] for j in pairs]

    if kind == "sphere":
        obj_h = _sphere_object(ph0)
        obj_r = _sphere_object(pr0, k_sc * obj_h.size)
        faces_h = tuple(-1 for _ in range(h.n_points))
        faces_r = tuple(-1 for _ in range(r.n_points))
        angle = math.nan
    else:
        obj_h, faces_h = _cube_object(ph0, human_thumb, None, params.face_margin)
        obj_r, faces_r = _cube_object(pr0, robot_thumb, k_sc * obj_h.size, params.face_margin)
        d_h = h.hand_frame @ obj_h.axes[:, 0]
        d_r = r.hand_frame @ obj_r.axes[:, 0]
        angle = math.degrees(math.acos(float(np.clip(d_h @ d_r, -1.0, 1.0))))
    grasp_h = _hand_grasp(h, qh0, obj_h, faces_h, params)
    grasp_r = _hand_grasp(r, qr0, obj_r, faces_r, params)
    k_grasp = min_enclosing_sphere(grasp_r.contacts)[1] / min_enclosing_sphere(grasp_h.contacts)[1]
    return GraspSetup(
        kind=kind,
        human=grasp_h,
        robot=grasp_r,
        k_sc=float(k_sc),
        k_sc_grasp=float(k_grasp),
        pairs=pairs,
        axis_angle=angle,
        synergy_name=label,
        human_hand=h,
        robot_hand=r,
    )


# --------------------------------------------------------------------------------------------
# Grasp analysis
# --------------------------------------------------------------------------------------------


def analyse_hand_grasp(
    grasp: HandGrasp,
    hand: Hand,
    S: ArrayLike,
    synergies: Sequence[int] | None = None,
    params: QualityParameters | None = None,
    contacts: Sequence[int] | None = None,
) -> GraspAnalysis:
    """:func:`synergy_kin.grasp.analyse_grasp` of one hand's grasp with a synergy matrix.

    Parameters
    ----------
    grasp : HandGrasp
    hand : Hand
        The same hand, reference points = ``grasp.points``.
    S : array_like, shape (nq, nz)
        Synergy matrix of this hand (its own, or mapped).
    synergies : sequence of int, optional
        0-based columns of ``S`` to actuate; default all.
    params : QualityParameters, optional
    contacts : sequence of int, optional
        Subset of the grasp's contacts (0-based); default all.

    Returns
    -------
    GraspAnalysis
    """
    params = params or QualityParameters()
    idx = list(range(len(grasp.points))) if contacts is None else [int(i) for i in contacts]
    p, jac = hand.kinematics(grasp.q)
    J = contact_jacobian(jac, idx)
    return analyse_grasp(
        J,
        p[idx],
        grasp.object.center,
        grasp.normals[idx],
        S,
        synergies,
        **params.grasp_kwargs(),
    )


def mapped_synergy_matrices(
    setup: GraspSetup,
    S_h: ArrayLike,
    *,
    solver: str = "pinv",
    k_sc: float | None = None,
    methods: Sequence[str] = COLUMNS,
) -> dict[str, FloatArray]:
    """The synergy matrix of each column at the grasp configurations.

    ``P`` is ``S_h`` itself (human nq x nz); the others are the robot's ``S_r`` (robot nq x nz)
    of :meth:`synergy_kin.Mapper.synergy_matrix` for the column's method, with both hands'
    contacts as reference points and the set-up's ``k_sc`` (or ``k_sc``).
    """
    S = np.asarray(S_h, dtype=float)
    out: dict[str, FloatArray] = {}
    for col in methods:
        if col == "P":
            out[col] = S.copy()
            continue
        if col not in COLUMN_METHODS:
            raise MappingError(f"unknown column {col!r}; use {', '.join(COLUMNS)}")
        mapper = Mapper(
            setup.human_hand,
            setup.robot_hand,
            COLUMN_METHODS[col],
            solver,
            S,
            human_q0=setup.human.q,
            robot_q0=setup.robot.q,
            k_sc=setup.k_sc if k_sc is None else k_sc,
        )
        out[col] = mapper.synergy_matrix()
    return out


@dataclass(frozen=True)
class QualityCell:
    """One cell of a quality table.

    Attributes
    ----------
    row, column : str
    synergies : tuple of int
        1-based synergy numbers.
    force_closure : bool
    cost : float
        Minimum force-closure cost [1/N^2] over the controllable internal forces (reported in
        the table only with force closure).
    internal_forces : int
        Dimension of the controllable internal forces (columns of E).
    converged : bool
        Whether the optimiser's stopping test was met.
    """

    row: str
    column: str
    synergies: tuple[int, ...]
    force_closure: bool
    cost: float
    internal_forces: int
    converged: bool

    @property
    def value(self) -> float | None:
        """The table value: the cost with force closure, else None."""
        return self.cost if self.force_closure else None

    @property
    def text(self) -> str:
        """The table text: the cost to 3 significant digits, or ``-``."""
        return f"{self.cost:.3g}" if self.force_closure else "-"


@dataclass(frozen=True, eq=False)
class QualityTable:
    """Grasp quality of one robot hand and object, rows x columns.

    Attributes
    ----------
    kind : str
        Object.
    robot : str
        Robot hand.
    setup : GraspSetup
    rows : tuple of str
    columns : tuple of str
    cells : tuple of tuple of QualityCell
        ``cells[i][j]`` is row i, column j.
    synergy_matrices : dict of str to ndarray
        The matrix of each column (:func:`mapped_synergy_matrices`).
    """

    kind: str
    robot: str
    setup: GraspSetup
    rows: tuple[str, ...]
    columns: tuple[str, ...]
    cells: tuple[tuple[QualityCell, ...], ...]
    synergy_matrices: dict[str, FloatArray] = field(repr=False)

    def cell(self, row: str, column: str) -> QualityCell:
        """The cell of a row label and a column name."""
        return self.cells[self.rows.index(row)][self.columns.index(column)]

    def value(self, row: str, column: str) -> float | None:
        """The cost with force closure, else None."""
        return self.cell(row, column).value

    def markdown(self) -> str:
        """The table as Markdown."""
        lines = [
            "| Synergies | " + " | ".join(self.columns) + " |",
            "|---|" + "---:|" * len(self.columns),
        ]
        for label, row in zip(self.rows, self.cells, strict=True):
            lines.append(f"| {label} | " + " | ".join(c.text for c in row) + " |")
        return "\n".join(lines)


@dataclass(frozen=True, eq=False)
class QualityResults:
    """Tables I (sphere) and II (cube) for each robot hand, with every parameter.

    Attributes
    ----------
    tables : tuple of QualityTable
    params : QualityParameters
    synergy_name : str
    n_synergies : int
        Columns of the basis.
    elapsed : float
        Computation time [s].
    """

    tables: tuple[QualityTable, ...]
    params: QualityParameters
    synergy_name: str
    n_synergies: int
    elapsed: float

    def table(self, robot: str, kind: str) -> QualityTable:
        """The table of a robot hand and an object."""
        for t in self.tables:
            if t.robot == robot and t.kind == kind:
                return t
        raise MappingError(f"no table for robot {robot!r} and object {kind!r}")


def quality_table(
    setup: GraspSetup,
    S_h: ArrayLike,
    params: QualityParameters | None = None,
    *,
    rows: Sequence[tuple[str, Sequence[int]]] = ROWS,
    columns: Sequence[str] = COLUMNS,
) -> QualityTable:
    """Grasp quality of a set-up for every synergy subset (rows) and mapping (columns).

    Parameters
    ----------
    setup : GraspSetup
    S_h : array_like, shape (human nq, nz)
        The paradigmatic hand's synergy matrix.
    params : QualityParameters, optional
    rows : sequence of (label, subset)
        Subsets as 0-based synergy columns; default :data:`ROWS`.
    columns : sequence of str
        Default :data:`COLUMNS`.

    Returns
    -------
    QualityTable
    """
    params = params or QualityParameters()
    mats = mapped_synergy_matrices(setup, S_h, solver=params.solver, methods=columns)
    cells = []
    for label, subset in rows:
        line = []
        for col in columns:
            grasp, hand = (
                (setup.human, setup.human_hand) if col == "P" else (setup.robot, setup.robot_hand)
            )
            res = analyse_hand_grasp(grasp, hand, mats[col], list(subset), params)
            line.append(
                QualityCell(
                    row=label,
                    column=col,
                    synergies=tuple(int(i) + 1 for i in subset),
                    force_closure=res.force_closure,
                    cost=float(res.cost),
                    internal_forces=int(res.E.shape[1]),
                    converged=res.optimum.converged,
                )
            )
        cells.append(tuple(line))
    return QualityTable(
        kind=setup.kind,
        robot=setup.robot.hand,
        setup=setup,
        rows=tuple(label for label, _ in rows),
        columns=tuple(columns),
        cells=tuple(cells),
        synergy_matrices=mats,
    )


def _prepare(
    params: QualityParameters | None, solver: str | None, synergies: Any, synergy_name: str | None
) -> tuple[QualityParameters, Hand, np.ndarray, np.ndarray | None, str]:
    """The parameters (with a solver override), the human hand on its contacts, its synergies."""
    params = params or QualityParameters()
    if solver is not None:
        params = _replace(params, solver=solver)
    human = load_hand(HUMAN_HAND, reference_points=list(HUMAN_CONTACTS))
    S_h, mean, label = resolve_synergies(synergies, human, synergy_name)
    return params, human, S_h, mean, label


def quality_tables(
    *,
    robots: Sequence[str | Hand] = ("modular", "dlr_hit2"),
    objects: Sequence[str] = OBJECT_KINDS,
    synergies: Any = None,
    synergy_name: str | None = None,
    params: QualityParameters | None = None,
    solver: str | None = None,
) -> QualityResults:
    """Tables I (sphere) and II (cube) of the paper for each robot hand.

    Parameters
    ----------
    robots : sequence of str or Hand
        Robot hands (default the modular and DLR/HIT II hands).
    objects : sequence of str
        Objects (default sphere and cube).
    synergies
        Synergy basis (:func:`resolve_synergies`; default ``default_synergies()``).
    synergy_name : str, optional
        Label of the basis in the report.
    params : QualityParameters, optional
        Default: SynGrasp's parameters (see the class).
    solver : str, optional
        Overrides ``params.solver``.

    Returns
    -------
    QualityResults
    """
    start = time.perf_counter()
    params, human, S_h, mean, label = _prepare(params, solver, synergies, synergy_name)
    basis = (S_h, mean)
    tables = []
    for robot in robots:
        for kind in objects:
            setup = grasp_setup(
                robot, kind, synergies=basis, synergy_name=label, params=params, human=human
            )
            tables.append(quality_table(setup, S_h, params))
    return QualityResults(
        tables=tuple(tables),
        params=params,
        synergy_name=label,
        n_synergies=int(S_h.shape[1]),
        elapsed=time.perf_counter() - start,
    )


def _replace(params: QualityParameters, **changes: Any) -> QualityParameters:
    values = params.as_dict()
    values.update(changes)
    return QualityParameters(**values)


# --------------------------------------------------------------------------------------------
# Rigid-body motion (Fig. 4)
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class RigidBodyRun:
    """The rigid-body experiment on one robot hand.

    Attributes
    ----------
    robot : str
    setup : GraspSetup
        The sphere set-up whose grasp configurations start the motion.
    human_contacts : tuple of str
        Human contacts of the rigid-body analysis (those paired with the robot's contacts); the
        mapping's human reference points.
    synergy_indices : tuple of int
        0-based synergies used (the first ``3 n - 5`` for n contacts).
    zdot : ndarray, (nz,)
        The constant synergy rate, a basis vector of ``null(P)`` scaled as documented.
    null_dim : int
        Dimension of ``null(P)``.
    force_change : float
        ``|P zdot| / (|P| |zdot|)``: relative contact-force change rate (0 for a rigid motion).
    twist : ndarray, (6,)
        ``V zdot``: first-order human object velocity [m/s] and angular velocity [rad/s] (base).
    t : ndarray, (T,)
        Sample times [s].
    paths : dict of str to ndarray (T, 3)
        Virtual-ellipsoid centre displacement from the start in the common hand frame [m]: ``P``
        the human's, then each mapping's robot.
    rms : dict of str to float
        RMS over the samples of ``|path - paths["P"]|`` [m] per mapping.
    final_error : dict of str to float
        ``|path - paths["P"]|`` at the end [m].
    rms_own_object : dict of str to float
        RMS deviation [m] measured on each method's own virtual objects as the Mapper records
        them: the same as ``rms`` except for VS, whose robot and human *sphere* centres are
        compared (VS imposes the sphere's motion, not the ellipsoid's).
    rotation_rms : dict of str to float
        RMS over the samples of the angle [rad] between the robot's and the human's rotation
        from the start (each the best rigid fit of its reference points, Kabsch, in the common
        hand frame): the part of the rigid motion a centre path cannot show.
    human_nonrigidity : float
        Largest RMS residual [m] of the human contacts from their best rigid fit to the start
        along the run: how rigid the constant-``zdot`` motion stays (exactly rigid only at first
        order, since ``null(P)`` turns as the hand moves).
    limit_excess : dict of str to float
        Largest joint-limit violation along the robot's run [rad] (the pinv and dls solvers do
        not enforce limits); 0 when none.
    """

    robot: str
    setup: GraspSetup
    human_contacts: tuple[str, ...]
    synergy_indices: tuple[int, ...]
    zdot: FloatArray
    null_dim: int
    force_change: float
    twist: FloatArray
    t: FloatArray
    paths: dict[str, FloatArray] = field(repr=False)
    rms: dict[str, float]
    final_error: dict[str, float]
    rms_own_object: dict[str, float]
    rotation_rms: dict[str, float]
    human_nonrigidity: float
    limit_excess: dict[str, float]

    @property
    def travel(self) -> float:
        """Path length of the human object centre [m]."""
        return float(np.linalg.norm(np.diff(self.paths["P"], axis=0), axis=1).sum())


@dataclass(frozen=True, eq=False)
class RigidBodyResults:
    """Fig. 4: one run per robot hand, with the experiment's parameters.

    Attributes
    ----------
    runs : tuple of RigidBodyRun
    solver : str
    duration, dt : float
        Run length and step [s].
    tip_travel : float
        First-order displacement of the fastest human contact over the run [m] (sets |zdot|).
    k_sc : float
        Scaling factor of the mapping (1, as in the paper).
    synergy_name : str
    elapsed : float
        Computation time [s].
    """

    runs: tuple[RigidBodyRun, ...]
    solver: str
    duration: float
    dt: float
    tip_travel: float
    k_sc: float
    synergy_name: str
    elapsed: float

    def run(self, robot: str) -> RigidBodyRun:
        """The run of a robot hand."""
        for r in self.runs:
            if r.robot == robot:
                return r
        raise MappingError(f"no rigid-body run for robot {robot!r}")


def _rigid_fit(p0: FloatArray, p: FloatArray) -> tuple[FloatArray, float]:
    """Best rotation R with ``p ~ R p0 + t`` (Kabsch) and the RMS residual [m]."""
    a = p0 - p0.mean(axis=0)
    b = p - p.mean(axis=0)
    u, _, vt = np.linalg.svd(b.T @ a)
    d = np.sign(np.linalg.det(u @ vt)) or 1.0
    R = u @ np.diag([1.0, 1.0, d]) @ vt
    return R, float(np.sqrt(np.mean(np.sum((a @ R.T - b) ** 2, axis=1))))


def _angle(R: FloatArray) -> float:
    """Rotation angle of a rotation matrix [rad]."""
    return math.acos(float(np.clip(0.5 * (np.trace(R) - 1.0), -1.0, 1.0)))


def _ellipsoid_centres(points: FloatArray) -> FloatArray:
    """Virtual-ellipsoid centre of each sample of reference points (T, n, 3), warm-started."""
    out = np.empty((points.shape[0], 3))
    prev = None
    for i, p in enumerate(points):
        prev = fit_ellipsoid(p, prev)
        out[i] = prev.center
    return out


def rigid_body_experiment(
    *,
    robots: Sequence[str | Hand] = ("modular", "dlr_hit2"),
    synergies: Any = None,
    synergy_name: str | None = None,
    params: QualityParameters | None = None,
    solver: str | None = None,
    methods: Sequence[str] = ("VE", "VS", "JtJ", "F"),
    n_synergies: int | None = None,
    duration: float = 1.0,
    dt: float = 0.01,
    tip_travel: float = 0.01,
    k_sc: float = 1.0,
) -> RigidBodyResults:
    """Fig. 4: map a rigid-body motion of the paradigmatic hand's grasp onto the robots.

    For each robot: the sphere set-up (:func:`grasp_setup`) gives both grasp configurations. The
    human contacts are those paired with the robot's contacts (thumb, index, middle for the
    modular hand; thumb..ring for the DLR/HIT II hand), the synergies the first ``3 n - 5``
    (the fewest whose contact-force map ``P`` has a null space: 4 for 3 contacts, 7 for 4, as in
    the paper). ``zdot`` is the basis vector of ``null(P)`` (:func:`synergy_kin.rigid_body_motions`;
    its largest entry made positive), scaled so that the fastest human contact moves
    ``tip_travel`` over ``duration`` at first order. Every mapping runs from the grasp
    configurations with constant ``zdot`` and the fixed ``k_sc`` (:meth:`synergy_kin.Mapper.run`);
    the virtual-ellipsoid centre of each hand's reference points is recorded as a displacement
    from the start in the common hand frame (``Hand.hand_frame``).

    Parameters
    ----------
    robots : sequence of str or Hand
    synergies, synergy_name
        As :func:`quality_tables`.
    params : QualityParameters, optional
        Grasp and placement parameters (stiffnesses for ``P``; ``solver`` of the mapping).
    solver : str, optional
        Overrides ``params.solver``.
    methods : sequence of str
        Mapped columns to run.
    n_synergies : int, optional
        Synergies to use; default ``3 n - 5``.
    duration, dt : float
        Run length and step [s].
    tip_travel : float
        First-order displacement of the fastest human contact [m].
    k_sc : float
        Scaling factor of the mapping (the paper uses 1).

    Returns
    -------
    RigidBodyResults
    """
    start = time.perf_counter()
    params, human_all, S_all, mean, label = _prepare(params, solver, synergies, synergy_name)
    runs = []
    for robot in robots:
        setup = grasp_setup(
            robot,
            "sphere",
            synergies=(S_all, mean),
            synergy_name=label,
            params=params,
            human=load_hand(HUMAN_HAND, reference_points=list(HUMAN_CONTACTS)),
        )
        used = sorted(set(setup.pairs))
        contacts = tuple(setup.human.points[i] for i in used)
        n = len(used)
        nz = 3 * n - 5 if n_synergies is None else int(n_synergies)
        if not 1 <= nz <= S_all.shape[1]:
            raise SynergyError(f"{nz} synergies requested, the basis has {S_all.shape[1]}")
        cols = tuple(range(nz))
        ana = analyse_hand_grasp(setup.human, setup.human_hand, S_all, cols, params, used)
        rb = rigid_body_motions(ana.maps)
        if rb.dz.shape[1] == 0:
            raise MappingError(
                f"the human grasp with {n} contacts and {nz} synergies has no rigid-body motion "
                "(null(P) is empty); use more synergies"
            )
        dz = rb.dz[:, 0].copy()
        if dz[np.argmax(np.abs(dz))] < 0:
            dz = -dz
        tip_speed = (ana.J @ (S_all[:, list(cols)] @ dz)).reshape(-1, 3)
        scale = tip_travel / (duration * float(np.linalg.norm(tip_speed, axis=1).max()))
        zdot = scale * dz
        P = ana.maps.P
        force_change = float(
            np.linalg.norm(P @ zdot) / (np.linalg.norm(P, 2) * np.linalg.norm(zdot))
        )
        twist = ana.maps.V @ zdot

        human = load_hand(HUMAN_HAND, reference_points=list(contacts))
        robot_hand = setup.robot_hand
        paths: dict[str, FloatArray] = {}
        rms: dict[str, float] = {}
        final: dict[str, float] = {}
        excess: dict[str, float] = {}
        own: dict[str, float] = {}
        rot: dict[str, float] = {}
        t = np.zeros(0)
        rot_h: list[FloatArray] = []
        nonrigid = 0.0
        for col in methods:
            mapper = Mapper(
                human,
                robot_hand,
                COLUMN_METHODS[col],
                params.solver,
                S_all[:, list(cols)],
                human_q0=setup.human.q,
                robot_q0=setup.robot.q,
                k_sc=k_sc,
            )
            traj = mapper.run(zdot, duration, dt)
            t = traj.t
            if "P" not in paths:
                c_h = _ellipsoid_centres(traj.p_h)
                paths["P"] = (c_h - c_h[0]) @ human.hand_frame.T
                fits = [_rigid_fit(traj.p_h[0], p) for p in traj.p_h]
                rot_h = [human.hand_frame @ R @ human.hand_frame.T for R, _ in fits]
                nonrigid = max(res for _, res in fits)
            rot_r = [
                robot_hand.hand_frame @ _rigid_fit(traj.p_r[0], p)[0] @ robot_hand.hand_frame.T
                for p in traj.p_r
            ]
            angles = [_angle(Rr @ Rh.T) for Rr, Rh in zip(rot_r, rot_h, strict=True)]
            rot[col] = float(np.sqrt(np.mean(np.square(angles))))
            c_r = _ellipsoid_centres(traj.p_r)
            paths[col] = (c_r - c_r[0]) @ robot_hand.hand_frame.T
            dev = np.linalg.norm(paths[col] - paths["P"], axis=1)
            rms[col] = float(np.sqrt(np.mean(dev**2)))
            final[col] = float(dev[-1])
            # the method's own virtual objects (the sphere's for VS), as the Mapper records them
            own_h = (traj.center_h - traj.center_h[0]) @ human.hand_frame.T
            own_r = (traj.center_r - traj.center_r[0]) @ robot_hand.hand_frame.T
            own[col] = float(np.sqrt(np.mean(np.sum((own_r - own_h) ** 2, axis=1))))
            over = np.maximum(traj.q_r - robot_hand.upper, robot_hand.lower - traj.q_r)
            excess[col] = float(max(over.max(), 0.0))
        runs.append(
            RigidBodyRun(
                robot=setup.robot.hand,
                setup=setup,
                human_contacts=contacts,
                synergy_indices=cols,
                zdot=zdot,
                null_dim=int(rb.dz.shape[1]),
                force_change=force_change,
                twist=twist,
                t=t,
                paths=paths,
                rms=rms,
                final_error=final,
                rms_own_object=own,
                rotation_rms=rot,
                human_nonrigidity=float(nonrigid),
                limit_excess=excess,
            )
        )
    return RigidBodyResults(
        runs=tuple(runs),
        solver=params.solver,
        duration=float(duration),
        dt=float(dt),
        tip_travel=float(tip_travel),
        k_sc=float(k_sc),
        synergy_name=label,
        elapsed=time.perf_counter() - start,
    )


_ROBOT_TITLES = {"modular": "modular hand", "dlr_hit2": "DLR/HIT II hand"}


def plot_rigid_body(results: RigidBodyResults, path: str | Path) -> Path:
    """Fig. 4: the object-centre paths of each run in 3-D [mm], one panel per robot hand.

    Drawn with matplotlib's Agg canvas (no display, no change of the global backend).
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    n = len(results.runs)
    fig = Figure(figsize=(6.0 * n, 5.4), constrained_layout=True)
    FigureCanvasAgg(fig)
    for i, run in enumerate(results.runs):
        ax = fig.add_subplot(1, n, i + 1, projection="3d")
        for label, xyz in run.paths.items():
            mm = 1e3 * xyz
            style = "-" if label in ("P", "VE") else "--"
            width = 2.4 if label == "P" else 1.6
            text = "P (paradigmatic)" if label == "P" else label
            ax.plot(*mm.T, style, color=_FIG4_COLOURS.get(label), lw=width, label=text)
        ax.scatter([0.0], [0.0], [0.0], color="k", s=12)
        ax.set_xlabel("x [mm]")
        ax.set_ylabel("y [mm]")
        ax.set_zlabel("z [mm]")
        ax.set_title(
            f"{_ROBOT_TITLES.get(run.robot, run.robot)}: {len(run.human_contacts)} contacts, "
            f"synergies 1-{len(run.synergy_indices)}",
            fontsize=10,
        )
        ax.legend(loc="upper left", fontsize=8)
    fig.suptitle(
        "Virtual-ellipsoid centre under a rigid-body synergy motion (common hand frame, "
        f"k_sc = {results.k_sc:g}, {results.solver})",
        fontsize=11,
    )
    path = Path(path)
    fig.savefig(path, dpi=110)
    return path


# --------------------------------------------------------------------------------------------
# Report
# --------------------------------------------------------------------------------------------


def _fmt_vec(values: ArrayLike, digits: int = 4) -> str:
    return "[" + ", ".join(f"{v:.{digits}f}" for v in np.asarray(values).reshape(-1)) + "]"


def _setup_lines(setup: GraspSetup) -> list[str]:
    lines = []
    for role, g in (("human", setup.human), ("robot", setup.robot)):
        obj = g.object
        size = (
            f"radius {1e3 * obj.size:.3f} mm"
            if obj.kind == "sphere"
            else (
                f"side {1e3 * obj.size:.3f} mm, axes (columns d, u, v) {obj.axes.round(4).tolist()}"
            )
        )
        lines.append(
            f"- {role} `{g.hand}`: contacts {', '.join(g.points)}; object {obj.kind} centre "
            f"{_fmt_vec(1e3 * obj.center, 3)} mm (base frame), {size}"
        )
        lines.append(
            f"  - q start [rad] {_fmt_vec(g.q_start)}; q grasp [rad] {_fmt_vec(g.q)} (joint order "
            f"{', '.join(g.joint_names)})"
        )
        faces = "" if obj.kind == "sphere" else f"; faces {list(g.faces)}"
        lines.append(
            f"  - placement: residual {g.residual:.2e} m after {g.iterations} DLS steps, surface "
            f"distance {g.surface_distance:.2e} m, joint-limit margin {g.limit_margin:.4f} rad"
            f"{faces}"
        )
    pairs = ", ".join(
        f"{setup.robot.points[i]}<-{setup.human.points[j]}" for i, j in enumerate(setup.pairs)
    )
    angle = (
        ""
        if math.isnan(setup.axis_angle)
        else (
            f"; angle between the cubes' thumb axes in the common frame {setup.axis_angle:.1f} deg"
        )
    )
    lines.append(
        f"- k_sc = {setup.k_sc:.4f} (start configurations; {setup.k_sc_grasp:.4f} at the grasp "
        f"configurations); fingertip pairs {pairs}{angle}"
    )
    return lines


def _parameter_lines(params: QualityParameters, synergy_name: str, n_syn: int) -> list[str]:
    lines = [f"- synergy basis: {synergy_name} ({n_syn} synergies)"]
    for key, value in params.as_dict().items():
        lines.append(f"- {key} = {value!r}: {_PARAMETER_DOC.get(key, '')}")
    lines.append("- external wrench: none (w = 0); contacts: hard finger")
    return lines


def _quality_markdown(results: QualityResults) -> list[str]:
    out = []
    kinds = [k for k in OBJECT_KINDS if any(t.kind == k for t in results.tables)]
    for kind in kinds:
        out.append(
            f"## {TABLE_NAMES.get(kind, kind)}: grasp quality evaluation for the "
            f"{'spherical' if kind == 'sphere' else 'cubic'} object"
        )
        out.append("")
        for table in (t for t in results.tables if t.kind == kind):
            out.append(f"### {_ROBOT_TITLES.get(table.robot, table.robot)}")
            out.append("")
            out.append(table.markdown())
            out.append("")
            out.append(_COLUMN_LEGEND)
            out.append("")
            out.append("Set-up:")
            out.append("")
            out.extend(_setup_lines(table.setup))
            out.append("")
        out.append("Parameters:")
        out.append("")
        out.extend(_parameter_lines(results.params, results.synergy_name, results.n_synergies))
        out.append("")
    return out


def _rigid_markdown(rigid: RigidBodyResults, image: str) -> list[str]:
    methods = list(rigid.runs[0].rms) if rigid.runs else []
    own = "VS, own sphere centres" if "VS" in methods else None
    head = [*methods, *([own] if own else []), "P path length"]
    out = [
        "## Fig. 4: rigid-body motion mapped onto the robot hands",
        "",
        f"![Fig. 4]({image})",
        "",
        "RMS deviation [mm] of each mapping's robot virtual-ellipsoid centre path from the "
        "paradigmatic hand's (P), both as displacements from the start in the common hand frame"
        + (
            "; the VS column after the mappings compares the robot's and the human's virtual "
            "*sphere* centres instead (the object VS imposes the motion of)"
            if own
            else ""
        )
        + ":",
        "",
        "| Hand | " + " | ".join(head) + " |",
        "|---|" + "---:|" * len(head),
    ]
    for run in rigid.runs:
        vals = [f"{1e3 * run.rms[m]:.3f}" for m in methods]
        if own:
            vals.append(f"{1e3 * run.rms_own_object['VS']:.3f}")
        vals.append(f"{1e3 * run.travel:.3f}")
        out.append(f"| {_ROBOT_TITLES.get(run.robot, run.robot)} | " + " | ".join(vals) + " |")
    out.append("")
    out.append(
        "RMS deviation [deg] of the robot's rotation from the human's (best rigid fits of the "
        "reference points from the start, common hand frame):"
    )
    out.append("")
    out.append("| Hand | " + " | ".join(methods) + " | P final rotation [deg] |")
    out.append("|---|" + "---:|" * (len(methods) + 1))
    for run in rigid.runs:
        vals = [f"{math.degrees(run.rotation_rms[m]):.3f}" for m in methods]
        vals.append(f"{math.degrees(float(np.linalg.norm(run.twist[3:])) * rigid.duration):.2f}")
        out.append(f"| {_ROBOT_TITLES.get(run.robot, run.robot)} | " + " | ".join(vals) + " |")
    out.append("")
    out.append("Runs:")
    out.append("")
    for run in rigid.runs:
        out.append(
            f"- {run.robot}: human contacts {', '.join(run.human_contacts)}; synergies "
            f"1-{len(run.synergy_indices)}; dim null(P) = {run.null_dim}; zdot = "
            f"{_fmt_vec(run.zdot, 5)} /s; |P zdot| / (|P| |zdot|) = {run.force_change:.1e}; "
            f"human object twist V zdot = {_fmt_vec(run.twist, 5)} (m/s, rad/s; base frame); "
            f"human contacts' largest RMS departure from a rigid motion along the run "
            f"{1e3 * run.human_nonrigidity:.3f} mm"
        )
        out.append(
            "  - final deviation [mm]: "
            + ", ".join(f"{m} {1e3 * v:.3f}" for m, v in run.final_error.items())
            + "; largest robot joint-limit excess along the run [rad]: "
            + ", ".join(f"{m} {v:.3f}" for m, v in run.limit_excess.items())
        )
    out.append(
        f"- solver {rigid.solver}, k_sc = {rigid.k_sc:g}, duration {rigid.duration:g} s, "
        f"dt {rigid.dt:g} s, constant zdot scaled so that the fastest human contact moves "
        f"{1e3 * rigid.tip_travel:g} mm at first order; synergies: {rigid.synergy_name}; grasp "
        "configurations from the sphere set-ups above"
    )
    out.append("")
    return out


def _write_tables_csv(results: QualityResults, out: Path) -> list[str]:
    names = []
    for kind in OBJECT_KINDS:
        tables = [t for t in results.tables if t.kind == kind]
        if not tables:
            continue
        name = f"{TABLE_NAMES.get(kind, kind).replace(' ', '_').lower()}_{kind}.csv"
        with open(out / name, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["hand", "synergies", *tables[0].columns])
            for t in tables:
                for label, row in zip(t.rows, t.cells, strict=True):
                    w.writerow([t.robot, label, *[c.text for c in row]])
        names.append(name)
    with open(out / "quality_cells.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(
            [
                "object",
                "hand",
                "synergies",
                "column",
                "force_closure",
                "cost_if_force_closure",
                "optimum_cost",
                "internal_force_dim",
                "optimiser_converged",
            ]
        )
        for t in results.tables:
            for row in t.cells:
                for c in row:
                    w.writerow(
                        [
                            t.kind,
                            t.robot,
                            c.row,
                            c.column,
                            int(c.force_closure),
                            "" if c.value is None else repr(c.value),
                            repr(c.cost),
                            c.internal_forces,
                            int(c.converged),
                        ]
                    )
    names.append("quality_cells.csv")
    return names


def _write_rigid_csv(rigid: RigidBodyResults, out: Path) -> list[str]:
    with open(out / "fig4_rms.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(
            [
                "hand",
                "method",
                "rms_deviation_mm",
                "final_deviation_mm",
                "rms_deviation_own_object_mm",
                "rms_rotation_deviation_deg",
                "robot_joint_limit_excess_rad",
                "p_path_mm",
            ]
        )
        for run in rigid.runs:
            for m in run.rms:
                w.writerow(
                    [
                        run.robot,
                        m,
                        1e3 * run.rms[m],
                        1e3 * run.final_error[m],
                        1e3 * run.rms_own_object[m],
                        math.degrees(run.rotation_rms[m]),
                        run.limit_excess[m],
                        1e3 * run.travel,
                    ]
                )
    with open(out / "fig4_paths.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["hand", "method", "t_s", "x_mm", "y_mm", "z_mm"])
        for run in rigid.runs:
            for m, xyz in run.paths.items():
                for t, p in zip(run.t, 1e3 * xyz, strict=True):
                    w.writerow([run.robot, m, t, *p])
    return ["fig4_rms.csv", "fig4_paths.csv"]


def _json_ready(results: QualityResults | None, rigid: RigidBodyResults | None) -> dict[str, Any]:
    out: dict[str, Any] = {}
    if results is not None:
        out["quality"] = {
            "parameters": results.params.as_dict(),
            "synergies": results.synergy_name,
            "n_synergies": results.n_synergies,
            "elapsed_s": results.elapsed,
            "tables": [
                {
                    "table": TABLE_NAMES.get(t.kind, t.kind),
                    "object": t.kind,
                    "robot": t.robot,
                    "rows": list(t.rows),
                    "columns": list(t.columns),
                    "values": [[c.value for c in row] for row in t.cells],
                    "optimum_costs": [[c.cost for c in row] for row in t.cells],
                    "setup": t.setup.as_dict(),
                }
                for t in results.tables
            ],
        }
    if rigid is not None:
        out["rigid_body"] = {
            "solver": rigid.solver,
            "k_sc": rigid.k_sc,
            "duration_s": rigid.duration,
            "dt_s": rigid.dt,
            "tip_travel_m": rigid.tip_travel,
            "synergies": rigid.synergy_name,
            "elapsed_s": rigid.elapsed,
            "runs": [
                {
                    "robot": r.robot,
                    "human_contacts": list(r.human_contacts),
                    "synergies_1_based": [i + 1 for i in r.synergy_indices],
                    "zdot": r.zdot.tolist(),
                    "null_dim": r.null_dim,
                    "force_change": r.force_change,
                    "human_object_twist": r.twist.tolist(),
                    "rms_m": r.rms,
                    "final_deviation_m": r.final_error,
                    "rms_own_object_m": r.rms_own_object,
                    "rms_rotation_rad": r.rotation_rms,
                    "human_nonrigidity_m": r.human_nonrigidity,
                    "robot_joint_limit_excess_rad": r.limit_excess,
                    "p_path_length_m": r.travel,
                }
                for r in rigid.runs
            ],
        }
    return out


def write_quality_report(
    out_dir: str | Path,
    *,
    results: QualityResults | None = None,
    rigid: RigidBodyResults | None = None,
    synergies: Any = None,
    synergy_name: str | None = None,
    params: QualityParameters | None = None,
    solver: str | None = None,
    robots: Sequence[str | Hand] = ("modular", "dlr_hit2"),
    rigid_body: bool = True,
    rigid_options: Mapping[str, Any] | None = None,
    progress: Callable[[str], None] | None = None,
) -> Path:
    """Compute (unless given) and write Tables I-II and Fig. 4 into a directory, atomically.

    Files: ``quality_report.md`` (tables, set-ups, every parameter, the Fig. 4 table),
    ``table_i_sphere.csv`` and ``table_ii_cube.csv`` (the tables as printed),
    ``quality_cells.csv`` (every cell at full precision, with the optimum cost also where force
    closure fails), ``fig4_rigid_body.png``, ``fig4_rms.csv``, ``fig4_paths.csv`` and
    ``parameters.json`` (everything, machine-readable). All are written into a temporary sibling
    directory renamed to ``out_dir`` at the end (an existing directory is replaced), so a failure
    leaves no partial output.

    Parameters
    ----------
    out_dir : str or Path
    results : QualityResults, optional
        Precomputed tables; default :func:`quality_tables` with the arguments below.
    rigid : RigidBodyResults, optional
        Precomputed Fig. 4; default :func:`rigid_body_experiment` (when ``rigid_body``).
    synergies, synergy_name, params, solver, robots
        As :func:`quality_tables`.
    rigid_body : bool
        Include Fig. 4.
    rigid_options : mapping, optional
        Extra keyword arguments of :func:`rigid_body_experiment`.
    progress : callable, optional
        Called with a short message before each stage.

    Returns
    -------
    Path
        The output directory.
    """
    from synergy_kin.io.mapping_json import versions

    out = prepare_output_dir(out_dir)  # fail before the computation, not after it
    say = progress or (lambda _msg: None)
    start = time.perf_counter()
    if results is None:
        say("grasp-quality tables")
        results = quality_tables(
            robots=robots,
            synergies=synergies,
            synergy_name=synergy_name,
            params=params,
            solver=solver,
        )
    if rigid is None and rigid_body:
        say("rigid-body experiment (Fig. 4)")
        rigid = rigid_body_experiment(
            robots=robots,
            synergies=synergies,
            synergy_name=synergy_name,
            params=params,
            solver=solver,
            **dict(rigid_options or {}),
        )
    say(f"writing {out}")
    with atomic_directory(out) as tmp:
        files = _write_tables_csv(results, tmp)
        md = [
            "# Grasp quality of the mapped synergies (Gioioso et al., section IV)",
            "",
            "Generated by `synergy_kin.paper.quality.write_quality_report`. Units: SI (m, rad, N); "
            "costs in 1/N^2. Set-ups and their construction: `synergy_kin.paper.quality` "
            "docstring.",
            "",
        ]
        md.extend(_quality_markdown(results))
        if rigid is not None:
            plot_rigid_body(rigid, tmp / "fig4_rigid_body.png")
            files.extend(_write_rigid_csv(rigid, tmp))
            files.append("fig4_rigid_body.png")
            md.extend(_rigid_markdown(rigid, "fig4_rigid_body.png"))
        elapsed = time.perf_counter() - start
        record = _json_ready(results, rigid)
        record["versions"] = versions()
        record["elapsed_s"] = elapsed
        (tmp / "parameters.json").write_text(json.dumps(record, indent=2))
        files.append("parameters.json")
        md.append(
            f"Computed in {elapsed:.1f} s (tables {results.elapsed:.1f} s"
            + (f", Fig. 4 {rigid.elapsed:.1f} s" if rigid is not None else "")
            + "). Files: "
            + ", ".join(f"`{f}`" for f in ["quality_report.md", *files])
            + "."
        )
        md.append("")
        (tmp / "quality_report.md").write_text("\n".join(md))
    return out
