"""The cluster backend of a dataset run: the same pairs as Ray tasks (the ``ray`` extra).

Each worker is a Ray actor holding one :class:`~synergy_kin.datasets.worker.Worker` (as a pool
process does: robots loaded once, kernels loaded once per actor), given one pair at a time; its
outputs are written by the actor, on its node, to the batch's output folder, which must therefore
be one path on a filesystem every node shares. The summary is written by the process that started
the run.

Address: ``"local"`` starts a Ray instance on this machine for the run (stopped after it);
``"auto"`` joins the cluster ``ray start`` made on this machine's network; anything else is
handed to ``ray.init(address=...)`` (``ray://HEAD:10001``). A Ray already initialised in this
process (``ray.init(...)`` before the run) is used as it is and left running.

An actor that dies (its node lost, the process killed) makes the pair it ran a ``failed`` row, as
a pool worker's death does, and a new actor takes its place. An interrupted run kills its actors:
a pair cut mid-write leaves no output (only, at worst, a hidden temporary directory beside it).
"""

from __future__ import annotations

import contextlib
from collections import deque
from collections.abc import Callable, Sequence
from typing import Any

from synergy_kin.datasets.hooks import RunHooks
from synergy_kin.datasets.items import Item
from synergy_kin.datasets.setup import WorkerSetup
from synergy_kin.datasets.summary import PairResult
from synergy_kin.errors import SynergyKinError, UsageError

__all__ = ["RAY_EXTRA", "import_ray", "run_ray"]

#: How a user installs the Ray backend.
RAY_EXTRA = "pip install 'synergy-kin[ray]'"


def import_ray() -> Any:
    """The ``ray`` module, or a one-line error naming the extra."""
    try:
        import ray
    except ImportError as exc:
        raise UsageError(
            f"--ray (ray=...) needs Ray, which is not installed ({exc}); install the extra: "
            f"{RAY_EXTRA}"
        ) from None
    return ray


class RayWorker:
    """A Ray actor's state: one worker, made once (see the module docstring)."""

    def __init__(self, setup: WorkerSetup) -> None:
        from synergy_kin.datasets.worker import Worker
        from synergy_kin.warmup import RETARGETING, precompile

        # a node of a cluster whose cache is cold compiles once here (a no-op where warm)
        precompile(processes=1, groups=RETARGETING)
        self.worker = Worker(setup)

    def ready(self) -> str:
        """This actor's worker name, once it is set up."""
        return self.worker.name

    def process(self, item: Item) -> PairResult:
        """One pair (:meth:`synergy_kin.datasets.worker.Worker.process`)."""
        return self.worker.process(item)


def _died(item: Item, exc: BaseException) -> PairResult:
    why = " ".join(str(exc).split())[:300]
    return PairResult(
        recording=item.name,
        robot=item.robot_name,
        status="failed",
        error=(
            f"its Ray worker died while running it ({type(exc).__name__}: {why}); nothing of it "
            "was kept: rerun the batch to retry it"
        ),
        output=item.output,
        source=str(item.recording),
    )


def _init(ray: Any, address: str) -> bool:
    """Connect to Ray as ``address`` says; whether this run started it."""
    if ray.is_initialized():
        return False
    try:
        ray.init(
            address=None if address == "local" else address,
            include_dashboard=False,
            log_to_driver=False,
            configure_logging=False,
        )
    except (ConnectionError, RuntimeError, ValueError) as exc:
        where = "a local instance" if address == "local" else f"the cluster at {address!r}"
        raise UsageError(
            f"cannot start or join Ray ({where}): {' '.join(str(exc).split())[:200]}; for a "
            "cluster run `ray start --head` first and give --ray auto"
        ) from None
    return True


def run_ray(
    items: Sequence[Item],
    setup: WorkerSetup,
    workers: int | None,
    on_result: Callable[[int, PairResult], None],
    address: str = "local",
    hooks: RunHooks | None = None,
) -> None:
    """Run ``items`` as Ray actor tasks on ``workers`` actors (None: one per CPU of the
    cluster); ``on_result(index, row)`` as each ends. Of ``hooks``, only
    :attr:`~synergy_kin.datasets.hooks.RunHooks.interrupted` applies (Ray starts its workers).

    Raises
    ------
    UsageError
        Ray is not installed, or cannot be started or joined.
    SynergyKinError
        An actor cannot start (a module of ``setup.imports`` fails on its node).
    """
    ray = import_ray()
    started = _init(ray, address)
    actors: list[Any] = []
    try:
        n = workers or max(1, int(ray.cluster_resources().get("CPU", 1)))
        remote = ray.remote(num_cpus=1, max_restarts=0)(RayWorker)
        actors = [remote.remote(setup) for _ in range(max(1, min(n, len(items))))]
        try:
            ray.get([a.ready.remote() for a in actors])
        except ray.exceptions.RayError as exc:
            raise SynergyKinError(
                f"a Ray worker could not start: {' '.join(str(exc).split())[-300:]}"
            ) from None
        queue = deque(enumerate(items))
        running: dict[Any, tuple[int, int, Item]] = {}

        def submit(k: int) -> None:
            if queue:
                index, item = queue.popleft()
                running[actors[k].process.remote(item)] = (k, index, item)

        for k in range(len(actors)):
            submit(k)
        while running:
            done, _ = ray.wait(list(running), num_returns=1)
            k, index, item = running.pop(done[0])
            try:
                result = ray.get(done[0])
            except ray.exceptions.RayActorError as exc:
                result = _died(item, exc)
                actors[k] = remote.remote(setup)
            except ray.exceptions.RayError as exc:
                result = _died(item, exc)
            on_result(index, result)
            submit(k)
    except KeyboardInterrupt:
        if hooks is not None:
            hooks.heard()  # reached the run that stops: no second one while Ray shuts down
        raise
    finally:
        for actor in actors:
            with contextlib.suppress(Exception):
                ray.kill(actor)
        if started:
            ray.shutdown()
