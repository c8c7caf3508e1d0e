"""The ``synergy-kin`` command: :func:`main` (parse the arguments, run the command, print an
error as one line with exit code 2, an interruption with 130) and :func:`entry`, the executable.

It imports the parser only when it runs: the parser imports the commands, and they the kernels,
not before :func:`entry` can defer them.
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys
import threading
from collections.abc import Iterator, Sequence

from synergy_kin.cli.signals import INTERRUPTED
from synergy_kin.errors import SynergyKinError

__all__ = ["main", "entry"]


def _interrupted(exc: BaseException) -> bool:
    """Whether ``exc`` is, or was raised while handling, a KeyboardInterrupt (numba's compiled
    code turns one raised inside it into a SystemError)."""
    seen: set[int] = set()
    while exc is not None and id(exc) not in seen:
        if isinstance(exc, KeyboardInterrupt):
            return True
        seen.add(id(exc))
        exc = exc.__cause__ or exc.__context__  # type: ignore[assignment]
    return False


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``synergy-kin``; returns the exit code."""
    from synergy_kin.cli.signals import raise_pending
    from synergy_kin.io.atomic import checked_commits

    # an interruption swallowed on its way stops the command before any output is committed
    with _ctrl_c_cannot_be_swallowed(), checked_commits(raise_pending):
        return _run(argv)


@contextlib.contextmanager
def _ctrl_c_cannot_be_swallowed() -> Iterator[None]:
    """Ctrl-C through :func:`synergy_kin.cli.signals.raising` (the command's own handler, put
    back after it): swallowed on the way (a C callback, a guarded import), it arrives again."""
    from synergy_kin.cli import signals

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    signals.quiet_swallowed()
    previous = signal.signal(signal.SIGINT, signals.raising(lambda signum: KeyboardInterrupt()))
    try:
        yield
    finally:
        if previous is not None:  # None: set outside Python, nothing to put back
            signal.signal(signal.SIGINT, previous)


def _run(argv: Sequence[str] | None) -> int:
    from synergy_kin.cli.console import error
    from synergy_kin.cli.signals import acknowledge

    try:
        from synergy_kin.cli.parser import build_parser

        try:
            args = build_parser().parse_args(argv)
        except SystemExit as exc:  # --help, or a usage error already printed on one line
            return int(exc.code or 0)
        return int(args.func(args))
    except SynergyKinError as exc:
        error(str(exc))
        return 2
    except BrokenPipeError:  # output piped into head & co.: stop quietly
        sys.stderr.close()
        return 0
    except (KeyboardInterrupt, SystemError) as exc:
        if not _interrupted(exc):
            raise
        acknowledge()
        error("interrupted; nothing was written (outputs are replaced only by a finished run)")
        return INTERRUPTED


def entry() -> int:
    """The ``synergy-kin`` executable: :func:`main` in a process whose compiled kernels are
    deferred while numba's cache lacks them (:func:`synergy_kin._kernels.warmup.defer_if_cold`),
    so that a first run after an install starts at once while they compile in the background,
    and later runs call the machine code directly (``SYNERGY_KIN_COMPILE=wait`` compiles
    them first, in parallel; ``lazy`` leaves numba to compile each on first use)."""
    if os.environ.get("SYNERGY_KIN_COMPILE", "background") == "background":
        from synergy_kin._kernels import warmup

        warmup.defer_if_cold()
    code = main()
    if code == INTERRUPTED:
        # said and cleaned up already: leave now, before a finaliser that a second signal (or
        # a C extension that saw the first) could turn into a death by SIGINT
        sys.stderr.flush()
        sys.stdout.flush()
        os._exit(code)
    return code
