"""Benchmark the per-step geometry of a mapping step (not a test: run it and read it).

Usage: python scripts/bench_geometry.py [--steps N] [--repeat R] [--module PATH]

Prints medians (microseconds) of ``mvee`` and ``min_enclosing_sphere`` on the point sets a control
loop feeds them: 5 human fingertips moving smoothly (2e-3 relative motion per step, the previous
step's fit given as ``previous``), 3-4 robot fingertips (n = rank + 1), and 20 points cold. Each
case is timed call by call along the motion, R passes of N steps, after a warm-up; the median is
over all calls. ``--module`` times another module with ``mvee`` and ``min_enclosing_sphere`` (e.g.
an older one) under the same conditions; cases it lacks are printed as n/a.
"""

from __future__ import annotations

import argparse
import importlib.util
import math
import statistics
import sys
import time
from collections.abc import Callable
from types import ModuleType

import numpy as np

STEP = 2e-3  # relative motion per step (displacement / set size)


def _load(path: str | None) -> ModuleType:
    if path is None:
        import synergy_kin.objects as geometry  # mvee and the enclosing spheres

        return geometry
    spec = importlib.util.spec_from_file_location("geometry_under_test", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up there
    spec.loader.exec_module(module)
    return module


def _rot(axis: np.ndarray, angle: float) -> np.ndarray:
    axis = axis / np.linalg.norm(axis)
    k = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    return np.eye(3) + math.sin(angle) * k + (1.0 - math.cos(angle)) * (k @ k)


def motion(n: int, steps: int, seed: int, planar: bool = False) -> list[np.ndarray]:
    """n points, 0.02-0.2 m apart, rotating, translating and deforming smoothly.

    Each step moves the points relative to their centroid (rotation and deformation, the part
    that changes the fit's shape) by STEP times the set's size on average; the translation of
    the whole set comes on top.
    """
    gen = np.random.default_rng(seed)
    base = 0.05 * gen.normal(size=(n, 3)) * [1.0, 0.7, 0.4]
    wobble = 0.02 * gen.normal(size=(n, 3))
    if planar:
        base[:, 2] = 0.0
        wobble[:, 2] = 0.0
    axis = gen.normal(size=3)
    offset = np.array([0.1, 0.05, 0.3])
    # Calibrate the phase increment h so that the median relative displacement per step is
    # STEP * size (two passes: the rate of deformation varies along the motion).
    h = 1e-3
    for _ in range(2):
        seq = [_pose(base, wobble, axis, offset, h * k) for k in range(steps + 1)]
        rel = [p - p.mean(axis=0) for p in seq]
        size = float(np.median([np.max(np.linalg.norm(r, axis=1)) for r in rel]))
        moved = [
            np.mean(np.linalg.norm(b - a, axis=1)) for a, b in zip(rel[:-1], rel[1:], strict=True)
        ]
        h *= STEP * size / float(np.median(moved))
    return [_pose(base, wobble, axis, offset, h * k) for k in range(steps)]


def _pose(base, wobble, axis, offset, s: float) -> np.ndarray:
    pts = (base + wobble * math.sin(3.0 * s)) @ _rot(axis, s).T
    return pts + offset + 0.05 * np.array([math.sin(s), math.cos(2 * s), 0.0])


def _time_along(calls: Callable[[np.ndarray, object], object], seq, repeat: int) -> float:
    """Median of per-call times of ``state = calls(points, state)`` along seq, repeat passes."""
    times: list[int] = []
    clock = time.perf_counter_ns
    for r in range(repeat + 1):
        state = None
        for pts in seq:
            t0 = clock()
            state = calls(pts, state)
            t1 = clock()
            if r > 0:  # the first pass is a warm-up
                times.append(t1 - t0)
    return statistics.median(times) / 1e3


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=1000)
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--module", default=None, help="path of a geometry.py to time instead")
    args = parser.parse_args()
    geo = _load(args.module)
    mvee, sphere = geo.mvee, geo.min_enclosing_sphere
    warm_sphere = getattr(geo, "min_enclosing_sphere_warm", None)

    five = motion(5, args.steps, 1)
    four = motion(4, args.steps, 2)
    three = motion(3, args.steps, 3)
    twenty = motion(20, args.steps, 4)

    def warm_mvee(pts, prev):
        return mvee(pts, previous=prev)

    def cold_mvee(pts, _):
        return mvee(pts)

    def cold_sphere(pts, _):
        return sphere(pts)

    def warm_sphere_call(pts, prev):
        return warm_sphere(pts, None if prev is None else prev[2])

    cases: list[tuple[str, Callable | None, list[np.ndarray]]] = [
        ("mvee 5 pts cold", cold_mvee, five),
        ("mvee 5 pts warm", warm_mvee, five),
        ("mvee 4 pts cold", cold_mvee, four),
        ("mvee 4 pts warm", warm_mvee, four),
        ("mvee 3 coplanar pts cold", cold_mvee, three),
        ("mvee 3 coplanar pts warm", warm_mvee, three),
        ("mvee 20 pts cold", cold_mvee, twenty),
        ("min sphere 4 pts cold", cold_sphere, four),
        ("min sphere 5 pts cold", cold_sphere, five),
        ("min sphere 5 pts warm", warm_sphere_call if warm_sphere else None, five),
    ]
    where = args.module or "synergy_kin.objects"
    print(f"{where}: {args.steps} steps x {args.repeat} passes, motion {STEP:g} of size per step")
    print(f"{'case':<28s} {'median us':>10s}")
    for label, fn, seq in cases:
        if fn is None:
            print(f"{label:<28s} {'n/a':>10s}")
            continue
        print(f"{label:<28s} {_time_along(fn, seq, args.repeat):>10.1f}")


if __name__ == "__main__":
    main()
