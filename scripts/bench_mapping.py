"""Benchmark one full mapping step, paradigmatic -> Allegro (not a test: run it and read it).

Usage: python scripts/bench_mapping.py [--steps N] [--rounds R] [--robot NAME]

A step is what a control loop pays per cycle: both hands' kinematics, both virtual objects (fit,
A matrices), the map and the joint-velocity solve, and the state update. Printed beside it, measured
in the same run: the Pinocchio kinematics alone for both hands (computeJointJacobians, the frame
placements and frame Jacobians of the reference points), the floor any step pays. Medians over N
steps of a real motion (a constant synergy rate), after a warm-up, taken in R rounds that
interleave the cases.

With ``--ab PYTHON`` (the venv of another checkout, e.g. today's main), the mapper cases are timed
by this checkout and by that one in alternating fresh processes (``--rounds`` of each, see
``scripts/ab.py``) and the ratios printed: a change measured against its baseline on the same
machine at the same time.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pinocchio as pin

import synergy_kin as sk


def _time_ns(fn, n: int, out: list[int]) -> None:
    for _ in range(n):
        t0 = time.perf_counter_ns()
        fn()
        out.append(time.perf_counter_ns() - t0)


def _median_p90_us(times: list[int]) -> tuple[float, float]:
    times = sorted(times)
    return statistics.median(times) / 1e3, times[int(0.9 * len(times))] / 1e3


def kinematics_floor(hands: list[sk.Hand], qs: list[np.ndarray], datas: list[pin.Data]) -> None:
    """Pinocchio's share of a step: joint Jacobians, frame placements, frame Jacobians."""
    for hand, q, data in zip(hands, qs, datas, strict=True):
        model = hand.model
        qp = hand.to_pinocchio(q)
        pin.computeJointJacobians(model, data, qp)
        for fid in hand.reference_set.frame_ids:  # Python ints, as the step passes them
            pin.updateFramePlacement(model, data, fid)
            pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=2000)
    parser.add_argument("--rounds", type=int, default=10)
    parser.add_argument("--robot", default="allegro_right")
    parser.add_argument("--ab", metavar="PYTHON", help="python of another checkout to A/B against")
    parser.add_argument("--json", action="store_true", help="the mapper cases' medians as JSON")
    args = parser.parse_args()
    if args.ab:
        sys.path.insert(0, str(Path(__file__).parent))
        import ab

        child = ["--steps", str(args.steps), "--rounds", "5", "--robot", args.robot]
        pythons = {"this": sys.executable, "other": args.ab}
        ab.report(ab.alternate(Path(__file__), pythons, child, args.rounds), "µs per step")
        return

    human, robot = sk.load_hand("paradigmatic"), sk.load_hand(args.robot)
    basis = sk.default_synergies()
    zdot = np.zeros(basis.nz)
    zdot[:2] = [0.2, 0.1]
    dt = 1e-3
    cases = [
        ("ellipsoid", "dls", {}),
        ("ellipsoid", "qp", {"backend": "daqp"}),
        ("ellipsoid", "qp", {"backend": "proxqp"}),
        ("sphere", "dls", {}),
        ("ellipsoid", "pinv", {}),
        ("fingertip", "dls", {}),
        ("joint_to_joint", "dls", {}),
    ]
    floor_label = "kinematics only (floor)"
    datas = [human.model.createData(), robot.model.createData()]
    timed: dict[str, Callable[[], object]] = {}
    if not args.json:  # the child of an A/B times only what both checkouts' API has
        timed[floor_label] = lambda: kinematics_floor(
            [human, robot], [human.start, robot.start], datas
        )
    for method, solver, opts in cases:
        mapper = sk.Mapper(human, robot, method, solver, basis, **opts)
        for _ in range(50):  # warm-up, and get the ellipsoid warm starts going
            mapper.step(zdot, dt)
        mapper.reset()
        label = f"{method} + {solver}" + (f" ({opts['backend']})" if opts else "")
        timed[label] = lambda m=mapper: m.step(zdot, dt)
    # Interleaved rounds: a burst of load on the shared machine then falls on every case alike,
    # not on whichever case happened to be running, and the ratios to the floor stay fair.
    times: dict[str, list[int]] = {label: [] for label in timed}
    per_round = max(1, args.steps // args.rounds)
    for _ in range(args.rounds):
        for label, fn in timed.items():
            _time_ns(fn, per_round, times[label])
    if args.json:
        print(json.dumps({label: _median_p90_us(t)[0] for label, t in times.items()}))
        return
    print(
        f"paradigmatic -> {robot.name}, {basis.nz} synergies, dt = {dt} s, "
        f"{per_round * args.rounds} steps per case in {args.rounds} interleaved rounds"
    )
    print(f"{'case':<26s} {'median us':>10s} {'p90 us':>9s} {'x floor':>8s}")
    floor = _median_p90_us(times[floor_label])[0]
    for label, samples in times.items():
        med, p90 = _median_p90_us(samples)
        print(f"{label:<26s} {med:>10.1f} {p90:>9.1f} {med / floor:>8.2f}")


if __name__ == "__main__":
    main()
