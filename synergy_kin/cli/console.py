"""What the command line prints besides results: warnings, the compile notice, progress."""

from __future__ import annotations

import contextlib
import sys
import warnings
from collections.abc import Iterator

from numba.core import event as numba_event
from tqdm import tqdm

from synergy_kin.errors import HandWarning, SynergyKinWarning

__all__ = ["warnings_to_stderr", "Progress", "announce_compilation", "CompileNotice"]


@contextlib.contextmanager
def warnings_to_stderr(quiet: bool = False) -> Iterator[None]:
    """Print the library's warnings as one ``synergy-kin: warning:`` line each; ``quiet`` drops
    the hand warnings (:class:`~synergy_kin.errors.HandWarning`: meshes not found, a mimic made
    independent), which, like the notes, say what was done for a hand that still works."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", SynergyKinWarning)
        try:
            yield
        finally:
            for w in caught:
                if quiet and issubclass(w.category, HandWarning):
                    continue
                if issubclass(w.category, SynergyKinWarning):
                    print(f"synergy-kin: warning: {w.message}", file=sys.stderr)
                else:
                    warnings.showwarning(w.message, w.category, w.filename, w.lineno)


class Progress:
    """A progress bar (tqdm) on stderr, only when stderr is an interactive terminal and not
    ``quiet``: a log or a pipe gets no bar updates. A context manager; the instance is the
    ``progress(step, total)`` callback of :meth:`synergy_kin.Mapper.run`."""

    def __init__(self, label: str, quiet: bool = False) -> None:
        self.label = label
        self.enabled = not quiet and sys.stderr.isatty()
        self._bar: tqdm | None = None

    def __enter__(self) -> Progress:
        return self

    def __call__(self, step: int, total: int) -> None:
        if not self.enabled:
            return
        if self._bar is None:
            # shown only once a run has lasted a second (short runs print nothing)
            self._bar = tqdm(total=total, desc=self.label, file=sys.stderr, delay=1.0, leave=False)
        self._bar.update(step - self._bar.n)

    def __exit__(self, *exc: object) -> None:
        if self._bar is not None:
            self._bar.close()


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
