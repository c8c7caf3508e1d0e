"""What the command line prints besides results: errors, warnings, notes, the compile notices,
progress. Every line it prints on stderr starts with ``synergy-kin:``."""

from __future__ import annotations

import contextlib
import os
import sys
import warnings
from collections.abc import Callable, Iterable, Iterator, Sequence
from typing import Any

from synergy_kin.errors import HandWarning, SynergyKinWarning

__all__ = [
    "PREFIX",
    "error",
    "note",
    "WarningLines",
    "warnings_to_stderr",
    "Progress",
    "CompileNotice",
    "start_kernels",
    "kernels_clause",
]

#: The first word of every line the command line prints on stderr.
PREFIX = "synergy-kin:"


def error(message: str) -> None:
    """Print an error as one ``synergy-kin: error:`` line on stderr."""
    print(f"{PREFIX} error: {message}", file=sys.stderr, flush=True)


def note(message: str) -> None:
    """Print a note (a choice made, a compilation) as one ``synergy-kin:`` line on stderr."""
    print(f"{PREFIX} {message}", file=sys.stderr, flush=True)


class WarningLines:
    """The library's warnings as one ``synergy-kin: warning:`` line each, each distinct message
    once (over every block :meth:`caught` records); ``quiet`` drops the hand warnings
    (:class:`~synergy_kin.errors.HandWarning`: meshes not found, a mimic made independent),
    which, like the notes, say what was done for a hand that still works. :attr:`write` prints a
    line (a progress bar replaces it with its own)."""

    def __init__(self, quiet: bool = False) -> None:
        self.quiet = quiet
        self.said: set[str] = set()
        self.write: Callable[[str], None] = lambda line: print(line, file=sys.stderr, flush=True)

    def say(self, messages: Iterable[str], hand: bool) -> None:
        """Say ``messages`` not said yet (none of a hand's when quiet)."""
        if self.quiet and hand:
            return
        for message in messages:
            if message not in self.said:
                self.said.add(message)
                self.write(f"{PREFIX} warning: {message}")

    @contextlib.contextmanager
    def caught(self) -> Iterator[None]:
        """Say the library's warnings of the block once it ends (others go on as warnings)."""
        caught: list[warnings.WarningMessage] = []
        try:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always", SynergyKinWarning)
                yield
        finally:
            # after the recording ends: a warning shown while recording would be recorded again
            for w in caught:
                if issubclass(w.category, SynergyKinWarning):
                    self.say([str(w.message)], issubclass(w.category, HandWarning))
                else:
                    warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)


@contextlib.contextmanager
def warnings_to_stderr(quiet: bool = False) -> Iterator[None]:
    """The library's warnings of the block as :class:`WarningLines` says them."""
    with WarningLines(quiet).caught():
        yield


class Progress:
    """A progress bar (tqdm) on stderr, only when stderr is an interactive terminal and not
    ``quiet``: a log or a pipe gets no bar updates. A context manager; the instance is the
    ``progress(step, total)`` callback of :meth:`synergy_kin.Mapper.run` and
    :meth:`synergy_kin.Retargeter.run`, which also gives ``poll`` (e.g. a background
    compilation's) a look at each call."""

    def __init__(
        self, label: str, quiet: bool = False, poll: Callable[[], object] | None = None
    ) -> None:
        self.label = label
        self.enabled = not quiet and sys.stderr.isatty()
        self._poll = poll
        self._bar: Any = None

    def __enter__(self) -> Progress:
        return self

    def __call__(self, step: int, total: int) -> None:
        if self._poll is not None:
            self._poll()
        if not self.enabled:
            return
        if self._bar is None:
            from tqdm import tqdm

            # shown only once a run has lasted a second (short runs print nothing)
            self._bar = tqdm(total=total, desc=self.label, file=sys.stderr, delay=1.0, leave=False)
        self._bar.update(step - self._bar.n)

    def __exit__(self, *exc: object) -> None:
        if self._bar is not None:
            self._bar.close()


class CompileNotice:
    """Says once per process when numba compiles in it (a kernel the warm-up does not cover),
    unless quiet: on a terminal and in a log alike."""

    def __init__(self) -> None:
        self.registered = self.said = self.quiet = False

    def on_start(self, name: str) -> None:
        """numba starts compiling the kernel ``name``."""
        if not (self.said or self.quiet):
            self.said = True
            note(
                f"compiling {name} and what it calls (numba: a path the warm-up does not cover, "
                "once per install; a few seconds)"
            )

    def listen(self, quiet: bool) -> None:
        """Hear numba's compilations from now on (registered once per process)."""
        self.quiet = quiet
        if self.registered:
            return
        from numba.core import event

        notice = self

        class Listener(event.Listener):
            def on_start(self, ev: event.Event) -> None:
                notice.on_start(getattr(ev.data.get("dispatcher"), "__name__", "a kernel"))

            def on_end(self, ev: event.Event) -> None:
                pass

        event.register("numba:compile", Listener())
        self.registered = True


_NOTICE = CompileNotice()


def start_kernels(groups: Sequence[str], quiet: bool = False) -> Callable[[], object] | None:
    """Get the compiled kernels of ``groups`` going for a run: in a process whose kernels are
    deferred (the ``synergy-kin`` executable on a cold cache), a background compilation of every
    group, unless one runs already (returns its ``poll`` for :class:`Progress`); otherwise compile
    them first in parallel (``SYNERGY_KIN_COMPILE=wait``, or a library caller) or leave numba to
    compile on demand (``lazy``). The command that starts a compilation says so once on stderr,
    unless ``quiet``; so does numba compiling a kernel the warm-up does not cover."""
    from synergy_kin._kernels import jit, warmup

    if jit.is_deferred():
        compilation = warmup.BackgroundCompile(groups, notify=None if quiet else note)

        def poll() -> object:
            was = compilation.compiled
            if compilation.poll() and not was:
                _NOTICE.listen(quiet)
            return None

        if compilation.compiled:
            _NOTICE.listen(quiet)
        return poll
    if os.environ.get("SYNERGY_KIN_COMPILE", "wait") != "lazy" and warmup.is_cold(groups):
        if not quiet:
            note(
                "first run after an install: compiling the per-step kernels (numba, in "
                f"parallel: about {warmup.COMPILE_SECONDS // max(warmup.cpus(), 1)} s here)"
            )
        warmup.precompile(groups=groups)
    _NOTICE.listen(quiet)
    return None


def kernels_clause() -> str:
    """The clause of a run's summary line on how its kernels ran, empty when as machine code
    throughout: a first run after an install ran them (partly) as plain Python, which is why it
    was slower than the runs after it will be."""
    from synergy_kin._kernels import jit

    seconds = jit.python_seconds()
    if seconds is None:
        return ""
    if jit.is_deferred():
        return " (kernels as plain Python, numba's cache not filled yet: slower per step)"
    return f" (kernels as plain Python for the first {seconds:.1f} s, until numba's cache had them)"
