"""A hand: its kinematic model with its reference points, start configuration and common frame.

Units are SI: positions in metres [m], joint values in radians [rad] (metres for prismatic joints).
Configurations are in the hand's joint order (:mod:`synergy_kin.hands.model`).

A :class:`Hand` is immutable and holds no Pinocchio data: a loop that runs its kinematics makes a
:class:`~synergy_kin.hands.state.HandState`; :meth:`Hand.kinematics` and its kin are one-off
conveniences that make one each call. Other points than the reference points are a
:class:`~synergy_kin.hands.points.PointSet` (:meth:`Hand.point_set`), and a hand with other
reference points is :meth:`Hand.with_reference_points` (the same model, not parsed again).
"""

from __future__ import annotations

import copy
import warnings
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin

from synergy_kin._math import rotation
from synergy_kin.errors import HandError, HandWarning
from synergy_kin.hands.collision import CollisionModel
from synergy_kin.hands.description import missing_meshes_message
from synergy_kin.hands.frame import estimate_hand_frame
from synergy_kin.hands.model import HandModel
from synergy_kin.hands.points import PointSet
from synergy_kin.hands.reference import ReferencePoint, ReferencePointLike
from synergy_kin.hands.start import choose_start, generic_rank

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


class Hand(HandModel):
    """A hand model: Pinocchio model, joint order, limits, start configuration, reference points.

    Build it with :func:`synergy_kin.load_hand`. Configurations ``q`` are in the hand's joint order
    (:attr:`joint_names`): the independent joints, mimic joints left out unless the hand was
    loaded with ``mimic=False``.

    Parameters
    ----------
    urdf_xml, name, tip_frames, mimic, source, root_link
        As :class:`~synergy_kin.hands.model.HandModel`.
    package_dirs
        As :class:`~synergy_kin.hands.model.HandModel`; a mesh found in none is warned about once,
        here (a :class:`~synergy_kin.errors.HandWarning`), and the views then draw the hand from
        its kinematics.
    reference_points
        Frames (or points in frames) whose positions define the virtual object; default: the tip
        frames.
    start
        Start configuration in the hand's joint order [rad]; default: chosen away from the limits
        and singular configurations (:func:`synergy_kin.hands.start.choose_start`). For a hand
        loaded with ``mimic=False`` it may also list the coupled hand's joints only (a config
        written for the coupled hand): the mimic joints then follow their leaders.
    joint_to_joint
        For the joint-to-joint baseline when this hand is the robot: ``{joint: human_joint}`` or
        ``{joint: [human_joint, gain]}``.
    point_pairs
        For the fingertip baseline when this hand is the robot: ``{point: human_point}``.
    hand_frame
        Rotation R (3 x 3) from the base frame to the common hand frame, ``v_common = R v_base``:
        its rows are the common axes in base coordinates. The common frame is the paradigmatic
        hand's: x from the thumb side towards the little finger, y along the extended fingers,
        z out of the back of the hand (the palm faces -z). Default: estimated from the kinematics
        (:func:`synergy_kin.hands.frame.estimate_hand_frame`). The mapping uses it to impose the
        human object's motion in the same anatomical directions on the robot.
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
        super().__init__(
            urdf_xml, name=name, tip_frames=tip_frames, mimic=mimic, package_dirs=package_dirs,
            source=source, root_link=root_link,
        )  # fmt: skip
        self.joint_to_joint = dict(joint_to_joint or {})
        self.point_pairs = dict(point_pairs or {})
        self._collision: CollisionModel | None = None
        if start is not None and not mimic and len(start) == self.nq - len(self.mimic_tags):
            start = self.expand_mimic(start)
        if start is not None:
            self.start = self.as_configuration(start, check_limits=True, what="start configuration")
        tips = [ReferencePoint(c.frame, c.offset) for c in self.tip_choices]
        self._use_points(self.point_set(reference_points if reference_points else tips))
        if start is None:
            self.start, note = choose_start(self, self.reference_set)
            self.notes.append(note)
        self.start.setflags(write=False)
        if hand_frame is not None:
            self.hand_frame = _rotation(hand_frame, self.name)
            self.hand_frame_source = "given"
        else:
            try:
                self.hand_frame, self.hand_frame_source = estimate_hand_frame(self)
            except ValueError as exc:
                self.hand_frame, self.hand_frame_source = np.eye(3), f"identity ({exc})"
            self.notes.append(f"hand frame: {self.hand_frame_source}")
        self.hand_frame.setflags(write=False)
        if self.missing_meshes:
            warnings.warn(
                missing_meshes_message(name, self.missing_meshes, self.package_dirs, self.source),
                HandWarning,
                stacklevel=2,
            )

    def _use_points(self, points: PointSet) -> None:
        self.reference_set = points
        self.reference_points: tuple[ReferencePoint, ...] = points.points
        self._generic_rank: int | None = None

    def with_reference_points(
        self, points: Sequence[ReferencePointLike] | tuple[str, ...] | str
    ) -> Hand:
        """This hand with other reference points (frame names, ``(frame, offset [m])`` pairs or
        ReferencePoints): the same model, start and frame, nothing parsed again."""
        other = copy.copy(self)
        other._use_points(self.point_set(points))
        return other

    # ----------------------------------------------------------------------------- properties
    @property
    def n_points(self) -> int:
        """Number of reference points."""
        return len(self.reference_points)

    @property
    def point_names(self) -> tuple[str, ...]:
        """Labels of the reference points."""
        return self.reference_set.names

    @property
    def generic_rank(self) -> int:
        """Rank of the reference points' Jacobian at a generic configuration
        (:func:`synergy_kin.hands.start.generic_rank`): only a drop *below* it is a singular
        configuration."""
        if self._generic_rank is None:
            self._generic_rank = generic_rank(self, self.reference_set)
        return self._generic_rank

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
            self._collision = CollisionModel(self)
        return self._collision

    # ------------------------------------------------------------------------- kinematics
    def kinematics(
        self, q: Sequence[float] | np.ndarray, check: bool = True
    ) -> tuple[np.ndarray, np.ndarray]:
        """Positions and stacked translational Jacobian of the reference points at ``q`` (a
        one-off: a loop keeps a :class:`~synergy_kin.hands.state.HandState`).

        Parameters
        ----------
        q
            Configuration in the hand's joint order [rad].
        check
            Validate ``q`` (shape, finite values).

        Returns
        -------
        positions : ndarray, shape (n, 3)
            Reference-point positions in the hand base frame [m].
        jacobian : ndarray, shape (3n, nq)
            d positions / d q, rows point by point (x, y, z), columns in the hand's joint order,
            in the base frame's axes; a mimic joint's motion is included in its leader's column.
        """
        qp = self.to_pinocchio_unchecked(self.as_configuration(q) if check else np.asarray(q))
        data = self.model.createData()
        pin.computeJointJacobians(self.model, data, qp)  # also runs forward kinematics
        return self.point_kinematics(data, self.reference_set)

    def positions(self, q: Sequence[float] | np.ndarray) -> np.ndarray:
        """Reference-point positions (n x 3) in the hand base frame at ``q`` [m] (a one-off)."""
        return self.kinematics(q)[0]

    def jacobian(self, q: Sequence[float] | np.ndarray) -> np.ndarray:
        """Stacked translational Jacobian (3n x nq) of the reference points at ``q``."""
        return self.kinematics(q)[1]

    def frame_position(self, frame: str, q: Sequence[float] | np.ndarray) -> np.ndarray:
        """Position of any frame of the hand at ``q`` [m], in the hand base frame."""
        fid = self.frame_id(frame)
        data = self.model.createData()
        pin.forwardKinematics(self.model, data, self.to_pinocchio(q))
        p = pin.updateFramePlacement(self.model, data, fid).translation
        R, t = self.base_pose
        return R.T @ (p - t)

    def __repr__(self) -> str:
        return (
            f"Hand({self.name!r}, nq={self.nq}, points={list(self.point_names)}, "
            f"mimic={list(self.mimic_joint_names) if self.mimic else 'independent'})"
        )
