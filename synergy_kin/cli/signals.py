"""The command line's signal handling: interruptions that nothing on the way can swallow.

The library handles no signal: it is told what to do by the hooks this module gives it (an
output's commit checked, :func:`synergy_kin.io.atomic.checked_commits`; a dataset run's
interruption heard and its worker processes set up, :class:`synergy_kin.datasets.hooks.RunHooks`).

A signal's Python handler raises its exception (``KeyboardInterrupt``, ``SystemExit``) at
whatever bytecode the main thread is running, and two kinds of code that a command runs drop
it there: a Python function that C code called back through ctypes (numba's cache loader has
llvmlite call ``ExecutionEngine._raw_object_cache_notify``, several times per kernel; ctypes
prints the exception as "Exception ignored" and goes on), and an import guarded by ``except
BaseException`` (trimesh wraps its optional imports so). Either way the command ran on as if
never interrupted, and wrote its outputs.

So a handler made by :func:`raising` records its signal as pending until the code that stops
the command says it has it (:func:`acknowledge`); a signal still pending a moment later was
swallowed and is sent to the main thread again, and :func:`raise_pending` raises it at once
where an output is about to be committed (the command line hands it to
:func:`synergy_kin.io.atomic.checked_commits`), so an interrupted command never writes.
:func:`quiet_swallowed` keeps ctypes from printing the dropped exception's traceback.

A batch's worker processes are the run's to stop (:mod:`synergy_kin.datasets.pool`): they are
started with SIGINT ignored (:func:`ctrl_c_ignored`: a terminal sends Ctrl-C to every process of
the command, and the run decides), and a SIGTERM sent to one from outside raises ``SystemExit``
where it is (:func:`batch_worker`), so that the pair it was writing leaves nothing behind.
"""

from __future__ import annotations

import contextlib
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterator
from types import FrameType
from typing import Any

__all__ = [
    "INTERRUPTED",
    "SignalExit",
    "raising",
    "acknowledge",
    "raise_pending",
    "quiet_swallowed",
    "signal_of",
    "ctrl_c_ignored",
    "batch_worker",
]

#: Exit code of a command stopped by Ctrl-C (128 + SIGINT), as shells report it.
INTERRUPTED = 130

#: Seconds an interruption may take from its handler to the code that stops the command
#: before it counts as swallowed and is sent again: cleaning up on the way (a temporary
#: directory removed) takes milliseconds.
REDELIVERY_DELAY = 0.25

_lock = threading.Lock()
_pending: dict[int, int] = {}  # signal -> how many times its handler has raised, unacknowledged


class SignalExit(SystemExit):
    """``SystemExit(128 + signum)`` raised by a signal handler, knowing its signal."""

    def __init__(self, signum: int) -> None:
        super().__init__(128 + signum)
        self.signum = int(signum)


def signal_of(exc: BaseException | None) -> int | None:
    """The signal whose handler raised ``exc``: its ``signum`` attribute, SIGINT for a plain
    ``KeyboardInterrupt`` (Python's own handler), else None."""
    signum = getattr(exc, "signum", None)
    if isinstance(signum, int):
        return signum
    if isinstance(exc, KeyboardInterrupt):
        return int(signal.SIGINT)
    return None


def _send_again(signum: int, raised: int) -> None:
    time.sleep(REDELIVERY_DELAY)
    with _lock:
        if _pending.get(signum) != raised:  # acknowledged, or raised again since
            return
    signal.pthread_kill(threading.main_thread().ident or 0, signum)


def raising(
    make: Callable[[int], BaseException],
) -> Callable[[int, FrameType | None], None]:
    """A signal handler that raises ``make(signum)`` and keeps the signal pending until
    :func:`acknowledge` (sending it again should the exception be swallowed)."""

    def handler(signum: int, frame: FrameType | None) -> None:
        with _lock:
            raised = _pending[signum] = _pending.get(signum, 0) + 1
        threading.Thread(
            target=_send_again, args=(signum, raised), daemon=True, name="synergy-kin signal"
        ).start()
        raise make(signum)

    return handler


def acknowledge() -> None:
    """Say that the interruption in flight has reached the code that stops the command."""
    with _lock:
        _pending.clear()


def raise_pending() -> None:
    """Raise now an interruption that was swallowed (its handler runs again, here)."""
    with _lock:
        pending = sorted(_pending)
        _pending.clear()
    for signum in pending:
        signal.raise_signal(signum)


def _hook(previous: Any) -> Any:
    def hook(unraisable: Any) -> None:
        if signal_of(unraisable.exc_value) is None:
            previous(unraisable)

    hook.quiet_signals = True  # type: ignore[attr-defined]
    return hook


def quiet_swallowed() -> None:
    """Print nothing for an interruption that a C callback drops (it is sent again); every
    other unraisable exception goes to the hook before (idempotent)."""
    if not getattr(sys.unraisablehook, "quiet_signals", False):
        sys.unraisablehook = _hook(sys.unraisablehook)


@contextlib.contextmanager
def ctrl_c_ignored() -> Iterator[None]:
    """SIGINT ignored while the block runs (in the main thread; elsewhere nothing changes): a
    process started in it inherits that from its first instruction, before it could set a
    handler of its own."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        if previous is not None:  # None: set outside Python, nothing to put back
            signal.signal(signal.SIGINT, previous)


def _exit_now(signum: int, frame: FrameType | None) -> None:
    raise SignalExit(signum)


def batch_worker() -> None:
    """Set up a worker process of a batch (called first in it): a SIGTERM sent to it from
    outside (a service manager stopping the whole group) raises :class:`SignalExit` where it is,
    so that a pair's temporary directory is removed on the way; it is raised once (the run,
    which stops its workers itself, kills one that lingers), and dropped by a C callback without
    a traceback."""
    quiet_swallowed()
    signal.signal(signal.SIGTERM, _exit_now)
