"""Time the first run after an install against a warm run (not a test: run it).

Usage: python scripts/bench_first_run.py [--runs N] [--robot NAME] [--seconds S] [--keypoints F]

Each case runs the ``synergy-kin`` executable (``python -m synergy_kin.cli``, fresh processes, from
a temporary directory) with its own numba cache (``NUMBA_CACHE_DIR``):

- ``cold``: an empty cache, as after an install: the kernels run as plain Python while a detached
  process compiles them in the background (the default);
- ``cold, wait``: an empty cache with ``SYNERGY_KIN_COMPILE=wait``: compile first, in parallel;
- ``warm``: the cache the ``cold`` run's background compilation filled (waited for, untimed).

for ``map --robot R --zdot 1,0.5 --duration 1`` (the demo's) and ``retarget --robot R`` of a
keypoint recording (``--keypoints``, else a synthetic one of ``--seconds`` at 30 fps). The cases
are interleaved over the runs, so that a burst of load on a shared machine falls on each alike;
medians are printed, each against the warm run of the same command in the same session.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time


def _env(cache: str, **extra: str) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith("SYNERGY_KIN_")}
    return dict(env, NUMBA_CACHE_DIR=cache, **extra)


def _run(argv: list[str], env: dict[str, str], workdir: str) -> float:
    start = time.perf_counter()
    subprocess.run(
        [sys.executable, "-m", "synergy_kin.cli", *argv, "--quiet"],
        env=env, cwd=workdir, check=True, capture_output=True,
    )  # fmt: skip
    return time.perf_counter() - start


def _wait_warm(env: dict[str, str], groups: str) -> float:
    """Wait for the background compilation to fill the cache; returns how long it took."""
    code = f"from synergy_kin import warmup; print(warmup.is_cold(warmup.{groups}))"
    start = time.perf_counter()
    while True:
        out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                             text=True, check=True)  # fmt: skip
        if out.stdout.strip() == "False":
            return time.perf_counter() - start
        time.sleep(1.0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--robot", default="allegro_right")
    parser.add_argument("--seconds", type=float, default=20.0, help="synthetic recording [s]")
    parser.add_argument("--keypoints", help="a keypoint recording (.npy/.npz/.csv) instead")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        keypoints = args.keypoints
        if keypoints is None:
            import numpy as np

            from synergy_kin.human import synthetic_recording

            frames, _ = synthetic_recording("synergies", seconds=args.seconds)
            keypoints = os.path.join(tmp, "keypoints.npy")
            np.save(keypoints, frames.frames)
        keypoints = os.path.abspath(keypoints)
        commands = {
            "map": (["map", "--robot", args.robot, "--zdot", "1,0.5", "--duration", "1"],
                    "MAPPING"),
            "retarget": (["retarget", "--robot", args.robot, "--keypoints", keypoints,
                          "--fps", "30"], "RETARGETING"),
        }  # fmt: skip
        cases = ("cold", "cold, wait", "warm")
        times = {(c, k): [] for c in commands for k in cases}
        compile_s: list[float] = []
        for r in range(args.runs):
            for name, (argv, groups) in commands.items():
                out = ["--out", os.path.join(tmp, f"{name}-{r}")]
                cache = os.path.join(tmp, f"cache-{name}-{r}")
                times[name, "cold"].append(_run([*argv, *out], _env(cache), tmp))
                compile_s.append(_wait_warm(_env(cache), groups))
                times[name, "warm"].append(_run([*argv, *out], _env(cache), tmp))
                wait = _env(cache + "-wait", SYNERGY_KIN_COMPILE="wait")
                times[name, "cold, wait"].append(_run([*argv, *out], wait, tmp))
    print(f"first runs on {os.cpu_count()} CPUs, {args.runs} runs each, medians [s]")
    print(f"{'command':<9s} {'case':<11s} {'median':>7s} {'min':>6s} {'x warm':>7s}")
    for name in commands:
        warm = statistics.median(times[name, "warm"])
        for case in cases:
            samples = times[name, case]
            med = statistics.median(samples)
            print(f"{name:<9s} {case:<11s} {med:>7.2f} {min(samples):>6.2f} {med / warm:>7.2f}")
    print(f"background compilation after a cold run finished {statistics.median(compile_s):.0f} s "
          "later (median)")  # fmt: skip
    print("map:     synergy-kin " + " ".join(commands["map"][0]))
    print("retarget: synergy-kin " + " ".join(commands["retarget"][0][:4]) + " <recording> ...")


if __name__ == "__main__":
    main()
