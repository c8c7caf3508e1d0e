"""The Mapper: the state of a synergy mapping (both hands) and its step loop.

Object-based methods (paper, eq. 9-19)::

    q̇_r = J_r^# A_r K_c A_h^# J_h S_h ż          S_r = J_r^# A_r K_c A_h^# J_h S_h

The map depends on both hands' configurations, so :meth:`Mapper.step` recomputes everything at each
step of the motion (the non-linear mapping of section III-B). What the robot is asked to do is the
method's (:mod:`synergy_kin.mapping.method`), how joint velocities follow the solver's
(:mod:`synergy_kin.solvers`); the Mapper holds the state and advances it.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from synergy_kin._kernels import step as kernels
from synergy_kin.errors import ConfigurationError, MappingError, SynergyError
from synergy_kin.hands.hand import Hand
from synergy_kin.hands.state import HandState
from synergy_kin.mapping.method import MappingMethod, method_class
from synergy_kin.mapping.recorder import Recorder
from synergy_kin.mapping.state import MappingState
from synergy_kin.mapping.trajectory import Trajectory
from synergy_kin.objects import VirtualObject, fit_virtual_object
from synergy_kin.solvers.limits import JointLimits
from synergy_kin.solvers.solve import solve
from synergy_kin.solvers.solver import Solver, make_solver
from synergy_kin.solvers.tasks import VelocityTask
from synergy_kin.synergies.arrays import synergy_arrays

__all__ = ["MAX_STEPS", "Mapper"]

#: The most steps one :meth:`Mapper.run` records (about 100 numbers each): a longer run is
#: almost always a unit slip (dt in ms); split it, or drive :meth:`Mapper.step` yourself.
MAX_STEPS = 1_000_000


def _positive_seconds(value: float, what: str) -> float:
    try:
        seconds = float(value)
    except (TypeError, ValueError):
        seconds = math.nan
    if not (math.isfinite(seconds) and seconds > 0):
        raise MappingError(f"{what} must be a positive number of seconds, got {value!r}")
    return seconds


class Mapper:
    """Map the synergies of a human(-like) hand onto a robot hand, step by step.

    Parameters
    ----------
    human, robot
        The hands; their reference points are the ones used (a hand with others:
        ``Hand.with_reference_points``).
    method
        A registered method name (:func:`synergy_kin.mapping.method_names`: ``"ellipsoid"``, the
        paper; ``"sphere"``, T-RO 2013 / SynGrasp; ``"joint_to_joint"``; ``"fingertip"``) or a
        :class:`synergy_kin.mapping.MappingMethod` subclass.
    solver
        A registered solver name (``"pinv"``, ``"dls"``, ``"qp"``) or a
        :class:`synergy_kin.solvers.Solver`.
    synergies
        A synergy basis (with ``for_hand``, e.g. :class:`synergy_kin.SynergyBasis`) or a matrix
        S_h (human nq x nz); default: :func:`synergy_kin.default_synergies`.
    synergy_indices
        Which synergies (columns, 0-based) to use; default: all.
    human_q0, robot_q0
        Start configurations [rad]; default: the basis's mean posture (else the human's start)
        and the robot's start.
    k_sc
        A fixed scaling factor; default None: ``r_robot / r_human`` of the minimum enclosing
        spheres, recomputed at every step (it depends on both configurations).
    align_frames
        Express the human object's translation and rotation in the robot's base frame through
        both hands' ``hand_frame`` (default). ``False`` imposes them in the robot's base frame
        coordinates as they are, as SynGrasp does.
    **options
        The method's options (its ``options``, e.g. ``joint_to_joint`` for the joint-to-joint
        baseline, ``point_pairs`` for the fingertip one); every other option goes to
        :func:`synergy_kin.solvers.make_solver` (e.g. ``damping``, ``backend``).
    """

    def __init__(
        self,
        human: Hand,
        robot: Hand,
        method: str | type[MappingMethod] = "ellipsoid",
        solver: str | Solver = "dls",
        synergies: Any = None,
        *,
        synergy_indices: Sequence[int] | None = None,
        human_q0: Sequence[float] | np.ndarray | None = None,
        robot_q0: Sequence[float] | np.ndarray | None = None,
        k_sc: float | None = None,
        align_frames: bool = True,
        **options: Any,
    ) -> None:
        cls = method_class(method)
        method_options = {k: options.pop(k) for k in cls.options if k in options}
        self.human, self.robot = human, robot
        self.solver = make_solver(solver, **options)
        if synergies is None:
            from synergy_kin.synergies import default_synergies

            synergies = default_synergies()
        S, mean = synergy_arrays(synergies, human)
        if synergy_indices is not None:
            idx = list(synergy_indices)
            if not idx or min(idx) < 0 or max(idx) >= S.shape[1]:
                raise SynergyError(
                    f"synergy indices {idx} out of range 0..{S.shape[1] - 1}; "
                    "give 0-based column numbers of the basis"
                )
            S = S[:, idx]
        self.S_h = S
        for hand in (human, robot):
            if hand.n_points < cls.min_points:
                raise MappingError(
                    f"{hand.name} has {hand.n_points} reference point; the {cls.name} method "
                    f"needs at least {cls.min_points}: add reference frames"
                )
        q_h0 = human_q0 if human_q0 is not None else (mean if mean is not None else human.start)
        q_r0 = robot_q0 if robot_q0 is not None else robot.start
        self.human_q0 = human.as_configuration(q_h0, check_limits=True, what="human start")
        self.robot_q0 = robot.as_configuration(q_r0, check_limits=True, what="robot start")
        if k_sc is not None and not (np.isfinite(k_sc) and k_sc > 0):
            raise MappingError(f"k_sc must be a positive finite number, got {k_sc!r}")
        self.fixed_k_sc = None if k_sc is None else float(k_sc)
        self.limits = JointLimits(robot.lower, robot.upper, robot.velocity_limit)
        self.align_frames = align_frames
        #: robot_from_human rotation of directions (identity without frame alignment)
        self.R_rh = robot.hand_frame.T @ human.hand_frame if align_frames else np.eye(3)
        self.method: MappingMethod = cls(human, robot, self.R_rh, **method_options)
        self._joint_target = cls.target == "joints"
        self._rank_r = robot.generic_rank
        # both hands' states (their points and Jacobians), and the robot's point velocity task
        self._state_h = HandState(human, self.human_q0)
        self._state_r = HandState(robot, self.robot_q0)
        self._task = VelocityTask()
        self.reset()

    # --------------------------------------------------------------------------------- state
    def reset(self) -> None:
        """Return both hands to their start configurations."""
        self.q_h = self.human_q0.copy()
        self.q_r = self.robot_q0.copy()
        self.z = np.zeros(self.S_h.shape[1])
        self.time = 0.0
        self._prev_h: VirtualObject | None = None
        self._prev_r: VirtualObject | None = None
        self._state: MappingState | None = None

    def set_configuration(
        self,
        q_h: Sequence[float] | np.ndarray | None = None,
        q_r: Sequence[float] | np.ndarray | None = None,
    ) -> None:
        """Place the hands at ``q_h`` and / or ``q_r`` [rad] (checked against their limits),
        keeping the time, z and the objects' warm starts (for a caller that moves the hands
        itself between steps, such as :class:`synergy_kin.Retargeter`)."""
        if q_h is not None:
            self.q_h = self.human.as_configuration(
                q_h, check_limits=True, what="human configuration"
            )
        if q_r is not None:
            self.q_r = self.robot.as_configuration(
                q_r, check_limits=True, what="robot configuration"
            )
        self._state = None

    @property
    def nz(self) -> int:
        """Number of synergies mapped."""
        return int(self.S_h.shape[1])

    def state(self) -> MappingState:
        """Both hands, their virtual objects and the map at the current configurations."""
        if self._state is None:
            self._state = self._evaluate()
        return self._state

    def _evaluate(self) -> MappingState:
        kind = self.method.object_kind
        self._state_h.update(self.q_h)  # q_h, q_r are checked arrays
        self._state_r.update(self.q_r)
        p_h, J_h = self._state_h.points, self._state_h.jacobian
        p_r, J_r = self._state_r.points, self._state_r.jacobian
        # kinematics returns finite, contiguous (n, 3) arrays for the checked q_h, q_r
        obj_h = fit_virtual_object(kind, p_h, self._prev_h, check=False)
        obj_r = fit_virtual_object(kind, p_r, self._prev_r, check=False)
        if obj_h.radius <= 0.0:
            raise MappingError(
                f"the reference points of {self.human.name} coincide; choose "
                "distinct reference frames"
            )
        k_sc = self.fixed_k_sc if self.fixed_k_sc is not None else obj_r.radius / obj_h.radius
        # q_h, q_r are replaced, never changed in place, by a step: the state may hold them
        return MappingState(
            self.q_h, self.q_r, p_h, p_r, J_h, J_r, obj_h, obj_r, float(k_sc),
            obj_h.matrix, obj_r.matrix,
        )  # fmt: skip

    # ------------------------------------------------------------------------------- the map
    def point_velocity_map(self) -> np.ndarray | None:
        """M (3 n_r x nq_h): human joint velocity -> robot target point velocity.

        ``A_r R K_c A_h^# J_h`` for the object methods, ``k_sc R J_h`` on the paired points for
        fingertip; None for a method with a joint target (joint_to_joint).
        """
        return None if self._joint_target else self.method.velocity_map(self.state())

    def synergy_matrix(self) -> np.ndarray:
        """S_r (robot nq x nz) at the current configurations (eq. 19).

        For a solver that enforces limits this is the unconstrained map: limits depend on ż and
        dt.
        """
        return self.joint_velocity_map() @ self.S_h

    def joint_velocity_map(self) -> np.ndarray:
        """(robot nq x human nq): human joint velocity -> robot joint velocity at the current
        configurations (eq. 19 without ``S_h``; the unconstrained map, as
        :meth:`synergy_matrix`)."""
        st = self.state()
        M = self.method.velocity_map(st)
        if self._joint_target:
            return np.asarray(M)
        return self.solver.matrix(st.J_r, self._rank_r) @ M

    def object_velocity_matrix(self) -> np.ndarray:
        """``R K_c A_h^# J_h S_h``: the robot object's commanded parameter rates per unit ż.

        R turns the translation and rotation from the human's into the robot's base frame.
        """
        return self.method.object_velocity_map(self.state()) @ self.S_h

    def robot_velocity(self, zdot: Sequence[float] | np.ndarray, dt: float) -> np.ndarray:
        """Robot joint velocity [rad/s] for ``zdot`` at the current configurations."""
        zdot = self._check_zdot(zdot)
        return self._velocity(self.state(), self.S_h @ zdot, _positive_seconds(dt, "dt"))

    def _velocity(self, st: MappingState, qdot_h: np.ndarray, dt: float) -> np.ndarray:
        """Robot joint velocity for the human joint velocity ``qdot_h`` (checked inputs)."""
        target = self.method.robot_target(st, qdot_h)
        if not self._joint_target:
            task = self._task
            task.target = target  # set_target's effect, one call less per step
            return solve(self._state_r, (task,), (self.limits,), dt, self.solver,
                         rank=self._rank_r).qdot  # fmt: skip
        if self.solver.enforces_limits:
            return self.limits.clip_velocity(self.q_r, target, dt)
        return target

    def _check_zdot(self, zdot: Sequence[float] | np.ndarray) -> np.ndarray:
        if type(zdot) is np.ndarray and zdot.shape == (self.nz,) and zdot.dtype == np.float64:
            arr = zdot  # the control loop's usual input: no conversion
        else:
            flat = np.asarray(zdot, dtype=float).reshape(-1) if np.ndim(zdot) <= 1 else None
            if flat is None or flat.shape != (self.nz,):
                raise MappingError(
                    f"zdot has shape {np.shape(zdot)}, expected ({self.nz},): one rate "
                    "per mapped synergy"
                )
            arr = flat
        if not np.isfinite(arr).all():
            raise MappingError("zdot contains NaN or inf; give finite synergy rates")
        return arr

    # ------------------------------------------------------------------------------ motion
    def step(self, zdot: Sequence[float] | np.ndarray, dt: float) -> np.ndarray:
        """Advance both hands by one step ``dt`` [s] under synergy velocity ``zdot``.

        Returns the robot configuration after the step [rad] (a copy). A step that fails (a
        non-finite result, a solver error) raises and leaves the mapper as it was before it.
        """
        dt = _positive_seconds(dt, "dt")
        zdot = self._check_zdot(zdot)
        st = self.state()
        qdot_h = self.S_h @ zdot
        qdot_r = self._velocity(st, qdot_h, dt)
        self._advance(zdot, qdot_h, qdot_r, dt, st)
        return self.q_r.copy()

    def _advance(
        self,
        zdot: np.ndarray,
        qdot_h: np.ndarray,
        qdot_r: np.ndarray,
        dt: float,
        st: MappingState,
    ) -> None:
        q_h, q_r, z = np.empty(self.q_h.shape), np.empty(self.q_r.shape), np.empty(self.z.shape)
        finite = kernels.euler(self.q_h, qdot_h, self.q_r, qdot_r, self.z, zdot, dt, q_h, q_r, z)
        if not finite:  # before any change: the mapper stays at its last good state
            raise ConfigurationError(
                "the mapped motion became non-finite (a singular configuration?); use the dls "
                "or qp solver"
            )
        if self.solver.enforces_limits:  # rounding in q + ((upper - q)/dt) dt must not cross
            q_r = self.limits.clip(q_r)
        self.q_h, self.q_r, self.z = q_h, q_r, z
        self.time += dt
        self._prev_h, self._prev_r = st.object_h, st.object_r
        self._state = None

    def run(
        self,
        zdot: Sequence[float] | np.ndarray | Callable[[float], np.ndarray],
        duration: float | None = None,
        dt: float = 0.01,
        progress: Callable[[int, int], None] | None = None,
    ) -> Trajectory:
        """Integrate a synergy input and record the motion.

        Parameters
        ----------
        zdot
            A constant synergy velocity (nz,), a time series (N, nz) applied one row per step,
            or a function of time [s] returning (nz,).
        duration
            Length of the run [s], > 0; for a time series default ``N dt``.
        dt
            Step [s].
        progress
            Called as ``progress(step, n_steps)`` after each step.

        Returns
        -------
        Trajectory
            N + 1 samples, the start included.
        """
        dt = _positive_seconds(dt, "dt")
        if duration is not None:
            duration = _positive_seconds(duration, "duration")
        series = None
        if callable(zdot):
            rate = zdot
        else:
            arr = np.asarray(zdot, dtype=float)
            if arr.ndim == 2:
                series = arr
            else:
                const = self._check_zdot(arr)
                rate = lambda _t: const  # noqa: E731
        if series is not None:
            n_steps = series.shape[0] if duration is None else int(round(duration / dt))
            if n_steps > series.shape[0]:
                raise MappingError(
                    f"the zdot series has {series.shape[0]} rows, fewer than the "
                    f"{n_steps} steps of duration/dt; give more rows or a shorter run"
                )
        else:
            if duration is None:
                raise MappingError("give a duration [s] for a constant or function zdot")
            n_steps = int(round(duration / dt))
        n_steps = max(n_steps, 1)
        if n_steps > MAX_STEPS:
            raise MappingError(
                f"the run would take {n_steps} steps (duration / dt), more than {MAX_STEPS}; "
                "check dt and duration are in seconds, or run shorter pieces"
            )
        rec = Recorder(
            self.human, self.robot, self.nz, n_steps + 1,
            method=self.method.name, solver=self.solver.name, align_frames=self.align_frames,
        )  # fmt: skip
        for k in range(n_steps):
            zd = self._check_zdot(series[k] if series is not None else rate(self.time))
            st = self.state()
            qdot_h = self.S_h @ zd
            qdot = self._velocity(st, qdot_h, dt)
            rec.add(k, self.time, self.z, st, zd, qdot)
            self._advance(zd, qdot_h, qdot, dt, st)
            if progress is not None:
                progress(k + 1, n_steps)
        rec.add(
            n_steps, self.time, self.z, self.state(), np.zeros(self.nz), np.zeros(self.robot.nq)
        )
        return rec.trajectory()
