"""Benchmark of ``sk.retarget_many``: a generated dataset on the local pool (1 and 2 workers) and
on a local Ray instance; the overhead per pair, a worker's peak memory against the dataset's
size, and the time projected for 10^7 frames beside dex-retargeting's.

Usage::

    python scripts/bench_batch.py [--recordings 200] [--frames 300] [--robot allegro_right]
        [--bad 4] [--no-ray] [--memory 50,500] [--peer-python /path/to/venv/bin/python]
    python scripts/bench_batch.py --ab /path/to/other/checkout/.venv/bin/python [--rounds 3]
        [--workers 2] [--recordings 40] [--frames 300]

The dataset: ``--recordings`` keypoint files of ``--frames`` frames at 30 fps, the paradigmatic
hand's motions (:func:`synergy_kin.human.synthetic_recording`: every motion in turn, hand sizes
0.9-1.15, noise and lost frames) with ``--bad`` bad files mixed in (millimetres, a text file
named ``.npy``, a wrong shape, no hand in any frame), each a failed row. The rates count the good
pairs' frames over the run's wall time (the compile, done once before the workers start, is
warm: a first run is left out). The overhead per pair is what a pair costs beyond its solve: its
worker's time for it (reading, the recording's checks, scoring, writing its directory) less the
time its frames took in the solver loop.

The memory check runs ``--memory`` datasets of short recordings (100 frames) with 2 workers and
reports the largest peak resident memory of a worker: it should not grow with the dataset's
size (recordings are read one at a time, nothing kept per pair but its summary row).

With ``--peer-python`` (a venv with ``dex-retargeting``), dex-retargeting's position retargeting
(its shipped config for the robot) is timed on one of the recordings for the projection
(``scripts/bench_retarget.py``'s peer run); without it, the projection for dex-retargeting is left
out.

With ``--ab PYTHON`` (the venv of another checkout, e.g. today's main), the same dataset is run on
the local pool (``--workers``) by this checkout and by that one, in alternating rounds in one run
(each side a fresh process running this script with ``--data DIR --json``, ``scripts/ab.py``),
and the ratios of their wall times, frame solve times and overheads per pair are printed: a
change is measured against its baseline on the same machine at the same time.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

import numpy as np

import synergy_kin as sk
from synergy_kin.datasets import BatchSummary
from synergy_kin.human import MOTIONS, synthetic_recording
from synergy_kin.warmup import RETARGETING, precompile

FPS = 30.0
FRAMES_PROJECTED = 10**7


def make_dataset(root: Path, recordings: int, frames: int, bad: int, seed: int = 0) -> int:
    """Write ``recordings`` keypoint files (and ``bad`` bad ones) under ``root``; the good
    frames."""
    rng = np.random.default_rng(seed)
    total = 0
    for i in range(recordings):
        kp, _ = synthetic_recording(
            MOTIONS[i % len(MOTIONS)], seconds=frames / FPS, fps=FPS,
            scale=float(rng.uniform(0.9, 1.15)), seed=seed + i,
        )  # fmt: skip
        folder = root / f"subject{i % 10:02d}"
        folder.mkdir(parents=True, exist_ok=True)
        np.save(folder / f"take{i:04d}.npy", kp.frames)
        total += len(kp.frames)
    shape = (frames, 21, 3)
    makers = [
        lambda p: np.save(p, 1000.0 * np.load(root / "subject00" / "take0000.npy")),
        lambda p: p.write_text("not an array\n"),
        lambda p: np.save(p, np.zeros((frames, 20, 3))),
        lambda p: np.save(p, np.full(shape, np.nan)),
    ]
    (root / "bad").mkdir(exist_ok=True)
    for k in range(bad):
        makers[k % len(makers)](root / "bad" / f"bad{k:02d}.npy")
    return total


def run(data: Path, robot: str, workers: int, ray: bool = False) -> BatchSummary:
    with tempfile.TemporaryDirectory(prefix="bench_batch_out_") as out:
        return sk.retarget_many(data, robot, Path(out) / "out", fps=FPS, workers=workers,
                                ray="local" if ray else None)  # fmt: skip


def rates(summary: BatchSummary) -> dict[str, float]:
    ok = [r for r in summary.rows if r.status == "ok"]
    frames = sum(r.frames or 0 for r in ok)
    overhead = [(r.seconds or 0.0) - (r.solve_seconds or 0.0) for r in ok]
    return {
        "pairs": len(summary.rows),
        "ok": len(ok),
        "failed": sum(r.status == "failed" for r in summary.rows),
        "frames": frames,
        "wall": summary.wall_seconds,
        "fps": frames / summary.wall_seconds,
        "us_per_frame": float(np.median([r.us_per_frame for r in ok])),
        "overhead_ms": 1e3 * float(np.median(overhead)),
        "overhead_p90_ms": 1e3 * float(np.percentile(overhead, 90)),
        "peak_mb": max(r.worker_peak_mb or 0.0 for r in summary.rows),
    }


def _hours(seconds: float) -> str:
    return f"{seconds / 3600:.1f} h"


def dex_us_per_frame(python: str, robot: str, data: Path) -> float | None:
    """dex-retargeting's median time per frame [µs] on one of the dataset's recordings."""
    sys.path.insert(0, str(Path(__file__).parent))
    from bench_retarget import peer

    recording = sk.read_keypoints(data / "subject00" / "take0000.npy", fps=FPS)
    result = peer(python, sk.load_hand(robot), [("take0000", recording)], "offline")
    return None if result is None else float(result["median_us"])


def ab(args: argparse.Namespace) -> None:
    """This checkout against ``args.ab`` on one dataset, in alternating rounds
    (``scripts/ab.py``): the pool's wall time, a frame's solve time and a pair's overhead."""
    sys.path.insert(0, str(Path(__file__).parent))
    import ab as ab_runs

    with tempfile.TemporaryDirectory(prefix="bench_batch_ab_") as tmp:
        good = make_dataset(Path(tmp), args.recordings, args.frames, args.bad)
        print(f"dataset: {args.recordings} recordings of {args.frames} frames ({good} frames) "
              f"and {args.bad} bad files, onto {args.robot}; pool of {args.workers} workers")
        child = ["--data", tmp, "--robot", args.robot, "--workers", str(args.workers)]
        pythons = {"this": sys.executable, "other": args.ab}
        found = ab_runs.alternate(Path(__file__), pythons, child, args.rounds)
    kept = {"wall [s]": "wall", "frame's solve [µs]": "us_per_frame",
            "overhead per pair [ms]": "overhead_ms"}  # fmt: skip
    ab_runs.report({side: [{label: r[key] for label, key in kept.items()} for r in rounds]
                    for side, rounds in found.items()}, "the units of each case")  # fmt: skip


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--recordings", type=int, default=200)
    p.add_argument("--frames", type=int, default=300)
    p.add_argument("--bad", type=int, default=4)
    p.add_argument("--robot", default="allegro_right")
    p.add_argument("--no-ray", action="store_true", help="leave the Ray run out")
    p.add_argument("--memory", default="50,500", help="dataset sizes of the memory check")
    p.add_argument("--peer-python", help="python of a venv with dex-retargeting")
    p.add_argument("--ab", metavar="PYTHON", help="python of another checkout to A/B against")
    p.add_argument("--rounds", type=int, default=3, help="rounds of the A/B (each side once)")
    p.add_argument("--workers", type=int, default=2, help="pool workers of the A/B")
    p.add_argument("--data", help="time the pool on this dataset only (a side of the A/B)")
    p.add_argument("--json", action="store_true", help="with --data: the rates as JSON")
    args = p.parse_args()
    if args.ab:
        ab(args)
        return
    if args.data:
        precompile(groups=RETARGETING)
        r = rates(run(Path(args.data), args.robot, args.workers))
        print(json.dumps(r) if args.json else r)
        return

    with tempfile.TemporaryDirectory(prefix="bench_batch_data_") as tmp:
        data = Path(tmp)
        good = make_dataset(data, args.recordings, args.frames, args.bad)
        print(f"dataset: {args.recordings} recordings of {args.frames} frames ({good} frames) "
              f"and {args.bad} bad files, onto {args.robot}\n")  # fmt: skip
        precompile(groups=RETARGETING)  # a warm cache: the first run is not timed
        runs = {"pool, 1 worker": run(data, args.robot, 1),
                "pool, 2 workers": run(data, args.robot, 2)}  # fmt: skip
        if not args.no_ray:
            runs["Ray (local), 2 workers"] = run(data, args.robot, 2, ray=True)
        print("| backend | pairs (ok / failed) | wall [s] | frames/s | vs 1 worker "
              "| µs/frame (median) | overhead/pair median (p90) [ms] | peak MB/worker "
              f"| {FRAMES_PROJECTED:.0e} frames |")  # fmt: skip
        print("|---|---|---|---|---|---|---|---|---|")
        base = rates(runs["pool, 1 worker"])["fps"]
        for name, summary in runs.items():
            r = rates(summary)
            print(f"| {name} | {r['pairs']} ({r['ok']} / {r['failed']}) | {r['wall']:.1f} "
                  f"| {r['fps']:.0f} | {r['fps'] / base:.2f}x | {r['us_per_frame']:.0f} "
                  f"| {r['overhead_ms']:.1f} ({r['overhead_p90_ms']:.1f}) | {r['peak_mb']:.0f} "
                  f"| {_hours(FRAMES_PROJECTED / r['fps'])} |", flush=True)  # fmt: skip
        if args.peer_python:
            us = dex_us_per_frame(args.peer_python, args.robot, data)
            if us is not None:
                print(f"| dex-retargeting position, its time per frame x 2 processes (no "
                      f"reading or writing counted) | | | {2e6 / us:.0f} | | {us:.0f} | | "
                      f"| {_hours(FRAMES_PROJECTED * us / 1e6 / 2)} |")  # fmt: skip

    sizes = [int(s) for s in args.memory.split(",") if s]
    if sizes:
        print("\n| recordings (100 frames) | peak MB per worker (largest) | wall [s] |")
        print("|---|---|---|")
    for n in sizes:
        with tempfile.TemporaryDirectory(prefix="bench_batch_mem_") as tmp:
            make_dataset(Path(tmp), n, 100, 0, seed=1)
            r = rates(run(Path(tmp), args.robot, 2))
            print(f"| {n} | {r['peak_mb']:.0f} | {r['wall']:.1f} |", flush=True)


if __name__ == "__main__":
    main()
