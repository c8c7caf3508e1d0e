"""A hand: a URDF description on Pinocchio, with its joint order, coupling and reference points.

Units are SI: positions in metres [m], joint values in radians [rad] (metres for prismatic joints).

Joint order. Pinocchio orders a model's joints by walking the URDF tree with sibling joints sorted
by name. Every vector this module takes or gives is instead in the *hand's joint order*: the order
in which the movable, independent (non-mimic) joints are declared in the URDF file.
``Hand.joint_names`` is the hand's order and ``Hand.pin_joint_names`` Pinocchio's. Mimic joints
follow their leaders through :mod:`synergy_kin.hands.coupling`.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin
import yourdfpy

from synergy_kin._kernels.kinematics import configuration, point_kinematics
from synergy_kin._math import rotation
from synergy_kin._text import counted
from synergy_kin.errors import ConfigurationError, FrameError, HandError, HandWarning
from synergy_kin.hands.coupling import JointCoupling, build_coupling, cut_limits

if TYPE_CHECKING:
    from synergy_kin.hands.collision import CollisionModel
from synergy_kin.hands.description import (
    MESH_DIRS_HINT,
    load_structure,
    missing_meshes,
    missing_meshes_message,
    subtree_joints,
    without_meshes,
)
from synergy_kin.hands.frame import estimate_hand_frame, open_configuration
from synergy_kin.hands.reference import ReferencePoint, ReferencePointLike
from synergy_kin.hands.start import choose_start
from synergy_kin.hands.tips import TipChoice, choose_tips

__all__ = ["Hand"]


def _rotation(matrix: Sequence[Sequence[float]] | np.ndarray | None, name: str) -> np.ndarray:
    if matrix is None:
        return np.eye(3)
    R = rotation(matrix)
    if R is None:
        raise HandError(
            f"hand_frame of {name} is not a 3 x 3 rotation (orthonormal, det +1); "
            "give its rows as the common x, y, z axes in base coordinates"
        )
    return R


def _last_joint(model: pin.Model, frame: str) -> str:
    """The joint a frame moves with (its parent joint's name)."""
    return str(model.names[model.frames[model.getFrameId(frame)].parentJoint])


class Hand:
    """A hand model: Pinocchio model, joint order, limits, start configuration, reference points.

    Build it with :func:`synergy_kin.load_hand`. Configurations ``q`` are in the hand's joint order
    (:attr:`joint_names`): the independent joints, mimic joints left out unless the hand was
    loaded with ``mimic=False``.

    Parameters
    ----------
    urdf_xml
        The URDF document.
    name
        A label for messages and outputs.
    reference_points
        Frames (or points in frames) whose positions define the virtual object; default: the tip
        frames.
    tip_frames
        The fingertip frames; default: the leaf links of the kinematic tree.
    start
        Start configuration in the hand's joint order [rad]; default: the middle of the limits.
        For a hand loaded with ``mimic=False`` it may also list the coupled hand's joints only
        (a config written for the coupled hand): the mimic joints then follow their leaders.
    mimic
        Honour ``<mimic>`` joints (default). With ``False`` they are independent joints.
    package_dirs
        Directories that ``package://NAME/...`` URIs resolve against, as ``DIR/NAME/...``
        (for meshes). A mesh found in none is warned about once, here (a
        :class:`~synergy_kin.errors.HandWarning`); the views then draw the hand from its
        kinematics.
    source
        Where the description came from (a path), kept for outputs.
    joint_to_joint
        For the joint-to-joint baseline when this hand is the robot: ``{joint: human_joint}`` or
        ``{joint: [human_joint, gain]}``.
    point_pairs
        For the fingertip baseline when this hand is the robot: ``{point: human_point}``.
    root_link
        Cut the hand out of a larger model (an arm, a humanoid): only the joints below this link
        move; every other joint is fixed at its neutral value (zero) and the link's frame becomes
        the hand's base frame.
    hand_frame
        Rotation R (3 x 3) from the base frame to the common hand frame, ``v_common = R v_base``:
        its rows are the common axes in base coordinates. The common frame is the paradigmatic
        hand's: x from the thumb side towards the little finger, y along the extended fingers,
        z out of the back of the hand (the palm faces -z). Default: identity. The mapping uses it
        to impose the human object's motion in the same anatomical directions on the robot.
    """

    def __init__(
        self,
        urdf_xml: str,
        *,
        name: str = "hand",
        reference_points: Sequence[ReferencePointLike] | None = None,
        tip_frames: Sequence[str] | None = None,
        start: Sequence[float] | np.ndarray | None = None,
        mimic: bool = True,
        package_dirs: Sequence[str | Path] = (),
        source: str | Path | None = None,
        joint_to_joint: Mapping[str, Any] | None = None,
        point_pairs: Mapping[str, str] | None = None,
        hand_frame: Sequence[Sequence[float]] | np.ndarray | None = None,
        root_link: str | None = None,
    ) -> None:
        self.name = name
        self.urdf_xml = urdf_xml
        self.source = Path(source) if source is not None else None
        self.package_dirs = tuple(str(p) for p in package_dirs)
        self.mimic = mimic
        self.joint_to_joint = dict(joint_to_joint or {})
        self.point_pairs = dict(point_pairs or {})
        #: the choices made for the user (tip frames, start configuration, ...), for messages
        self.notes: list[str] = []
        structure = load_structure(urdf_xml, name)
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
        tags = {
            j.name: (j.mimic.joint, float(j.mimic.multiplier or 1.0), float(j.mimic.offset or 0.0))
            for j in joints
            if j.mimic is not None and j.type != "fixed"
        }
        #: the mimic tags as declared: follower -> (leader, multiplier, offset)
        self._mimic_tags = tags
        self.coupling: JointCoupling = build_coupling(movable, tags if mimic else {}, outside, name)
        self.mimic_joint_names: tuple[str, ...] = tuple(self.coupling.declared)
        self._build_model(urdf_xml, outside, root_link)
        if not movable:
            where = f" below link {root_link!r}" if root_link else ""
            raise HandError(
                f"{name} has no movable joints{where}; a hand needs revolute or prismatic joints"
            )
        if root_link is not None:
            self.notes.append(
                f"root link {root_link}: {counted(len(self.coupling.independent), 'joint')} below "
                f"it can move, {counted(len(self._locked), 'other')} fixed at 0"
            )
        self._index_joints(movable)

        self._choose_tips(structure, joints, tip_frames)
        if start is not None and not mimic and len(start) == self.nq - len(tags):
            start = self._expand_mimic(start)
        if start is not None:
            self.start = self.as_configuration(start, check_limits=True, what="start configuration")
        self._ref_ids: list[int] = []
        self.reference_points: tuple[ReferencePoint, ...] = ()
        tips = [ReferencePoint(c.frame, c.offset) for c in self.tip_choices]
        self.set_reference_points(reference_points if reference_points else tips)
        if start is None:
            self.start, note = choose_start(self)
            self.notes.append(note)
        self._choose_frame(hand_frame)
        self.missing_meshes = missing_meshes(structure, self.package_dirs, self.source)
        if self.missing_meshes:
            warnings.warn(
                missing_meshes_message(name, self.missing_meshes, self.package_dirs, self.source),
                HandWarning,
                stacklevel=2,
            )

    # ----------------------------------------------------------------------------------- set-up
    def _choose_tips(
        self, structure: yourdfpy.URDF, joints: list[yourdfpy.Joint], given: Sequence[str] | None
    ) -> None:
        """The fingertips: the frames given, else each finger's end (:mod:`.tips`)."""
        if given:
            for f in given:
                self._frame_id(f)
            self.tip_choices: tuple[TipChoice, ...] = tuple(
                TipChoice(f, (0.0, 0.0, 0.0), _last_joint(self.model, f), "given") for f in given
            )
        else:
            q_open = self._to_pinocchio(open_configuration(self.lower, self.upper))
            self.tip_choices = choose_tips(
                structure, joints, self.model, q_open, self.package_dirs, self.source, self.name
            )
            ends = ", ".join(c.frame for c in self.tip_choices)
            self.notes.append(f"tip frames: {ends} (the end of each finger)")
            self.notes += [f"tip {c.frame}: {c.reason}" for c in self.tip_choices]
        self.tip_frames: tuple[str, ...] = tuple(c.frame for c in self.tip_choices)

    def _choose_frame(self, given: Sequence[Sequence[float]] | np.ndarray | None) -> None:
        """The common hand frame: the one given, else estimated from the kinematics."""
        if given is not None:
            self.hand_frame = _rotation(given, self.name)
            self.hand_frame_source = "given"
            return
        try:
            self.hand_frame, self.hand_frame_source = estimate_hand_frame(self)
        except ValueError as exc:
            self.hand_frame, self.hand_frame_source = np.eye(3), f"identity ({exc})"
        self.notes.append(f"hand frame: {self.hand_frame_source}")

    def _build_model(self, urdf_xml: str, outside: set[str], root_link: str | None) -> None:
        """The Pinocchio model, every joint independent (the coupling is applied here), reduced
        to the sub-tree below ``root_link``."""
        try:
            full = pin.buildModelFromXML(urdf_xml, mimic=False)
        except Exception as exc:  # Pinocchio raises RuntimeError/ValueError with its own text
            msg = " ".join(str(exc).split())
            raise HandError(f"Pinocchio cannot build {self.name} ({msg}); fix the URDF") from None
        self._full_model = full
        self._locked = [full.getJointId(n) for n in sorted(outside) if full.existJointName(n)]
        self.model = (
            pin.buildReducedModel(full, self._locked, pin.neutral(full)) if self._locked else full
        )
        self.data = self.model.createData()
        self._neutral = pin.neutral(self.model)
        self._velocity_coupling: np.ndarray | None = None
        self._collision: CollisionModel | None = None
        self._base_rot, self._base_pos = np.eye(3), np.zeros(3)
        if root_link is not None:
            pin.framesForwardKinematics(self.model, self.data, self._neutral)
            base = self.data.oMf[self.model.getFrameId(root_link)]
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
        self._check_limits(movable, lo, hi)
        self.lower, self.upper, self.velocity_limit = cut_limits(
            self.coupling, lo, hi, vel, self.name
        )

    def _check_limits(self, names: Sequence[str], lower: np.ndarray, upper: np.ndarray) -> None:
        bad = [
            n
            for n, lo, hi in zip(names, lower, upper, strict=True)
            if not (np.isfinite(lo) and np.isfinite(hi) and lo <= hi)
        ]
        if bad:
            raise HandError(
                f"{self.name}: joints {', '.join(bad)} have no finite position limits; "
                "give each a <limit lower=... upper=...>"
            )

    def _expand_mimic(self, q_coupled: Sequence[float] | np.ndarray) -> list[float]:
        """Values for every joint from values for the non-mimic ones (declared order)."""
        coupled = [n for n in self.joint_names if n not in self._mimic_tags]
        by_name = dict(zip(coupled, (float(v) for v in q_coupled), strict=True))
        pending = dict(self._mimic_tags)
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

    def _frame_id(self, frame: str) -> int:
        if not self.model.existFrame(frame):
            known = [f.name for f in self.model.frames if f.type == pin.FrameType.BODY]
            hint = ", ".join(known[:8]) + (", ..." if len(known) > 8 else "")
            raise FrameError(f"{self.name} has no frame {frame!r}; known links include {hint}")
        return int(self.model.getFrameId(frame))

    def set_reference_points(self, points: Sequence[ReferencePointLike] | str) -> None:
        """Choose the reference points (frame names, ``(frame, offset)`` pairs or ReferencePoints).

        Each point becomes an operational frame of the Pinocchio model, so that its position comes
        from Pinocchio directly.
        """
        if isinstance(points, str):
            points = [points]
        refs = [ReferencePoint.coerce(p) for p in points]
        if not refs:
            raise FrameError(f"{self.name}: no reference points given; name at least one frame")
        labels = [r.label for r in refs]
        dup = sorted({n for n in labels if labels.count(n) > 1})
        if dup:
            raise FrameError(
                f"{self.name}: duplicate reference point {', '.join(dup)}; name each once"
            )
        ids = []
        for ref in refs:
            parent = self.model.frames[self._frame_id(ref.frame)]
            placement = parent.placement * pin.SE3(np.eye(3), np.asarray(ref.offset, dtype=float))
            key = f"synergy_kin_ref:{ref.frame}:{ref.offset}"
            if self.model.existFrame(key):
                ids.append(self.model.getFrameId(key))
                continue
            frame = pin.Frame(
                key,
                parent.parentJoint,
                self.model.getFrameId(ref.frame),
                placement,
                pin.FrameType.OP_FRAME,
            )
            ids.append(self.model.addFrame(frame, False))
        self.data = self.model.createData()
        self._ref_ids = ids
        # the velocity coordinates that move each point: those of the joints supporting its frame
        self._supports = np.zeros((len(ids), self.model.nv), dtype=np.bool_)
        for i, fid in enumerate(ids):
            for j in self.model.supports[self.model.frames[fid].parentJoint]:
                joint = self.model.joints[j]
                if j > 0 and joint.nv > 0:
                    self._supports[i, joint.idx_v : joint.idx_v + joint.nv] = True
        self.reference_points = tuple(refs)
        self._generic_rank: int | None = None

    # ----------------------------------------------------------------------------- properties
    @property
    def nq(self) -> int:
        """Number of joints in the hand's configuration vector (mimic joints excluded)."""
        return len(self.joint_names)

    @property
    def mimic_joints(self) -> dict[str, tuple[str, float, float]]:
        """Mimic joints as declared: name -> (leader joint, multiplier, offset)."""
        return {f: (m.leader, m.multiplier, m.offset) for f, m in self.coupling.declared.items()}

    @property
    def generic_rank(self) -> int:
        """Rank of the reference points' Jacobian at a generic configuration.

        The largest rank seen at a few seeded random configurations within the limits: a hand
        whose fingers are planar (the modular hand) has fewer than 3n point directions by design,
        and only a drop *below* this rank is a singular configuration.
        """
        if self._generic_rank is None:
            rng = np.random.default_rng(0)
            ranks = [
                np.linalg.matrix_rank(
                    self.kinematics(rng.uniform(self.lower, self.upper))[1], tol=None
                )
                for _ in range(5)
            ]
            self._generic_rank = int(max(ranks))
        return self._generic_rank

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

    def has_geometry(self) -> bool:
        """Whether the hand has collision or visual geometry to check its fingers with."""
        try:
            self.collision_model()
        except HandError:
            return False
        return True

    def collision_model(self) -> CollisionModel:
        """The hand's self-collision geometry and pairs (:mod:`synergy_kin.hands.collision`),
        built on first use."""
        if self._collision is None:
            from synergy_kin.hands.collision import CollisionModel

            self._collision = CollisionModel(self)
        return self._collision

    def to_pinocchio_unchecked(self, q: np.ndarray) -> np.ndarray:
        """:meth:`to_pinocchio` of a checked float array (nq,): a loop's path."""
        return self._to_pinocchio(q)

    def point_kinematics(self, data: pin.Data) -> tuple[np.ndarray, np.ndarray]:
        """Positions (n, 3) [m] and Jacobian (3n, nq) of the reference points in the base frame
        from ``data`` after ``pinocchio.computeJointJacobians`` (see :meth:`kinematics`)."""
        upd = pin.updateFramePlacement
        world = np.array([upd(self.model, data, fid).translation for fid in self._ref_ids])
        # reshape: eigenpy returns a one-column matrix (a one-joint hand) as a flat vector
        return point_kinematics(
            data.J.reshape(6, -1), world, self._supports, self._coupling_v, self._coupling_cols,
            self._coupling_gains, self._base_rot, self._base_pos, self.nq,
        )  # fmt: skip

    @property
    def n_points(self) -> int:
        """Number of reference points."""
        return len(self._ref_ids)

    @property
    def point_names(self) -> tuple[str, ...]:
        """Labels of the reference points."""
        return tuple(r.label for r in self.reference_points)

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
        return self._to_pinocchio(self.as_configuration(q))

    def _to_pinocchio(self, q: np.ndarray) -> np.ndarray:
        return configuration(
            q, self._neutral, self._q_all, self.coupling.offset,
            self._coupling_rows, self._coupling_cols, self._coupling_gains,
        )  # fmt: skip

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
        return np.clip(q, self.lower, self.upper)

    # ------------------------------------------------------------------------- kinematics
    def kinematics(
        self, q: Sequence[float] | np.ndarray, check: bool = True
    ) -> tuple[np.ndarray, np.ndarray]:
        """Positions and stacked translational Jacobian of the reference points at ``q``.

        Parameters
        ----------
        q
            Configuration in the hand's joint order [rad].
        check
            Validate ``q`` (shape, finite values). A control loop that already holds a checked
            float array of shape (nq,) may skip it.

        Returns
        -------
        positions : ndarray, shape (n, 3)
            Reference-point positions in the hand base frame [m].
        jacobian : ndarray, shape (3n, nq)
            d positions / d q, rows point by point (x, y, z), columns in the hand's joint order,
            in the base frame's axes; a mimic joint's motion is included in its leader's column.
        """
        qp = self._to_pinocchio(self.as_configuration(q) if check else np.asarray(q))
        pin.computeJointJacobians(self.model, self.data, qp)  # also runs forward kinematics
        return self.point_kinematics(self.data)

    def positions(self, q: Sequence[float] | np.ndarray) -> np.ndarray:
        """Reference-point positions (n x 3) in the hand base frame at ``q`` [m]."""
        return self.kinematics(q)[0]

    def jacobian(self, q: Sequence[float] | np.ndarray) -> np.ndarray:
        """Stacked translational Jacobian (3n x nq) of the reference points at ``q``."""
        return self.kinematics(q)[1]

    @property
    def base_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """The hand base frame in the model's world frame: its rotation (3, 3) and origin (3,)
        [m] (identity and zero unless the hand is cut out of a larger description at
        ``root_link``); a world point ``p`` is ``R.T @ (p - origin)`` in the base frame."""
        return self._base_rot.copy(), self._base_pos.copy()

    def frame_position(self, frame: str, q: Sequence[float] | np.ndarray) -> np.ndarray:
        """Position of any frame of the hand at ``q`` [m], in the hand base frame."""
        fid = self._frame_id(frame)
        pin.forwardKinematics(self.model, self.data, self.to_pinocchio(q))
        p = pin.updateFramePlacement(self.model, self.data, fid).translation
        return self._base_rot.T @ (p - self._base_pos)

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
                self._full_model, xml, gtype, package_dirs=list(self.package_dirs)
            )
            if self._locked:  # re-attach the geometry to the reduced model's joints
                _, geom = pin.buildReducedModel(
                    self._full_model, geom, self._locked, pin.neutral(self._full_model)
                )
            return geom
        except (RuntimeError, ValueError, OSError) as exc:
            msg = " ".join(str(exc).split())
            raise HandError(
                f"cannot load the {kind} geometry of {self.name} ({msg}); check that its "
                f"package:// meshes are installed, or {MESH_DIRS_HINT}"
            ) from None

    def __repr__(self) -> str:
        return (
            f"Hand({self.name!r}, nq={self.nq}, points={list(self.point_names)}, "
            f"mimic={list(self.mimic_joint_names) if self.mimic else 'independent'})"
        )
