"""One worker of a dataset run: the pairs it is handed, one at a time, each read, retargeted and
written on its own.

A worker lives as long as the run (a pool process or a Ray actor) and keeps what the pairs share:
each robot hand loaded once, each (robot, settings) :class:`~synergy_kin.Retargeter` built once
and reset by every run (its compiled kernels loaded from numba's cache at the first pair), each
video detector made once. A recording is read when its pair runs and let go when it ends, so a
worker's memory does not grow with the dataset. A pair that fails (a corrupt file, a wrong shape,
millimetres, no hand) is a ``failed`` row with its one-line reason; the worker goes on.

A pair's warnings are its row's ``notes``; what is said of a robot hand (its warnings on loading,
what the retargeting leaves out for it: a :class:`~synergy_kin.errors.HandWarning`, a
Retargeter's notes) is its ``robot_notes``, in every row of that robot (the summary writes them
once, :mod:`synergy_kin.datasets.summary`). A worker told to stop (``stopped``) ends the pair it
runs at its next frames, unwritten (:class:`Stopped`).
"""

from __future__ import annotations

import importlib
import os
import resource
import socket
import sys
import time
import warnings
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

from synergy_kin.datasets.complete import REQUIRED_FILES, completed_record
from synergy_kin.datasets.items import Item
from synergy_kin.datasets.reading import file_digest, recording_kind
from synergy_kin.datasets.setup import WorkerSetup
from synergy_kin.datasets.summary import PairResult
from synergy_kin.errors import HandWarning, SynergyKinError, SynergyKinWarning
from synergy_kin.hands.builtin import BUILTIN_HANDS
from synergy_kin.human.config import RetargetConfig

if TYPE_CHECKING:
    from synergy_kin.hands import Hand
    from synergy_kin.human import Recording, Retargeter
    from synergy_kin.human.detection import HandDetector

__all__ = ["Worker", "Stopped", "peak_memory_mb", "effective_config", "interruption"]

#: How many (robot, settings) retargeters a worker keeps (the least recently used goes).
RETARGETERS_KEPT = 8

_T = TypeVar("_T")


class Stopped(Exception):
    """A pair ended unwritten because its worker was told to stop (see the module docstring)."""


def interruption(exc: BaseException) -> bool:
    """Whether ``exc`` is, or was raised while handling, a ``KeyboardInterrupt`` (numba's
    compiled code turns one raised inside it into a ``SystemError``)."""
    seen: set[int] = set()
    at: BaseException | None = exc
    while at is not None and id(at) not in seen:
        if isinstance(at, KeyboardInterrupt):
            return True
        seen.add(id(at))
        at = at.__cause__ or at.__context__
    return False


def _noted(call: Callable[[], _T]) -> tuple[_T, tuple[str, ...]]:
    """``call()`` and the library's warnings it gave, each once."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", SynergyKinWarning)
        value = call()
    said = [str(w.message) for w in caught if issubclass(w.category, SynergyKinWarning)]
    return value, tuple(dict.fromkeys(said))


def peak_memory_mb() -> float:
    """This process's peak resident memory so far [MB]."""
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return peak / 1e6 if sys.platform == "darwin" else peak / 1024.0  # bytes there, KiB here


def effective_config(item: Item, kind: str) -> RetargetConfig:
    """The settings a pair runs with: joint angles take the synergies route; a left keypoint
    file is mirrored (a video's detector mirrors a left hand itself)."""
    config = item.config
    if kind == "angles":
        return config.replace(route="synergies", left=False)
    return config.replace(left=kind == "keypoints" and item.hand == "left")


class Worker:
    """Runs pairs (see the module docstring).

    Parameters
    ----------
    setup
        What the run gives every worker: its modules are imported and its solvers registered
        here, before the first pair.
    stopped
        Whether the worker is told to stop, asked along a pair's run (every 64 frames); then
        the pair raises :class:`Stopped`, nothing of it written.
    """

    def __init__(self, setup: WorkerSetup, stopped: Callable[[], bool] | None = None) -> None:
        from synergy_kin.solvers.solver import register_solver, solver_class

        self.setup = setup
        for module in setup.imports:
            importlib.import_module(module)
        for cls in setup.solvers:
            if solver_class(cls.name) is not cls:
                register_solver(cls)
        self.name = f"{socket.gethostname()}:{os.getpid()}"
        self._stopped = stopped
        self._robots: dict[str, tuple[Hand, tuple[str, ...]]] = {}
        self._robot_digests: dict[str, str] = {}
        self._retargeters: OrderedDict[
            tuple[str, RetargetConfig], tuple[Retargeter, tuple[str, ...]]
        ] = OrderedDict()
        self._detectors: dict[str, HandDetector] = {}
        self._joint_names: tuple[str, ...] | None = None

    # ------------------------------------------------------------------------------ shared
    def robot(self, source: str) -> Hand:
        """The robot hand ``source``, loaded once."""
        return self._robot(source)[0]

    def _robot(self, source: str) -> tuple[Hand, tuple[str, ...]]:
        """The robot hand ``source`` and its warnings on loading, loaded once."""
        if source not in self._robots:
            from synergy_kin.hands import load_hand

            dirs = list(self.setup.package_dirs) or None
            self._robots[source] = _noted(lambda: load_hand(source, package_dirs=dirs))
        return self._robots[source]

    def retargeter(self, source: str, config: RetargetConfig) -> Retargeter:
        """The retargeter of ``source`` with ``config``, built once (its run resets it)."""
        return self._retargeter(source, config)[0]

    def _retargeter(
        self, source: str, config: RetargetConfig
    ) -> tuple[Retargeter, tuple[str, ...]]:
        """The retargeter of ``source`` with ``config`` and what is said of the robot hand with
        it (its warnings on loading and on building, the retargeter's notes), built once."""
        key = (source, config)
        if key in self._retargeters:
            self._retargeters.move_to_end(key)
            return self._retargeters[key]
        from synergy_kin.human import Retargeter

        robot, loading = self._robot(source)
        made, building = _noted(lambda: Retargeter(robot, config=config))
        self._retargeters[key] = (made, tuple(dict.fromkeys([*loading, *building, *made.notes])))
        while len(self._retargeters) > RETARGETERS_KEPT:
            self._retargeters.popitem(last=False)
        return self._retargeters[key]

    def detector(self, hand: str) -> HandDetector:
        """The video detector following ``hand``, made once (it resets for each video)."""
        if hand not in self._detectors:
            from synergy_kin.human.detection import HandDetector
            from synergy_kin.human.smoothing import Smoothing

            d = self.setup.detection
            smoothing = None if d.smoothing is None else Smoothing(*d.smoothing)
            self._detectors[hand] = HandDetector(
                d.model, hand=hand, selfie=d.selfie, min_score=d.min_score,
                smoothing=smoothing, max_hands=d.max_hands,
            )  # fmt: skip
        return self._detectors[hand]

    def close(self) -> None:
        """Free the video detectors."""
        for detector in self._detectors.values():
            detector.close()
        self._detectors.clear()

    def _joints(self) -> tuple[str, ...]:
        if self._joint_names is None:
            from synergy_kin.human.hand_fit import HandFit

            self._joint_names = tuple(HandFit().hand.joint_names)
        return self._joint_names

    # ---------------------------------------------------------------------------- one pair
    def fingerprint(self, item: Item, kind: str) -> dict[str, Any]:
        """What a pair's earlier output must have been made from to be kept (besides the
        settings): see :mod:`synergy_kin.datasets.complete`."""
        if item.robot in BUILTIN_HANDS:
            robot: Any = item.robot
        else:
            if item.robot not in self._robot_digests:
                self._robot_digests[item.robot] = file_digest(item.robot)
            robot = {"file": Path(item.robot).name, "sha256": self._robot_digests[item.robot]}
        return {
            "recording_sha256": file_digest(item.recording),
            "kind": kind,
            "fps": item.fps,
            "hand": item.hand,
            "robot": robot,
            "detection": self.setup.detection.as_dict() if kind == "video" else None,
        }

    def _read(self, item: Item, kind: str) -> tuple[Recording, dict[str, bytes]]:
        from synergy_kin.human import read_joint_angles, read_keypoints

        if kind == "keypoints":
            return read_keypoints(item.recording, fps=item.fps), {}
        if kind == "angles":
            return read_joint_angles(item.recording, self._joints(), fps=item.fps), {}
        from synergy_kin.human.sources.record import record
        from synergy_kin.human.sources.video import VideoFile

        detector = self.detector(item.hand)
        tracked, _ = record(VideoFile(item.recording), detector, progress=self._progress())
        return tracked.as_recording(), {"keypoints.npz": tracked.npz_bytes()}

    def _progress(self) -> Callable[[int, int], None] | None:
        """The progress callback of a pair's run: raises :class:`Stopped` once told to stop."""
        stopped = self._stopped
        if stopped is None:
            return None

        def check(done: int, total: int) -> None:
            if stopped():
                raise Stopped(f"stopped after {done} of {total} frames")

        return check

    def process(self, item: Item) -> PairResult:
        """Run one pair: skip it when its output is complete, else read, retarget and write it
        (atomically); a failure is a ``failed`` row, never an exception (but an interruption,
        or :class:`Stopped`)."""
        start = time.perf_counter()
        base = PairResult(item.name, item.robot_name, "failed", output=item.output,
                          source=str(item.recording))  # fmt: skip
        kind = item.kind or ""
        robot_notes: list[str] = []
        caught: list[warnings.WarningMessage] = []
        try:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always", SynergyKinWarning)
                kind = item.kind or recording_kind(item.recording)
                result = self._process(item, kind, base, start, robot_notes)
        except Stopped:
            raise
        except SynergyKinError as exc:
            result = self._failed(base, kind, str(exc), start)
        except Exception as exc:  # noqa: BLE001 - a pair's failure never stops the batch
            if interruption(exc):
                raise KeyboardInterrupt from exc
            message = f"{type(exc).__name__}: {exc} (unexpected: please report it)"
            result = self._failed(base, kind, message, start)
        mine = [w for w in caught if issubclass(w.category, SynergyKinWarning)]
        robot_notes += [str(w.message) for w in mine if issubclass(w.category, HandWarning)]
        notes = [str(w.message) for w in mine if not issubclass(w.category, HandWarning)]
        return replace(result, notes=tuple(dict.fromkeys(notes)),
                       robot_notes=tuple(dict.fromkeys(robot_notes)))  # fmt: skip

    def _process(
        self, item: Item, kind: str, base: PairResult, start: float, robot_notes: list[str]
    ) -> PairResult:
        from synergy_kin.outputs.retarget import retarget_to_directory

        config = effective_config(item, kind)
        fingerprint = self.fingerprint(item, kind)
        out = item.out_dir(self.setup.out)
        done = self._completed(item, kind, config, fingerprint)
        if done is not None:
            return self._row(base, "skipped", done, kind, start, None)
        retargeter, said = self._retargeter(item.robot, config)
        robot_notes += said  # first: a recording that cannot be read still has them in its row
        recording, extra = self._read(item, kind)
        inputs = {"batch": fingerprint, "recording": str(item.recording), "robot": item.robot,
                  "name": item.name}  # fmt: skip
        _, traj, record = retarget_to_directory(
            retargeter, recording, out, inputs, self._progress(), extra=extra,
            plot=self.setup.plots,
        )  # fmt: skip
        return self._row(base, "ok", record, kind, start, float(traj.ns.sum()) / 1e9)

    def _completed(
        self, item: Item, kind: str, config: RetargetConfig, fingerprint: dict[str, Any]
    ) -> dict[str, Any] | None:
        """The record of the pair's output when it is complete (else None)."""
        files = [*REQUIRED_FILES]
        files += ["trajectory.png"] if self.setup.plots else []
        files += ["keypoints.npz"] if kind == "video" else []
        out = item.out_dir(self.setup.out)
        return completed_record(out, config.as_dict(), fingerprint, files)

    def written(self, item: Item, status: str = "ok") -> PairResult | None:
        """The row of a pair whose output is complete (``status``: ``ok`` for one written by
        this run, ``skipped`` for an earlier run's), for a pair whose worker stopped or died
        while it held it, or that a stopped run did not reach: a complete output is kept, and
        must not lose its row. None when the output is not complete, or cannot be checked."""
        start = time.perf_counter()
        base = PairResult(item.name, item.robot_name, "failed", output=item.output,
                          source=str(item.recording))  # fmt: skip
        try:
            kind = item.kind or recording_kind(item.recording)
            config = effective_config(item, kind)
            done = self._completed(item, kind, config, self.fingerprint(item, kind))
        except Exception:  # noqa: BLE001 - unreadable now: the rerun decides
            return None
        return None if done is None else self._row(base, status, done, kind, start, None)

    def _row(
        self,
        base: PairResult,
        status: str,
        record: dict[str, Any],
        kind: str,
        start: float,
        solve: float | None,
    ) -> PairResult:
        fidelity = record.get("fidelity", {})
        return replace(
            base,
            status=status,
            frames=record.get("frames"),
            held=record.get("frames_held"),
            us_per_frame=record.get("us_per_frame", {}).get("median"),
            aperture_r=fidelity.get("aperture_r"),
            spread_r=fidelity.get("spread_r"),
            kind=kind,
            route=str(record.get("route", "")),
            seconds=time.perf_counter() - start,
            solve_seconds=solve,
            worker=self.name,
            worker_peak_mb=peak_memory_mb(),
        )

    def _failed(self, base: PairResult, kind: str, error: str, start: float) -> PairResult:
        return replace(
            base,
            status="failed",
            error=" ".join(error.split()),
            kind=kind,
            seconds=time.perf_counter() - start,
            worker=self.name,
            worker_peak_mb=peak_memory_mb(),
        )
