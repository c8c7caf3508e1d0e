"""Time the first run after an install against a warm run (not a test: run it).

Usage: python scripts/bench_first_run.py [--runs N] [--robot NAME] [--seconds S] [--keypoints F]
                                        [--every-limit S]

Each case runs the ``synergy-kin`` executable (``python -m synergy_kin.cli``, fresh processes, from
a temporary directory) with its own numba cache (``NUMBA_CACHE_DIR``):

- ``cold``: an empty cache, as after an install: the kernels run as plain Python while a detached
  process compiles them in the background (the default);
- ``cold, wait``: an empty cache with ``SYNERGY_KIN_COMPILE=wait``: compile first, in parallel;
- ``warm``: the cache the ``cold`` run's background compilation filled (waited for, untimed);
- ``after map`` (retarget only): the cache a cold ``map``'s background compilation filled, as
  ``make demo`` leaves it for a first ``retarget``.

for ``map --robot R --zdot 1,0.5 --duration 1`` (the demo's) and ``retarget --robot R`` of a
keypoint recording (``--keypoints``, else a synthetic one of ``--seconds`` at 30 fps). The cases
are interleaved over the runs, so that a burst of load on a shared machine falls on each alike;
medians are printed, each against the warm run of the same command in the same session, with a
retargeting's own median frame time [µs] as its summary line prints it. Runs against any
checkout's installed ``synergy_kin`` (the Python running it).
"""

from __future__ import annotations

import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time


def _env(cache: str, **extra: str) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith("SYNERGY_KIN_")}
    return dict(env, NUMBA_CACHE_DIR=cache, **extra)


def _run(argv: list[str], env: dict[str, str], workdir: str) -> tuple[float, float | None]:
    """Wall time [s] of the command, and its median frame time [µs] if it printed one."""
    start = time.perf_counter()
    done = subprocess.run(
        [sys.executable, "-m", "synergy_kin.cli", *argv, "--quiet"],
        env=env, cwd=workdir, check=True, capture_output=True, text=True,
    )  # fmt: skip
    seconds = time.perf_counter() - start
    frame = re.search(r"(\d+) us/frame median", done.stdout)
    return seconds, None if frame is None else float(frame.group(1))


def _wait_warm(env: dict[str, str], groups: str, limit: float = 300.0) -> float | None:
    """Wait for the background compilation to fill the cache for ``groups`` (a name in the
    warm-up module, or ``*``: every group); returns how long it took (None: not within
    ``limit`` s, e.g. a warm-up that compiles a run's groups only)."""
    which = "tuple(warmup.GROUPS)" if groups == "*" else f"warmup.{groups}"
    code = f"from synergy_kin import warmup; print(warmup.is_cold({which}))"
    start = time.perf_counter()
    while time.perf_counter() - start < limit:
        out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                             text=True, check=True)  # fmt: skip
        if out.stdout.strip() == "False":
            return time.perf_counter() - start
        time.sleep(1.0)
    return None


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--robot", default="allegro_right")
    parser.add_argument("--seconds", type=float, default=20.0, help="synthetic recording [s]")
    parser.add_argument("--keypoints", help="a keypoint recording (.npy/.npz/.csv) instead")
    parser.add_argument("--every-limit", type=float, default=300.0,
                        help="how long to wait for every run's kernels after a command's [s]")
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
        cases = ("cold", "cold, wait", "warm", "after map")
        times: dict[tuple[str, str], list[tuple[float, float | None]]] = {
            (c, k): [] for c in commands for k in cases
        }
        own_s: list[float] = []
        every_s: list[float] = []  # inf: not within the wait's limit
        for r in range(args.runs):
            for name, (argv, groups) in commands.items():
                out = ["--out", os.path.join(tmp, f"{name}-{r}")]
                cache = os.path.join(tmp, f"cache-{name}-{r}")
                times[name, "cold"].append(_run([*argv, *out], _env(cache), tmp))
                own = _wait_warm(_env(cache), groups, limit=1800.0)
                assert own is not None, "the background compilation never filled the cache"
                every = _wait_warm(_env(cache), "*", limit=args.every_limit)
                own_s.append(own)
                every_s.append(own + every if every is not None else float("inf"))
                times[name, "warm"].append(_run([*argv, *out], _env(cache), tmp))
                if name == "map":  # make demo's cache, for a first retarget
                    retarget = [*commands["retarget"][0], "--out", os.path.join(tmp, f"rm-{r}")]
                    times["retarget", "after map"].append(_run(retarget, _env(cache), tmp))
                wait = _env(cache + "-wait", SYNERGY_KIN_COMPILE="wait")
                times[name, "cold, wait"].append(_run([*argv, *out], wait, tmp))
    print(f"first runs on {os.cpu_count()} CPUs, {args.runs} runs each, medians [s]")
    print(f"{'command':<9s} {'case':<11s} {'median':>7s} {'min':>6s} {'x warm':>7s} "
          f"{'us/frame':>9s}")  # fmt: skip
    for name in commands:
        warm = statistics.median(s for s, _ in times[name, "warm"])
        for case in cases:
            samples = times[name, case]
            if not samples:
                continue
            med = statistics.median(s for s, _ in samples)
            frames = [f for _, f in samples if f is not None]
            frame = f"{statistics.median(frames):>9.0f}" if frames else ""
            print(f"{name:<9s} {case:<11s} {med:>7.2f} {min(s for s, _ in samples):>6.2f} "
                  f"{med / warm:>7.2f} {frame}")  # fmt: skip
    print(f"background compilation after a cold run: the command's own kernels cached "
          f"{statistics.median(own_s):.0f} s later, every run's {statistics.median(every_s):.0f} "
          "s later (medians)")  # fmt: skip
    print("map:     synergy-kin " + " ".join(commands["map"][0]))
    print("retarget: synergy-kin " + " ".join(commands["retarget"][0][:4]) + " <recording> ...")


if __name__ == "__main__":
    main()
