"""Compiling the per-step kernels ahead of a first run, in parallel processes.

Numba compiles a kernel at its first call and caches the machine code on disk, where later
processes load it in a fraction of a second. The first run after an install (or with a fresh
``NUMBA_CACHE_DIR``) therefore compiles every kernel it calls, one after the other. When the
cache is cold, :func:`precompile` compiles them instead in groups at once, all but one in worker
processes (numba's on-disk cache is shared between processes and written atomically), so that the
run itself only loads them. Each group calls the library's own code on small inputs of the types
a run uses, so the signatures compiled are the ones a run asks for
(``tests/_kernels/test_warmup.py`` checks that a mapping or a retargeting after
:func:`precompile` compiles nothing).
"""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Callable, Sequence

import numpy as np

__all__ = ["GROUPS", "MAPPING", "RETARGETING", "is_cold", "precompile"]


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
        DlsSolver().solve(J, target, rank=rank)
        QpSolver().solve(J, target, q, limits, 1e-3, rank)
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
        first = fit_shape("ellipsoid", points)
        fit_shape("ellipsoid", np.ascontiguousarray(points + 1e-3), first.warm)
    start = fit_virtual_object("ellipsoid", points, None, check=False)
    cal = Calibration(start, points, start, points, np.eye(3), 0.3)  # as the tracker's
    shape = fit_shape("ellipsoid", points)
    targets = tracking.carried_points(
        points, shape.center, shape.axes, shape.semi_axes, 0.01, cal.human_points,
        cal.human_center, cal.human_inverse_shape, cal.robot_points, cal.robot_center, cal.k,
        np.eye(3),
    )  # fmt: skip
    J = np.ascontiguousarray(rng.normal(size=(3 * n, 9)))
    tracking.tracking_task(targets, points, J, 0.3, 1.0)


#: The groups of kernels compiled together, by name.
GROUPS: dict[str, Callable[[], None]] = {"fits": _fits, "step": _step, "tracking": _tracking}
#: The groups a mapping run needs, and a retargeting run.
MAPPING: tuple[str, ...] = ("fits", "step")
RETARGETING: tuple[str, ...] = ("step", "tracking", "fits")


def _entry_points(groups: Sequence[str]) -> list[object]:
    from synergy_kin._kernels import kinematics, mvee, objects, solve, sphere, step, tracking

    points: dict[str, list[object]] = {
        "fits": [mvee.fit_direct, objects.ellipsoid_matrix, sphere.meb_few],
        "step": [kinematics.point_kinematics, kinematics.configuration, step.object_target,
                 step.euler, solve.dls],
        "tracking": [tracking.carried_points, tracking.tracking_task, mvee.fit_direct],
    }  # fmt: skip
    return [entry for group in groups for entry in points[group]]


def is_cold(groups: Sequence[str] = MAPPING) -> bool:
    """Whether numba's cache lacks a kernel of ``groups`` (for these sources). False when that
    cannot be told (a numba without an on-disk cache, caching off): then nothing is done ahead
    and numba compiles on demand as usual."""
    try:
        indexes = [disp._cache._cache_file._load_index() for disp in _entry_points(groups)]  # type: ignore[attr-defined]
    except (AttributeError, OSError, TypeError):  # numba internals differ, or no cache
        return False
    return not all(indexes)


def _cpus() -> int:
    if hasattr(os, "sched_getaffinity"):  # the CPUs this process may run on (Linux)
        return len(os.sched_getaffinity(0))
    return os.cpu_count() or 1


def precompile(processes: int | None = None, groups: Sequence[str] = MAPPING) -> bool:
    """Compile the kernels of ``groups`` (:data:`MAPPING` by default, :data:`RETARGETING` for a
    retargeting run) now if numba's cache is cold, in parallel processes (at most ``processes``,
    default: the CPUs available).

    Returns whether anything was compiled. A worker that fails is ignored: the run then compiles
    what is missing on demand. ``SYNERGY_KIN_PRECOMPILE=0`` in the environment turns this off.
    """
    unknown = [g for g in groups if g not in GROUPS]
    if unknown:
        raise ValueError(f"unknown kernel groups {unknown}; choose from {', '.join(GROUPS)}")
    if os.environ.get("SYNERGY_KIN_PRECOMPILE", "1") == "0" or not is_cold(groups):
        return False
    names = list(groups)
    workers = min(len(names), processes or _cpus()) - 1
    # fresh interpreters (not multiprocessing, which would re-run the caller's main script)
    started = [
        subprocess.Popen(
            [sys.executable, "-m", __name__, name],
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        for name in names[:workers]
    ]
    try:
        for name in names[workers:]:  # the rest here, meanwhile
            GROUPS[name]()
    finally:
        for proc in started:
            proc.wait()
    return True


if __name__ == "__main__":  # a worker of precompile: python -m synergy_kin._kernels.warmup NAME
    GROUPS[sys.argv[1]]()
