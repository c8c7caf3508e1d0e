"""A hand's kinematic model: a URDF on Pinocchio, with its joint order, coupling, limits and tips.

Units are SI: positions in metres [m], joint values in radians [rad] (metres for prismatic joints).

Joint order. Pinocchio orders a model's joints by walking the URDF tree with sibling joints sorted
by name. Every vector this module takes or gives is instead in the *hand's joint order*: the order
in which the movable, independent (non-mimic) joints are declared in the URDF file.
``joint_names`` is the hand's order and ``pin_joint_names`` Pinocchio's. Mimic joints follow their
leaders through :mod:`synergy_kin.hands.coupling`.

The model is immutable and holds no Pinocchio data: whatever runs kinematics makes its own (a
:class:`~synergy_kin.hands.state.HandState`). A URDF document is parsed once per process
(:func:`parsed`), so that every model of it shares the parse.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pinocchio as pin
import yourdfpy

from synergy_kin._kernels.kinematics import configuration, point_kinematics
from synergy_kin._math import clip
from synergy_kin._text import counted
from synergy_kin.errors import ConfigurationError, FrameError, HandError
from synergy_kin.hands.coupling import JointCoupling, build_coupling, cut_limits
from synergy_kin.hands.description import (
    MESH_DIRS_HINT,
    load_structure,
    missing_meshes,
    subtree_joints,
    without_meshes,
)
from synergy_kin.hands.points import PointSet, frame_id
from synergy_kin.hands.ranges import open_configuration
from synergy_kin.hands.reference import ReferencePointLike
from synergy_kin.hands.tips import TipChoice, choose_tips

__all__ = ["HandModel", "parsed"]


@functools.lru_cache(maxsize=64)
def parsed(urdf_xml: str, name: str) -> tuple[yourdfpy.URDF, pin.Model]:
    """The URDF document's structure (yourdfpy) and its Pinocchio model with every joint
    independent, parsed once per process (neither is changed after: models share them)."""
    structure = load_structure(urdf_xml, name)
    try:
        full = pin.buildModelFromXML(urdf_xml, mimic=False)
    except Exception as exc:  # Pinocchio raises RuntimeError/ValueError with its own text
        msg = " ".join(str(exc).split())
        raise HandError(f"Pinocchio cannot build {name} ({msg}); fix the URDF") from None
    return structure, full


def _last_joint(model: pin.Model, frame: str) -> str:
    """The joint a frame moves with (its parent joint's name)."""
    return str(model.names[model.frames[model.getFrameId(frame)].parentJoint])


class HandModel:
    """The kinematic model of a hand: Pinocchio model, joint order, coupling, limits, tips.

    Parameters
    ----------
    urdf_xml
        The URDF document.
    name
        A label for messages and outputs.
    tip_frames
        The fingertip frames; default: each finger's end (:mod:`synergy_kin.hands.tips`).
    mimic
        Honour ``<mimic>`` joints (default). With ``False`` they are independent joints.
    package_dirs
        Directories that ``package://NAME/...`` URIs resolve against, as ``DIR/NAME/...``.
    source
        Where the description came from (a path), kept for outputs and relative mesh paths.
    root_link
        Cut the hand out of a larger model (an arm, a humanoid): only the joints below this link
        move; every other joint is fixed at its neutral value (zero) and the link's frame becomes
        the hand's base frame.
    """

    def __init__(
        self,
        urdf_xml: str,
        *,
        name: str = "hand",
        tip_frames: Sequence[str] | None = None,
        mimic: bool = True,
        package_dirs: Sequence[str | Path] = (),
        source: str | Path | None = None,
        root_link: str | None = None,
    ) -> None:
        self.name = name
        self.urdf_xml = urdf_xml
        self.source = Path(source) if source is not None else None
        self.package_dirs = tuple(str(p) for p in package_dirs)
        self.mimic = mimic
        #: the choices made for the user (tip frames, start configuration, ...), for messages
        self.notes: list[str] = []
        structure, full = parsed(urdf_xml, name)
        keep = set(structure.joint_map)
        if root_link is not None:
            if root_link not in structure.link_map:
                links = ", ".join(list(structure.link_map)[:8])
                raise FrameError(
                    f"{name} has no link {root_link!r} to use as root; links include {links}, ..."
                )
            keep = subtree_joints(structure, root_link)
        self.root_link = root_link
        joints = [j for j in structure.joint_map.values() if j.name in keep]
        movable = [j.name for j in joints if j.type != "fixed"]
        outside = {
            j.name for j in structure.joint_map.values() if j.type != "fixed" and j.name not in keep
        }
        #: the mimic tags as declared: follower -> (leader, multiplier, offset)
        self.mimic_tags: dict[str, tuple[str, float, float]] = {
            j.name: (j.mimic.joint, float(j.mimic.multiplier or 1.0), float(j.mimic.offset or 0.0))
            for j in joints
            if j.mimic is not None and j.type != "fixed"
        }
        self.coupling: JointCoupling = build_coupling(
            movable, self.mimic_tags if mimic else {}, outside, name
        )
        self.mimic_joint_names: tuple[str, ...] = tuple(self.coupling.declared)
        self._build_model(full, outside, root_link)
        if not movable:
            where = f" below link {root_link!r}" if root_link else ""
            raise HandError(
                f"{name} has no movable joints{where}; a hand needs revolute or prismatic joints"
            )
        if root_link is not None:
            self.notes.append(
                f"root link {root_link}: {counted(len(self.coupling.independent), 'joint')} below "
                f"it can move, {counted(len(self.locked), 'other')} fixed at 0"
            )
        self._index_joints(movable)
        self._choose_tips(structure, joints, tip_frames)
        self.missing_meshes: list[str] = missing_meshes(structure, self.package_dirs, self.source)

    # ----------------------------------------------------------------------------------- set-up
    def _build_model(self, full: pin.Model, outside: set[str], root_link: str | None) -> None:
        """The Pinocchio model, every joint independent (the coupling is applied here), reduced
        to the sub-tree below ``root_link``."""
        self.full_model = full
        #: the joints of the full model fixed at zero (outside ``root_link``)
        self.locked = [full.getJointId(n) for n in sorted(outside) if full.existJointName(n)]
        self.model = (
            pin.buildReducedModel(full, self.locked, pin.neutral(full)) if self.locked else full
        )
        self._neutral = pin.neutral(self.model)
        self._velocity_coupling: np.ndarray | None = None
        self._base_rot, self._base_pos = np.eye(3), np.zeros(3)
        if root_link is not None:
            data = self.model.createData()
            pin.framesForwardKinematics(self.model, data, self._neutral)
            base = data.oMf[self.model.getFrameId(root_link)]
            self._base_rot, self._base_pos = base.rotation.copy(), base.translation.copy()

    def _index_joints(self, movable: list[str]) -> None:
        """Pinocchio's coordinates of the movable joints, the coupling's non-zeros, the limits."""
        idx_q, idx_v = [], []
        for jname in movable:
            joint = self.model.joints[self.model.getJointId(jname)]
            if joint.nq != 1 or joint.nv != 1:
                raise HandError(
                    f"joint {jname!r} of {self.name} is {joint.shortname()} ({joint.nq} "
                    "coordinates); only revolute and prismatic joints are supported: give it "
                    "limits as revolute"
                )
            idx_q.append(joint.idx_q)
            idx_v.append(joint.idx_v)
        if sorted(idx_v) != list(range(self.model.nv)):
            raise HandError(f"{self.name}: the movable joints do not cover the model's velocities")
        self.joint_names: tuple[str, ...] = self.coupling.independent
        #: number of joints in the hand's configuration vector (mimic joints excluded)
        self.nq = len(self.joint_names)
        self._q_all = np.array(idx_q, dtype=np.int64)
        M = self.coupling.matrix
        rows, cols = np.nonzero(M)
        # the coupling's non-zeros, by movable joint (row) and in Pinocchio's velocity order
        self._coupling_rows = rows.astype(np.int64)
        self._coupling_v = np.array(idx_v, dtype=np.int64)[rows]
        self._coupling_cols = cols.astype(np.int64)
        self._coupling_gains = M[rows, cols].copy()
        self.pin_joint_names: tuple[str, ...] = tuple(
            n for i, n in enumerate(self.model.names) if i > 0 and self.model.joints[i].nq == 1
        )
        lo = self.model.lowerPositionLimit[self._q_all]
        hi = self.model.upperPositionLimit[self._q_all]
        vel = self.model.velocityLimit[np.array(idx_v, dtype=np.int64)]
        bad = [
            n
            for n, a, b in zip(movable, lo, hi, strict=True)
            if not (np.isfinite(a) and np.isfinite(b) and a <= b)
        ]
        if bad:
            raise HandError(
                f"{self.name}: joints {', '.join(bad)} have no finite position limits; "
                "give each a <limit lower=... upper=...>"
            )
        self.lower, self.upper, self.velocity_limit = cut_limits(
            self.coupling, lo, hi, vel, self.name
        )

    def _choose_tips(
        self, structure: yourdfpy.URDF, joints: list[yourdfpy.Joint], given: Sequence[str] | None
    ) -> None:
        """The fingertips: the frames given, else each finger's end (:mod:`.tips`)."""
        if given:
            for f in given:
                frame_id(self.model, f, self.name)
            self.tip_choices: tuple[TipChoice, ...] = tuple(
                TipChoice(f, (0.0, 0.0, 0.0), _last_joint(self.model, f), "given") for f in given
            )
        else:
            q_open = self.to_pinocchio_unchecked(open_configuration(self.lower, self.upper))
            self.tip_choices = choose_tips(
                structure, joints, self.model, q_open, self.package_dirs, self.source, self.name
            )
            ends = ", ".join(c.frame for c in self.tip_choices)
            self.notes.append(f"tip frames: {ends} (the end of each finger)")
            self.notes += [f"tip {c.frame}: {c.reason}" for c in self.tip_choices]
        self.tip_frames: tuple[str, ...] = tuple(c.frame for c in self.tip_choices)

    # ----------------------------------------------------------------------------- properties
    @property
    def mimic_joints(self) -> dict[str, tuple[str, float, float]]:
        """Mimic joints as declared: name -> (leader joint, multiplier, offset)."""
        return {f: (m.leader, m.multiplier, m.offset) for f, m in self.coupling.declared.items()}

    @property
    def velocity_coupling(self) -> np.ndarray:
        """C (nv, nq): Pinocchio's joint velocities from the hand's, ``v = C q̇`` (the joint
        coupling's derivative), so that any Pinocchio Jacobian ``J`` (rows, nv) is ``J C`` in the
        hand's joint order."""
        if self._velocity_coupling is None:
            C = np.zeros((self.model.nv, self.nq))
            np.add.at(C, (self._coupling_v, self._coupling_cols), self._coupling_gains)
            C.setflags(write=False)
            self._velocity_coupling = C
        return self._velocity_coupling

    @property
    def base_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """The hand base frame in the model's world frame: its rotation (3, 3) and origin (3,)
        [m] (identity and zero unless the hand is cut out of a larger description at
        ``root_link``); a world point ``p`` is ``R.T @ (p - origin)`` in the base frame.
        Read-only views."""
        rot, pos = self._base_rot.view(), self._base_pos.view()
        rot.setflags(write=False)
        pos.setflags(write=False)
        return rot, pos

    # ------------------------------------------------------------------------- joint order
    def as_configuration(
        self,
        q: Sequence[float] | np.ndarray,
        *,
        check_limits: bool = False,
        what: str = "configuration",
    ) -> np.ndarray:
        """Check ``q`` (hand order) and return it as a float array of shape (nq,).

        Raises :class:`ConfigurationError` on a wrong length, non-finite values, or (with
        ``check_limits``) values outside the joint limits.
        """
        try:
            arr = np.asarray(q, dtype=float).reshape(-1) if np.ndim(q) <= 1 else None
        except (TypeError, ValueError):
            arr = None
        if arr is None or arr.shape != (self.nq,):
            shape = np.shape(q)
            raise ConfigurationError(
                f"{what} of {self.name} has shape {shape}, expected ({self.nq},): one value per "
                f"joint in the hand's order {', '.join(self.joint_names[:4])}, ..."
            )
        if not np.all(np.isfinite(arr)):
            raise ConfigurationError(
                f"{what} of {self.name} contains NaN or inf; give finite values"
            )
        if check_limits:
            tol = 1e-12
            out = [
                n
                for n, v, lo, hi in zip(self.joint_names, arr, self.lower, self.upper, strict=True)
                if v < lo - tol or v > hi + tol
            ]
            if out:
                raise ConfigurationError(
                    f"{what} of {self.name} is outside the joint limits at {', '.join(out[:5])}; "
                    "give values within [lower, upper] (see Hand.lower / Hand.upper)"
                )
        return arr

    def to_pinocchio(self, q: Sequence[float] | np.ndarray) -> np.ndarray:
        """Map a configuration in the hand's order to Pinocchio's configuration vector (mimic
        joints set from their leaders)."""
        return self.to_pinocchio_unchecked(self.as_configuration(q))

    def to_pinocchio_unchecked(self, q: np.ndarray) -> np.ndarray:
        """:meth:`to_pinocchio` of a checked float array (nq,): a loop's path."""
        qp = np.empty(self._neutral.shape[0])
        configuration(
            q, self._neutral, self._q_all, self.coupling.offset,
            self._coupling_rows, self._coupling_cols, self._coupling_gains, qp,
        )  # fmt: skip
        return qp

    def from_pinocchio(self, q_pin: np.ndarray) -> np.ndarray:
        """Map a Pinocchio configuration vector to the hand's joint order."""
        q_pin = np.asarray(q_pin, dtype=float)
        if q_pin.shape != (self.model.nq,):
            raise ConfigurationError(
                f"Pinocchio configuration of {self.name} has shape {q_pin.shape}, "
                f"expected ({self.model.nq},)"
            )
        rows = [self.coupling.joints.index(n) for n in self.joint_names]
        return q_pin[self._q_all[rows]].copy()

    def clip(self, q: np.ndarray) -> np.ndarray:
        """Clip a configuration (hand order) to the joint limits."""
        return clip(q, self.lower, self.upper)

    def expand_mimic(self, q_coupled: Sequence[float] | np.ndarray) -> list[float]:
        """Values for every joint of a model loaded with ``mimic=False`` from values for the
        non-mimic ones (declared order): the followers from their leaders."""
        coupled = [n for n in self.joint_names if n not in self.mimic_tags]
        by_name = dict(zip(coupled, (float(v) for v in q_coupled), strict=True))
        pending = dict(self.mimic_tags)
        while pending:  # chains: a follower's leader may itself be a follower
            ready = {f: t for f, t in pending.items() if t[0] in by_name}
            if not ready:
                raise HandError(
                    f"{self.name}: the start lists the coupled joints only, but the mimic tags of "
                    f"{', '.join(pending)} name joints outside them; list every joint"
                )
            for follower, (leader, mult, off) in ready.items():
                by_name[follower] = mult * by_name[leader] + off
                del pending[follower]
        return [by_name[n] for n in self.joint_names]

    # ------------------------------------------------------------------------- kinematics
    def frame_id(self, frame: str) -> int:
        """The Pinocchio id of ``frame`` (a :class:`FrameError` naming the links if none)."""
        return frame_id(self.model, frame, self.name)

    def point_set(self, points: Sequence[ReferencePointLike] | str) -> PointSet:
        """Points fixed in this model's frames (frame names, ``(frame, offset [m])`` pairs or
        :class:`~synergy_kin.hands.reference.ReferencePoint`), for a state or a task."""
        return PointSet.resolve(self.model, points, self.name)

    def point_kinematics(self, data: pin.Data, points: PointSet) -> tuple[np.ndarray, np.ndarray]:
        """Positions (n, 3) [m] and Jacobian (3n, nq) of ``points`` in the base frame, from
        ``data`` after ``pinocchio.computeJointJacobians`` (rows point by point, columns in the
        hand's joint order, a mimic joint's motion in its leader's column)."""
        if points.any_offset:
            world = points.world(self.model, data)
        else:  # a loop's usual set: the frames' origins (one binding call each)
            upd, model = pin.updateFramePlacement, self.model
            world = np.array([upd(model, data, f).translation for f in points.frame_ids])
        n = world.shape[0]
        pos, jac = np.empty((n, 3)), np.zeros((3 * n, self.nq))
        # reshape: eigenpy returns a one-column matrix (a one-joint hand) as a flat vector
        point_kinematics(
            data.J.reshape(6, -1), world, points.supports, self._coupling_v, self._coupling_cols,
            self._coupling_gains, self._base_rot, self._base_pos, pos, jac,
        )  # fmt: skip
        return pos, jac

    def point_positions(self, data: pin.Data, points: PointSet) -> np.ndarray:
        """Positions (n, 3) [m] of ``points`` in the base frame, from ``data`` after forward
        kinematics."""
        R, t = self._base_rot, self._base_pos
        return (points.world(self.model, data) - t) @ R

    def geometry_model(self, kind: str = "visual", meshes: bool = True) -> pin.GeometryModel:
        """The hand's visual or collision geometry, meshes resolved through ``package_dirs``.

        ``meshes=False`` leaves the mesh elements out (the URDF's boxes, cylinders and spheres
        only). Raises :class:`HandError` when a mesh cannot be found.
        """
        gtype = {"visual": pin.GeometryType.VISUAL, "collision": pin.GeometryType.COLLISION}[kind]
        if meshes and self.missing_meshes:
            raise HandError(
                f"{self.name}: mesh {self.missing_meshes[0]} not found "
                f"({len(self.missing_meshes)} missing); install its package or {MESH_DIRS_HINT}"
            )
        xml = self.urdf_xml if meshes else without_meshes(self.urdf_xml)
        try:
            geom = pin.buildGeomFromUrdfString(
                self.full_model, xml, gtype, package_dirs=list(self.package_dirs)
            )
            if self.locked:  # re-attach the geometry to the reduced model's joints
                _, geom = pin.buildReducedModel(
                    self.full_model, geom, self.locked, pin.neutral(self.full_model)
                )
            return geom
        except (RuntimeError, ValueError, OSError) as exc:
            msg = " ".join(str(exc).split())
            raise HandError(
                f"cannot load the {kind} geometry of {self.name} ({msg}); check that its "
                f"package:// meshes are installed, or {MESH_DIRS_HINT}"
            ) from None
