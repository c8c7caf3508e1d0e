"""Time a first run after an install: the compile of the per-step kernels (not a test: run it).

Usage: python scripts/bench_first_run.py [--runs N] [--robot NAME]

Runs ``synergy-kin map --robot NAME --zdot 1,0.5 --duration 0.2`` (in fresh processes, from a
temporary directory) with an empty numba cache (``NUMBA_CACHE_DIR`` pointed at a new folder):
with the parallel warm-up (the default, :func:`synergy_kin._kernels.warmup.precompile`), without
it (``SYNERGY_KIN_PRECOMPILE=0``: numba compiles on demand, one kernel after another), and once
the cache is warm. The cases are interleaved over the runs, so that a burst of load on a shared
machine falls on each alike; medians are printed, with the warm run as the baseline.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time


def _run(robot: str, cache: str, workdir: str, precompile: bool) -> float:
    env = dict(os.environ, NUMBA_CACHE_DIR=cache, SYNERGY_KIN_PRECOMPILE="1" if precompile else "0")
    argv = [sys.executable, "-m", "synergy_kin.cli", "map", "--robot", robot]
    argv += ["--zdot", "1,0.5", "--duration", "0.2", "--out", os.path.join(workdir, "run")]
    start = time.perf_counter()
    subprocess.run(argv, env=env, cwd=workdir, check=True, capture_output=True)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--robot", default="modular")
    args = parser.parse_args()
    cases = ("cold, parallel warm-up", "cold, on demand", "warm")
    times: dict[str, list[float]] = {label: [] for label in cases}
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(args.runs):
            for label, precompile in (("cold, parallel warm-up", True), ("cold, on demand", False)):
                cache = os.path.join(tmp, f"cache-{r}-{precompile}")
                times[label].append(_run(args.robot, cache, tmp, precompile))
                times["warm"].append(_run(args.robot, cache, tmp, precompile))
    warm = statistics.median(times["warm"])
    command = f"synergy-kin map --robot {args.robot} --zdot 1,0.5 --duration 0.2"
    print(f"{command}, {args.runs} runs each")
    print(f"{'case':<24s} {'median s':>9s} {'min s':>7s} {'x warm':>7s}")
    for label, samples in times.items():
        med = statistics.median(samples)
        print(f"{label:<24s} {med:>9.1f} {min(samples):>7.1f} {med / warm:>7.1f}")


if __name__ == "__main__":
    main()
