"""The Retargeter: drive a robot hand from a real human hand, frame by frame, drift-free.

Two routes (see the README):

- ``"object"`` (no human model): the human virtual object is fitted to measured keypoints (by
  default the five fingertips) and the robot's reference points track where its motion since
  the calibration carries them (:mod:`synergy_kin.human.tracking`);
- ``"synergies"`` (the paper's pipeline): the paradigmatic hand is fitted to the keypoints
  (:mod:`synergy_kin.human.hand_fit`, the posture ``q_h``) and, within its first K synergies, the
  posture ``q̄ + S_K z`` whose landmarks are nearest the keypoints (``z`` fitted inside the joint
  limits, :mod:`synergy_kin.human.synergy_fit`); joint angles skip the fits and are projected,
  ``z = S_K^+ (q_h - q̄)``. The rebuilt hand's landmarks give the human object, tracked as in the
  object route (optionally with the paper's rate map, eq. 19, as a feed-forward term for the
  change of z since the last frame).

Calibration (when the two objects are made to coincide): ``"reference"`` (default) the human
hand at the synergies' mean posture q̄, scaled to the person by bone lengths, with the robot at
``robot_q0`` (the paper's pair of reference postures); ``"first"`` the first frame; ``"open"``
both hands open (every joint at 0 inside its limits); or a given frame (keypoints (21, 3) or
angles (20,)). A frame with NaN or missing points (tracking loss), or whose tracked points all
coincide, holds the last target, and is counted.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable, Sequence
from dataclasses import fields
from pathlib import Path
from time import perf_counter_ns
from typing import Any, NamedTuple

import numpy as np

from synergy_kin._kernels.tracking import usable_points
from synergy_kin._math import rotation as as_rotation
from synergy_kin.errors import ConfigurationError, HandError, MappingError, SynergyKinWarning
from synergy_kin.hands import Hand, load_hand
from synergy_kin.hands.frame import open_configuration
from synergy_kin.hands.pairing import point_pairs
from synergy_kin.human.calibration import (
    fit_posture,
    hand_scale,
    human_finger_lengths,
    robot_finger_lengths,
)
from synergy_kin.human.config import TRACKING_DAMPING, RetargetConfig
from synergy_kin.human.fidelity import thumb_and_index
from synergy_kin.human.frames import check_frame_sizes
from synergy_kin.human.hand_fit import HandFit
from synergy_kin.human.landmarks import (
    INDEX_TIP,
    LANDMARKS,
    N_LANDMARKS,
    PARADIGMATIC_FRAMES,
    THUMB_TIP,
    TIPS,
    mirror_left,
)
from synergy_kin.human.pinch import PinchTask
from synergy_kin.human.recording import Recording, check_angles, check_keypoints, frame_times
from synergy_kin.human.routes import CALIBRATIONS, ROUTES
from synergy_kin.human.sources.tracked import TrackedRecording
from synergy_kin.human.synergy_fit import SynergyFit
from synergy_kin.human.tracking import ObjectTracker
from synergy_kin.mapping import Mapper, Trajectory
from synergy_kin.objects import fit_virtual_object
from synergy_kin.solvers import DlsSolver, Solver, make_solver
from synergy_kin.solvers.limits import Limit, SelfCollisionLimit
from synergy_kin.synergies.arrays import synergy_arrays

__all__ = ["ROUTES", "CALIBRATIONS", "TRACKING_DAMPING", "StepResult", "Retargeter"]

#: The finger of each fingertip landmark.
_TIP_FINGER = {4: "thumb", 8: "index", 12: "middle", 16: "ring", 20: "little"}
#: Points closer together than this [m] are one point: no object, the frame is held.
COINCIDENT = 1e-6


class StepResult(NamedTuple):
    """What one frame of a retargeting gave.

    Attributes
    ----------
    q_r
        The robot configuration [rad] (a copy).
    held
        Whether the frame was lost (its last target held).
    human_points
        The human points tracked (n, 3) [m, the common frame], None for a lost frame.
    """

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
        The robot hand (a :class:`synergy_kin.Hand`, or anything :func:`synergy_kin.load_hand`
        takes).
    route
        ``"object"`` or ``"synergies"`` (joint angles take the synergies route).
    solver
        A solver name or instance (default ``"qp"``: the joint limits hold).
    config
        The settings (default :class:`~synergy_kin.human.config.RetargetConfig`'s); named options
        override them.
    calibration
        ``"reference"``, ``"first"``, ``"open"``, a frame number of :meth:`run`'s recording, or
        a frame (keypoints (21, 3) or angles (20,)); see the module docstring.
    synergies
        A basis object or file (default :func:`synergy_kin.default_synergies`).
    robot_q0
        The robot's configuration at the calibration [rad]; default: the posture fitted to the
        human's calibration points at the hands' scale (:mod:`synergy_kin.human.calibration`),
        the robot's open configuration for ``calibration="open"``.
    **options
        Other settings of the config (``tip_weight``, ``scale``, ``collisions``, ``pinch``,
        ``velocity_scale``, ``center_weight``, ``pad``, ``gain``, ``human_keypoints``,
        ``rotation``, ``left``, ``synergies_k``, ``feed_forward``, ``fps``, ``method``,
        ``damping``, ``backend``), and options of :func:`synergy_kin.solvers.make_solver` (e.g.
        ``singular_threshold``).
    """

    def __init__(
        self,
        robot: Hand | str,
        route: str | None = None,
        solver: str | Solver | None = None,
        *,
        config: RetargetConfig | None = None,
        calibration: str | int | Sequence[Any] | np.ndarray | None = None,
        synergies: Any = None,
        robot_q0: Sequence[float] | np.ndarray | None = None,
        **options: Any,
    ) -> None:
        known = {f.name for f in fields(RetargetConfig)}
        settings = {k: options.pop(k) for k in list(options) if k in known}
        if route is not None:
            settings["route"] = route
        if isinstance(solver, str):
            settings["solver"] = solver
        self._calibration_frame: np.ndarray | None = None
        if isinstance(calibration, str) or (
            isinstance(calibration, int | np.integer) and not isinstance(calibration, bool)
        ):
            cal = calibration
            settings["calibration"] = cal if isinstance(cal, str) else int(cal)
        elif calibration is not None:
            self._calibration_frame = np.asarray(calibration, dtype=float)
        if isinstance(synergies, str | Path):
            settings["synergies"] = str(synergies)
            synergies = None
        if robot_q0 is not None:
            settings["robot_q0"] = np.asarray(robot_q0, dtype=float).reshape(-1).tolist()
        self.config = (config or RetargetConfig()).replace(**settings)
        cfg = self.config
        self.robot = robot if isinstance(robot, Hand) else load_hand(robot)
        self.route, self.method, self.left = cfg.route, cfg.method, cfg.left
        self.feed_forward = cfg.feed_forward
        solver_options = dict(options)
        if cfg.damping is not None:
            solver_options["damping"] = cfg.damping
        if cfg.backend is not None:
            solver_options["backend"] = cfg.backend
        chosen = solver if isinstance(solver, Solver) else cfg.solver
        # the rate map keeps the solver's own damping: the tracking's would damp it away
        self._rate_solver = make_solver(chosen, **solver_options)
        self.solver = self._rate_solver
        if (
            isinstance(chosen, str)
            and isinstance(self.solver, DlsSolver)
            and "damping" not in solver_options
        ):
            # the tracking damping dwarfs the singularity damping (<= max_damping² = 4e-4 m²)
            tracking = {"damping": TRACKING_DAMPING, "singular_threshold": 0.0, **solver_options}
            self.solver = make_solver(chosen, **tracking)
        self.fps = 1.0 / float(frame_times(2, cfg.fps, None, "the Retargeter")[1])
        self.rotation = self._rotation(cfg.rotation)
        self.fit = HandFit()
        self._pairing(cfg.human_keypoints)
        # the paradigmatic hand carrying only the landmarks tracked (fewer points per frame)
        self._landmark_hand = load_hand(
            "paradigmatic", reference_points=[PARADIGMATIC_FRAMES[i] for i in self.human_keypoints]
        )
        #: keypoint frame -> the human's common frame (row vectors: ``common = kp @ G``)
        self._to_common = np.ascontiguousarray(self.fit.keypoint_to_common.T)
        self.notes: list[str] = []
        rows, tasks = self._limits_and_tasks()
        self.tracker = ObjectTracker(
            self.robot, self.solver, cfg.method, cfg.gain, cfg.center_weight, cfg.pad,
            pairs=self.pairs, tip_weight=cfg.tip_weight, velocity_scale=cfg.velocity_scale,
            limits=rows, tasks=tasks,
        )  # fmt: skip
        self.calibration = self._calibration(
            cfg.calibration if self._calibration_frame is None else self._calibration_frame
        )
        self._given_q0 = None if cfg.robot_q0 is None else self.robot.as_configuration(
            cfg.robot_q0, check_limits=True, what="robot start"
        )  # fmt: skip
        default_q0 = (
            open_configuration(self.robot.lower, self.robot.upper)
            if isinstance(self.calibration, str) and self.calibration == "open"
            else self.robot.start
        )
        self.start_q = self._given_q0 if self._given_q0 is not None else default_q0
        self._synergy_setup(synergies if synergies is not None else cfg.synergies, cfg.synergies_k)
        self.reset()

    # ---------------------------------------------------------------------------------- set-up
    def _pairing(self, human_keypoints: Sequence[int] | None) -> None:
        """The landmarks tracked and, for each robot point, the tracked point it follows with its
        own motion (-1: none): by default the fingertips of the robot's fingers, finger by finger
        (:func:`synergy_kin.hands.pairing.point_pairs`)."""
        tips = load_hand("paradigmatic", reference_points=[PARADIGMATIC_FRAMES[i] for i in TIPS])
        pairs, how = point_pairs(tips, self.robot)
        paired = [TIPS[j] for j in pairs]
        if human_keypoints is None:
            paired_ok = len(set(paired)) == len(paired) and len(paired) >= 2
            chosen = paired if paired_ok else list(TIPS)
        else:
            chosen = list(human_keypoints)
        self.human_keypoints = self._indices(chosen)
        tracked = self.human_keypoints.tolist()
        self.pairs = np.array([tracked.index(k) if k in tracked else -1 for k in paired])
        #: robot point -> (human landmark it follows, how the pair was found)
        self.point_pairs = {
            name: (LANDMARKS[k], why)
            for name, k, why in zip(self.robot.point_names, paired, how, strict=True)
        }

    @staticmethod
    def _indices(indices: Sequence[int]) -> np.ndarray:
        try:
            arr = np.asarray(list(indices), dtype=int)
        except (TypeError, ValueError):
            arr = np.zeros(0, dtype=int)
        if arr.ndim != 1 or arr.size < 2 or arr.min() < 0 or arr.max() >= N_LANDMARKS:
            raise MappingError(
                f"human keypoints {indices!r} must be two or more landmark indices 0-20"
            )
        if len(set(arr.tolist())) != arr.size:
            raise MappingError(f"human keypoints {arr.tolist()} repeat a landmark; list each once")
        return arr

    def _limits_and_tasks(self) -> tuple[list[Limit], list[PinchTask]]:
        """The self-collision limit and the pinch, where the settings ask for them and the
        robot has the geometry (else a note says why not)."""
        cfg, robot = self.config, self.robot
        rows: list[Limit] = []
        tasks: list[PinchTask] = []
        if not (cfg.collisions or cfg.pinch):
            return rows, tasks
        try:
            robot.collision_model()
        except HandError as exc:
            self.notes.append(f"no self-collision limit or pinch: {exc}")
            return rows, tasks
        if cfg.collisions and self.solver.enforces_limits:
            rows.append(SelfCollisionLimit())
        if cfg.pinch:
            thumb, index = thumb_and_index(robot)
            if thumb == index:
                self.notes.append("no pinch: the robot has no thumb and index finger")
            else:
                tasks.append(PinchTask(robot, thumb, index))
        return rows, tasks

    @staticmethod
    def _rotation(rotation: Sequence[Any] | np.ndarray | None) -> np.ndarray | None:
        if rotation is None:
            return None
        flat = np.asarray(rotation, dtype=float).reshape(-1)
        R = as_rotation(flat.reshape(3, 3) if flat.size == 9 else flat)
        if R is None:
            raise MappingError("the keypoint rotation must be a 3 x 3 rotation matrix (det +1)")
        return R

    def _calibration(
        self, calibration: str | int | Sequence[Any] | np.ndarray
    ) -> str | int | np.ndarray:
        if isinstance(calibration, int) and not isinstance(calibration, bool):
            return calibration  # a frame of run()'s recording
        if isinstance(calibration, str):
            if calibration not in CALIBRATIONS:
                raise MappingError(
                    f"unknown calibration {calibration!r}; choose one of "
                    f"{', '.join(CALIBRATIONS)} or give a frame"
                )
            return calibration
        frame = np.asarray(calibration, dtype=float)
        if frame.shape == (N_LANDMARKS, 3):
            return check_keypoints(frame[None])[0]
        if frame.shape == (self.fit.hand.nq,) and self.route == "object":
            raise MappingError("the object route calibrates on keypoints (21, 3), not angles")
        if frame.shape == (self.fit.hand.nq,):
            return check_angles(frame[None], self.fit.hand.nq)[0]
        raise MappingError(
            f"a calibration frame has shape {frame.shape}; give keypoints (21, 3) [m] or "
            f"{self.fit.hand.nq} joint angles [rad]"
        )

    def _synergy_setup(self, synergies: Any, k: int) -> None:
        model = self.fit.hand
        if synergies is None:
            from synergy_kin.synergies import default_synergies

            synergies = default_synergies()
        elif isinstance(synergies, str):
            from synergy_kin.synergies import SynergyBasis

            synergies = SynergyBasis.load(synergies)
        S, mean = synergy_arrays(synergies, model)
        if isinstance(k, bool) or not (isinstance(k, int | np.integer) and 1 <= k <= S.shape[1]):
            raise MappingError(f"synergies_k must be an integer 1..{S.shape[1]}, got {k!r}")
        mean = model.start if mean is None else mean
        self.S_k = S[:, : int(k)]
        self.mean = np.clip(np.asarray(mean, dtype=float), model.lower, model.upper)
        self._S_pinv = np.linalg.pinv(self.S_k)
        self._synergy_fit = SynergyFit(self.fit, self.S_k, self.mean)
        self._mapper: Mapper | None = None
        if self.route == "synergies" and self.feed_forward:
            # the paper's rate map S_r (eq. 19) between the same hands' tips
            tips = load_hand("paradigmatic")
            self._mapper = Mapper(tips, self.robot, self.method, self._rate_solver, self.S_k,
                                  human_q0=self.mean, robot_q0=self.start_q)  # fmt: skip

    def reset(self) -> None:
        """Back to the start: no calibration, no target, the robot at its start (the given
        ``robot_q0``, else its own start; the calibration then sets :attr:`robot_q0`)."""
        #: the robot's configuration at the calibration [rad] (its start until then)
        self.robot_q0 = self.start_q.copy()
        self.q_r = self.robot_q0.copy()
        #: the robot's size against the human's, from the calibration
        self.scale: float | None = None
        self._robot_lengths: np.ndarray | None = getattr(self, "_robot_lengths", None)
        self.tracker.reset()
        self.fit.reset()
        self._synergy_fit.reset()
        if self._mapper is not None:
            self._mapper.reset()
        self._targets: np.ndarray | None = None
        self._z_last: np.ndarray | None = None
        self.q_h: np.ndarray | None = None
        self.z: np.ndarray | None = None
        self.human_points: np.ndarray | None = None
        self.reconstruction_error = np.nan
        self.held = 0

    # ---------------------------------------------------------------------------------- a frame
    def _keypoints(self, frame: np.ndarray) -> np.ndarray:
        kp = frame if self.rotation is None else frame @ self.rotation.T
        return mirror_left(kp) if self.left else kp

    def _model_points(self, q: np.ndarray, scale: float) -> np.ndarray:
        """The human points of the paradigmatic hand at ``q`` (``scale`` x its size; common
        frame)."""
        points = self._landmark_hand.positions(q) * scale
        return np.ascontiguousarray(points @ self._landmark_hand.hand_frame.T)

    def _human_points(self, frame: np.ndarray) -> np.ndarray | None:
        """The human points (common frame) of a frame, None for a lost frame."""
        if (self.route == "synergies" or frame.shape != (N_LANDMARKS, 3)) and not np.isfinite(
            frame
        ).all():
            return None
        if self.route == "object":
            if frame.shape != (N_LANDMARKS, 3):
                raise MappingError(
                    "joint angles take the synergies route: Retargeter(robot, route='synergies')"
                )
            points = self._keypoints(frame)[self.human_keypoints]
            if not usable_points(np.ascontiguousarray(points), COINCIDENT):
                return None  # lost, or a tracker's glitch that put every point at one place
            if (
                self.fit.scale is None
                and isinstance(self.calibration, str)
                and (self.calibration != "first")
            ):
                self.fit.to_model(self._keypoints(frame))  # the person's size, for a model posture
            return np.ascontiguousarray(points @ self._to_common)
        if frame.shape == (N_LANDMARKS, 3):  # fitted; the synergy posture nearest the hand seen
            keypoints = self._keypoints(frame)
            self.q_h, _ = self.fit.fit(keypoints)
            q_k, self.z = self._synergy_fit.fit_frame(keypoints)
        else:  # angles: given; the synergy posture nearest them
            self.q_h = frame
            self.z = self._S_pinv @ (self.q_h - self.mean)
            q_k = self._rebuilt(self.q_h)
        self.reconstruction_error = float(np.sqrt(np.mean((q_k - self.q_h) ** 2)))
        self._q_k = q_k
        return self._model_points(q_k, 1.0)

    def _rebuilt(self, q_h: np.ndarray) -> np.ndarray:
        """The posture rebuilt from its first K synergies, ``q̄ + S_K S_K^+ (q_h - q̄)``, inside
        the paradigmatic hand's limits."""
        model = self.fit.hand
        return np.clip(
            self.mean + self.S_k @ (self._S_pinv @ (q_h - self.mean)), model.lower, model.upper
        )

    def _calibration_points(self, points: np.ndarray) -> np.ndarray:
        """The human points the robot's at ``robot_q0`` are made to coincide with."""
        cal = self.calibration
        # the object route's points are at the person's size, the synergies route's at the model's
        scale = 1.0 if self.route == "synergies" else float(self.fit.scale or 1.0)
        if isinstance(cal, np.ndarray):
            if self.route == "object":
                return np.ascontiguousarray(
                    self._keypoints(cal)[self.human_keypoints] @ self._to_common
                )
            if cal.shape == (N_LANDMARKS, 3):  # as every frame's posture
                q, _ = self._synergy_fit.fit_posture(self._keypoints(cal))
            else:
                q = self._rebuilt(cal)
            return self._model_points(q, 1.0)
        if cal == "first":
            return points
        q = self.mean if cal == "reference" else self.fit._q_open
        if self.route == "synergies":
            q = self._rebuilt(q)
        return self._model_points(q, scale)

    def _calibrate(self, points: np.ndarray, frame: np.ndarray) -> None:
        """Make the objects coincide now: the human's calibration points, the hands' scale, the
        robot's corresponding posture (see :mod:`synergy_kin.human.calibration`)."""
        if isinstance(self.calibration, int):
            raise MappingError(
                "a calibration by frame number needs the recording: give it to run(), or give "
                "the frame itself as the calibration"
            )
        human = self._calibration_points(points)
        scale = self.config.scale if self.config.scale is not None else self._hand_scale(frame)
        q0 = self.start_q
        fitted = (
            self._given_q0 is None
            and not (isinstance(self.calibration, str) and self.calibration == "open")
            and scale is not None
            and (self.pairs >= 0).all()
        )
        if fitted:
            targets = (scale * human[self.pairs]) @ self.robot.hand_frame
            q0, _, _ = fit_posture(self.robot, targets, q_init=self.start_q)
        self.robot_q0, self.q_r, self.scale = q0.copy(), q0.copy(), scale
        self.tracker.calibrate(human, q0, scale)

    def _hand_scale(self, frame: np.ndarray) -> float | None:
        """The robot's size against the human's by their paired fingers' lengths (None when no
        finger pairs: the enclosing spheres' ratio, the paper's k_sc, is taken)."""
        if self._robot_lengths is None:
            self._robot_lengths = robot_finger_lengths(self.robot)
        fingers = [
            _TIP_FINGER.get(int(self.human_keypoints[j])) if j >= 0 else None for j in self.pairs
        ]
        # the model's fingers at the person's size: the median ratio of all their bones, steadier
        # than one finger's bones in one frame (MediaPipe's depth varies them); the synergies
        # route's points are the model's own, at its size
        model = self.fit.hand.positions(self.fit._q_open)
        if frame.shape == (N_LANDMARKS, 3) and self.route == "object":
            if self.fit.scale is None:
                self.fit.to_model(self._keypoints(frame))
            model = model * float(self.fit.scale or 1.0)
        human = human_finger_lengths(model, fingers)
        try:
            return hand_scale(self._robot_lengths, human)
        except MappingError:
            return None

    def _set_pinch(self, frame: np.ndarray, points: np.ndarray) -> None:
        """Tell the pinch how far apart the human's thumb and index tips are now."""
        for task in self.tracker.tasks:
            if frame.shape == (N_LANDMARKS, 3) and self.route == "object":
                aperture = math.dist(frame[THUMB_TIP], frame[INDEX_TIP])
            else:
                tracked = self.human_keypoints.tolist()
                if THUMB_TIP in tracked and INDEX_TIP in tracked:
                    a, b = points[tracked.index(THUMB_TIP)], points[tracked.index(INDEX_TIP)]
                    aperture = float(np.linalg.norm(a - b))
                else:
                    aperture = float("nan")
            task.set_human_aperture(aperture)

    def step(self, frame: np.ndarray, dt: float | None = None) -> np.ndarray:
        """The robot configuration [rad] for one frame (:meth:`step_result`'s ``q_r``).

        Parameters
        ----------
        frame
            Keypoints (21, 3) or (63,) [m] or the paradigmatic hand's joint angles (20,) [rad];
            NaN anywhere in the points used (tracking loss) holds the last target.
        dt
            Time since the last frame [s] (default ``1 / fps``).
        """
        return self.step_result(frame, dt).q_r

    def step_result(self, frame: np.ndarray, dt: float | None = None) -> StepResult:
        """One frame (as :meth:`step`): the robot configuration, whether the frame was held, the
        human points tracked."""
        frame = self._check(frame)
        dt = 1.0 / self.fps if dt is None else float(dt)
        if not (np.isfinite(dt) and dt > 0.0):
            raise MappingError(f"dt must be a positive time [s], got {dt!r}")
        return self._step(frame, dt)

    def _step(self, frame: np.ndarray, dt: float) -> StepResult:
        """:meth:`step_result` of a frame and a time step already checked."""
        points = self._human_points(frame)
        self.human_points = points
        if points is None:
            self.held += 1
        else:
            if self.tracker.calibration is None:
                self._calibrate(points, frame)
            self._set_pinch(frame, points)
            self._targets = self.tracker.targets(points)
            if self._mapper is not None:
                self._move_along_synergies(dt)
        if self._targets is not None:
            self.q_r = self.tracker.step(self._targets, self.q_r, dt)
        return StepResult(self.q_r.copy(), points is None, points)

    def _check(self, frame: np.ndarray) -> np.ndarray:
        """A frame's shape, and a keypoint frame's units (as :meth:`run` checks a recording)."""
        arr = np.asarray(frame, dtype=float)
        if arr.shape == (3 * N_LANDMARKS,):
            arr = arr.reshape(N_LANDMARKS, 3)
        if arr.shape not in ((N_LANDMARKS, 3), (self.fit.hand.nq,)):
            raise ConfigurationError(
                f"a frame has shape {arr.shape}; give 21 keypoints (21, 3) [m] or "
                f"{self.fit.hand.nq} joint angles [rad]"
            )
        if arr.shape == (N_LANDMARKS, 3):
            check_frame_sizes(arr[None], "a keypoint frame")
        return arr

    def _move_along_synergies(self, dt: float) -> None:
        """The paper's rate map for the change of z since the last frame (feed-forward)."""
        mapper, z = self._mapper, self.z
        assert mapper is not None and z is not None
        if self._z_last is not None:
            mapper.set_configuration(self._q_k, self.q_r)
            self.q_r = self.robot.clip(
                self.q_r + dt * mapper.robot_velocity((z - self._z_last) / dt, dt)
            )
        self._z_last = z.copy()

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
        frames
            Keypoints (T, 21, 3) or (T, 63) [m], joint angles (T, 20) [rad], or a recording
            (:class:`~synergy_kin.Recording` as read from a file, or a video's
            :class:`~synergy_kin.human.sources.tracked.TrackedRecording`), whose times are taken.
        fps, t
            A frame rate [1/s] or the frames' times [s] (default the recording's, else the
            Retargeter's ``fps``).
        progress
            Called with (frames done, frames) now and then.

        Returns
        -------
        Trajectory
            Arrays ``t``, ``q_r``, ``p_r``, ``held`` (frames whose last target was held),
            ``ns`` (time per frame), the input (``keypoints`` or ``angles``), ``landmarks``
            (T, 21, 3: the human hand the robot followed, keypoint frame; the input keypoints,
            or the rebuilt posture's landmarks in the synergies route), both objects
            (``center_h`` ... in the keypoint frame, ``center_r`` ... in the robot's base frame)
            and for the synergies route ``q_h``, ``z`` and ``reconstruction_error`` [rad].
        """
        if isinstance(frames, Recording | TrackedRecording):
            if t is None and fps is None:
                t = frames.t
            frames = frames.frames if isinstance(frames, Recording) else frames.keypoints
        arr = np.asarray(frames, dtype=float)
        keypoints = arr.ndim == 3 or (arr.ndim == 2 and arr.shape[1] == 3 * N_LANDMARKS)
        if keypoints:
            arr = check_keypoints(arr)  # each frame too, as a step checks one
        else:
            arr = check_angles(arr, self.fit.hand.nq)
        times = frame_times(
            len(arr), fps if fps is not None or t is not None else self.fps, t, "frames"
        )
        if keypoints and not self.left:
            self._check_side(arr)
        self.reset()
        if isinstance(self.calibration, int):  # a frame number of this recording
            if not 0 <= self.calibration < len(arr) or not np.isfinite(arr[self.calibration]).all():
                raise MappingError(
                    f"calibration frame {self.calibration} is not a whole frame of the recording "
                    f"(0..{len(arr) - 1}, no NaN); choose another"
                )
            given = self.calibration
            self.calibration = arr[given]
            try:
                return self._run(arr, times, keypoints, progress)
            finally:
                self.calibration = given
        return self._run(arr, times, keypoints, progress)

    def _check_side(self, keypoints: np.ndarray) -> None:
        """Warn when a recording given as a right hand looks like a left one (the thumb's side of
        the palm), as a mirrored recording does."""
        from synergy_kin.human.alignment import hand_side

        rotated = keypoints if self.rotation is None else keypoints @ self.rotation.T
        if hand_side(rotated) == "left":
            warnings.warn(
                "the keypoints look like a left hand (the thumb on the other side of the palm); "
                "if they are, say so (left=True, --left), else check their frame",
                SynergyKinWarning,
                stacklevel=3,
            )

    def _run(
        self,
        arr: np.ndarray,
        times: np.ndarray,
        keypoints: bool,
        progress: Callable[[int, int], None] | None,
    ) -> Trajectory:
        n, robot = len(arr), self.robot
        q_r = np.zeros((n, robot.nq))
        held, ns = np.zeros(n, dtype=bool), np.zeros(n, dtype=np.int64)
        nq_h = self.fit.hand.nq
        q_h, z = np.full((n, nq_h), np.nan), np.full((n, self.S_k.shape[1]), np.nan)
        q_k = np.full((n, nq_h), np.nan)  # the rebuilt postures the robot followed
        error = np.full(n, np.nan)
        human = np.full((n, self.human_keypoints.size, 3), np.nan)
        for i in range(n):
            start = perf_counter_ns()
            result = self._step(arr[i], times[i] - times[i - 1] if i else 1.0 / self.fps)
            ns[i] = perf_counter_ns() - start
            q_r[i], held[i] = result.q_r, result.held
            if progress is not None and (i % 64 == 63 or i == n - 1):
                progress(i + 1, n)
            if result.human_points is not None:
                human[i] = result.human_points
                if self.route == "synergies":
                    assert self.q_h is not None and self.z is not None
                    q_h[i], z[i], error[i] = self.q_h, self.z, self.reconstruction_error
                    q_k[i] = self._q_k
        arrays = {"t": times, "q_r": q_r, "held": held, "ns": ns,
                  ("keypoints" if keypoints else "angles"): arr}  # fmt: skip
        arrays.update(self._views(arr if keypoints else None, human, q_k, q_r))
        if self.route == "synergies":
            arrays.update(q_h=q_h, z=z, reconstruction_error=error)
        return Trajectory(
            arrays,
            human_joints=self.fit.hand.joint_names,
            robot_joints=robot.joint_names,
            robot_points=robot.point_names,
            meta={"route": self.route, "method": self.method, "solver": self.solver.name,
                  "robot": robot.name, "calibration": self._calibration_name(),
                  "hand_frame_r": robot.hand_frame.tolist(), "robot_q0": self.robot_q0.tolist(),
                  "scale": self.scale},
        )  # fmt: skip

    def _calibration_name(self) -> str:
        cal = self.calibration
        if isinstance(cal, str):
            return cal
        return f"frame {cal}" if isinstance(cal, int) else "given frame"

    def _views(
        self, keypoints: np.ndarray | None, human: np.ndarray, q_k: np.ndarray, q_r: np.ndarray
    ) -> dict[str, np.ndarray]:
        """What a view of the run shows (after the run, untimed): the human hand and object in
        the keypoint frame, the robot's points and object in its base frame."""
        n = len(q_r)
        to_kp = self._to_common  # common = kp @ G, so kp = common @ G^T
        scale = 1.0 if self.route == "object" else float(self.fit.scale or 1.0)
        if self.route == "object" and keypoints is not None:
            landmarks = np.array([self._keypoints(k) for k in keypoints])
        else:
            model = self.fit.hand
            landmarks = np.full((n, N_LANDMARKS, 3), np.nan)
            for i in np.flatnonzero(np.isfinite(q_k).all(axis=1)):
                landmarks[i] = scale * (model.positions(q_k[i]) @ self.fit.frame.T)
        out: dict[str, np.ndarray] = {"landmarks": landmarks}
        p_r = np.array([self.robot.positions(q) for q in q_r])
        out["p_r"] = p_r
        for side, pts, rot, factor in (("h", human, to_kp, scale), ("r", p_r, np.eye(3), 1.0)):
            center, axes, semi = (
                np.full((n, 3), np.nan),
                np.full((n, 3, 3), np.nan),
                np.full((n, 3), np.nan),
            )
            for i in np.flatnonzero(np.isfinite(pts).all(axis=(1, 2))):
                obj = fit_virtual_object(self.method, pts[i], None, check=False)
                center[i], axes[i], semi[i] = (
                    factor * (rot @ obj.center),
                    rot @ obj.axes,
                    factor * obj.semi_axes,
                )
            out[f"center_{side}"], out[f"axes_{side}"], out[f"semi_axes_{side}"] = (
                center,
                axes,
                semi,
            )
        return out

