"""Running a dataset: many recordings onto many robot hands, on a local pool or on Ray.

:func:`retarget_many` checks the run (:func:`synergy_kin.datasets.plan.plan_batch`), compiles the
retargeting kernels once into numba's cache if it is cold (:func:`synergy_kin.warmup.precompile`,
before any worker starts: each worker loads them), runs the pairs on the chosen backend
(:mod:`~synergy_kin.datasets.pool` or :mod:`~synergy_kin.datasets.ray_backend`: running apart
from writing, each pair's directory written by its worker, atomically) and writes
``OUT/summary.csv`` (:mod:`synergy_kin.datasets.summary`).

Rerunning the same call skips every pair whose output is complete
(:mod:`synergy_kin.datasets.complete`) and does the rest; an interrupted run
(:class:`BatchInterrupted`) keeps every pair that finished, wherever the interruption comes (the
compile, the pairs, the summary's write), and its summary lists exactly the pairs a rerun skips:
the ones that finished, and the ones it did not reach whose outputs are complete (an earlier
run's; checked on disk, as the rerun will).
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Sequence
from pathlib import Path

from synergy_kin.datasets.hooks import RunHooks
from synergy_kin.datasets.plan import BatchPlan, plan_batch
from synergy_kin.datasets.root import ROOT_MARKER, prepare_root
from synergy_kin.datasets.setup import Detection
from synergy_kin.datasets.summary import BatchSummary, PairResult, write_summary
from synergy_kin.errors import OutputError
from synergy_kin.human.config import RetargetConfig
from synergy_kin.io.atomic import MARKER

__all__ = ["BatchInterrupted", "retarget_many", "run_plan"]

#: Called as each pair ends: (its row, pairs ended so far, pairs).
OnResult = Callable[[PairResult, int, int], None]


class BatchInterrupted(KeyboardInterrupt):
    """A dataset run was interrupted (Ctrl-C, SIGTERM); every pair that finished is kept.

    Attributes
    ----------
    summary
        The rows of the pairs that finished and of those not reached whose outputs are complete
        (``skipped``), as ``summary.csv`` lists them; its ``path`` is None when ``summary.csv``
        was not written (a second interruption as it was written, or a folder not yet made).
    cause
        The interruption (a ``KeyboardInterrupt``, or a subclass the caller raised for SIGTERM).
    unchecked
        Pairs not reached whose outputs were not checked (a second interruption cut the check
        short): a rerun may find some of them complete.
    """

    def __init__(self, summary: BatchSummary, cause: BaseException, unchecked: int = 0) -> None:
        super().__init__(f"interrupted after {len(summary.rows)} of {summary.pairs} pairs")
        self.summary = summary
        self.cause = cause
        self.unchecked = unchecked

    @property
    def kept(self) -> int:
        """Pairs whose outputs are complete: those a rerun skips."""
        return self.summary.count("ok") + self.summary.count("skipped")


def _complete_rows(plan: BatchPlan, results: dict[int, PairResult], hooks: RunHooks) -> int:
    """Add a ``skipped`` row for each pair without a row whose output is complete (an earlier
    run's); returns how many of them were left unchecked by another interruption."""
    from synergy_kin.datasets.worker import Worker

    left = [i for i, item in enumerate(plan.items)
            if i not in results and (item.out_dir(plan.out) / MARKER).is_file()]  # fmt: skip
    if not left:
        return 0
    checker = Worker(plan.setup)
    for n, i in enumerate(left):
        try:
            row = checker.written(plan.items[i], status="skipped")
        except KeyboardInterrupt:
            hooks.heard()
            return len(left) - n
        if row is not None:
            results[i] = row
    return 0


def _finish(
    plan: BatchPlan, results: dict[int, PairResult], start: float, hooks: RunHooks
) -> tuple[BatchSummary, KeyboardInterrupt | None]:
    """Write ``summary.csv``; the summary, and an interruption that came while it was written
    (it is written once more: a second one leaves it unwritten)."""
    rows = tuple(results[i] for i in sorted(results))
    path = plan.out / "summary.csv"
    written: Path | None = None
    cut: KeyboardInterrupt | None = None
    for _ in range(2):
        try:
            write_summary(path, rows)
            written = path
            break
        except OutputError:
            break
        except KeyboardInterrupt as exc:
            hooks.heard()
            cut = cut or exc
    return BatchSummary(rows, len(plan.items), time.perf_counter() - start, written), cut


def run_plan(
    plan: BatchPlan,
    on_result: OnResult | None = None,
    on_compile: Callable[[], None] | None = None,
    hooks: RunHooks | None = None,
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
    hooks
        The caller's part in an interruption (:class:`~synergy_kin.datasets.hooks.RunHooks`).

    Raises
    ------
    BatchInterrupted
        Ctrl-C (or any KeyboardInterrupt, e.g. raised by a SIGTERM handler) from the start of
        the run to the end of ``summary.csv``: the workers are stopped, ``summary.csv`` lists
        the pairs that are complete (and those that failed).
    """
    from synergy_kin import warmup

    hooks = hooks or RunHooks()
    results: dict[int, PairResult] = {}
    total = len(plan.items)

    def record(index: int, row: PairResult) -> None:
        results[index] = row
        if on_result is not None:
            on_result(row, len(results), total)

    start = time.perf_counter()
    interrupted: KeyboardInterrupt | None = None
    try:
        prepare_root(plan.out)
        if on_compile is not None and warmup.is_cold(warmup.RETARGETING):
            on_compile()
        warmup.precompile(groups=warmup.RETARGETING)
        start = time.perf_counter()
        if plan.ray is not None:
            from synergy_kin.datasets.ray_backend import run_ray

            run_ray(plan.items, plan.setup, plan.workers, record, plan.ray, hooks)
        else:
            from synergy_kin.datasets.pool import run_pool

            run_pool(plan.items, plan.setup, plan.workers or 1, record, hooks)
    except KeyboardInterrupt as exc:
        hooks.heard()
        interrupted = exc
    if interrupted is not None and not (plan.out / ROOT_MARKER).is_file():
        # stopped before the output folder was made: nothing to list, nowhere to write
        raise BatchInterrupted(BatchSummary((), total, 0.0), interrupted) from None
    unchecked = _complete_rows(plan, results, hooks) if interrupted is not None else 0
    summary, cut = _finish(plan, results, start, hooks)
    cause = interrupted if interrupted is not None else cut
    if cause is not None:
        raise BatchInterrupted(summary, cause, unchecked) from None
    return summary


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
    hooks: RunHooks | None = None,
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
    hooks
        The caller's part in an interruption, for one with signal handlers of its own
        (:class:`~synergy_kin.datasets.hooks.RunHooks`); a script needs none.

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
    return run_plan(plan, on_result, hooks=hooks)
