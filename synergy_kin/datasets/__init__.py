"""Whole datasets: many recordings onto many robot hands, on a local process pool or on Ray,
resumable, nothing lost.

- :mod:`~synergy_kin.datasets.items`: a pair (recording, robot) and where recordings come from;
  :mod:`~synergy_kin.datasets.manifest`: a manifest's rows; :mod:`~synergy_kin.datasets.reading`:
  what a file holds;
- :mod:`~synergy_kin.datasets.plan`: the run checked before it starts;
- :mod:`~synergy_kin.datasets.worker`: one worker running pairs (robots and kernels loaded once);
  :mod:`~synergy_kin.datasets.setup`: what every worker is given (registered solvers included);
- :mod:`~synergy_kin.datasets.pool` and :mod:`~synergy_kin.datasets.ray_backend`: the backends;
  :mod:`~synergy_kin.datasets.hooks`: a caller's part in an interruption (the CLI's signals);
- :mod:`~synergy_kin.datasets.complete`: an earlier output kept on a rerun;
  :mod:`~synergy_kin.datasets.root`: the output folder; :mod:`~synergy_kin.datasets.summary`:
  ``summary.csv``;
- :mod:`~synergy_kin.datasets.run`: :func:`retarget_many`.
"""

from typing import TYPE_CHECKING

from synergy_kin._lazy import lazy_attributes

if TYPE_CHECKING:
    from synergy_kin.datasets.hooks import (
        RunHooks,
    )
    from synergy_kin.datasets.items import (
        Item,
    )
    from synergy_kin.datasets.plan import (
        BatchPlan,
        plan_batch,
    )
    from synergy_kin.datasets.run import (
        BatchInterrupted,
        retarget_many,
        run_plan,
    )
    from synergy_kin.datasets.setup import (
        Detection,
        WorkerSetup,
    )
    from synergy_kin.datasets.summary import (
        BatchSummary,
        PairResult,
        read_summary,
    )

__getattr__, __dir__ = lazy_attributes(
    __name__,
    {
        "RunHooks": "synergy_kin.datasets.hooks",
        "Item": "synergy_kin.datasets.items",
        "BatchPlan": "synergy_kin.datasets.plan",
        "plan_batch": "synergy_kin.datasets.plan",
        "BatchInterrupted": "synergy_kin.datasets.run",
        "retarget_many": "synergy_kin.datasets.run",
        "run_plan": "synergy_kin.datasets.run",
        "Detection": "synergy_kin.datasets.setup",
        "WorkerSetup": "synergy_kin.datasets.setup",
        "BatchSummary": "synergy_kin.datasets.summary",
        "PairResult": "synergy_kin.datasets.summary",
        "read_summary": "synergy_kin.datasets.summary",
    },
)

__all__ = [
    "BatchInterrupted",
    "BatchPlan",
    "BatchSummary",
    "Detection",
    "Item",
    "PairResult",
    "RunHooks",
    "WorkerSetup",
    "plan_batch",
    "read_summary",
    "retarget_many",
    "run_plan",
]
