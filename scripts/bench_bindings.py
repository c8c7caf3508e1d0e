"""How much of a retargeting frame is Pinocchio's, coal's and daqp's own calls (not a test: run it
and read it).

Usage: python scripts/bench_bindings.py [--recordings REC.npz ...] [--robots allegro_right,...]
       [--repeats 5]

Retargets each recording (default: the shared video, tracked first as ``bench_retarget.py`` does)
onto each robot on the object route with its defaults (pinch task and self-collision limit on),
twice in one process: once as is, for the time a frame takes (the median over the recording, the
least of ``--repeats`` runs), and once with every call into the bindings the step makes timed
(forward kinematics and Jacobians, frame and geometry placements, coal's distances and collision
tests, daqp's solves). The second run's binding time per frame is the floor a frame cannot go
under while the step calls these libraries one call at a time from Python, whatever the rest of
it costs; the rest is ours (numpy, numba's dispatch, the Python between). Calls per frame are
printed with it, so that a change of the floor is told from a change in how often they are made.
"""

from __future__ import annotations

import argparse
import sys
from collections import Counter
from collections.abc import Callable
from pathlib import Path
from time import perf_counter_ns
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_retarget import real_set  # noqa: E402

import synergy_kin as sk  # noqa: E402
from synergy_kin.human.retargeter import Retargeter  # noqa: E402

#: The binding calls a retargeting step makes, by module and name.
BINDINGS = {
    "pinocchio": ("computeJointJacobians", "updateFramePlacement", "updateGeometryPlacements",
                  "computeDistance", "computeCollision"),
    "daqp": ("solve",),
}  # fmt: skip


class Timed:
    """Replace the bindings' functions with timed ones while inside (``with Timed() as t``)."""

    def __init__(self) -> None:
        self.ns: Counter[str] = Counter()
        self.calls: Counter[str] = Counter()
        #: counted only while a frame's step runs
        self.active = False
        self._saved: list[tuple[Any, str, Callable[..., Any]]] = []

    def __enter__(self) -> Timed:
        import importlib

        for module_name, names in BINDINGS.items():
            module = importlib.import_module(module_name)
            for name in names:
                self._saved.append((module, name, getattr(module, name)))
                setattr(module, name, self._timed(f"{module_name}.{name}", getattr(module, name)))
        return self

    def __exit__(self, *exc: object) -> None:
        for module, name, original in self._saved:
            setattr(module, name, original)

    def _timed(self, label: str, call: Callable[..., Any]) -> Callable[..., Any]:
        ns, calls = self.ns, self.calls

        def timed(*args: Any, **kwargs: Any) -> Any:
            if not self.active:
                return call(*args, **kwargs)
            start = perf_counter_ns()
            out = call(*args, **kwargs)
            ns[label] += perf_counter_ns() - start
            calls[label] += 1
            return out

        return timed


def frame_time(robot: sk.Hand, rec: sk.Recording, repeats: int) -> float:
    """The median µs a frame over the recording, the least of ``repeats`` runs."""
    rt = Retargeter(robot)
    rt.run(rec.frames[:3], t=rec.t[:3])  # warm: the first call of a kernel loads it
    medians = []
    for _ in range(repeats):
        traj = rt.run(rec)
        medians.append(float(np.median(traj.ns[~traj.held])) / 1e3)
    return min(medians)


def binding_time(robot: sk.Hand, rec: sk.Recording) -> tuple[Counter[str], Counter[str]]:
    """The bindings' ns and calls inside the frames' steps over one run of the recording (its own
    Retargeter, made inside so that the solver's daqp is the timed one)."""
    with Timed() as timed:
        rt = Retargeter(robot)
        rt.run(rec.frames[:3], t=rec.t[:3])
        step = rt._step

        def counted(frame: np.ndarray, dt: float) -> Any:
            timed.active = True
            try:
                return step(frame, dt)
            finally:
                timed.active = False

        rt._step = counted  # type: ignore[method-assign]
        rt.run(rec)
    return timed.ns, timed.calls


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--recordings", nargs="*", default=[])
    parser.add_argument("--robots", default="allegro_right,modular,dlr_hit2")
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args(argv)
    data = real_set(args.recordings)
    if not data:
        print("no recording: give --recordings, or the shared video and its model", file=sys.stderr)
        return 2
    print("| robot | recording | µs a frame | of it in the bindings (µs) | share | calls a frame |")
    print("|---|---|---|---|---|---|")
    for name in args.robots.split(","):
        robot = sk.load_hand(name)
        for label, rec in data:
            total = frame_time(robot, rec, args.repeats)
            ns, calls = binding_time(robot, rec)
            n = len(rec.frames)
            floor = sum(ns.values()) / n / 1e3
            spread = ", ".join(f"{k.split('.')[1]} {v / n:.1f}" for k, v in calls.most_common())
            print(f"| {name} | {label} | {total:.0f} | {floor:.0f} | {floor / total:.0%} | "
                  f"{spread} |")  # fmt: skip
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
