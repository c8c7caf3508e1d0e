"""A hand: a URDF or xacro description on Pinocchio, with its joint order and reference points.

Units are SI: positions in metres [m], joint values in radians [rad] (metres for prismatic joints).

Joint order. Pinocchio orders a model's joints by walking the URDF tree with sibling joints sorted
by name. Every vector this module takes or gives is instead in the *hand's joint order*: the order
in which the movable, non-mimic joints are declared in the URDF file. :class:`Hand` converts to and
from Pinocchio's order by joint name; ``Hand.joint_names`` is the hand's order and
``Hand.pin_joint_names`` Pinocchio's.
"""

from __future__ import annotations

import io
import warnings
import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
import yourdfpy

from synergy_kin.errors import ConfigurationError, FrameError, HandError, HandWarning

__all__ = [
    "ReferencePoint",
    "Hand",
    "expand_xacro",
    "read_description",
]

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


@dataclass(frozen=True)
class ReferencePoint:
    """A point fixed in a frame of the hand.

    Parameters
    ----------
    frame
        Name of a Pinocchio frame (a link, a fixed-joint frame or a joint) of the hand.
    offset
        Position of the point in that frame [m].
    name
        Label of the point; defaults to the frame name.
    """

    frame: str
    offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    name: str = ""

    @property
    def label(self) -> str:
        """The point's name, or its frame's when it has none."""
        return self.name or self.frame

    @staticmethod
    def coerce(spec: str | tuple[str, Sequence[float]] | ReferencePoint) -> ReferencePoint:
        """Make a ReferencePoint of a frame name, a ``(frame, offset)`` pair or a ReferencePoint."""
        if isinstance(spec, ReferencePoint):
            return spec
        if isinstance(spec, str):
            return ReferencePoint(spec)
        try:
            frame, offset = spec
            off = tuple(float(v) for v in offset)
        except (TypeError, ValueError):
            raise FrameError(
                f"reference point {spec!r} is not a frame name or a (frame, (x, y, z)) pair; "
                "give one of those"
            ) from None
        if len(off) != 3 or not np.all(np.isfinite(off)):
            raise FrameError(
                f"reference point offset {offset!r} of frame {frame!r} must be 3 finite numbers [m]"
            )
        return ReferencePoint(str(frame), off)  # type: ignore[arg-type]


def expand_xacro(path: str | Path, args: Mapping[str, str] | None = None) -> str:
    """Expand a xacro file into URDF XML.

    Parameters
    ----------
    path
        The ``.xacro`` file; includes are resolved relative to it.
    args
        xacro arguments (``<xacro:arg>``), name to value.

    Returns
    -------
    str
        The URDF document.
    """
    import xacro  # imported here: xacro is slow to import and only xacro sources need it

    path = Path(path)
    if not path.is_file():
        raise HandError(f"xacro file {str(path)!r} not found; check the path")
    try:
        doc = xacro.process_file(str(path), mappings={k: str(v) for k, v in (args or {}).items()})
    except Exception as exc:  # xacro raises XacroException, XML and name errors alike
        msg = " ".join(str(exc).split()) or type(exc).__name__
        hint = (
            "pass it with xacro_args / --xacro-arg NAME=VALUE"
            if "arg" in msg.lower()
            else ("fix the xacro source")
        )
        raise HandError(f"cannot expand xacro file {path.name}: {msg}; {hint}") from None
    return doc.toprettyxml(indent="  ")


def read_description(source: str | Path, xacro_args: Mapping[str, str] | None = None) -> str:
    """Read a URDF or xacro file and return checked URDF XML text.

    Files whose name ends in ``.xacro`` are expanded with :func:`expand_xacro`. The text must be
    well-formed XML whose root element is ``<robot>``.
    """
    path = Path(source)
    if not path.exists():
        raise HandError(
            f"hand description {str(path)!r} not found; check the path or give a built-in hand name"
        )
    if not path.is_file():
        raise HandError(f"hand description {str(path)!r} is not a file; give a URDF or xacro file")
    if path.name.endswith(".xacro"):
        text = expand_xacro(path, xacro_args)
    else:
        try:
            text = path.read_text()
        except (OSError, UnicodeDecodeError) as exc:
            raise HandError(f"cannot read {path.name}: {exc}; give a text URDF file") from None
    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        raise HandError(f"{path.name} is not well-formed XML ({exc}); fix the file") from None
    if root.tag != "robot":
        raise HandError(
            f"{path.name} is XML but not a URDF (root element <{root.tag}>, expected <robot>); "
            "give a URDF or xacro file"
        )
    return text


def _load_structure(urdf_xml: str, name: str) -> yourdfpy.URDF:
    """The URDF's links and joints as yourdfpy reads them (no meshes loaded)."""
    try:
        return yourdfpy.URDF.load(
            io.BytesIO(urdf_xml.encode()),
            build_scene_graph=False,
            build_collision_scene_graph=False,
            load_meshes=False,
            load_collision_meshes=False,
        )
    except Exception as exc:  # yourdfpy raises assorted errors on schema violations
        msg = " ".join(str(exc).split()) or type(exc).__name__
        raise HandError(f"{name} is not a valid URDF ({msg}); fix the file") from None


def _resolve_mesh(uri: str, package_dirs: Sequence[str], base: Path | None) -> Path | None:
    """The file a URDF mesh URI names, or None when it cannot be found."""
    if uri.startswith("package://"):
        rest = uri.removeprefix("package://")
        hits = (Path(d) / rest for d in package_dirs)
        return next((p for p in hits if p.is_file()), None)
    path = Path(uri.removeprefix("file://"))
    if not path.is_absolute() and base is not None:
        path = base.parent / path
    return path if path.is_file() else None


def _missing_meshes(
    structure: yourdfpy.URDF, package_dirs: Sequence[str], source: Path | None
) -> list[str]:
    missing = []
    for link in structure.link_map.values():
        for item in [*link.visuals, *link.collisions]:
            mesh = item.geometry.mesh if item.geometry is not None else None
            if mesh is not None and _resolve_mesh(mesh.filename, package_dirs, source) is None:
                missing.append(mesh.filename)
    return sorted(set(missing))


def _subtree_joints(robot: yourdfpy.URDF, root_link: str) -> set[str]:
    """Names of the joints below ``root_link`` in the kinematic tree."""
    children: dict[str, list[yourdfpy.Joint]] = {}
    for joint in robot.joint_map.values():
        children.setdefault(joint.parent, []).append(joint)
    found, stack = set(), [root_link]
    while stack:
        for joint in children.get(stack.pop(), []):
            found.add(joint.name)
            stack.append(joint.child)
    return found


def _rotation(matrix: Sequence[Sequence[float]] | np.ndarray | None, name: str) -> np.ndarray:
    if matrix is None:
        return np.eye(3)
    R = np.asarray(matrix, dtype=float)
    if R.shape != (3, 3) or not np.allclose(R @ R.T, np.eye(3), atol=1e-9) or np.linalg.det(R) < 0:
        raise HandError(
            f"hand_frame of {name} is not a 3 x 3 rotation (orthonormal, det +1); "
            "give its rows as the common x, y, z axes in base coordinates"
        )
    return R


class Hand:
    """A hand model: Pinocchio model, joint order, limits, start configuration, reference points.

    Build it with :func:`synergy_kin.load_hand`. Configurations ``q`` are in the hand's joint order
    (:attr:`joint_names`), mimic joints left out unless the hand was loaded with ``mimic=False``.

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
        (a config written for the coupled hand): the mimic joints then follow their masters.
    mimic
        Honour ``<mimic>`` joints (default). With ``False`` they are independent joints.
    package_dirs
        Directories that ``package://`` URIs resolve against (for meshes).
    source
        Where the description came from (a path), kept for outputs.
    joint_correspondence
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
        reference_points: Sequence[str | tuple[str, Sequence[float]] | ReferencePoint]
        | None = None,
        tip_frames: Sequence[str] | None = None,
        start: Sequence[float] | np.ndarray | None = None,
        mimic: bool = True,
        package_dirs: Sequence[str | Path] = (),
        source: str | Path | None = None,
        joint_correspondence: Mapping[str, Any] | None = None,
        point_pairs: Mapping[str, str] | None = None,
        hand_frame: Sequence[Sequence[float]] | np.ndarray | None = None,
        root_link: str | None = None,
    ) -> None:
        self.name = name
        self.urdf_xml = urdf_xml
        self.source = Path(source) if source is not None else None
        self.package_dirs = tuple(str(p) for p in package_dirs)
        self.mimic = mimic
        self.joint_correspondence = dict(joint_correspondence or {})
        self.point_pairs = dict(point_pairs or {})
        self.hand_frame = _rotation(hand_frame, name)
        #: the choices made for the user (tip frames, start configuration, ...), for messages
        self.notes: list[str] = []
        structure = _load_structure(urdf_xml, name)
        keep = set(structure.joint_map)
        if root_link is not None:
            if root_link not in structure.link_map:
                links = ", ".join(list(structure.link_map)[:8])
                raise FrameError(
                    f"{name} has no link {root_link!r} to use as root; links include {links}, ..."
                )
            keep = _subtree_joints(structure, root_link)
        self.root_link = root_link
        joints = [j for j in structure.joint_map.values() if j.name in keep]
        self._mimic = {
            j.name: (j.mimic.joint, float(j.mimic.multiplier or 1.0), float(j.mimic.offset or 0.0))
            for j in joints
            if j.mimic is not None
        }
        declared = [j.name for j in joints if j.type != "fixed" and (not mimic or j.mimic is None)]
        self.mimic_joint_names: tuple[str, ...] = tuple(self._mimic)
        try:
            full = pin.buildModelFromXML(urdf_xml, mimic=mimic)
        except Exception as exc:  # Pinocchio raises RuntimeError/ValueError with its own text
            msg = " ".join(str(exc).split())
            raise HandError(f"Pinocchio cannot build {name} ({msg}); fix the URDF") from None
        self._full_model = full
        self._locked = [
            full.getJointId(j.name)
            for j in structure.joint_map.values()
            if j.type != "fixed"
            and j.name not in keep
            and j.mimic is None
            and full.existJointName(j.name)
        ]
        self.model = (
            pin.buildReducedModel(full, self._locked, pin.neutral(full)) if self._locked else full
        )
        self.data = self.model.createData()
        self._neutral = pin.neutral(self.model)
        self._base_rot: np.ndarray | None = None
        self._base_pos = np.zeros(3)
        if root_link is not None:
            pin.framesForwardKinematics(self.model, self.data, self._neutral)
            base = self.data.oMf[self.model.getFrameId(root_link)]
            self._base_rot, self._base_pos = base.rotation.copy(), base.translation.copy()
            self.notes.append(
                f"root link {root_link}: {len(declared)} joints below it move, "
                f"{len(self._locked)} others are fixed at 0"
            )
        if not declared:
            where = f" below link {root_link!r}" if root_link else ""
            raise HandError(
                f"{name} has no movable joints{where}; a hand needs revolute or prismatic joints"
            )

        idx_q, idx_v = [], []
        for jname in declared:
            jid = self.model.getJointId(jname)
            joint = self.model.joints[jid]
            if joint.nq != 1 or joint.nv != 1:
                raise HandError(
                    f"joint {jname!r} of {name} is {joint.shortname()} ({joint.nq} coordinates); "
                    "only revolute and prismatic joints are supported: give it limits as revolute"
                )
            idx_q.append(joint.idx_q)
            idx_v.append(joint.idx_v)
        if sorted(idx_v) != list(range(self.model.nv)):
            raise HandError(f"{name}: the movable joints do not cover the model's velocity vector")
        self.joint_names: tuple[str, ...] = tuple(declared)
        self._q_index = np.array(idx_q, dtype=int)
        self._v_index = np.array(idx_v, dtype=int)
        self.pin_joint_names: tuple[str, ...] = tuple(
            n for i, n in enumerate(self.model.names) if i > 0 and self.model.joints[i].nq == 1
        )
        self.lower = self.model.lowerPositionLimit[self._q_index].copy()
        self.upper = self.model.upperPositionLimit[self._q_index].copy()
        self.velocity_limit = self.model.velocityLimit[self._v_index].copy()
        self._check_limits()

        if tip_frames:
            self.tip_frames: tuple[str, ...] = tuple(tip_frames)
        else:
            self.tip_frames = self._leaf_frames(structure, keep)
            self.notes.append(f"tip frames: the leaf links {', '.join(self.tip_frames)}")
        for f in self.tip_frames:
            self._frame_id(f)
        if start is not None and not mimic and len(start) == self.nq - len(self._mimic):
            start = self._expand_mimic(start)
        if start is not None:
            self.start = self.as_configuration(start, check_limits=True, what="start configuration")
        self._ref_ids: list[int] = []
        self.reference_points: tuple[ReferencePoint, ...] = ()
        self.set_reference_points(reference_points if reference_points else self.tip_frames)
        if start is None:
            self.start = self._choose_start()
        self.missing_meshes = _missing_meshes(structure, self.package_dirs, self.source)
        if self.missing_meshes:
            warnings.warn(
                f"{name}: {len(self.missing_meshes)} meshes not found (first: "
                f"{self.missing_meshes[0]}); kinematics work, a view needs them: give their "
                "package directory in package_dirs",
                HandWarning,
                stacklevel=2,
            )

    def _choose_start(self) -> np.ndarray:
        """A start configuration away from the limits and from singular configurations.

        Tries fractions of each joint's range, the middle first, and takes the first where the
        reference points' Jacobian keeps its generic rank with σ_min >= 1e-2 σ_max (a straight
        finger drops rank); else the best-conditioned one tried.
        """
        best, best_ratio, best_frac = None, -1.0, 0.5
        for frac in (0.5, 0.35, 0.65, 0.2, 0.8):
            q = self.lower + frac * (self.upper - self.lower)
            s = np.linalg.svd(self.kinematics(q)[1], compute_uv=False)
            ratio = float(s[self.generic_rank - 1] / s[0]) if s[0] > 0 else 0.0
            if ratio > best_ratio:
                best, best_ratio, best_frac = q, ratio, frac
            if ratio >= 1e-2:
                break
        self.notes.append(
            f"start configuration: {best_frac:.0%} of each joint's range (no start given); "
            f"point Jacobian sigma_min/sigma_max = {best_ratio:.2g} at rank {self.generic_rank}"
        )
        return best

    # ----------------------------------------------------------------------------------- set-up
    def _check_limits(self) -> None:
        bad = [
            n
            for n, lo, hi in zip(self.joint_names, self.lower, self.upper, strict=True)
            if not (np.isfinite(lo) and np.isfinite(hi) and lo <= hi)
        ]
        if bad:
            raise HandError(
                f"{self.name}: joints {', '.join(bad)} have no finite position limits; "
                "give each a <limit lower=... upper=...>"
            )

    def _expand_mimic(self, q_coupled: Sequence[float]) -> list[float]:
        """Values for every joint from values for the non-mimic ones (declared order)."""
        coupled = [n for n in self.joint_names if n not in self._mimic]
        by_name = dict(zip(coupled, (float(v) for v in q_coupled), strict=True))
        for jname, (master, mult, off) in self._mimic.items():
            by_name[jname] = mult * by_name[master] + off
        return [by_name[n] for n in self.joint_names]

    def _leaf_frames(self, structure: yourdfpy.URDF, keep: set[str]) -> tuple[str, ...]:
        """Links that no joint hangs from, in declaration order: the ends of the finger chains.

        Only chains with a movable joint count (a fixed sensor link on the palm is no fingertip).
        """
        joints = [j for j in structure.joint_map.values() if j.name in keep]
        parents = {j.parent for j in joints}
        by_child = {j.child: j for j in joints}
        leaves = []
        for joint in joints:
            if joint.child in parents:
                continue
            link, movable = joint.child, False
            while link in by_child and not movable:
                movable = by_child[link].type != "fixed"
                link = by_child[link].parent
            if movable and self.model.existFrame(joint.child):
                leaves.append(joint.child)
        if not leaves:
            raise FrameError(
                f"{self.name} has no fingertip candidates (no leaf link below a "
                "movable joint); name the reference frames"
            )
        return tuple(leaves)

    def _frame_id(self, frame: str) -> int:
        if not self.model.existFrame(frame):
            known = [f.name for f in self.model.frames if f.type == pin.FrameType.BODY]
            hint = ", ".join(known[:8]) + (", ..." if len(known) > 8 else "")
            raise FrameError(f"{self.name} has no frame {frame!r}; known links include {hint}")
        return self.model.getFrameId(frame)

    def set_reference_points(
        self, points: Sequence[str | tuple[str, Sequence[float]] | ReferencePoint]
    ) -> None:
        """Choose the reference points (frame names, ``(frame, offset)`` pairs or ReferencePoints).

        Each point becomes an operational frame of the Pinocchio model, so that its position and
        Jacobian come from Pinocchio directly.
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
        self.reference_points = tuple(refs)
        self._generic_rank: int | None = None

    # ----------------------------------------------------------------------------- properties
    @property
    def nq(self) -> int:
        """Number of joints in the hand's configuration vector (mimic joints excluded)."""
        return len(self.joint_names)

    @property
    def mimic_joints(self) -> dict[str, tuple[str, float, float]]:
        """Mimic joints: name -> (master joint, multiplier, offset)."""
        return dict(self._mimic)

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
        arr = np.asarray(q, dtype=float).reshape(-1) if np.ndim(q) <= 1 else None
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
        """Map a configuration in the hand's order to Pinocchio's configuration vector."""
        qp = self._neutral.copy()
        qp[self._q_index] = self.as_configuration(q)
        return qp

    def from_pinocchio(self, q_pin: np.ndarray) -> np.ndarray:
        """Map a Pinocchio configuration vector to the hand's joint order."""
        q_pin = np.asarray(q_pin, dtype=float)
        if q_pin.shape != (self.model.nq,):
            raise ConfigurationError(
                f"Pinocchio configuration of {self.name} has shape {q_pin.shape}, "
                f"expected ({self.model.nq},)"
            )
        return q_pin[self._q_index].copy()

    @property
    def velocity_index(self) -> np.ndarray:
        """Pinocchio velocity index of each joint in the hand's order (columns of a Jacobian)."""
        return self._v_index.copy()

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
            frame LOCAL_WORLD_ALIGNED; mimic joints' motion is included in their master's column.
        """
        qp = self._neutral.copy()
        qp[self._q_index] = self.as_configuration(q) if check else q
        model, data = self.model, self.data
        pin.computeJointJacobians(model, data, qp)  # also runs forward kinematics
        ids = self._ref_ids
        n = len(ids)
        upd, frame_jacobian = pin.updateFramePlacement, pin.getFrameJacobian
        pos = np.array([upd(model, data, fid).translation for fid in ids])
        # [:3] then reshape: eigenpy returns a 6 x 1 Jacobian as a flat vector
        jac = np.array([frame_jacobian(model, data, fid, _LWA)[:3] for fid in ids])
        jac = jac.reshape(3 * n, model.nv)[:, self._v_index]
        if self._base_rot is not None:  # express in the root link's frame
            R = self._base_rot
            pos = (pos - self._base_pos) @ R
            jac = np.einsum("ji,njk->nik", R, jac.reshape(n, 3, -1)).reshape(3 * n, -1)
        return pos, jac

    def positions(self, q: Sequence[float] | np.ndarray) -> np.ndarray:
        """Reference-point positions (n x 3) in the hand base frame at ``q`` [m]."""
        qp = self.to_pinocchio(q)
        pin.forwardKinematics(self.model, self.data, qp)
        pos = np.array(
            [
                pin.updateFramePlacement(self.model, self.data, fid).translation
                for fid in self._ref_ids
            ]
        )
        return self._to_base(pos)

    def _to_base(self, points: np.ndarray) -> np.ndarray:
        """Model-world points (n, 3) into the hand base frame (the root link's, when cut)."""
        if self._base_rot is None:
            return points
        return (points - self._base_pos) @ self._base_rot

    @property
    def base_placement(self) -> pin.SE3:
        """Placement of the hand base frame in the Pinocchio model's world frame."""
        if self._base_rot is None:
            return pin.SE3.Identity()
        return pin.SE3(self._base_rot, self._base_pos)

    def jacobian(self, q: Sequence[float] | np.ndarray) -> np.ndarray:
        """Stacked translational Jacobian (3n x nq) of the reference points at ``q``."""
        return self.kinematics(q)[1]

    def frame_position(self, frame: str, q: Sequence[float] | np.ndarray) -> np.ndarray:
        """Position of any frame of the hand at ``q`` [m]."""
        fid = self._frame_id(frame)
        pin.forwardKinematics(self.model, self.data, self.to_pinocchio(q))
        p = pin.updateFramePlacement(self.model, self.data, fid).translation.copy()
        return self._to_base(p[None, :])[0]

    def geometry_model(self, kind: str = "visual") -> pin.GeometryModel:
        """The hand's visual or collision geometry, meshes resolved through ``package_dirs``.

        Raises :class:`HandError` when a mesh cannot be found.
        """
        gtype = {"visual": pin.GeometryType.VISUAL, "collision": pin.GeometryType.COLLISION}[kind]
        if self.missing_meshes:
            raise HandError(
                f"{self.name}: mesh {self.missing_meshes[0]} not found "
                f"({len(self.missing_meshes)} missing); install its package or give its "
                "directory in package_dirs"
            )
        try:
            geom = pin.buildGeomFromUrdfString(
                self._full_model, self.urdf_xml, gtype, package_dirs=list(self.package_dirs)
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
                "package:// meshes are installed or give their directory in package_dirs"
            ) from None

    def __repr__(self) -> str:
        return (
            f"Hand({self.name!r}, nq={self.nq}, points={list(self.point_names)}, "
            f"mimic={list(self.mimic_joint_names) if self.mimic else 'independent'})"
        )
