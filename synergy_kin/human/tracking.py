"""Position-level tracking: the robot's reference points follow where the human virtual object's
motion since a calibration carries them.

At the calibration the two objects are made to coincide: the human object (centre c0, shape
matrix M0, points P0) and the robot's at its configuration then (centre C0, points Q0), both in
their hands' common frames, ``k = r_robot / r_human`` (the enclosing spheres, the paper's k_sc).
Each frame the human object now (c, M) and the rotation R of its points since then give the
object's motion, its translation scaled by k and its rotation and strain as they are:

    Q_i* = C0 + k (c - c0) + M R M0^-1 (Q0_i - C0)

the position-level form of the paper's ``A_r K_c A_h^#`` (the robot object moved and strained as
the human's, carrying the robot's points). A tip's own motion, which no motion of the object holds
(a pinch moves two tips of five), is added with ``tip_weight`` for each robot point paired with a
human one: ``w k (P_j - c - M R M0^-1 (P0_j - c0))``, what the human tip did beyond where the
object carries it, at the robot's scale (0: the paper's object alone). The scale k is the
calibration's: the ratio of the enclosing spheres (the paper's k_sc) unless one is given (the
hands' finger lengths, :mod:`synergy_kin.human.calibration`).

The robot's points are pulled toward Q* by the solver, the error about their mean first and the
mean's error with ``center_weight`` (a hand of other proportions often cannot follow both; its
object's shape is what the grasp is), with any other tasks (a pinch) and under the joint box and
any other limits (the fingers kept apart). The target depends only on the human's current state
and the calibration, so nothing drifts.

The MVEE on measured points: its shape matrix does not change when the fit's axes swap order or
sign; a support switch moves it continuously; nearly coplanar tips give a semi-axis near zero,
whose ratio would swing the target with every millimetre of noise, so every semi-axis is padded
by ``pad`` times the largest (a thin axis's change counts as a change of a ``pad``-times-largest
one). ``pad = 0.3`` and ``center_weight = 0.3`` were chosen on the
benchmark of ``scripts/bench_retarget.py`` (see the README).
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence

import numpy as np

from synergy_kin._kernels import tracking as kernels
from synergy_kin.errors import MappingError, SynergyKinWarning
from synergy_kin.hands.hand import Hand
from synergy_kin.hands.state import HandState
from synergy_kin.objects import VirtualObject, VirtualShape, fit_shape, fit_virtual_object
from synergy_kin.solvers.damping import Damping
from synergy_kin.solvers.limits import JointLimits, Limit
from synergy_kin.solvers.solve import Solution, solve
from synergy_kin.solvers.solver import Solver
from synergy_kin.solvers.tasks import Task, TrackingTask

__all__ = ["Calibration", "ObjectTracker"]


class Calibration:
    """The two objects when they were made to coincide (see the module docstring).

    Parameters
    ----------
    human, human_points
        The human object and its points (n, 3) [m, common frame].
    robot, robot_points
        The robot's object and reference points [m, its base frame].
    frame
        The robot's ``hand_frame`` (rows: the common axes in its base coordinates).
    pad
        Added to every semi-axis, times the object's largest.
    scale
        The robot's size against the human's (default: the enclosing spheres' ratio).
    """

    def __init__(self, human: VirtualObject, human_points: np.ndarray, robot: VirtualObject,
                 robot_points: np.ndarray, frame: np.ndarray, pad: float,
                 scale: float | None = None) -> None:  # fmt: skip
        if not human.radius > 0.0:
            raise MappingError(
                "the human reference points coincide at the calibration; calibrate on a frame "
                "where the hand's points are apart"
            )
        self.k = robot.radius / human.radius if scale is None else float(scale)
        self.human_center = human.center.copy()
        self.human_points = np.ascontiguousarray(human_points, dtype=float)
        self.human_inverse_shape = kernels.shape_matrix(
            np.ascontiguousarray(human.axes),
            human.semi_axes,
            pad * float(human.semi_axes.max()),
            True,
        )
        self.robot_center = frame @ robot.center
        self.robot_points = np.ascontiguousarray(robot_points @ frame.T)


class ObjectTracker:
    """Pull a robot hand's reference points toward those the human object carries, one frame
    at a time.

    Parameters
    ----------
    robot
        The robot hand (its reference points define its object; its ``hand_frame`` the common
        directions).
    solver
        A solver (:mod:`synergy_kin.solvers`); one that enforces limits keeps the joints inside
        them.
    kind
        The virtual object: ``"ellipsoid"`` or ``"sphere"``.
    gain
        The fraction of the error corrected per frame (1: all of it).
    center_weight
        Weight (> 0) of the reference points' mean error against their shape's.
    pad
        Added to every semi-axis, times the enclosing radius (see the module docstring).
    pairs
        The human point each robot point follows with its own motion (-1: none).
    tip_weight
        How much of that motion it follows (see the module docstring).
    velocity_scale
        The robot's joint velocity limits times this (0: none).
    limits
        Limits the solve keeps besides the joint limits (e.g.
        :class:`synergy_kin.solvers.limits.SelfCollisionLimit`), for a solver that enforces
        limits.
    tasks
        Tasks solved with the tracking's (:class:`~synergy_kin.solvers.tasks.Task`, e.g. the
        pinch).
    damping
        The tracking solve's damping (default: the solver's own).

    Attributes
    ----------
    last
        The last step's :class:`~synergy_kin.solvers.Solution` (None before the first).
    infeasible
        The steps since the last reset whose limits' rows could not be kept within the joint
        limits (the first is warned about: a :class:`~synergy_kin.errors.SynergyKinWarning`).
    """

    def __init__(self, robot: Hand, solver: Solver, kind: str = "ellipsoid", gain: float = 1.0,
                 center_weight: float = 0.3, pad: float = 0.3,
                 pairs: Sequence[int] | np.ndarray | None = None, tip_weight: float = 0.0,
                 velocity_scale: float = 1.0, limits: Sequence[Limit] = (),
                 tasks: Sequence[Task] = (), damping: Damping | None = None) -> None:  # fmt: skip
        self.tracking = TrackingTask(center_weight, gain)
        if not (np.isfinite(pad) and pad >= 0.0):
            raise MappingError(f"pad must be a finite number >= 0, got {pad!r}")
        if kind not in ("ellipsoid", "sphere"):
            raise MappingError(f"unknown virtual object {kind!r}; choose ellipsoid or sphere")
        if not (velocity_scale >= 0.0):
            raise MappingError(f"velocity_scale must be >= 0, got {velocity_scale!r}")
        self.robot, self.solver, self.kind, self.pad = robot, solver, kind, float(pad)
        self.tip_weight = float(tip_weight)
        self.pairs = np.full(robot.n_points, -1, dtype=np.int64)
        if pairs is not None:
            self.pairs[:] = np.asarray(pairs, dtype=np.int64)
        velocity = robot.velocity_limit * velocity_scale if velocity_scale > 0 else np.full(
            robot.nq, np.inf
        )  # fmt: skip
        self.joint_limits = JointLimits(robot.lower, robot.upper, velocity)
        self.limits: tuple[Limit, ...] = (self.joint_limits, *limits)
        self.tasks = tuple(tasks)
        self.damping = damping
        needs = solver.enforces_limits and any(limit.needs_collisions for limit in limits)
        needs = needs or any(task.needs_collisions for task in self.tasks)
        self.state = HandState(robot, robot.start, collisions=needs)
        self.last: Solution | None = None
        self.infeasible = 0
        self._frame = np.array(robot.hand_frame, dtype=float)  # writable, as the kernels take it
        self.calibration: Calibration | None = None
        self._warm: object = None

    def reset(self) -> None:
        """Forget the calibration, the human object's warm start and the collision queries'."""
        self.calibration = None
        self._warm = None
        self.state.reset()
        self.last, self.infeasible = None, 0

    def human_object(self, points: np.ndarray) -> VirtualShape:
        """The human object's shape of ``points`` (finite, contiguous (n, 3) [m], common frame),
        warm-started from the last."""
        shape = fit_shape(self.kind, points, self._warm)
        self._warm = shape.warm
        return shape

    def calibrate(
        self, human_points: np.ndarray, q_r: np.ndarray, scale: float | None = None
    ) -> Calibration:
        """Make the objects coincide: the human's of ``human_points``, the robot's at ``q_r``,
        the robot ``scale`` times the human's size (default: the enclosing spheres' ratio)."""
        human = fit_virtual_object(self.kind, human_points, None)
        points = self.robot.positions(q_r)
        robot = fit_virtual_object(self.kind, points, None, check=False)
        self.calibration = Calibration(
            human, human_points, robot, points, self._frame, self.pad, scale
        )
        return self.calibration

    def targets(self, human_points: np.ndarray) -> np.ndarray:
        """The robot's reference points (n_r, 3) [m, its base frame] carried by the motion of
        the human object of ``human_points`` (n, 3) [m, common frame] since the calibration,
        with each paired tip's own motion (see the module docstring)."""
        cal = self.calibration
        if cal is None:
            raise MappingError("the tracker is not calibrated; call calibrate() first")
        if human_points.shape != cal.human_points.shape or not np.isfinite(human_points).all():
            raise MappingError(
                f"the human points have shape {human_points.shape} or NaN; give finite points of "
                f"the calibration's shape {cal.human_points.shape}"
            )
        human = self.human_object(np.ascontiguousarray(human_points, dtype=float))
        return kernels.carried_points(
            human_points, human.center, human.axes, human.semi_axes,
            self.pad * float(human.semi_axes.max()),
            cal.human_points, cal.human_center, cal.human_inverse_shape, cal.robot_points,
            cal.robot_center, cal.k, self._frame, self.pairs, self.tip_weight,
        )  # fmt: skip

    def step(self, targets: np.ndarray, q_r: np.ndarray, dt: float) -> np.ndarray:
        """The robot configuration [rad] after one correction from ``q_r`` toward ``targets``
        (with the tasks and under the limits; :attr:`last` says how the solve went)."""
        state = self.state
        state.update(q_r)
        self.tracking.set_targets(targets)
        self.last = solve(
            state, (self.tracking, *self.tasks), self.limits, dt, self.solver,
            damping=self.damping, rank=self.robot.generic_rank,
        )  # fmt: skip
        if not self.last.feasible:
            self.infeasible += 1
            if self.infeasible == 1:
                warnings.warn(
                    "a step's self-collision rows could not be kept within the joint limits (the "
                    "fingers start inside each other?): it kept the joint limits alone, and the "
                    "collision check shortened it; such steps are counted (infeasible_steps)",
                    SynergyKinWarning,
                    stacklevel=3,
                )
        return self.last.integrate(q_r, dt)
