"""The Retargeter: drive a robot hand from a real human hand, frame by frame, drift-free.

It composes a route (:mod:`synergy_kin.human.routes`: a frame to human points, built once for the
frames' input kind), a calibration (:mod:`synergy_kin.human.calibrations`: when the objects
coincide) and the tracking solve (:class:`~synergy_kin.human.tracking.ObjectTracker`, its limits
and tasks from :mod:`synergy_kin.human.solve_setup`). A lost frame (NaN, missing or coincident
points) holds the last target, and is counted."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from time import perf_counter_ns
from typing import Any, NamedTuple

import numpy as np

from synergy_kin.errors import ConfigurationError, MappingError
from synergy_kin.hands.hand import Hand
from synergy_kin.hands.loading import load_hand
from synergy_kin.human.calibration import fit_posture, paired_scale, robot_finger_lengths
from synergy_kin.human.calibrations import Calibration, calibration_from, calibration_setting
from synergy_kin.human.config import RetargetConfig
from synergy_kin.human.hand_fit import HandFit
from synergy_kin.human.human_model import HumanModel, human_synergies, keypoint_rotation
from synergy_kin.human.inputs import frame_input, run_input
from synergy_kin.human.pairing import landmark_pairs
from synergy_kin.human.recording import Recording, frame_times
from synergy_kin.human.routes.registry import route_class
from synergy_kin.human.routes.route import Route, RouteContext
from synergy_kin.human.run_views import run_views
from synergy_kin.human.solve_setup import solve_setup
from synergy_kin.human.sources.tracked import TrackedRecording
from synergy_kin.human.tracking import ObjectTracker
from synergy_kin.mapping.trajectory import Trajectory
from synergy_kin.solvers.solver import Solver

__all__ = ["StepResult", "Retargeter"]


class StepResult(NamedTuple):
    """One frame's robot configuration [rad] (a copy), whether the frame was lost (its last
    target held), and the human points tracked (n, 3) [m, the common frame; None if lost]."""

    q_r: np.ndarray
    held: bool
    human_points: np.ndarray | None


class Retargeter:
    """Drive ``robot`` from a human hand's keypoints (21, 3) or joint angles (20,).

    The settings are a :class:`~synergy_kin.human.config.RetargetConfig` (``config``), each of
    which may also be given by name (``Retargeter(robot, "object", tip_weight=0.5)``); what a
    config cannot hold (a solver or synergy basis object, a calibration frame, a posture array) is
    given by name too.

    Parameters
    ----------
    robot
        The robot hand (a :class:`synergy_kin.Hand`, or what :func:`synergy_kin.load_hand` takes).
    route
        A route name (``"object"``, ``"synergies"``: :func:`~synergy_kin.human.route_names`).
    solver
        A solver name or instance (default ``"qp"``: the joint limits hold).
    config
        The settings (default :class:`~synergy_kin.human.config.RetargetConfig`'s); named options
        override them.
    calibration
        A name, a frame number of :meth:`run`'s recording, a frame, or a calibration
        (:func:`~synergy_kin.human.calibrations.calibration_from`).
    synergies
        A basis object or file (default :func:`synergy_kin.default_synergies`).
    robot_q0
        The robot's configuration at the calibration [rad]; default: the posture fitted to the
        human's calibration points at the hands' scale (:mod:`synergy_kin.human.calibration`),
        the robot's open configuration for ``calibration="open"``.
    **options
        Other settings of the config (``tip_weight``, ``scale``, ``collisions``, ``pinch``, ...)
        and options of :func:`synergy_kin.solvers.make_solver` (e.g. ``singular_threshold``).
    """

    def __init__(
        self,
        robot: Hand | str,
        route: str | None = None,
        solver: str | Solver | None = None,
        *,
        config: RetargetConfig | None = None,
        calibration: str | int | Sequence[Any] | np.ndarray | Calibration | None = None,
        synergies: Any = None,
        robot_q0: Sequence[float] | np.ndarray | None = None,
        **options: Any,
    ) -> None:
        setting = calibration_setting(calibration)
        cfg, options = (config or RetargetConfig()).with_arguments(
            options, route=route, solver=solver if isinstance(solver, str) else None,
            calibration=setting,
            synergies=str(synergies) if isinstance(synergies, str | Path) else None,
            robot_q0=None if robot_q0 is None else np.ravel(robot_q0).tolist(),
        )  # fmt: skip
        self.config = cfg
        self.robot = robot if isinstance(robot, Hand) else load_hand(robot)
        self.route, self.method, self.left = cfg.route, cfg.method, cfg.left
        setup = solve_setup(self.robot, cfg, solver, options)
        self.solver, self.notes, self._pinch = setup.solver, list(setup.notes), setup.pinch
        self.fps = 1.0 / float(frame_times(2, cfg.fps, None, "the Retargeter")[1])
        pairing = landmark_pairs(self.robot, cfg.human_keypoints)
        self.human_keypoints, self.pairs = pairing.tracked, pairing.pairs
        #: robot point -> (human landmark it follows, how the pair was found)
        self.point_pairs, self._fingers = pairing.described, pairing.fingers
        S, mean = human_synergies(synergies, cfg.synergies)
        self.rotation = keypoint_rotation(cfg.rotation)
        self.human = HumanModel(self.human_keypoints, mean, self.rotation, cfg.left)
        #: the paradigmatic hand's fit to the keypoints
        self.fit: HandFit = self.human.fit
        self.tracker = ObjectTracker(
            self.robot, self.solver, cfg.method, cfg.gain, cfg.center_weight, cfg.pad,
            pairs=self.pairs, tip_weight=cfg.tip_weight, velocity_scale=cfg.velocity_scale,
            limits=setup.limits, tasks=setup.pinch, damping=setup.damping,
        )  # fmt: skip
        given = cfg.calibration if setting is not None or calibration is None else calibration
        self.calibration = calibration_from(given, self.human.hand.nq)
        self._route_class: type[Route] = route_class(cfg.route)
        self.calibration.check(cfg.route, self._route_class.inputs)
        self._given_q0 = None if cfg.robot_q0 is None else self.robot.as_configuration(
            cfg.robot_q0, check_limits=True, what="robot start"
        )  # fmt: skip
        self.start_q = (
            self._given_q0 if self._given_q0 is not None
            else self.calibration.robot_start(self.robot)
        )  # fmt: skip
        self._context = RouteContext(self.human, self.robot, self.solver, S, mean,
                                     cfg.synergies_k, cfg.method, cfg.feed_forward,
                                     self.start_q)  # fmt: skip
        self._routes: dict[str, Route] = {}
        self.route_for(self._route_class.inputs[0])  # its settings checked now
        self.reset()

    def route_for(self, kind: str) -> Route:
        """The route built for frames of ``kind`` (``"keypoints"`` or ``"angles"``), once."""
        route = self._routes.get(kind)
        if route is None:
            route = self._routes[kind] = self._route_class(self._context, kind)
        return route

    def reset(self, calibration: Calibration | None = None) -> None:
        """Back to the start: no calibration or target, the robot at its start (the given
        ``robot_q0``, else the calibration's; the calibration sets :attr:`robot_q0`), the frames
        from now on calibrated by ``calibration`` (default :attr:`calibration`)."""
        self._calibration = calibration or self.calibration
        #: the robot's configuration at the calibration [rad] (its start until then)
        self.robot_q0 = self.start_q.copy()
        self.q_r = self.robot_q0.copy()
        #: the robot's size against the human's, from the calibration
        self.scale: float | None = None
        self.tracker.reset()
        for route in self._routes.values():
            route.reset()
        self._kind: str | None = None  # the frames' input kind, decided by the first
        self._targets: np.ndarray | None = None
        self.human_points: np.ndarray | None = None
        self.held = 0

    infeasible = property(lambda self: self.tracker.infeasible, doc="steps without their rows")

    @property
    def active_route(self) -> Route:
        """The route of the frames since the last reset (keypoints until a frame says)."""
        return self.route_for(self._kind or self._route_class.inputs[0])

    # the route's record of the last frame (the synergies route's; None for a route without)
    q_h = property(lambda self: getattr(self.active_route, "q_h", None), doc="posture [rad]")
    z = property(lambda self: getattr(self.active_route, "z", None), doc="synergy coordinates")
    S_k = property(lambda self: getattr(self.active_route, "S_k", None), doc="synergies kept")
    reconstruction_error = property(
        lambda self: getattr(self.active_route, "reconstruction_error", np.nan),
        doc="RMS joint error of the rebuilt posture [rad]",
    )

    # ---------------------------------------------------------------------------------- a frame
    def step(self, frame: np.ndarray, dt: float | None = None) -> np.ndarray:
        """The robot configuration [rad] for one frame (:meth:`step_result`'s ``q_r``)."""
        return self.step_result(frame, dt).q_r

    def step_result(self, frame: np.ndarray, dt: float | None = None) -> StepResult:
        """One frame: keypoints (21, 3) or (63,) [m] or the paradigmatic hand's joint angles (20,)
        [rad] (NaN in the points used holds the last target), ``dt`` the time since the last
        frame [s] (default ``1 / fps``). Gives the robot configuration, whether the frame was
        held, the human points tracked."""
        arr, kind = frame_input(frame, self.human.hand.nq)
        self._decide(kind)
        dt = 1.0 / self.fps if dt is None else float(dt)
        if not (np.isfinite(dt) and dt > 0.0):
            raise MappingError(f"dt must be a positive time [s], got {dt!r}")
        return self._step(arr, dt)

    def _decide(self, kind: str) -> None:
        """The input kind of the frames since the last reset: the first frame's."""
        if self._kind is None:
            self.route_for(kind)
            self._kind = kind
        elif kind != self._kind:
            raise ConfigurationError(
                f"a frame of {kind} in a run of {self._kind}: give one kind of frame, or reset()"
            )

    def _step(self, frame: np.ndarray, dt: float) -> StepResult:
        """:meth:`step_result` of a frame and a time step already checked."""
        route = self.active_route
        points = route.points(frame)
        self.human_points = points
        if points is None:
            self.held += 1
        else:
            if self.tracker.calibration is None:
                self._calibrate(route, points, frame)
            for task in self._pinch:
                task.set_human_aperture(route.aperture(frame, points))
            self._targets = self.tracker.targets(points)
            self.q_r = route.feed_forward(self.q_r, dt)
        if self._targets is not None:
            self.q_r = self.tracker.step(self._targets, self.q_r, dt)
        return StepResult(self.q_r.copy(), points is None, points)

    def _calibrate(self, route: Route, points: np.ndarray, frame: np.ndarray) -> None:
        """Make the objects coincide now: the human's calibration points, the hands' scale, the
        robot's corresponding posture (see :mod:`synergy_kin.human.calibration`)."""
        cal, robot = self._calibration, self.robot
        human = cal.human_points(route, points, frame)
        scale = self.config.scale
        if scale is None:  # the robot's size against the human's by their paired fingers
            landmarks = self.human.open_landmarks(route.person_scale(frame))
            scale = paired_scale(robot_finger_lengths(robot), landmarks, self._fingers)
        q0 = self.start_q
        paired = scale is not None and bool((self.pairs >= 0).all())
        if self._given_q0 is None and cal.fits_robot and paired:
            targets = (scale * human[self.pairs]) @ robot.hand_frame
            q0, _, _ = fit_posture(robot, targets, q_init=self.start_q)
        self.robot_q0, self.q_r, self.scale = q0.copy(), q0.copy(), scale
        self.tracker.calibrate(human, q0, scale)

    # ---------------------------------------------------------------------------------- a run
    def run(
        self,
        frames: np.ndarray | Recording | TrackedRecording,
        fps: float | None = None,
        t: np.ndarray | None = None,
        progress: Callable[[int, int], None] | None = None,
    ) -> Trajectory:
        """Retarget a whole recording from the start.

        Parameters
        ----------
        frames, fps, t
            A recording and its times (:func:`synergy_kin.human.inputs.run_input`).
        progress
            Called with (frames done, frames) now and then.

        Returns
        -------
        Trajectory
            ``t``, ``q_r``, ``p_r``, ``held`` (frames whose last target was held), ``ns`` (time
            per frame), the input (``keypoints`` or ``angles``), the view's arrays
            (:func:`~synergy_kin.human.run_views.run_views`) and the route's records.
        """
        arr, kind, times = run_input(frames, fps, t, self.human.hand.nq, self.fps)
        self.route_for(kind).check_run(arr)
        self.reset(self.calibration.for_recording(arr))
        self._decide(kind)
        route, n = self.active_route, len(arr)
        q_r, held, ns = np.zeros((n, self.robot.nq)), np.zeros(n, dtype=bool), np.zeros(n, np.int64)
        human = np.full((n, self.human_keypoints.size, 3), np.nan)
        records = route.fields(n)
        for i in range(n):
            start = perf_counter_ns()
            result = self._step(arr[i], times[i] - times[i - 1] if i else 1.0 / self.fps)
            ns[i] = perf_counter_ns() - start
            q_r[i], held[i] = result.q_r, result.held
            if progress is not None and (i % 64 == 63 or i == n - 1):
                progress(i + 1, n)
            if result.human_points is not None:
                human[i] = result.human_points
                route.store(records, i)
        arrays = {"t": times, "q_r": q_r, "held": held, "ns": ns, kind: arr}
        arrays.update(run_views(route, self.method, arr, human, records, q_r))
        arrays.update(route.records(records))
        robot = self.robot
        return Trajectory(
            arrays,
            human_joints=self.human.hand.joint_names,
            robot_joints=robot.joint_names,
            robot_points=robot.point_names,
            meta={"route": self.route, "method": self.method, "solver": self.solver.name,
                  "robot": robot.name, "calibration": self._calibration.label,
                  "hand_frame_r": robot.hand_frame.tolist(), "robot_q0": self.robot_q0.tolist(),
                  "scale": self.scale, "infeasible_steps": self.tracker.infeasible},
        )  # fmt: skip
