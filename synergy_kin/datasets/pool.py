"""The local backend of a dataset run: a pool of worker processes on this machine.

Each worker is a fresh (spawned) Python process holding one :class:`~synergy_kin.datasets.worker.
Worker` for the whole run; it is handed one pair at a time over its own pipe and answers with the
pair's row. The pool starts no process per pair and compiles nothing: the run fills numba's cache
before the workers start (:func:`synergy_kin.warmup.precompile`), and each worker loads it.
Spawned, not forked: a fork of a process that holds numba's and OpenMP's threads, or pinocchio's
state, is not safe.

What an interruption does:

- a worker that dies (killed, out of memory) is seen at once (its process's sentinel); the pair
  it was running is a ``failed`` row giving its exit code or signal (or, had it written the pair
  before it died, the pair's row), and a new worker takes its place;
- an interruption of the run (a ``KeyboardInterrupt`` in its process) stops it: every worker is
  sent its end at once, which a busy worker looks for along its pair (a message waiting on its
  pipe while it runs a pair can only be that: the pair ends at its next frames, unwritten,
  :class:`~synergy_kin.datasets.worker.Stopped`; a pair already writing finishes); one still
  running :data:`STOP_GRACE` seconds later is killed. So every pair is either complete or
  absent, and each one that finished has its row;
- a run killed outright leaves its workers to finish the pair they hold, then find their pipe
  closed and exit.

The pool handles no signal itself: the caller's hooks (:class:`~synergy_kin.datasets.hooks.
RunHooks`) decide what a worker inherits and does first; the command line has its workers
ignore SIGINT, so that a terminal's Ctrl-C (sent to every process of the command) reaches the run
alone, which decides. A worker without that (a script's run) takes its Ctrl-C as the run does:
the pair it runs ends unwritten, and it exits.

Why not :class:`concurrent.futures.ProcessPoolExecutor` (as of Python 3.13): when one worker dies,
the executor fails every pending future alike with ``BrokenProcessPool`` (not the dead worker's
pair alone, and with no exit code or signal), terminates the other workers in the middle of their
pairs and cannot be used again; it has no way to stop a call that is running (``shutdown
(cancel_futures=True)`` cancels only the calls not yet handed out, and the interpreter's exit then
waits for the running ones; ``terminate_workers`` comes with 3.14); and its workers outlive a
parent killed outright, blocked for ever on their call queue. Each of these is a guarantee of a
batch (a crash fails its pair alone, an interrupted run stops at once and keeps every finished
pair, nothing is left running).
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import time
from collections import deque
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from multiprocessing.connection import Connection, wait
from typing import Any

from synergy_kin.datasets.hooks import RunHooks
from synergy_kin.datasets.items import Item
from synergy_kin.datasets.setup import WorkerSetup
from synergy_kin.datasets.summary import PairResult
from synergy_kin.datasets.worker import Stopped, Worker
from synergy_kin.errors import SynergyKinError

__all__ = ["run_pool", "default_workers"]

#: Seconds a stopped worker is given to end its pair and exit before it is killed.
STOP_GRACE = 10.0
#: Thread pools of the numerical libraries in each worker: one thread, the pool is the
#: parallelism (set for a worker unless the environment says otherwise).
_THREADS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS")

OnResult = Callable[[int, PairResult], None]


def default_workers() -> int:
    """The CPUs this process may run on."""
    if hasattr(os, "sched_getaffinity"):
        return len(os.sched_getaffinity(0))
    return os.cpu_count() or 1


def _serve(conn: Connection, setup: WorkerSetup, initializer: Callable[[], None] | None) -> None:
    """A worker process: set up, then run each pair it is sent until it is sent None (its end:
    looked for along a pair too), or interrupted."""
    try:
        if initializer is not None:
            initializer()
        _work(conn, setup)
    except KeyboardInterrupt:  # a Ctrl-C its run did not keep from it: the run decides
        pass


def _told_to_stop(conn: Connection) -> Callable[[], bool]:
    """Whether the run sent its end while the worker runs a pair (the only message a busy
    worker is sent); a closed pipe (the run killed outright) lets the pair finish."""
    gone = False

    def stopped() -> bool:
        nonlocal gone
        if gone or not conn.poll():
            return False
        try:
            conn.recv()
        except (EOFError, OSError):
            gone = True
            return False
        return True

    return stopped


def _work(conn: Connection, setup: WorkerSetup) -> None:
    try:
        worker = Worker(setup, stopped=_told_to_stop(conn))
    except Exception as exc:  # noqa: BLE001 - told to the run, which stops
        conn.send(("error", f"a worker could not start: {' '.join(str(exc).split())}"))
        return
    conn.send(("ready", None))
    try:
        while True:
            try:
                message = conn.recv()
            except EOFError:  # the run is gone
                return
            if message is None:
                return
            index, item = message
            try:
                result = worker.process(item)
                conn.send(("result", (index, result)))
            except (BrokenPipeError, OSError):
                return
            except Stopped:  # nothing of the pair written
                with contextlib.suppress(OSError):
                    conn.send(("stopped", index))
                return
            except (KeyboardInterrupt, SystemExit):  # a pair already written still gets its row
                written = worker.written(item)
                if written is not None:
                    with contextlib.suppress(OSError):
                        conn.send(("result", (index, written)))
                raise
    finally:
        worker.close()


@contextlib.contextmanager
def _worker_environment(hooks: RunHooks) -> Iterator[None]:
    """For starting a worker: one numerical thread each (unless set), in the caller's
    context for it (:attr:`RunHooks.starting`)."""
    saved = {k: os.environ.get(k) for k in _THREADS}
    for key in _THREADS:
        os.environ.setdefault(key, "1")
    try:
        with hooks.start():
            yield
    finally:
        for key, value in saved.items():
            if value is None:
                os.environ.pop(key, None)
            else:
                os.environ[key] = value


@dataclass
class _Slot:
    process: Any
    conn: Connection
    ready: bool = False
    busy: tuple[int, Item] | None = None


class _Pool:
    """The workers of one run and what each is doing."""

    def __init__(
        self,
        setup: WorkerSetup,
        workers: int,
        on_result: OnResult,
        hooks: RunHooks,
    ) -> None:
        self.context = multiprocessing.get_context("spawn")
        self.setup, self.on_result, self.hooks = setup, on_result, hooks
        self.workers = workers
        self.stopping = False
        self._checker: Worker | None = None
        self.slots: list[_Slot] = []

    def _start(self) -> _Slot:
        parent, child = self.context.Pipe()
        process = self.context.Process(
            target=_serve, args=(child, self.setup, self.hooks.initializer),
            name="synergy-kin batch worker",
        )  # fmt: skip
        with _worker_environment(self.hooks):
            process.start()
        child.close()
        return _Slot(process, parent)

    def written(self, item: Item) -> PairResult | None:
        """The row of ``item`` if its output is complete (checked here, in the run's process)."""
        if self._checker is None:
            self._checker = Worker(self.setup)
        return self._checker.written(item)

    def run(self, queue: deque[tuple[int, Item]]) -> None:
        while len(self.slots) < self.workers:
            self.slots.append(self._start())
        slots = self.slots
        while queue or any(s.busy is not None for s in slots):
            for slot in slots:
                if slot.ready and slot.busy is None and queue:
                    job = queue.popleft()
                    try:
                        slot.conn.send(job)
                        slot.busy = job
                    except OSError:  # it just died: the pair goes to another worker
                        queue.appendleft(job)
            waiting: list[Any] = [s.conn for s in slots] + [s.process.sentinel for s in slots]
            ready = set(wait(waiting))
            for i, slot in enumerate(slots):
                closed = slot.conn in ready and not self._receive(slot)
                if closed or (slot.process.sentinel in ready and not slot.process.is_alive()):
                    slots[i] = self._replace_dead(slot)

    def _replace_dead(self, slot: _Slot) -> _Slot:
        """A worker whose pipe closed or whose process ended: what it said before, then the pair
        it held (its row if it was written, else failed), and a new worker in its place."""
        while slot.conn.poll() and self._receive(slot):  # what it said before it died
            pass
        slot.process.join(STOP_GRACE)
        if slot.process.is_alive():
            slot.process.kill()
            slot.process.join()
        slot.conn.close()
        if not slot.ready:
            raise SynergyKinError(
                f"a worker process exited before it started (exit code {slot.process.exitcode}; "
                "its error is above); a solver defined where a new process cannot import it (an "
                "interactive session) must move to a module, named with --import MODULE "
                "(imports=[...])"
            )
        if slot.busy is not None:
            index, item = slot.busy
            self.on_result(index, self.written(item) or _died(item, slot.process.exitcode))
        return self._start()

    def _receive(self, slot: _Slot) -> bool:
        """Read one message of a worker; False when its pipe is closed."""
        try:
            kind, payload = slot.conn.recv()
        except (EOFError, OSError):
            return False
        if kind == "ready":
            slot.ready = True
        elif kind == "error":
            if not self.stopping:
                raise SynergyKinError(payload)
        elif kind == "stopped":
            slot.busy = None
        else:
            index, result = payload
            slot.busy = None
            self.on_result(index, result)
        return True

    def close(self) -> None:
        """End every worker: each sent its end (a busy one stops its pair); the rows they send
        as they end (a pair written as the run stopped); a worker still there after
        :data:`STOP_GRACE` (or at a second interruption) is killed."""
        self.stopping = True
        for slot in self.slots:
            with contextlib.suppress(OSError):
                slot.conn.send(None)
        try:
            self._drain(time.monotonic() + STOP_GRACE)
        except KeyboardInterrupt:  # again, while stopping: stop now
            self.hooks.heard()
        for slot in self.slots:
            killed = slot.process.is_alive()
            if killed:
                slot.process.kill()
            slot.process.join()
            with contextlib.suppress(Exception):  # a message cut short by the kill: no row
                while slot.conn.poll() and self._receive(slot):
                    pass
            slot.conn.close()
            if killed and slot.busy is not None:  # killed as it wrote the pair: kept if whole
                index, item = slot.busy
                row = self.written(item)
                if row is not None:
                    self.on_result(index, row)

    def _drain(self, deadline: float) -> None:
        """The workers' last messages, until every one has ended or ``deadline``."""
        live = [s for s in self.slots if s.process.is_alive()]
        while live and (left := deadline - time.monotonic()) > 0:
            waiting: list[Any] = [s.conn for s in live] + [s.process.sentinel for s in live]
            ready = set(wait(waiting, timeout=left))
            for slot in live:
                if slot.conn in ready and not self._receive(slot):
                    slot.process.join(left)
            live = [s for s in live if s.process.is_alive()]


def _died(item: Item, code: int | None) -> PairResult:
    how = f"killed by signal {-code}" if code is not None and code < 0 else f"exit code {code}"
    return PairResult(
        recording=item.name,
        robot=item.robot_name,
        status="failed",
        error=(
            f"its worker process died while running it ({how}); nothing of it was kept: rerun "
            "the batch to retry it (a pair that kills its worker again may need more memory)"
        ),
        output=item.output,
        source=str(item.recording),
    )


def run_pool(
    items: Sequence[Item],
    setup: WorkerSetup,
    workers: int,
    on_result: OnResult,
    hooks: RunHooks | None = None,
) -> None:
    """Run ``items`` on ``workers`` local processes; ``on_result(index, row)`` as each ends.

    Parameters
    ----------
    items
        The pairs.
    setup
        What every worker is given.
    workers
        Worker processes (at most one per pair).
    on_result
        Called in this process as each pair ends, with its index in ``items`` and its row.
    hooks
        The caller's part in an interruption, and in each worker's start (see the module
        docstring).

    Raises
    ------
    SynergyKinError
        A worker cannot start (a module of ``setup.imports`` fails in it, or the process dies
        before it is ready).
    KeyboardInterrupt
        The run was interrupted; the workers are stopped first (see the module docstring).
    """
    hooks = hooks or RunHooks()
    pool = _Pool(setup, max(1, min(workers, len(items))), on_result, hooks)
    try:
        pool.run(deque(enumerate(items)))
    except KeyboardInterrupt:
        hooks.heard()  # reached the run that stops: no second one while the workers stop
        raise
    finally:
        pool.close()
