"""How a caller's own handling of interruptions takes part in a dataset run.

A run handles no signal. It is interrupted by a ``KeyboardInterrupt`` raised in its process
(Ctrl-C, or whatever the caller's handlers raise), stops its workers itself
(:mod:`synergy_kin.datasets.pool`: a stop they watch for, then a kill for one that lingers), and
keeps every pair that finished. What a caller with signal handlers of its own needs of it (the
command line, :mod:`synergy_kin.cli.signals`) it passes in as these hooks; a script needs none.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable
from contextlib import AbstractContextManager
from dataclasses import dataclass

__all__ = ["RunHooks"]


@dataclass(frozen=True)
class RunHooks:
    """What a run calls at the points where a caller's interruption handling takes part.

    Attributes
    ----------
    interrupted
        Called in the run's process as soon as the run catches an interruption, and again for
        one that comes while it stops: e.g. to say that it was heard (a handler that would send
        it again otherwise).
    starting
        Entered in the run's process around the start of each local worker process: what the
        process inherits from its first instruction (the command line ignores SIGINT there, so
        that a terminal's Ctrl-C, sent to every process of the command, reaches the run alone).
    initializer
        Called first in each local worker process; it must pickle (a module's function): e.g.
        how the process answers a signal sent to it from outside.
    """

    interrupted: Callable[[], None] | None = None
    starting: Callable[[], AbstractContextManager[object]] | None = None
    initializer: Callable[[], None] | None = None

    def heard(self) -> None:
        """Call :attr:`interrupted`, if given."""
        if self.interrupted is not None:
            self.interrupted()

    def start(self) -> AbstractContextManager[object]:
        """The context :attr:`starting` gives, or one that does nothing."""
        return self.starting() if self.starting is not None else contextlib.nullcontext()
