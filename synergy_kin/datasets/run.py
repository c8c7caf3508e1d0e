"""Running a dataset: many recordings onto many robot hands, on a local pool or on Ray.

:func:`retarget_many` checks the run (:func:`synergy_kin.datasets.plan.plan_batch`), compiles the
retargeting kernels once into numba's cache if it is cold (:func:`synergy_kin.warmup.precompile`,
before any worker starts: each worker loads them), runs the pairs on the chosen backend
(:mod:`~synergy_kin.datasets.pool` or :mod:`~synergy_kin.datasets.ray_backend`: running apart
from writing, each pair's directory written by its worker, atomically) and writes
``OUT/summary.csv`` (:mod:`synergy_kin.datasets.summary`).

Rerunning the same call skips every pair whose output is complete
(:mod:`synergy_kin.datasets.complete`) and does the rest; an interrupted run
(:class:`BatchInterrupted`) keeps every pair that finished.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Sequence
from pathlib import Path

from synergy_kin.datasets.plan import BatchPlan, plan_batch
from synergy_kin.datasets.root import prepare_root
from synergy_kin.datasets.setup import Detection
from synergy_kin.datasets.summary import BatchSummary, PairResult, write_summary
from synergy_kin.errors import OutputError
from synergy_kin.human.config import RetargetConfig

__all__ = ["BatchInterrupted", "retarget_many", "run_plan"]

#: Called as each pair ends: (its row, pairs ended so far, pairs).
OnResult = Callable[[PairResult, int, int], None]


class BatchInterrupted(KeyboardInterrupt):
    """A dataset run was interrupted (Ctrl-C, SIGTERM); every pair that finished is kept.

    Attributes
    ----------
    summary
        The rows of the pairs that finished (also written to ``summary.csv``).
    cause
        The interruption (a ``KeyboardInterrupt``, or a subclass the caller raised for SIGTERM).
    """

    def __init__(self, summary: BatchSummary, cause: BaseException) -> None:
        super().__init__(f"interrupted after {len(summary.rows)} of {summary.pairs} pairs")
        self.summary = summary
        self.cause = cause


def _finish(
    plan: BatchPlan, results: dict[int, PairResult], start: float
) -> BatchSummary:
    rows = tuple(results[i] for i in sorted(results))
    written: Path | None = plan.out / "summary.csv"
    try:
        write_summary(plan.out / "summary.csv", rows)
    except OutputError:
        written = None
    return BatchSummary(rows, len(plan.items), time.perf_counter() - start, written)


def run_plan(
    plan: BatchPlan,
    on_result: OnResult | None = None,
    on_compile: Callable[[], None] | None = None,
) -> BatchSummary:
    """Run a checked plan (see the module docstring).

    Parameters
    ----------
    plan
        From :func:`~synergy_kin.datasets.plan.plan_batch`.
    on_result
        Called as each pair ends: (its row, pairs ended so far, pairs).
    on_compile
        Called once before the kernels compile, when numba's cache is cold.

    Raises
    ------
    BatchInterrupted
        Ctrl-C (or any KeyboardInterrupt, e.g. raised by a SIGTERM handler): the workers are
        stopped, ``summary.csv`` lists the pairs that finished.
    """
    from synergy_kin import warmup

    prepare_root(plan.out)
    if on_compile is not None and warmup.is_cold(warmup.RETARGETING):
        on_compile()
    warmup.precompile(groups=warmup.RETARGETING)
    results: dict[int, PairResult] = {}
    total = len(plan.items)

    def record(index: int, row: PairResult) -> None:
        results[index] = row
        if on_result is not None:
            on_result(row, len(results), total)

    start = time.perf_counter()
    try:
        if plan.ray is not None:
            from synergy_kin.datasets.ray_backend import run_ray

            run_ray(plan.items, plan.setup, plan.workers, record, plan.ray)
        else:
            from synergy_kin.datasets.pool import run_pool

            run_pool(plan.items, plan.setup, plan.workers or 1, record)
    except KeyboardInterrupt as exc:
        raise BatchInterrupted(_finish(plan, results, start), exc) from None
    return _finish(plan, results, start)


def retarget_many(
    recordings: str | os.PathLike[str] | Sequence[str | os.PathLike[str]] | None,
    robots: str | Sequence[str] | None,
    out: str | os.PathLike[str],
    *,
    manifest: str | os.PathLike[str] | None = None,
    config: RetargetConfig | None = None,
    fps: float | None = None,
    hand: str = "right",
    plots: bool = False,
    workers: int | None = None,
    ray: str | bool | None = None,
    detection: Detection | None = None,
    imports: Sequence[str] = (),
    package_dirs: Sequence[str] | None = None,
    on_result: OnResult | None = None,
) -> BatchSummary:
    """Retarget many recordings onto many robot hands; every (recording, robot) pair written to
    ``OUT/<recording>/<robot>/`` as ``synergy-kin retarget`` writes it.

    Parameters
    ----------
    recordings
        Recording files, folders (searched recursively) or globs (``"data/**/*.npy"``), or None
        with a ``manifest``.
    robots
        Robot hands: built-in names, URDF, xacro or hand config files. A manifest row may name
        its own.
    out
        The output folder: new, empty, or an earlier batch's (:mod:`synergy_kin.datasets.root`).
    manifest
        A CSV or JSON-lines file, one recording a row (:mod:`synergy_kin.datasets.manifest`).
    config
        The retargeting settings of every pair (a manifest row's over them).
    fps
        The frame rate [1/s] of files without times.
    hand
        ``"right"`` or ``"left"``: the recorded hands (a manifest row may say its own).
    plots
        Also draw each pair's ``trajectory.png``.
    workers
        Worker processes (default: the CPUs available) or, with ``ray``, Ray actors (default:
        the cluster's CPUs).
    ray
        Run on Ray (the ``ray`` extra): True or ``"local"`` for a local instance, ``"auto"`` for
        the cluster ``ray start`` made, or an address; a Ray already initialised is used.
    detection
        How videos are detected.
    imports
        Modules every worker imports first (where user solvers are registered).
    package_dirs
        Where the robot hands' ``package://`` meshes resolve.
    on_result
        Called as each pair ends: (its row, pairs ended so far, pairs).

    Returns
    -------
    BatchSummary
        Every pair's row (``summary.csv``) and the totals.

    Notes
    -----
    The local pool spawns its workers: a script that calls this must do so under
    ``if __name__ == "__main__":``, as with any ``multiprocessing`` start method but fork.
    """
    plan = plan_batch(
        recordings, robots, out, manifest=manifest, config=config, fps=fps, hand=hand,
        plots=plots, workers=workers, ray=ray, detection=detection, imports=imports,
        package_dirs=package_dirs,
    )  # fmt: skip
    return run_plan(plan, on_result)
