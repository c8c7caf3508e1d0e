"""The synergy mapping: from the paradigmatic hand's synergies to a robot hand's joints.

Object-based methods (paper, eq. 9-19)::

    q̇_r = J_r^# A_r K_c A_h^# J_h S_h ż          S_r = J_r^# A_r K_c A_h^# J_h S_h

with A the virtual object's matrix (sphere or ellipsoid, :mod:`synergy_kin.objects.virtual_object`),
``K_c`` the scaling of eq. 14 and ``J_r^#`` the solver's inverse (:mod:`synergy_kin.solvers`).
The map depends on both hands' configurations, so :meth:`Mapper.step` recomputes everything at each
step of the motion (the non-linear mapping of section III-B).

Baselines:

- ``joint_to_joint``: ``q̇_r = C S_h ż`` with a joint correspondence C (robot joint <- human joint,
  with a gain); unmatched robot joints stay still.
- ``fingertip``: each robot reference point moves as ``k_sc`` times its corresponding human point
  (Cartesian point-to-point), solved by the same solver.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numba import njit

from synergy_kin.errors import ConfigurationError, MappingError, SynergyError
from synergy_kin.hands.hand import Hand
from synergy_kin.mapping.trajectory import Trajectory
from synergy_kin.objects.virtual_object import (
    VirtualObject,
    fit_virtual_object,
    normal_rates,
    object_pinv,
    object_rates,
)
from synergy_kin.solvers import JointLimits, Solver, make_solver, step_bounds

__all__ = ["MAPPING_METHODS", "Mapper", "MappingState", "joint_correspondence_matrix"]

#: Mapping methods accepted by :class:`Mapper`.
MAPPING_METHODS: tuple[str, ...] = ("ellipsoid", "sphere", "joint_to_joint", "fingertip")


@dataclass(frozen=True)
class MappingState:
    """Both hands at one instant, and the map between them.

    Attributes
    ----------
    q_h, q_r
        Configurations [rad], hands' joint order.
    p_h, p_r
        Reference points [m], (n, 3).
    J_h, J_r
        Stacked point Jacobians (3n, nq).
    object_h, object_r
        Virtual objects (the ellipsoid for the baselines, for comparison).
    k_sc
        Scaling factor used.
    A_h, A_r
        The virtual objects' A matrices (eq. 11) for the object methods, else None.
    """

    q_h: np.ndarray
    q_r: np.ndarray
    p_h: np.ndarray
    p_r: np.ndarray
    J_h: np.ndarray
    J_r: np.ndarray
    object_h: VirtualObject
    object_r: VirtualObject
    k_sc: float
    A_h: np.ndarray | None
    A_r: np.ndarray | None


def joint_correspondence_matrix(
    human: Hand, robot: Hand, correspondence: Mapping[str, Any]
) -> np.ndarray:
    """The joint-to-joint matrix C (robot nq x human nq) from ``{robot_joint: human_joint}``.

    A value may be a human joint name (gain 1) or a ``[name, gain]`` pair.
    """
    C = np.zeros((robot.nq, human.nq))
    for r_name, spec in correspondence.items():
        h_name, gain = (spec, 1.0) if isinstance(spec, str) else (spec[0], float(spec[1]))
        if r_name not in robot.joint_names:
            raise MappingError(
                f"joint correspondence names robot joint {r_name!r}, which "
                f"{robot.name} lacks; use one of {', '.join(robot.joint_names[:6])}, ..."
            )
        if h_name not in human.joint_names:
            raise MappingError(
                f"joint correspondence names human joint {h_name!r}, which "
                f"{human.name} lacks; use one of {', '.join(human.joint_names[:6])}, ..."
            )
        C[robot.joint_names.index(r_name), human.joint_names.index(h_name)] = gain
    return C


def _synergy_arrays(synergies: Any, human: Hand) -> tuple[np.ndarray, np.ndarray | None]:
    """S_h (human nq x nz) in the human's joint order, and the basis's mean posture if any."""
    if hasattr(synergies, "for_hand"):
        basis = synergies.for_hand(human)
        S = np.asarray(basis.S, dtype=float)
        mean = None if basis.mean is None else np.asarray(basis.mean, dtype=float)
    else:
        S, mean = np.asarray(synergies, dtype=float), None
        if S.ndim == 1:
            S = S[:, None]
    if S.ndim != 2 or S.shape[0] != human.nq or S.shape[1] < 1:
        raise SynergyError(
            f"synergy matrix has shape {S.shape}, expected ({human.nq}, nz): one row "
            f"per joint of {human.name}"
        )
    if not np.all(np.isfinite(S)):
        raise SynergyError("synergy matrix contains NaN or inf; give finite values")
    return S, mean


@njit(cache=True)
def _object_target(J_h, qdot_h, A_h, observable, k_sc, R_params, A_r):
    """``A_r R K_c A_h^# J_h q̇_h`` by the normal equations of A_h (see :func:`object_rates`);
    ok flag False when they are singular (the caller then takes the pseudo-inverse)."""
    mask = np.ones(A_h.shape[1], dtype=np.bool_)  # VirtualObject.param_mask
    mask[6:] = observable
    rates, ok = normal_rates(A_h, mask, J_h @ qdot_h)
    rates[0:3] *= k_sc
    return A_r @ (R_params @ rates), ok


@njit(cache=True)
def _euler(q_h, qdot_h, q_r, qdot_r, z, zdot, dt):
    """One explicit Euler step of both hands and of z; flag: both configurations finite."""
    q_h = q_h + dt * qdot_h
    q_r = q_r + dt * qdot_r
    return q_h, q_r, z + dt * zdot, bool(np.isfinite(q_h).all() and np.isfinite(q_r).all())


class Mapper:
    """Map the synergies of a human(-like) hand onto a robot hand, step by step.

    Parameters
    ----------
    human, robot
        The hands; their reference points are the ones used (``Hand.set_reference_points``).
    method
        ``"ellipsoid"`` (the paper), ``"sphere"`` (T-RO 2013 / SynGrasp), ``"joint_to_joint"`` or
        ``"fingertip"``.
    solver
        ``"pinv"``, ``"dls"``, ``"qp"`` or a :class:`synergy_kin.solvers.Solver`.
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
    correspondence
        ``{robot_joint: human_joint or [human_joint, gain]}`` for ``joint_to_joint``; default: the
        robot config's ``joint_to_joint`` table.
    point_pairs
        For ``fingertip``: the human point index for each robot point; default: the robot
        config's ``point_pairs``, else the human point of the same name, else human point i.
    align_frames
        Express the human object's translation and rotation in the robot's base frame through
        both hands' ``hand_frame`` (default). ``False`` imposes them in the robot's base frame
        coordinates as they are, as SynGrasp does.
    solver_options
        Passed to :func:`synergy_kin.solvers.make_solver` (e.g. ``damping``, ``backend``).
    """

    def __init__(
        self,
        human: Hand,
        robot: Hand,
        method: str = "ellipsoid",
        solver: str | Solver = "dls",
        synergies: Any = None,
        *,
        synergy_indices: Sequence[int] | None = None,
        human_q0: Sequence[float] | None = None,
        robot_q0: Sequence[float] | None = None,
        k_sc: float | None = None,
        correspondence: Mapping[str, Any] | None = None,
        point_pairs: Sequence[int] | None = None,
        align_frames: bool = True,
        **solver_options: Any,
    ) -> None:
        if method not in MAPPING_METHODS:
            raise MappingError(
                f"unknown method {method!r}; choose one of {', '.join(MAPPING_METHODS)}"
            )
        self.human, self.robot, self.method = human, robot, method
        self.solver = make_solver(solver, **solver_options)
        if synergies is None:
            from synergy_kin.synergies import default_synergies

            synergies = default_synergies()
        S, mean = _synergy_arrays(synergies, human)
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
            if method != "joint_to_joint" and hand.n_points < 2:
                raise MappingError(
                    f"{hand.name} has {hand.n_points} reference point; the virtual "
                    "object needs at least 2: add reference frames"
                )
        q_h0 = human_q0 if human_q0 is not None else (mean if mean is not None else human.start)
        q_r0 = robot_q0 if robot_q0 is not None else robot.start
        self.human_q0 = human.as_configuration(q_h0, check_limits=True, what="human start")
        self.robot_q0 = robot.as_configuration(q_r0, check_limits=True, what="robot start")
        if k_sc is not None and not (np.isfinite(k_sc) and k_sc > 0):
            raise MappingError(f"k_sc must be a positive finite number, got {k_sc!r}")
        self.fixed_k_sc = None if k_sc is None else float(k_sc)
        self.limits = JointLimits(robot.lower, robot.upper, robot.velocity_limit)
        self._object_kind = method if method in ("ellipsoid", "sphere") else "ellipsoid"
        self.C = None
        if method == "joint_to_joint":
            table = correspondence if correspondence is not None else robot.joint_correspondence
            if not table:
                raise MappingError(
                    f"no joint correspondence for {robot.name}; give "
                    "correspondence={robot_joint: human_joint} or a config table"
                )
            self.C = joint_correspondence_matrix(human, robot, table)
        self.point_pairs = self._pairs(point_pairs) if method == "fingertip" else None
        #: robot_from_human rotation of directions (identity without frame alignment)
        self.align_frames = align_frames
        self.R_rh = robot.hand_frame.T @ human.hand_frame if align_frames else np.eye(3)
        # R on the translation and rotation rates, strains unchanged
        n_params = 7 if self._object_kind == "sphere" else 9
        self._R_params = np.eye(n_params)
        self._R_params[0:3, 0:3] = self._R_params[3:6, 3:6] = self.R_rh
        self._rank_r = robot.generic_rank
        self.reset()

    # --------------------------------------------------------------------------------- state
    def _pairs(self, pairs: Sequence[int] | None) -> np.ndarray:
        n_h, n_r = self.human.n_points, self.robot.n_points
        if pairs is None:
            names = self.human.point_names
            by_config = self.robot.point_pairs
            pairs = []
            for i, n in enumerate(self.robot.point_names):
                h = by_config.get(n, n)
                pairs.append(names.index(h) if h in names else i)
        out = np.asarray(pairs, dtype=int)
        if out.shape != (n_r,) or out.min() < 0 or out.max() >= n_h:
            raise MappingError(
                f"fingertip mapping needs one human point (0..{n_h - 1}) for each of "
                f"the robot's {n_r} points; give point_pairs of length {n_r}"
            )
        return out

    def reset(self) -> None:
        """Return both hands to their start configurations."""
        self.q_h = self.human_q0.copy()
        self.q_r = self.robot_q0.copy()
        self.z = np.zeros(self.S_h.shape[1])
        self.time = 0.0
        self._prev_h: VirtualObject | None = None
        self._prev_r: VirtualObject | None = None
        self._state: MappingState | None = None

    @property
    def nz(self) -> int:
        """Number of synergies mapped."""
        return self.S_h.shape[1]

    def state(self) -> MappingState:
        """Both hands, their virtual objects and the map at the current configurations."""
        if self._state is None:
            self._state = self._evaluate()
        return self._state

    def _evaluate(self) -> MappingState:
        p_h, J_h = self.human.kinematics(self.q_h, check=False)  # q_h, q_r are checked arrays
        p_r, J_r = self.robot.kinematics(self.q_r, check=False)
        # kinematics returns finite, contiguous (n, 3) arrays for the checked q_h, q_r
        obj_h = fit_virtual_object(self._object_kind, p_h, self._prev_h, check=False)
        obj_r = fit_virtual_object(self._object_kind, p_r, self._prev_r, check=False)
        if obj_h.radius <= 0.0:
            raise MappingError(
                f"the reference points of {self.human.name} coincide; choose "
                "distinct reference frames"
            )
        k_sc = self.fixed_k_sc if self.fixed_k_sc is not None else obj_r.radius / obj_h.radius
        A_h = A_r = None
        if self.method in ("ellipsoid", "sphere"):
            A_h, A_r = obj_h.matrix, obj_r.matrix
        q_h, q_r = self.q_h.copy(), self.q_r.copy()
        return MappingState(q_h, q_r, p_h, p_r, J_h, J_r, obj_h, obj_r, float(k_sc), A_h, A_r)

    def _object_map(self, k_sc: float, A_h: np.ndarray, obj_h: VirtualObject) -> np.ndarray:
        """Human point velocities -> the robot object's parameter rates: R K_c A_h^#."""
        return self._rotate_scale(k_sc, object_pinv(A_h, obj_h.param_mask))

    def _rotate_scale(self, k_sc: float, rates: np.ndarray) -> np.ndarray:
        """R K_c applied to parameter rates (a vector, or the rows of a matrix)."""
        out = np.array(rates, dtype=float)
        out[0:3] *= k_sc
        return self._R_params @ out

    def point_velocity_map(self) -> np.ndarray | None:
        """M (3 n_r x nq_h): human joint velocity -> robot target point velocity.

        ``A_r R K_c A_h^# J_h`` for the object methods, ``k_sc R J_h`` on the paired points for
        fingertip; None for joint_to_joint.
        """
        st = self.state()
        if self.method in ("ellipsoid", "sphere"):
            return st.A_r @ self._object_map(st.k_sc, st.A_h, st.object_h) @ st.J_h
        if self.method == "fingertip":
            rows = (3 * self.point_pairs[:, None] + np.arange(3)).reshape(-1)
            return st.k_sc * np.kron(np.eye(len(self.point_pairs)), self.R_rh) @ st.J_h[rows]
        return None

    def _target(self, st: MappingState, qdot_h: np.ndarray) -> np.ndarray:
        """The robot's reference-point velocity [m/s] for a human joint velocity (vectors only:
        the per-step path builds no matrix product beyond the Jacobians)."""
        if self.method == "fingertip":
            pdot_h = st.J_h @ qdot_h
            return st.k_sc * (pdot_h.reshape(-1, 3)[self.point_pairs] @ self.R_rh.T).reshape(-1)
        obj = st.object_h
        target, ok = _object_target(
            st.J_h, qdot_h, st.A_h, obj.observable, st.k_sc, self._R_params, st.A_r
        )
        if ok:
            return target
        rates = object_rates(st.A_h, obj.param_mask, st.J_h @ qdot_h)  # by the pseudo-inverse
        return st.A_r @ self._rotate_scale(st.k_sc, rates)

    # ------------------------------------------------------------------------------- the map
    def synergy_matrix(self) -> np.ndarray:
        """S_r (robot nq x nz) at the current configurations (eq. 19).

        For the ``qp`` solver this is the unconstrained (DLS) map: limits depend on ż and dt.
        """
        st = self.state()
        if self.C is not None:
            return self.C @ self.S_h
        return self.solver.matrix(st.J_r, self._rank_r) @ self.point_velocity_map() @ self.S_h

    def object_velocity_matrix(self) -> np.ndarray:
        """``R K_c A_h^# J_h S_h``: the robot object's commanded parameter rates per unit ż.

        R turns the translation and rotation from the human's into the robot's base frame.
        """
        st = self.state()
        if self.method not in ("ellipsoid", "sphere"):
            raise MappingError("object velocities are defined for the ellipsoid and sphere methods")
        return self._object_map(st.k_sc, st.A_h, st.object_h) @ st.J_h @ self.S_h

    def robot_velocity(self, zdot: Sequence[float] | np.ndarray, dt: float) -> np.ndarray:
        """Robot joint velocity [rad/s] for ``zdot`` at the current configurations."""
        zdot = self._check_zdot(zdot)
        return self._velocity(self.state(), self.S_h @ zdot, self._check_dt(dt))

    def _velocity(self, st: MappingState, qdot_h: np.ndarray, dt: float) -> np.ndarray:
        """Robot joint velocity for the human joint velocity ``qdot_h`` (checked inputs)."""
        if self.C is not None:
            qdot = self.C @ qdot_h
            if self.solver.name == "qp":  # the box-constrained closest velocity is the clip
                lb, ub = step_bounds(self.q_r, self.limits, dt)
                qdot = np.clip(qdot, lb, ub)
            return qdot
        target = self._target(st, qdot_h)
        return self.solver.solve(st.J_r, target, self.q_r, self.limits, dt, self._rank_r)

    def _check_zdot(self, zdot: Sequence[float] | np.ndarray) -> np.ndarray:
        if type(zdot) is np.ndarray and zdot.shape == (self.nz,) and zdot.dtype == np.float64:
            arr = zdot  # the control loop's usual input: no conversion
        else:
            arr = np.asarray(zdot, dtype=float).reshape(-1) if np.ndim(zdot) <= 1 else None
            if arr is None or arr.shape != (self.nz,):
                raise MappingError(
                    f"zdot has shape {np.shape(zdot)}, expected ({self.nz},): one rate "
                    "per mapped synergy"
                )
        if not np.isfinite(arr).all():
            raise MappingError("zdot contains NaN or inf; give finite synergy rates")
        return arr

    @staticmethod
    def _check_dt(dt: float, what: str = "dt") -> float:
        if not (math.isfinite(dt) and dt > 0):
            raise MappingError(f"{what} must be a positive number of seconds, got {dt!r}")
        return float(dt)

    # ------------------------------------------------------------------------------ motion
    def step(self, zdot: Sequence[float] | np.ndarray, dt: float) -> np.ndarray:
        """Advance both hands by one step ``dt`` [s] under synergy velocity ``zdot``.

        Returns the robot configuration after the step [rad] (a copy).
        """
        dt = self._check_dt(dt)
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
        self.q_h, q_r, self.z, finite = _euler(
            self.q_h, qdot_h, self.q_r, qdot_r, self.z, zdot, dt
        )
        if self.solver.name == "qp":  # rounding in q + ((upper - q)/dt) dt must not cross a limit
            q_r = np.clip(q_r, self.robot.lower, self.robot.upper)
        self.q_r = q_r
        self.time += dt
        self._prev_h, self._prev_r = st.object_h, st.object_r
        self._state = None
        if not finite:
            raise ConfigurationError(
                "the mapped motion became non-finite (a singular "
                "configuration?); use the dls or qp solver"
            )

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
            Length of the run [s]; for a time series default ``N dt``.
        dt
            Step [s].
        progress
            Called as ``progress(step, n_steps)`` after each step.

        Returns
        -------
        Trajectory
            N + 1 samples, the start included.
        """
        dt = self._check_dt(dt)
        series = None
        if callable(zdot):
            rate = zdot
        else:
            arr = np.asarray(zdot, dtype=float)
            if arr.ndim == 2:
                series = arr
                rate = None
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
            n_steps = int(round(self._check_dt(duration, "duration") / dt))
        n_steps = max(n_steps, 1)
        rec = _Recorder(self, n_steps + 1)
        for k in range(n_steps):
            zd = self._check_zdot(series[k] if series is not None else rate(self.time))
            st = self.state()
            qdot_h = self.S_h @ zd
            qdot = self._velocity(st, qdot_h, dt)
            rec.add(k, st, self, zd, qdot)
            self._advance(zd, qdot_h, qdot, dt, st)
            if progress is not None:
                progress(k + 1, n_steps)
        rec.add(n_steps, self.state(), self, np.zeros(self.nz), np.zeros(self.robot.nq))
        return rec.trajectory()


class _Recorder:
    """Preallocated arrays of a run."""

    def __init__(self, mapper: Mapper, n: int) -> None:
        h, r, nz = mapper.human, mapper.robot, mapper.nz
        shapes = {
            "t": (n,), "z": (n, nz), "zdot": (n, nz), "q_h": (n, h.nq), "q_r": (n, r.nq),
            "qdot_r": (n, r.nq), "p_h": (n, h.n_points, 3), "p_r": (n, r.n_points, 3),
            "center_h": (n, 3), "center_r": (n, 3), "semi_axes_h": (n, 3), "semi_axes_r": (n, 3),
            "axes_h": (n, 3, 3), "axes_r": (n, 3, 3), "radius_h": (n,), "radius_r": (n,),
            "k_sc": (n,),
        }  # fmt: skip
        self.arrays = {k: np.zeros(s) for k, s in shapes.items()}
        self.mapper = mapper

    def add(self, k: int, st: MappingState, m: Mapper, zdot: np.ndarray, qdot: np.ndarray) -> None:
        a = self.arrays
        a["t"][k], a["z"][k], a["zdot"][k] = m.time, m.z, zdot
        a["q_h"][k], a["q_r"][k], a["qdot_r"][k] = st.q_h, st.q_r, qdot
        a["p_h"][k], a["p_r"][k] = st.p_h, st.p_r
        for side, obj in (("h", st.object_h), ("r", st.object_r)):
            a[f"center_{side}"][k] = obj.center
            a[f"semi_axes_{side}"][k] = obj.semi_axes
            a[f"axes_{side}"][k] = obj.axes
            a[f"radius_{side}"][k] = obj.radius
        a["k_sc"][k] = st.k_sc

    def trajectory(self) -> Trajectory:
        m = self.mapper
        return Trajectory(
            self.arrays,
            human_joints=m.human.joint_names,
            robot_joints=m.robot.joint_names,
            human_points=m.human.point_names,
            robot_points=m.robot.point_names,
            meta={
                "method": m.method,
                "solver": m.solver.name,
                "human": m.human.name,
                "robot": m.robot.name,
                # rotations base -> common hand frame that the mapping used (identity without
                # frame alignment), so that views compare the two hands' motions
                "hand_frame_h": (m.human.hand_frame if m.align_frames else np.eye(3)).tolist(),
                "hand_frame_r": (m.robot.hand_frame if m.align_frames else np.eye(3)).tolist(),
            },
        )
