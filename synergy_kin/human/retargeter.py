"""The Retargeter: drive a robot hand from a real human hand, frame by frame, drift-free.

Two routes (see the README):

- ``"object"`` (no human model): the human virtual object is fitted to measured keypoints (by
  default the five fingertips) and the robot's reference points track where its motion since
  the calibration carries them (:mod:`synergy_kin.human.tracking`);
- ``"synergies"`` (the paper's pipeline): the paradigmatic hand is fitted to the keypoints
  (:mod:`synergy_kin.human.hand_fit`; joint-angle input skips the fit), its posture projected on
  the first K synergies ``z = S_K^+ (q_h - q̄)`` and rebuilt ``q̄ + S_K z``; the rebuilt hand's
  landmarks give the human object, tracked as in the object route (optionally with the paper's
  rate map, eq. 19, as a feed-forward term for the change of z since the last frame).

Calibration (when the two objects are made to coincide): ``"reference"`` (default) the human
hand at the synergies' mean posture q̄, scaled to the person by bone lengths, with the robot at
``robot_q0`` (the paper's pair of reference postures); ``"first"`` the first frame; ``"open"``
both hands open (every joint at 0 inside its limits); or a given frame (keypoints (21, 3) or
angles (20,)). A frame with NaN or missing points (tracking loss), or whose tracked points all
coincide, holds the last target, and is counted.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from time import perf_counter_ns
from typing import Any

import numpy as np

from synergy_kin.errors import ConfigurationError, MappingError
from synergy_kin.hands import Hand, load_hand
from synergy_kin.hands.frame import open_configuration
from synergy_kin.human.hand_fit import HandFit
from synergy_kin.human.landmarks import N_LANDMARKS, PARADIGMATIC_FRAMES, TIPS, mirror_left
from synergy_kin.human.recording import check_angles, check_keypoints, frame_times
from synergy_kin.human.routes import CALIBRATIONS, ROUTES
from synergy_kin.human.tracking import ObjectTracker
from synergy_kin.mapping import Mapper, Trajectory
from synergy_kin.objects import fit_virtual_object
from synergy_kin.solvers import DlsSolver, Solver, make_solver

__all__ = ["ROUTES", "CALIBRATIONS", "Retargeter"]

#: The damping [m] of a solver given by name: the tracking follows the keypoints' noise less
#: (chosen on ``scripts/bench_retarget.py``: the jerk falls 4.5 times from 1e-3, the aperture and
#: spread r stay).
TRACKING_DAMPING = 0.3
#: Points closer together than this [m] are one point: no object, the frame is held.
COINCIDENT = 1e-6


class Retargeter:
    """Drive ``robot`` from a human hand's keypoints (21, 3) or joint angles (20,).

    Parameters
    ----------
    robot
        The robot hand (a :class:`synergy_kin.Hand`, or anything :func:`synergy_kin.load_hand`
        takes).
    route
        ``"object"`` or ``"synergies"`` (joint angles take the synergies route).
    solver
        A solver name or instance (default ``"qp"``: the joint limits hold).
    method
        The virtual object: ``"ellipsoid"`` or ``"sphere"``.
    human_keypoints
        Landmarks whose object is tracked (default the five tips).
    calibration
        ``"reference"``, ``"first"``, ``"open"`` or a frame (see the module docstring).
    synergies, synergies_k
        The basis (default :func:`synergy_kin.default_synergies`) and how many synergies the
        posture is projected on (synergies route).
    feed_forward
        Synergies route: move the robot by the paper's rate map ``S_r`` (eq. 19) for the change
        of z before each correction. Off by default: on the benchmark it left the aperture and
        spread r as they were or lowered them, doubled the jerk and tripled the time per frame
        (the position-level target already holds the synergy change).
    fps
        Frame rate of :meth:`step` [1/s] (:meth:`run` takes times from its input).
    gain, center_weight, pad
        Of the tracking (:class:`synergy_kin.human.tracking.ObjectTracker`).
    rotation
        A 3 x 3 rotation from the input's frame to the keypoint frame
        (:data:`synergy_kin.human.landmarks.KEYPOINT_FRAME`); default: already in it.
    left
        The keypoints are of a left hand: mirrored into a right hand's (x -> -x).
    robot_q0
        The robot's configuration at the calibration [rad]; default its start (its open
        configuration for ``calibration="open"``).
    **solver_options
        For :func:`synergy_kin.solvers.make_solver` (e.g. ``damping``; default for a damped
        solver given by name: :data:`TRACKING_DAMPING`, without singularity damping).
    """

    def __init__(
        self,
        robot: Hand | str,
        route: str = "object",
        solver: str | Solver = "qp",
        *,
        method: str = "ellipsoid",
        human_keypoints: Sequence[int] = TIPS,
        calibration: str | Sequence[Any] | np.ndarray = "reference",
        synergies: Any = None,
        synergies_k: int = 5,
        feed_forward: bool = False,
        fps: float = 30.0,
        gain: float = 1.0,
        center_weight: float = 0.3,
        pad: float = 0.3,
        rotation: Sequence[Sequence[float]] | np.ndarray | None = None,
        left: bool = False,
        robot_q0: Sequence[float] | np.ndarray | None = None,
        **solver_options: Any,
    ) -> None:
        if route not in ROUTES:
            raise MappingError(f"unknown route {route!r}; choose one of {', '.join(ROUTES)}")
        self.robot = robot if isinstance(robot, Hand) else load_hand(robot)
        self.route, self.method, self.left = route, method, bool(left)
        self.feed_forward = bool(feed_forward)
        # the rate map keeps the solver's own damping: the tracking's would damp it away
        self._rate_solver = make_solver(solver, **solver_options)
        self.solver = self._rate_solver
        if (
            isinstance(solver, str)
            and isinstance(self.solver, DlsSolver)
            and "damping" not in solver_options
        ):
            # the tracking damping dwarfs the singularity damping (<= max_damping² = 4e-4 m²)
            tracking = {"damping": TRACKING_DAMPING, "singular_threshold": 0.0, **solver_options}
            self.solver = make_solver(solver, **tracking)
        self.fps = 1.0 / float(frame_times(2, fps, None, "the Retargeter")[1])
        self.human_keypoints = self._indices(human_keypoints)
        self.rotation = self._rotation(rotation)
        self.fit = HandFit()
        # the paradigmatic hand carrying only the landmarks tracked (fewer points per frame)
        self._landmark_hand = load_hand(
            "paradigmatic", reference_points=[PARADIGMATIC_FRAMES[i] for i in self.human_keypoints]
        )
        #: keypoint frame -> the human's common frame (row vectors: ``common = kp @ G``)
        self._to_common = np.ascontiguousarray(self.fit.keypoint_to_common.T)
        self.tracker = ObjectTracker(self.robot, self.solver, method, gain, center_weight, pad)
        self.calibration = self._calibration(calibration)
        default_q0 = (
            open_configuration(self.robot.lower, self.robot.upper)
            if isinstance(self.calibration, str) and self.calibration == "open"
            else self.robot.start
        )
        self.robot_q0 = self.robot.as_configuration(
            default_q0 if robot_q0 is None else robot_q0, check_limits=True, what="robot start"
        )
        self._synergy_setup(synergies, synergies_k)
        self.reset()

    # ---------------------------------------------------------------------------------- set-up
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

    @staticmethod
    def _rotation(rotation: Sequence[Sequence[float]] | np.ndarray | None) -> np.ndarray | None:
        if rotation is None:
            return None
        R = np.asarray(rotation, dtype=float)
        if (
            R.shape != (3, 3)
            or not np.isfinite(R).all()
            or not np.allclose(R @ R.T, np.eye(3), atol=1e-6)
            or np.linalg.det(R) < 0
        ):
            raise MappingError("the keypoint rotation must be a 3 x 3 rotation matrix (det +1)")
        return R

    def _calibration(self, calibration: str | Sequence[Any] | np.ndarray) -> str | np.ndarray:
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
        basis = synergies.for_hand(model) if hasattr(synergies, "for_hand") else None
        S = np.asarray(basis.S if basis is not None else synergies, dtype=float)
        if S.ndim != 2 or S.shape[0] != model.nq:
            raise MappingError(f"the synergy matrix must be ({model.nq}, nz), got {S.shape}")
        if isinstance(k, bool) or not (isinstance(k, int | np.integer) and 1 <= k <= S.shape[1]):
            raise MappingError(f"synergies_k must be an integer 1..{S.shape[1]}, got {k!r}")
        mean = basis.mean if basis is not None and basis.mean is not None else model.start
        self.S_k = S[:, : int(k)]
        self.mean = np.clip(np.asarray(mean, dtype=float), model.lower, model.upper)
        self._S_pinv = np.linalg.pinv(self.S_k)
        self._mapper: Mapper | None = None
        if self.route == "synergies" and self.feed_forward:
            # the paper's rate map S_r (eq. 19) between the same hands' tips
            tips = load_hand("paradigmatic")
            self._mapper = Mapper(tips, self.robot, self.method, self._rate_solver, self.S_k,
                                  human_q0=self.mean, robot_q0=self.robot_q0)  # fmt: skip

    def reset(self) -> None:
        """Back to the start: the robot at ``robot_q0``, no calibration, no target."""
        self.q_r = self.robot_q0.copy()
        self.tracker.reset()
        self.fit.reset()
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

    def _posture(self, frame: np.ndarray) -> np.ndarray:
        """The paradigmatic hand's posture of a (finite) frame: fitted or given."""
        if frame.shape == (N_LANDMARKS, 3):
            q, _ = self.fit.fit(self._keypoints(frame))
            return q
        return frame

    def _human_points(self, frame: np.ndarray) -> np.ndarray | None:
        """The human points (common frame) of a frame, None for a lost frame."""
        if not np.isfinite(frame).all() and (
            self.route == "synergies" or frame.shape != (N_LANDMARKS, 3)
        ):
            return None
        if self.route == "object":
            if frame.shape != (N_LANDMARKS, 3):
                raise MappingError(
                    "joint angles take the synergies route: Retargeter(robot, route='synergies')"
                )
            points = self._keypoints(frame)[self.human_keypoints]
            if not np.isfinite(points).all() or np.ptp(points, axis=0).max() < COINCIDENT:
                return None  # lost, or a tracker's glitch that put every point at one place
            if (
                self.fit.scale is None
                and isinstance(self.calibration, str)
                and (self.calibration != "first")
            ):
                self.fit.to_model(self._keypoints(frame))  # the person's size, for a model posture
            return np.ascontiguousarray(points @ self._to_common)
        self.q_h = self._posture(frame)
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
            keypoints = cal.shape == (N_LANDMARKS, 3)
            q = self.fit.fit_posture(self._keypoints(cal)) if keypoints else cal
            return self._model_points(self._rebuilt(q), 1.0)  # as every frame's posture
        if cal == "first":
            return points
        q = self.mean if cal == "reference" else self.fit._q_open
        if self.route == "synergies":
            q = self._rebuilt(q)
        return self._model_points(q, scale)

    def step(self, frame: np.ndarray, dt: float | None = None) -> np.ndarray:
        """The robot configuration [rad] for one frame.

        Parameters
        ----------
        frame
            Keypoints (21, 3) [m] or the paradigmatic hand's joint angles (20,) [rad]; NaN
            anywhere in the points used (tracking loss) holds the last target.
        dt
            Time since the last frame [s] (default ``1 / fps``).
        """
        frame = self._check(frame)
        dt = 1.0 / self.fps if dt is None else float(dt)
        if not (np.isfinite(dt) and dt > 0.0):
            raise MappingError(f"dt must be a positive time [s], got {dt!r}")
        points = self._human_points(frame)
        self.human_points = points
        if points is None:
            self.held += 1
        else:
            if self.tracker.calibration is None:
                self.tracker.calibrate(self._calibration_points(points), self.q_r)
            self._targets = self.tracker.targets(points)
            if self._mapper is not None:
                self._move_along_synergies(dt)
        if self._targets is not None:
            self.q_r = self.tracker.step(self._targets, self.q_r, dt)
        return self.q_r.copy()

    def _check(self, frame: np.ndarray) -> np.ndarray:
        arr = np.asarray(frame, dtype=float)
        if arr.shape not in ((N_LANDMARKS, 3), (self.fit.hand.nq,)):
            raise ConfigurationError(
                f"a frame has shape {arr.shape}; give 21 keypoints (21, 3) [m] or "
                f"{self.fit.hand.nq} joint angles [rad]"
            )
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
        frames: np.ndarray,
        fps: float | None = None,
        t: np.ndarray | None = None,
        progress: Callable[[int, int], None] | None = None,
    ) -> Trajectory:
        """Retarget a whole recording from the start.

        Parameters
        ----------
        frames
            Keypoints (T, 21, 3) [m] or joint angles (T, 20) [rad].
        fps, t
            A frame rate [1/s] or the frames' times [s] (default the Retargeter's ``fps``).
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
        arr = np.asarray(frames, dtype=float)
        keypoints = arr.ndim == 3
        arr = check_keypoints(arr) if keypoints else check_angles(arr, self.fit.hand.nq)
        times = frame_times(
            len(arr), fps if fps is not None or t is not None else self.fps, t, "frames"
        )
        self.reset()
        n, robot = len(arr), self.robot
        q_r = np.zeros((n, robot.nq))
        held, ns = np.zeros(n, dtype=bool), np.zeros(n, dtype=np.int64)
        nq_h = self.fit.hand.nq
        q_h, z = np.full((n, nq_h), np.nan), np.full((n, self.S_k.shape[1]), np.nan)
        q_k = np.full((n, nq_h), np.nan)  # the rebuilt postures the robot followed
        error = np.full(n, np.nan)
        human = np.full((n, self.human_keypoints.size, 3), np.nan)
        for i in range(n):
            before = self.held
            start = perf_counter_ns()
            q_r[i] = self.step(arr[i], times[i] - times[i - 1] if i else 1.0 / self.fps)
            ns[i] = perf_counter_ns() - start
            held[i] = self.held > before
            if progress is not None and (i % 64 == 63 or i == n - 1):
                progress(i + 1, n)
            if not held[i]:
                assert self.human_points is not None
                human[i] = self.human_points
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
                  "hand_frame_r": robot.hand_frame.tolist()},
        )  # fmt: skip

    def _calibration_name(self) -> str:
        return self.calibration if isinstance(self.calibration, str) else "given frame"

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
