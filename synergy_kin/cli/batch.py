"""``synergy-kin batch``: many recordings (keypoints, glove angles, videos) onto many robot
hands, on a local process pool or on Ray; each pair written as ``retarget`` writes it, and
``OUT/summary.csv``.

Exit codes: 0 every pair done (now or by an earlier run), 1 one or more pairs failed (their rows
in ``summary.csv`` say why), 2 a usage error (nothing started), 130 interrupted by Ctrl-C, 143 by
SIGTERM (every pair that finished is kept: rerun the same command to complete the set). An
interrupted batch says how many pairs are complete (exactly those the rerun skips) and whether
``summary.csv`` was written.

The library's warnings are one line each on stderr, each distinct one once per run (a robot
hand's, such as meshes not found, when the plan loads it); ``summary.csv`` has a robot's once, in
its first row (:mod:`synergy_kin.datasets.summary`).
"""

from __future__ import annotations

import argparse
import contextlib
import signal
import sys
import threading
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any

from synergy_kin.cli.console import PREFIX, WarningLines, note
from synergy_kin.cli.detection import add_detection_options, smoothing
from synergy_kin.cli.hands import add_package_dir_option
from synergy_kin.cli.settings_options import add_settings_options
from synergy_kin.cli.signals import (
    INTERRUPTED,
    acknowledge,
    batch_worker,
    ctrl_c_ignored,
    raising,
)
from synergy_kin.cli.values import positive_float, positive_int
from synergy_kin.errors import UsageError

if TYPE_CHECKING:
    from synergy_kin.datasets.run import BatchInterrupted
    from synergy_kin.datasets.summary import BatchSummary, PairResult

__all__ = ["register", "FAILED", "TERMINATED"]

#: Exit code of a batch with a failed pair.
FAILED = 1
#: Exit code of a batch stopped by SIGTERM (128 + 15).
TERMINATED = 143


class _Terminated(KeyboardInterrupt):
    """SIGTERM, raised where the run is, to stop it as Ctrl-C does."""

    signum = int(signal.SIGTERM)  # the signal it stands for (synergy_kin.cli.signals)


@contextlib.contextmanager
def _sigterm_stops() -> Iterator[None]:
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    previous = signal.signal(signal.SIGTERM, raising(lambda signum: _Terminated()))
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


class _Report:
    """Progress over pairs: a bar on an interactive terminal, else a line every few pairs; each
    failure one line as it happens (unless quiet), and each distinct warning once."""

    def __init__(self, total: int, quiet: bool, said: WarningLines) -> None:
        self.total, self.quiet, self.warnings = total, quiet, said
        self.every = max(1, min(50, total // 10))
        self.bar: Any = None
        if not quiet and sys.stderr.isatty():
            from tqdm import tqdm

            self.bar = tqdm(total=total, desc="pairs", unit="pair", file=sys.stderr, leave=False)
        self.counts = {"ok": 0, "failed": 0, "skipped": 0}
        self.frames = 0
        said.write = self._say_line  # above the bar, when there is one

    def __call__(self, row: PairResult, done: int, total: int) -> None:
        self.counts[row.status] += 1
        self.frames += (row.frames or 0) if row.status == "ok" else 0
        self.warnings.say(row.notes, hand=False)
        self.warnings.say(row.robot_notes, hand=True)
        if self.quiet:
            return
        if row.status == "failed":
            self._say(f"failed: {row.recording} -> {row.robot}: {row.error}")
        if self.bar is not None:
            self.bar.update(1)
            self.bar.set_postfix(failed=self.counts["failed"], refresh=False)
        elif done % self.every == 0 or done == total:
            c = self.counts
            note(
                f"{done}/{total} pairs ({c['ok']} done, {c['failed']} failed, {c['skipped']} "
                f"skipped), {self.frames} frames"
            )

    def _say(self, line: str) -> None:
        self._say_line(f"{PREFIX} {line}")

    def _say_line(self, line: str) -> None:
        if self.bar is not None:
            self.bar.write(line, file=sys.stderr)
        else:
            print(line, file=sys.stderr, flush=True)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
            self.bar = None


def _ray_address(args: argparse.Namespace) -> str | None:
    address = args.ray
    if address is None:
        return None
    if address not in ("local", "auto") and Path(address).exists():
        raise UsageError(
            f"--ray took {address!r} as the cluster's address; put the recordings before --ray, "
            "or write --ray=auto (or --ray=local)"
        )
    return str(address)


def _end(summary: BatchSummary, out: Path) -> None:
    """The totals, on stdout (each failure was said as it happened; summary.csv lists them)."""
    where = summary.path if summary.path is not None else "(summary.csv not written)"
    print(f"{summary.totals()}; outputs in {out}/, summary: {where}")


def _pairs(n: int) -> str:
    return f"{n} pair" if n == 1 else f"{n} pairs"


def _say_interrupted(stop: BatchInterrupted, how: str) -> None:
    """What an interrupted run leaves: the pairs complete (exactly those a rerun skips), the
    others, and whether summary.csv was written."""
    summary, kept = stop.summary, stop.kept
    failed = summary.count("failed")
    left = summary.pairs - kept - failed
    if kept == summary.pairs:
        what = f"all {_pairs(kept)} are complete"
    else:
        what = f"{kept} of {_pairs(summary.pairs)} are complete and kept (a rerun skips them)"
        what += f", {failed} failed" if failed else ""
        what += f", {left} not done" if left else ""
    if stop.unchecked:
        what += f" ({stop.unchecked} not reached were not checked: a rerun may skip some too)"
    written = summary.path is not None
    what += "; summary.csv written" if written else "; summary.csv was not written"
    if kept < summary.pairs:
        what += ": run the same command again to do the rest"
    elif not written:
        what += ": run the same command again to write it (every pair is skipped)"
    print(f"{PREFIX} interrupted ({how}): {what}", file=sys.stderr)


def _cmd_batch(args: argparse.Namespace) -> int:
    from synergy_kin.cli.retarget import settings_of
    from synergy_kin.datasets.hooks import RunHooks
    from synergy_kin.datasets.plan import plan_batch
    from synergy_kin.datasets.run import BatchInterrupted, run_plan
    from synergy_kin.datasets.setup import Detection

    address = _ray_address(args)  # first: `--ray DATA` took the recordings for an address
    if not args.recordings and args.manifest is None:
        raise UsageError("give recordings (files, folders, globs) or --manifest FILE")
    smooth = smoothing(args)
    detection = Detection(
        model=args.hand_model, selfie=args.selfie, min_score=args.min_score,
        smoothing=None if smooth is None else (smooth.min_cutoff, smooth.beta),
        max_hands=args.max_hands,
    )  # fmt: skip
    said = WarningLines(args.quiet)
    with said.caught():  # a robot hand's warnings on loading, once each
        plan = plan_batch(
            args.recordings or None,
            [*(args.robot or []), *(args.config or [])],
            args.out,
            manifest=args.manifest,
            config=settings_of(args),
            fps=args.fps,
            hand=args.hand,
            plots=args.plots,
            workers=args.workers,
            ray=address,
            detection=detection,
            imports=args.imports or (),
            package_dirs=args.package_dir,
        )
    where = f"Ray ({address})" if address is not None else f"{plan.workers} worker processes"
    robots = len({i.robot for i in plan.items})
    if not args.quiet:
        note(f"{len(plan.items)} pairs ({robots} robot hands) on {where}; outputs in {plan.out}/")
    report = _Report(len(plan.items), args.quiet, said)
    hooks = RunHooks(interrupted=acknowledge, starting=ctrl_c_ignored, initializer=batch_worker)

    def compiling() -> None:
        if not args.quiet:
            note(
                "first run after an install: compiling the retargeting kernels once, before the "
                "workers start (numba; each worker then loads them)"
            )

    try:
        with _sigterm_stops():
            summary = run_plan(plan, report, compiling, hooks)
    except BatchInterrupted as stop:
        report.close()
        _end(stop.summary, plan.out)
        _say_interrupted(stop, "SIGTERM" if isinstance(stop.cause, _Terminated) else "Ctrl-C")

        return TERMINATED if isinstance(stop.cause, _Terminated) else INTERRUPTED
    finally:
        report.close()
    _end(summary, plan.out)
    return FAILED if summary.failed else 0


def register(sub: Any) -> None:
    """Add ``batch`` to the subcommands ``sub``."""
    p = sub.add_parser(
        "batch",
        help="many recordings onto many robot hands (a process pool, or Ray), resumable",
        description="Retarget every recording onto every robot hand: OUT/<recording>/<robot>/ "
        "as retarget writes it, and OUT/summary.csv. A rerun skips the pairs already complete. "
        "Exit codes: 0 all done, 1 a pair failed, 2 usage error, 130/143 interrupted.",
    )
    p.add_argument(
        "recordings",
        nargs="*",
        metavar="RECORDING",
        help="recording files, folders (searched recursively) or globs ('data/**/*.npy'): "
        "keypoints, joint angles or videos",
    )
    p.add_argument(
        "--manifest",
        metavar="FILE",
        help="CSV or JSON lines, one recording a row: recording, fps, hand, robot or config, "
        "settings, name, kind, and any retargeting setting",
    )
    p.add_argument(
        "--robot",
        action="append",
        metavar="HAND",
        help="robot hand: built-in name, URDF, xacro or config (.toml); repeat for more",
    )
    p.add_argument(
        "--config", action="append", metavar="FILE", help="robot hand config file (.toml); repeat"
    )
    p.add_argument("--out", required=True, help="output folder (new, empty, or a batch's)")
    p.add_argument(
        "--workers",
        type=positive_int,
        metavar="N",
        help="worker processes (default: the CPUs available; with --ray: the cluster's CPUs)",
    )
    p.add_argument(
        "--ray",
        nargs="?",
        const="local",
        metavar="ADDRESS",
        help="run on Ray (pip install 'synergy-kin[ray]'): alone, a local instance; auto, the "
        "cluster `ray start` made; or an address (outputs: a path every node shares)",
    )
    p.add_argument("--plots", action="store_true", help="also draw each pair's trajectory.png")
    p.add_argument("--fps", type=positive_float, help="frame rate [1/s] of files without t")
    p.add_argument(
        "--import",
        dest="imports",
        action="append",
        metavar="MODULE",
        help="a module every worker imports first (one that registers a solver); repeatable",
    )
    add_settings_options(p)
    add_detection_options(p)
    p.add_argument("--quiet", action="store_true", help="no notes, no progress")
    add_package_dir_option(p)
    p.set_defaults(func=_cmd_batch)
