"""The first run after an install: the per-step kernels compiled ahead, or in the background.

Numba compiles a kernel at its first call and caches the machine code on disk, where later
processes load it in a fraction of a second. Compiling every kernel a run needs takes tens of
seconds, once per install (or per ``NUMBA_CACHE_DIR``). Two ways keep that off a run's path:

- :func:`precompile` compiles the kernels of some groups now, in parallel processes (for a
  downstream CI, or a control loop that must not start slow);
- :class:`BackgroundCompile` is the command line's way: while a detached, low-priority process
  fills the cache, the run goes on with the same kernels as plain Python (deferred by
  :func:`synergy_kin._kernels.jit.defer`) and switches to the machine code once it is there.

Each group calls the library's own code on small inputs of the types a run uses, so the
signatures compiled are the ones a run asks for (``tests/test_warmup.py`` checks that a mapping
or a retargeting after the warm-up compiles nothing).
"""

from __future__ import annotations

import contextlib
import os
import subprocess
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from synergy_kin._kernels import jit

__all__ = [
    "GROUPS",
    "MAPPING",
    "RETARGETING",
    "COMPILE_SECONDS",
    "is_cold",
    "precompile",
    "BackgroundCompile",
]


def _fits() -> None:
    """The virtual ellipsoid's fit and A matrix and the enclosing sphere, cold and warm started,
    on a hand's 3-5 fingertips (a plane, a simplex, one point more)."""
    from synergy_kin.objects import fit_virtual_object

    rng = np.random.default_rng(0)
    for n in (3, 4, 5):
        points = 0.05 * rng.normal(size=(n, 3))
        if n == 3:
            points[:, 2] = 0.0
        first = fit_virtual_object("ellipsoid", points, None, check=False)
        fit_virtual_object("ellipsoid", points + 1e-3, first, check=False)


def _step() -> None:
    """A step's other kernels: kinematics, the object method's target, the solvers (the damping
    near singularities too), the Euler step, the sphere's A matrix."""
    from synergy_kin._kernels import step
    from synergy_kin.hands import load_hand
    from synergy_kin.objects import fit_virtual_object
    from synergy_kin.solvers import DlsSolver, JointLimits, QpSolver

    hand = load_hand("paradigmatic")
    q = hand.start.copy()
    points, J = hand.kinematics(q, check=False)
    fit_virtual_object("sphere", points, None, check=False)
    target = np.zeros(J.shape[0])
    limits = JointLimits(hand.lower, hand.upper, hand.velocity_limit)
    for rank in (J.shape[0], J.shape[0] - 1):  # full, and deficient by design (eigenvalues)
        DlsSolver().problem(J, target, rank).solve()
        QpSolver().problem(J, target, rank, box=limits.step_bounds(q, 1e-3)).solve()
    A = np.zeros((J.shape[0], 9))
    A[:, :3] = np.tile(np.eye(3), (J.shape[0] // 3, 1))
    observable = np.ones(3, dtype=bool)
    for arr in (A, observable):
        arr.setflags(write=False)  # as a VirtualObject's
    step.object_target(J, np.zeros(hand.nq), A, observable, 1.0, np.eye(9), A)
    z = np.zeros(2)
    step.euler(q, q, q, q, z, z, 1e-3)


def _tracking() -> None:
    """A retargeting frame's own kernels: the human object's lean fit (the default ellipsoid,
    cold and warm started, on 3-5 points; a sphere's compiles on first need), the tracking target
    and task (the kinematics, the solvers and the calibration's object fits are the other
    groups')."""
    from synergy_kin._kernels import tracking
    from synergy_kin.human.tracking import Calibration
    from synergy_kin.objects import fit_shape, fit_virtual_object

    rng = np.random.default_rng(0)
    for n in (3, 4, 5):
        points = np.ascontiguousarray(0.05 * rng.normal(size=(n, 3)))
        tracking.usable_points(points, 1e-6)
        first = fit_shape("ellipsoid", points)
        fit_shape("ellipsoid", np.ascontiguousarray(points + 1e-3), first.warm)
    start = fit_virtual_object("ellipsoid", points, None, check=False)
    cal = Calibration(start, points, start, points, np.eye(3), 0.3)  # as the tracker's
    shape = fit_shape("ellipsoid", points)
    targets = tracking.carried_points(
        points, shape.center, shape.axes, shape.semi_axes, 0.01, cal.human_points,
        cal.human_center, cal.human_inverse_shape, cal.robot_points, cal.robot_center, cal.k,
        np.eye(3), np.arange(n, dtype=np.int64), 1.0,
    )  # fmt: skip
    J = np.ascontiguousarray(rng.normal(size=(3 * n, 9)))
    tracking.tracking_task(targets, points, J, 0.3, 1.0)


def _collisions() -> None:
    """The self-collision limit's and the pinch's kernels: which pairs may be near, their
    distance rows."""
    from synergy_kin.hands import load_hand
    from synergy_kin.hands.state import HandState

    hand = load_hand("paradigmatic")
    state = HandState(hand, hand.start, collisions=True)
    near = state.distances(1.0)
    state.distance_jacobians(near[:2])
    pairs = np.array([pd.pair for pd in near[:2]], dtype=np.int64)
    state.pairs_moving_beyond(pairs, hand.start, np.zeros(2), np.zeros(2, dtype=bool))


#: The groups of kernels compiled together, by name.
GROUPS: dict[str, Callable[[], None]] = {
    "fits": _fits,
    "step": _step,
    "tracking": _tracking,
    "collisions": _collisions,
}
#: The groups a mapping run needs, and a retargeting run.
MAPPING: tuple[str, ...] = ("fits", "step")
RETARGETING: tuple[str, ...] = ("step", "tracking", "fits", "collisions")
#: About how long one core takes to compile every group [s] (``scripts/bench_first_run.py``),
#: for the notice of a first run.
COMPILE_SECONDS = 40


def _entry_points(groups: Sequence[str]) -> list[Callable[..., Any]]:
    """The kernels each group calls from Python (their callees compile inside them)."""
    from synergy_kin._kernels import (
        collision,
        kinematics,
        mvee,
        objects,
        solve,
        sphere,
        step,
        tracking,
    )

    points: dict[str, list[Callable[..., Any]]] = {
        "fits": [mvee.fit_direct, objects.ellipsoid_matrix, sphere.meb_few],
        "step": [kinematics.point_kinematics, kinematics.configuration, step.object_target,
                 step.euler, solve.dls],
        "tracking": [tracking.carried_points, tracking.tracking_task, tracking.usable_points,
                     mvee.fit_direct],
        "collisions": [collision.unsure_pairs, collision.distance_rows,
                       collision.pairs_moving_beyond],
    }  # fmt: skip
    return [entry for group in groups for entry in points[group]]


def _check_groups(groups: Sequence[str]) -> None:
    unknown = [g for g in groups if g not in GROUPS]
    if unknown:
        raise ValueError(f"unknown kernel groups {unknown}; choose from {', '.join(GROUPS)}")


def is_cold(groups: Sequence[str] = MAPPING) -> bool:
    """Whether numba's cache lacks a kernel of ``groups`` (for these sources). False when that
    cannot be told (a numba without an on-disk cache, caching impossible here): then nothing is
    done ahead and numba compiles on demand as usual."""
    _check_groups(groups)
    return jit.is_cached(_entry_points(groups)) is False


def _cpus() -> int:
    if hasattr(os, "sched_getaffinity"):  # the CPUs this process may run on (Linux)
        return len(os.sched_getaffinity(0))
    return os.cpu_count() or 1


def _worker(groups: Sequence[str], *, nice: bool = False) -> subprocess.Popen[bytes]:
    """A fresh interpreter compiling ``groups`` (not multiprocessing, which would re-run the
    caller's main script); ``nice``: detached from the caller's session, at low priority."""
    argv = [sys.executable, "-m", __name__, *(["--background"] if nice else []), *groups]
    return subprocess.Popen(
        argv,
        stdin=subprocess.DEVNULL,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=nice,  # a Ctrl-C of the command does not stop it
    )


def precompile(processes: int | None = None, groups: Sequence[str] = MAPPING) -> bool:
    """Compile the kernels of ``groups`` (:data:`MAPPING` by default, :data:`RETARGETING` for a
    retargeting run) now if numba's cache is cold, in parallel processes (at most ``processes``,
    default: the CPUs available).

    Returns whether anything was compiled. A worker that fails is ignored: the run then compiles
    what is missing on demand. ``SYNERGY_KIN_PRECOMPILE=0`` in the environment turns this off.
    In a process whose kernels are deferred (the command line's), every group compiles in a
    worker and the kernels then switch to the machine code.
    """
    _check_groups(groups)
    if os.environ.get("SYNERGY_KIN_PRECOMPILE", "1") == "0" or not is_cold(groups):
        if jit.is_deferred() and not is_cold(groups):
            jit.use_compiled()
        return False
    names = list(groups)
    n = max(1, min(len(names), processes or _cpus()))
    if jit.is_deferred():  # deferred kernels cannot compile here: every group in a worker
        chunks, here = [names[i::n] for i in range(n)], []
    else:  # one group a worker, the rest here meanwhile
        chunks, here = [[name] for name in names[: n - 1]], names[n - 1 :]
    started = [_worker(chunk) for chunk in chunks]
    try:
        for name in here:
            GROUPS[name]()
    finally:
        for proc in started:
            proc.wait()
    jit.use_compiled()
    return True


class BackgroundCompile:
    """Fill numba's cache for ``groups`` in a detached, low-priority process while this process
    runs its kernels as plain Python; :meth:`poll` switches to the machine code once it is there.

    Use it in a process whose kernels are deferred (:func:`synergy_kin._kernels.jit.defer`).
    Starting it where the cache is warm switches at once; where the cache cannot be told or used
    the kernels stay Python. One background compilation runs at a time per cache (a lock file
    next to numba's index files); a second one started meanwhile exits at once, and this
    process keeps polling the cache.

    Parameters
    ----------
    groups
        The kernel groups the run needs (:data:`MAPPING`, :data:`RETARGETING`).
    notify
        Called once with a one-line message when a compilation starts (what, why, how long).
    """

    #: Seconds between two looks at the cache.
    POLL_INTERVAL = 0.5

    def __init__(
        self, groups: Sequence[str] = MAPPING, notify: Callable[[str], None] | None = None
    ) -> None:
        _check_groups(groups)
        self.groups = tuple(groups)
        self.started = False
        self._next = 0.0
        if not jit.is_deferred():
            return
        cached = jit.is_cached(_entry_points(self.groups))
        if cached:
            jit.use_compiled()
            return
        if cached is None or os.environ.get("SYNERGY_KIN_PRECOMPILE", "1") == "0":
            return  # no cache to fill here: the kernels stay Python
        _worker(self.groups, nice=True)
        self.started = True
        if notify is not None:
            notify(
                "first run after an install: compiling the per-step kernels for later runs in "
                f"the background (numba, about {COMPILE_SECONDS} s of one core); until then "
                "they run as plain Python (the same results, slower per step)"
            )

    @property
    def compiled(self) -> bool:
        """Whether the kernels run as machine code now."""
        return not jit.is_deferred()

    def poll(self) -> bool:
        """Switch to the machine code if the background compilation has filled the cache (a
        look at most every :attr:`POLL_INTERVAL` s); returns :attr:`compiled`."""
        if self.started and jit.is_deferred():
            now = time.monotonic()
            if now >= self._next:
                self._next = now + self.POLL_INTERVAL
                if jit.is_cached(_entry_points(self.groups)):
                    jit.use_compiled(after_python=True)
        return self.compiled


@contextlib.contextmanager
def _exclusive(groups: Sequence[str]) -> Any:
    """Hold the cache's compile lock (yields False where another process holds it)."""
    try:
        import fcntl

        from numba.core.caching import FunctionCache

        first = _entry_points(groups)[0]
        folder = Path(FunctionCache(getattr(first, "py_func", first))._cache_path)
        folder.mkdir(parents=True, exist_ok=True)
        handle = open(folder / "synergy_kin-warmup.lock", "w")  # noqa: SIM115
    except (ImportError, AttributeError, OSError, RuntimeError, TypeError):
        yield True  # no lock to be had: compiling twice is only wasted time
        return
    with handle:
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            yield False
            return
        yield True


def _main(argv: Sequence[str]) -> int:
    """A worker: ``python -m synergy_kin.warmup [--background] GROUP...``."""
    background = bool(argv) and argv[0] == "--background"
    groups = list(argv[1:] if background else argv)
    if not background:
        for name in groups:
            GROUPS[name]()
        return 0
    os.nice(10)
    with _exclusive(groups) as mine:
        if mine and is_cold(groups):
            precompile(processes=max(_cpus() - 1, 1), groups=groups)
    return 0


if __name__ == "__main__":
    sys.exit(_main(sys.argv[1:]))
