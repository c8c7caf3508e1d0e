"""The local backend of a dataset run: a pool of worker processes on this machine.

Each worker is a fresh (spawned) Python process holding one :class:`~synergy_kin.datasets.worker.
Worker` for the whole run; it is handed one pair at a time over its own pipe and answers with the
pair's row. The pool starts no process per pair and compiles nothing: the run fills numba's cache
before the workers start (:func:`synergy_kin.warmup.precompile`), and each worker loads it.

What an interruption does:

- a worker that dies (killed, out of memory) is seen at once (its process's sentinel); the pair
  it was running is a ``failed`` row saying so, and a new worker takes its place;
- Ctrl-C or SIGTERM of the run stops it: the workers are sent SIGTERM, which ends a pair's write
  before its swap (its temporary directory removed, :func:`synergy_kin.io.atomic.
  atomic_directory`), so every pair is either complete or absent. The workers ignore SIGINT (a
  terminal sends it to every process of the command): the run decides;
- a run killed outright leaves its workers to finish the pair they hold, then find their pipe
  closed and exit.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import signal
import threading
from collections import deque
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from multiprocessing.connection import Connection, wait
from typing import Any

from synergy_kin._signals import SignalExit, acknowledge, quiet_swallowed, raising
from synergy_kin.datasets.items import Item
from synergy_kin.datasets.setup import WorkerSetup
from synergy_kin.datasets.summary import PairResult
from synergy_kin.errors import SynergyKinError

__all__ = ["run_pool", "default_workers"]

#: Seconds a stopped worker is given to exit before it is killed.
STOP_GRACE = 10.0
#: Thread pools of the numerical libraries in each worker: one thread, the pool is the
#: parallelism (set for a worker unless the environment says otherwise).
_THREADS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS")


def default_workers() -> int:
    """The CPUs this process may run on."""
    if hasattr(os, "sched_getaffinity"):
        return len(os.sched_getaffinity(0))
    return os.cpu_count() or 1


def _serve(conn: Connection, setup: WorkerSetup) -> None:
    """A worker process: set up, then run each pair it is sent until it is sent None."""
    quiet_swallowed()
    signal.signal(signal.SIGTERM, raising(SignalExit))
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        _work(conn, setup)
    except SystemExit:
        acknowledge()  # stopped (a pair's temporary directory already gone): now exit
        raise


def _work(conn: Connection, setup: WorkerSetup) -> None:
    from synergy_kin.datasets.worker import Worker

    try:
        worker = Worker(setup)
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
            except SystemExit:  # stopped: a pair already written (or sent) still gets its row
                acknowledge()
                written = worker.written(item)
                if written is not None:
                    with contextlib.suppress(OSError):
                        conn.send(("result", (index, written)))
                raise
    finally:
        worker.close()


@contextlib.contextmanager
def _worker_environment() -> Iterator[None]:
    """For starting a worker: one numerical thread each (unless set), and SIGINT ignored (the
    worker inherits it from its very start, before it can set its own)."""
    saved = {k: os.environ.get(k) for k in _THREADS}
    for key in _THREADS:
        os.environ.setdefault(key, "1")
    main = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN) if main else None
    try:
        yield
    finally:
        if main:
            signal.signal(signal.SIGINT, previous)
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


def _start(context: Any, setup: WorkerSetup) -> _Slot:
    parent, child = context.Pipe()
    process = context.Process(target=_serve, args=(child, setup), name="synergy-kin batch worker")
    with _worker_environment():
        process.start()
    child.close()
    return _Slot(process, parent)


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


def _stop(slots: Sequence[_Slot], on_result: Callable[[int, PairResult], None]) -> None:
    """End every worker: None to the idle ones, SIGTERM to the busy ones; kill what lingers;
    then the results they sent before they ended (a pair written as the run stopped)."""
    for slot in slots:
        if not slot.process.is_alive():
            continue
        if slot.busy is None and slot.ready:
            with contextlib.suppress(OSError):
                slot.conn.send(None)
        else:
            slot.process.terminate()
    for slot in slots:
        slot.process.join(STOP_GRACE)
        if slot.process.is_alive():
            slot.process.kill()
            slot.process.join()
        with contextlib.suppress(Exception):  # a message cut short by the kill: no row
            while slot.busy is not None and slot.conn.poll() and _receive(slot, on_result):
                pass
        slot.conn.close()


def run_pool(
    items: Sequence[Item],
    setup: WorkerSetup,
    workers: int,
    on_result: Callable[[int, PairResult], None],
) -> None:
    """Run ``items`` on ``workers`` local processes; ``on_result(index, row)`` as each ends.

    Raises
    ------
    SynergyKinError
        A worker cannot start (a module of ``setup.imports`` fails in it, or the process dies
        before it is ready).
    KeyboardInterrupt
        The run was interrupted; the workers are stopped first (see the module docstring).
    """
    context = multiprocessing.get_context("spawn")
    queue = deque(enumerate(items))
    slots = [_start(context, setup) for _ in range(max(1, min(workers, len(items))))]
    try:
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
                closed = slot.conn in ready and not _receive(slot, on_result)
                if closed or (slot.process.sentinel in ready and not slot.process.is_alive()):
                    slots[i] = _replace_dead(context, setup, slot, on_result)
    except KeyboardInterrupt:
        acknowledge()  # reached the run that stops: no second one while the workers stop
        raise
    finally:
        _stop(slots, on_result)


def _replace_dead(
    context: Any, setup: WorkerSetup, slot: _Slot, on_result: Callable[[int, PairResult], None]
) -> _Slot:
    """A worker whose pipe closed or whose process ended: what it said before, then the pair it
    held as failed, and a new worker in its place."""
    while slot.conn.poll() and _receive(slot, on_result):  # what it said before it died
        pass
    slot.process.join(STOP_GRACE)
    if slot.process.is_alive():
        slot.process.kill()
        slot.process.join()
    slot.conn.close()
    if not slot.ready:
        raise SynergyKinError(
            f"a worker process exited before it started (exit code {slot.process.exitcode}; its "
            "error is above); a solver defined where a new process cannot import it (an "
            "interactive session) must move to a module, named with --import MODULE "
            "(imports=[...])"
        )
    if slot.busy is not None:
        index, item = slot.busy
        on_result(index, _died(item, slot.process.exitcode))
    return _start(context, setup)


def _receive(slot: _Slot, on_result: Callable[[int, PairResult], None]) -> bool:
    """Read one message of a worker; False when its pipe is closed."""
    try:
        kind, payload = slot.conn.recv()
    except (EOFError, OSError):
        return False
    if kind == "ready":
        slot.ready = True
    elif kind == "error":
        raise SynergyKinError(payload)
    else:
        index, result = payload
        slot.busy = None
        on_result(index, result)
    return True
