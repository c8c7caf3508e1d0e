"""The inputs on which test_deferred.py runs every kernel both ways (plain Python, as a deferred
process does, and numba's machine code): each call a kernel module declares, and edge inputs of
the same types (so that they compile nothing new), at the borders of each kernel's domain.

Imported by the test process (for the cases' names) and by a deferred subprocess (for the runs);
a case is ``(name, kernel, args)``, its arguments made afresh at each :func:`cases` call.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from synergy_kin._kernels import (
    collision,
    kinematics,
    linalg,
    mvee,
    objects,
    solve,
    sphere,
    step,
    tracking,
    warmup,
)
from synergy_kin._kernels.layout import WEIGHTS
from synergy_kin._kernels.samples import fingertips, fortran, readonly, rotation

Case = tuple[str, Any, tuple[Any, ...]]

NO_SUPPORT = np.zeros(0, dtype=np.int64)
NO_PREVIOUS = np.zeros(WEIGHTS)


def _ro(array: np.ndarray) -> np.ndarray:
    return readonly(np.array(array))


def _fit_direct(points: np.ndarray) -> tuple[Any, ...]:
    n = points.shape[0]
    return (np.ascontiguousarray(points, dtype=float), 1e-6, 1e-9, 0.1, _ro(NO_PREVIOUS), -1,
            False, np.zeros(WEIGHTS + n))  # fmt: skip


def _fit(points: np.ndarray) -> tuple[Any, ...]:
    n = points.shape[0]
    return (np.ascontiguousarray(points, dtype=float), 1e-6, 1e-9, 0.1, 1e-6, 100,
            _ro(NO_PREVIOUS), -1, False, np.zeros(WEIGHTS + n))  # fmt: skip


def _point_sets() -> dict[str, np.ndarray]:
    """Degenerate and extreme sets of a hand's few points."""
    tri = fingertips(3, 30, flat=True)
    return {
        "coincident": np.tile([0.01, 0.02, 0.03], (4, 1)),
        "two points": fingertips(2, 31),
        "collinear": np.outer([0.0, 0.3, 1.0], [0.02, 0.05, -0.01]) + 0.1,
        "inside the triangle": np.vstack([tri, tri.mean(axis=0)]),  # one point inside: a_k big
        "regular tetrahedron": 0.03 * np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]]),
        "square": np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0.0]]) * 0.04,
        "nearly flat": fingertips(5, 32) * [1.0, 1.0, 1e-8],
        "far away": fingertips(4, 33) + 1e6,
        "huge": fingertips(4, 34) * 1e160,  # squares overflow to inf
        "tiny": fingertips(4, 35) * 1e-160,  # squares underflow
    }


def _edges() -> list[Case]:
    cases: list[Case] = []
    sets = _point_sets()
    for name, pts in sets.items():
        cases.append((f"mvee.fit_direct: {name}", mvee.fit_direct, _fit_direct(pts)))
        cases.append((f"sphere.meb_few: {name}", sphere.meb_few, (np.array(pts), _ro(NO_SUPPORT))))
        n = pts.shape[0]
        cases.append((f"objects.ellipsoid_matrix: {name}", objects.ellipsoid_matrix,
                      (np.array(pts), np.zeros(WEIGHTS + n))))  # fmt: skip
        cases.append((f"tracking.usable_points: {name}", tracking.usable_points,
                      (np.array(pts), 1e-6)))  # fmt: skip
    nan = fingertips(5, 36)
    nan[2, 1] = np.nan
    inf = fingertips(5, 37)
    inf[0, 0] = np.inf
    for name, pts in (("NaN", nan), ("inf", inf)):
        cases.append((f"tracking.usable_points: {name}", tracking.usable_points, (pts, 1e-6)))
        cases.append((f"sphere.meb_few: {name}", sphere.meb_few, (pts.copy(), _ro(NO_SUPPORT))))
    cases.append(("sphere.meb_few: a hint of other points", sphere.meb_few,
                  (fingertips(3, 38), _ro(np.array([0, 1, 7], dtype=np.int64)))))  # fmt: skip
    # the iterative MVEE and Welzl's sphere (more points than the closed forms take), the hull
    many = {"random": fingertips(9, 40), "cube": np.array(
        [[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=float) * 0.05,
        "duplicates": np.vstack([fingertips(4, 41)] * 2), "coplanar": fingertips(7, 42, True),
        "coincident": np.tile([0.01, 0.02, 0.03], (6, 1))}  # fmt: skip
    for name, pts in many.items():
        cases.append((f"mvee.fit: {name}", mvee.fit, _fit(pts)))
        cases.append((f"sphere.meb: {name}", sphere.meb, (np.array(pts), _ro(NO_SUPPORT))))
        cases.append((f"mvee.hull: {name}", mvee.hull, (np.array(pts), 1e-9)))
    sphere_pts = fingertips(20, 43)
    sphere_pts /= np.linalg.norm(sphere_pts, axis=1, keepdims=True)
    cases.append(("sphere.meb: cospherical", sphere.meb, (sphere_pts, _ro(NO_SUPPORT))))
    # the solves at and past singularities
    rng = np.random.default_rng(44)
    zero = np.zeros((9, 16))
    singular = rng.normal(size=(9, 2)) @ rng.normal(size=(2, 16))
    nan_j = rng.normal(size=(9, 16))
    nan_j[3, 4] = np.nan
    inf_j = rng.normal(size=(9, 16))
    inf_j[0, 0] = np.inf
    for name, J in (("zero", zero), ("rank 2 of 9", singular), ("NaN", nan_j), ("inf", inf_j)):
        rhs = rng.normal(size=9)
        for lam2 in (-1.0, 0.0, 1e-4):
            cases.append((f"solve.dls: {name}, lam2 {lam2}", solve.dls,
                          (J.copy(), rhs, 9, 0.01, 0.01, lam2)))  # fmt: skip
        cases.append((f"solve.qp_objective: {name}", solve.qp_objective,
                      (J.copy(), rhs, 9, 0.01, 0.01, -1.0)))  # fmt: skip
        for rank in (0, 9, 30):
            cases.append((f"solve.gram_sigma: {name}, rank {rank}", solve.gram_sigma,
                          (J.copy(), rank)))  # fmt: skip
    x = np.array([np.nan, -np.inf, np.inf, 0.5])
    cases.append(("solve.clip: NaN and inf", solve.clip, (x, np.full(4, -1.0), np.full(4, 1.0))))
    cases.append(("solve.step_bounds: past both limits, no speed", solve.step_bounds,
                  (np.array([-1.0, 2.0, np.nan, 0.5]), np.zeros(4), np.ones(4),
                   np.array([0.0, 0.0, 1.0, np.inf]), 0.01)))  # fmt: skip
    # the object rates of unobservable strains and of coincident points
    for name, pts in (("coincident", sets["coincident"]), ("collinear", sets["collinear"])):
        A = objects.object_matrix(pts, pts.mean(axis=0), _ro(np.eye(3)), True)
        obs = objects.observable_strains(A)
        cases.append((f"step.object_target: {name}", step.object_target,
                      (rng.normal(size=(12, 20)), rng.normal(size=20), readonly(A),
                       readonly(obs), 0.8, np.eye(9), readonly(A.copy()))))  # fmt: skip
        cases.append((f"objects.normal_rates: {name}", objects.normal_rates,
                      (A, np.ones(9, dtype=bool), rng.normal(size=12))))  # fmt: skip
    steps = (rng.normal(size=20), np.full(20, np.inf), rng.normal(size=16), rng.normal(size=16),
             np.zeros(2), np.zeros(2))  # fmt: skip
    cases.append(("step.euler: an infinite rate", step.euler,
                  (*steps, 0.01, np.empty(20), np.empty(16), np.empty(2))))  # fmt: skip
    # the broad phase: an unbounded sweep that does and does not move, every pair skipped
    first, second = np.array([0, 1], dtype=np.int64), np.array([2, 3], dtype=np.int64)
    sweep = np.full((4, 3), np.inf)
    q = np.array([0.1, 0.2, 0.3])
    cases.append(("collision.unsure_pairs: unbounded, not moved", collision.unsure_pairs,
                  (q, np.tile(q, (2, 1)), np.array([0.1, np.inf]), first, second, sweep, 0.01)))
    cases.append(("collision.unsure_pairs: unbounded, moved", collision.unsure_pairs,
                  (q, np.tile(q + 1e-9, (2, 1)), np.array([0.1, np.nan]), first, second, sweep,
                   0.01)))  # fmt: skip
    cases.append(("collision.pairs_moving_beyond: all skipped", collision.pairs_moving_beyond,
                  (np.ones(3), np.array([0, 1], dtype=np.int64), np.array([True, True]),
                   np.zeros(2), first, second, sweep)))  # fmt: skip
    cases.append(("collision.distance_rows: no pairs", collision.distance_rows,
                  (fortran(np.ones((6, 5))), np.zeros((0, 5), dtype=bool),
                   np.zeros((0, 5), dtype=bool), np.zeros((0, 3)), np.zeros((0, 3)),
                   np.zeros((0, 3)))))  # fmt: skip
    # tracking: a collinear and a coincident calibration (Kabsch's completed rotations)
    for name, calib in (("collinear", sets["collinear"]), ("coincident", sets["coincident"])):
        n = calib.shape[0]
        now = calib @ rotation(45).T + 0.01
        inverse = np.eye(3) * 20.0
        cases.append((f"tracking.carried_points: {name}", tracking.carried_points,
                      (now, now.mean(axis=0), rotation(46), np.array([0.05, 0.01, 0.001]), 0.0,
                       np.array(calib), calib.mean(axis=0), inverse, fingertips(n, 47),
                       np.zeros(3), 1.0, np.eye(3), np.full(n, -1, dtype=np.int64), 0.5)))
    one = fingertips(1, 48)
    cases.append(("tracking.tracking_task: one point", tracking.tracking_task,
                  (one + 0.01, one, rng.normal(size=(3, 16)), 0.3, 1.0)))  # fmt: skip
    cases.append(("tracking.shape_matrix: a flat ellipsoid", tracking.shape_matrix,
                  (_ro(rotation(49)), _ro(np.array([0.05, 0.02, 0.0])), 0.001, True)))
    # kinematics of points that no joint moves, through a coupling of zero gains
    idx = np.arange(3, dtype=np.int64)
    cases.append(("kinematics.point_kinematics: nothing moves", kinematics.point_kinematics,
                  (fortran(rng.normal(size=(6, 3))), fingertips(2, 51), np.zeros((2, 3), bool),
                   idx, idx, np.zeros(3), rotation(52), np.ones(3), np.empty((2, 3)),
                   np.zeros((6, 3)))))  # fmt: skip
    cases.append(("kinematics.configuration: zero gains", kinematics.configuration,
                  (np.ones(3), np.full(4, 0.5), np.array([0, 1, 3], dtype=np.int64), np.ones(3),
                   idx, idx, np.zeros(3), np.empty(4))))  # fmt: skip
    # the small dense algebra used directly: graded, rank-deficient, zero
    for name, a in (("graded", np.diag([1.0, 1e-8, 1e-15]) @ rotation(50)),
                    ("rank 1", np.outer(np.arange(5.0), [1.0, 2.0, 3.0])),
                    ("zero", np.zeros((4, 3)))):  # fmt: skip
        cases.append((f"linalg.svd_columns: {name}", linalg.svd_columns, (np.array(a),)))
    return cases


def cases() -> list[Case]:
    """Every case, in a fixed order."""
    out: list[Case] = []
    for call in warmup.declarations():
        name = f"{call.module.rsplit('.', 1)[1]}.{call.kernel.__name__}"
        for i, args in enumerate(call.examples()):
            out.append((f"{name}: declared call {i} ({', '.join(call.runs)})", call.kernel, args))
    return out + _edges()


def copied(args: tuple[Any, ...]) -> tuple[Any, ...]:
    """Arguments copied with their order and read-only flags (a kernel may write into one)."""

    def one(a: Any) -> Any:
        if not isinstance(a, np.ndarray):
            return a
        b = a.copy(order="K")
        b.setflags(write=a.flags.writeable)
        return b

    return tuple(one(a) for a in args)


def run(kernel: Callable[..., Any], args: tuple[Any, ...]) -> tuple[str, Any, tuple[Any, ...]]:
    """``("ok", result, the arguments after)`` or ``("raised", the exception's type, ())``."""
    mine = copied(args)
    try:
        result = kernel(*mine)
    except Exception as exc:  # both ways must raise the same
        return "raised", type(exc).__name__, ()
    return "ok", result, mine
