"""What the command line prints besides results: warnings, the compile notice, progress."""

from __future__ import annotations

import contextlib
import sys
import time
import warnings
from collections.abc import Iterator

from numba.core import event as numba_event

from synergy_kin.errors import SynergyKinWarning

__all__ = ["warnings_to_stderr", "Progress", "announce_compilation", "CompileNotice"]


@contextlib.contextmanager
def warnings_to_stderr() -> Iterator[None]:
    """Print the library's warnings as one ``synergy-kin: warning:`` line each."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", SynergyKinWarning)
        try:
            yield
        finally:
            for w in caught:
                if issubclass(w.category, SynergyKinWarning):
                    print(f"synergy-kin: warning: {w.message}", file=sys.stderr)
                else:
                    warnings.showwarning(w.message, w.category, w.filename, w.lineno)


class Progress:
    """A progress bar on stderr, shown only once a run has taken more than a second."""

    def __init__(self, label: str, delay: float = 1.0) -> None:
        self.label, self.delay, self.start, self.shown = label, delay, time.perf_counter(), False

    def __call__(self, step: int, total: int) -> None:
        if time.perf_counter() - self.start < self.delay:
            return
        if step < total and step % max(1, total // 100):
            return
        done = int(30 * step / total)
        sys.stderr.write(f"\r{self.label} [{'#' * done}{'.' * (30 - done)}] {step}/{total}")
        self.shown = True
        if step == total:
            sys.stderr.write("\n")
        sys.stderr.flush()


class CompileNotice(numba_event.Listener):
    """Tells a terminal once that numba is compiling: the first run after an install is otherwise
    a silent minute (later runs load the cached machine code and never compile)."""

    def __init__(self) -> None:
        self.registered = self.said = False

    def on_start(self, event: numba_event.Event) -> None:
        if not self.said and sys.stderr.isatty():
            self.said = True
            print(
                "synergy-kin: compiling the per-step kernels (first run after an install or "
                "update; later runs load them from numba's cache)",
                file=sys.stderr,
                flush=True,
            )

    def on_end(self, event: numba_event.Event) -> None:
        pass


_NOTICE = CompileNotice()


def announce_compilation() -> None:
    """Register the compile notice (once per process)."""
    if not _NOTICE.registered:
        _NOTICE.registered = True
        numba_event.register("numba:compile", _NOTICE)
