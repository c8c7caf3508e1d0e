"""The first run after an install: the kernels compiled ahead, or in the background, from the
calls the kernel modules declare (:func:`synergy_kin._kernels.jit.calls`).

Numba compiles a kernel at its first call and caches the machine code on disk, where later
processes load it in a fraction of a second. Compiling every kernel a run needs takes tens of
seconds, once per install (or per ``NUMBA_CACHE_DIR``). Two ways keep that off a run's path:

- :func:`precompile` compiles the kernels of some runs now, in parallel processes (for a
  downstream CI, a dataset's pool, or a control loop that must not start slow);
- :class:`BackgroundCompile` is the command line's way: while a detached, low-priority process
  fills the cache for every run, the command goes on with the same kernels as plain Python
  (deferred by :func:`defer_if_cold`) and switches to the machine code once its run's are there.

Each kernel is called with the example arguments its module declares, of the types a run
passes, so the signatures compiled are the ones a run asks for (``tests/test_warmup.py`` checks
that a mapping or a retargeting after the warm-up compiles nothing). Nothing here imports the
layers above the kernels. What the cache holds is this module's own stamps
(:mod:`synergy_kin._kernels.cache`).
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import os
import pkgutil
import subprocess
import sys
import time
from collections.abc import Callable, Sequence
from typing import IO

from synergy_kin._kernels import cache, jit

__all__ = [
    "GROUPS",
    "MAPPING",
    "RETARGETING",
    "COMPILE_SECONDS",
    "cpus",
    "is_cold",
    "defer_if_cold",
    "declarations",
    "compile_declared",
    "precompile",
    "BackgroundCompile",
]

#: The groups of kernels compiled together: the runs whose calls the kernel modules declare.
GROUPS: tuple[str, ...] = jit.RUNS
#: The groups a mapping run needs, and a retargeting run.
MAPPING: tuple[str, ...] = ("mapping",)
RETARGETING: tuple[str, ...] = ("retargeting",)
#: About how long one core takes to compile every group [s] (``scripts/bench_first_run.py``),
#: for the notice of a first run.
COMPILE_SECONDS = 40

#: This package, and this module by name (``__name__`` is ``__main__`` in a worker).
_PACKAGE = jit.__name__.rsplit(".", 1)[0]
_MODULE = f"{_PACKAGE}.warmup"
#: The modules of this package that hold no kernels.
_NOT_KERNELS = frozenset({"cache", "jit", "layout", "samples", "warmup"})


def _check_groups(groups: Sequence[str]) -> None:
    unknown = [g for g in groups if g not in GROUPS]
    if unknown or isinstance(groups, str):
        raise ValueError(f"unknown kernel groups {unknown or groups}; choose from {GROUPS}")


def cpus() -> int:
    """The CPUs this process may run on."""
    if hasattr(os, "sched_getaffinity"):  # Linux: the affinity mask, not the machine's count
        return len(os.sched_getaffinity(0))
    return os.cpu_count() or 1


def is_cold(groups: Sequence[str] = MAPPING) -> bool:
    """Whether the kernels of ``groups`` may be missing from numba's cache (no stamp of the
    current kernels). False when that cannot be told (no writable cache folder): then nothing is
    done ahead and numba compiles on demand as usual."""
    _check_groups(groups)
    return any(cache.is_marked(g) is False for g in groups)


def defer_if_cold() -> bool:
    """Defer the kernels (:func:`synergy_kin._kernels.jit.defer`) if any group is cold, before
    any kernel module is imported: the command line's first runs go on as plain Python while the
    cache fills, and every later run calls numba's dispatchers directly. Returns whether they
    are deferred."""
    return jit.defer() if is_cold(GROUPS) else jit.is_deferred()


def _kernel_modules() -> list[str]:
    here = sys.modules[_PACKAGE].__path__
    names = [m.name for m in pkgutil.iter_modules(here)]
    return [f"{_PACKAGE}.{name}" for name in names if name not in _NOT_KERNELS]


def declarations(groups: Sequence[str] = GROUPS) -> list[jit.Calls]:
    """The calls the kernel modules declare for ``groups`` (importing every kernel module)."""
    _check_groups(groups)
    for name in _kernel_modules():
        importlib.import_module(name)
    return jit.declared(groups)


def compile_declared(declared: Sequence[jit.Calls]) -> None:
    """Make each declared call: numba compiles the kernels for their types, or loads them from
    its cache (in a deferred process, :func:`precompile` switches to the machine code first)."""
    for call in declared:
        for args in call.examples():
            call.kernel(*args)


def _by_module(declared: Sequence[jit.Calls], n: int) -> list[list[str]]:
    """The kernel modules of ``declared`` dealt into at most ``n`` chunks of about equal compile
    time, the longest first: a module's is about the size of the bytecode its calls compile
    (each call's kernel and every kernel it reaches), which numba takes in proportion."""
    weights: dict[str, int] = {}
    for call in declared:
        size = sum(len(k.py_func.__code__.co_code) for k in jit.reach(call.kernel))
        weights[call.module] = weights.get(call.module, 0) + size
    chunks: list[list[str]] = [[] for _ in range(max(1, min(n, len(weights))))]
    loads = [0] * len(chunks)
    for module in sorted(weights, key=lambda m: -weights[m]):
        least = loads.index(min(loads))
        chunks[least].append(module)
        loads[least] += weights[module]
    return chunks


def _worker(
    argv: Sequence[str], *, background: bool = False, lock: IO[str] | None = None
) -> subprocess.Popen[bytes]:
    """A fresh interpreter running :func:`_main` (not multiprocessing, which would re-run the
    caller's main script); ``background``: detached from the caller's session (a Ctrl-C of the
    command does not stop it), inheriting the compile lock when given."""
    fds = () if lock is None else (lock.fileno(),)
    lock_arg = [] if lock is None else ["--lock-fd", str(lock.fileno())]
    return subprocess.Popen(
        [sys.executable, "-m", _MODULE, *lock_arg, *argv],
        stdin=subprocess.DEVNULL,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=background,
        pass_fds=fds,
    )


def precompile(processes: int | None = None, groups: Sequence[str] = MAPPING) -> bool:
    """Compile the kernels of ``groups`` (:data:`MAPPING` by default, :data:`RETARGETING` for a
    retargeting run) now if the cache is cold, in parallel processes (at most ``processes``,
    default: the CPUs available), then stamp them cached.

    Returns whether anything was compiled. A worker that fails is ignored: what it missed
    compiles here afterwards. ``SYNERGY_KIN_PRECOMPILE=0`` in the environment turns this off.
    A process whose kernels are deferred (the command line's) switches to the machine code.
    """
    _check_groups(groups)
    if os.environ.get("SYNERGY_KIN_PRECOMPILE", "1") == "0" or not is_cold(groups):
        if jit.is_deferred() and not is_cold(groups):
            jit.use_compiled()
        return False
    jit.use_compiled()  # the machine code from here on, compiled here or loaded from the cache
    declared = declarations(groups)
    chunks = _by_module(declared, processes or cpus())
    started = [_worker(["--groups", ",".join(groups), *chunk]) for chunk in chunks[1:]]
    try:
        compile_declared([c for c in declared if c.module in chunks[0]])
    finally:
        for proc in started:
            proc.wait()
    # The workers' machine code loads here (as the run's first calls would load it anyway), and
    # anything a worker missed compiles: only then is the cache known to hold every call.
    compile_declared(declared)
    for group in groups:
        cache.mark(group)
    return True


class BackgroundCompile:
    """Fill numba's cache for every group in a detached, low-priority process (``groups`` first)
    while this process runs its kernels as plain Python; :meth:`poll` switches to the machine
    code once the cache holds ``groups``.

    Use it in a process whose kernels are deferred (:func:`defer_if_cold`). Starting it where
    ``groups`` are cached switches at once; where the cache cannot be told the kernels are not
    deferred. One background compilation runs at a time per cache (a lock next to the stamps):
    while one runs, a command started meanwhile starts none and says nothing (the first one
    said it), and polls the cache as well.

    Parameters
    ----------
    groups
        The kernel groups the run needs (:data:`MAPPING`, :data:`RETARGETING`).
    notify
        Called once with a one-line message when this process starts a compilation (what, why,
        how long).
    """

    #: Seconds between two looks at the cache.
    POLL_INTERVAL = 0.5

    def __init__(
        self, groups: Sequence[str] = MAPPING, notify: Callable[[str], None] | None = None
    ) -> None:
        _check_groups(groups)
        self.groups = tuple(groups)
        self.started = False
        self._next = 0.0
        if not jit.is_deferred():
            return
        if not is_cold(self.groups):
            jit.use_compiled()  # this run's kernels are cached (the others may not be yet)
        if not is_cold(GROUPS) or os.environ.get("SYNERGY_KIN_PRECOMPILE", "1") == "0":
            return  # nothing to fill, or not wanted (then the kernels stay Python)
        with cache.compile_lock() as lock:
            if not lock.mine:
                return  # another process is compiling: poll its stamps
            order = [*self.groups, *(g for g in GROUPS if g not in self.groups)]
            _worker(["--background", "--groups", ",".join(order)], background=True,
                    lock=lock.handle)  # fmt: skip
        self.started = True
        if notify is not None and jit.is_deferred():  # said by the run it slows down
            notify(
                "first run after an install: compiling the per-step kernels for later runs in "
                f"the background (numba, about {COMPILE_SECONDS} s of one core); until then "
                "they run as plain Python (the same results, slower per step)"
            )

    @property
    def compiled(self) -> bool:
        """Whether the kernels run as machine code now."""
        return not jit.is_deferred()

    def poll(self) -> bool:
        """Switch to the machine code if the cache holds ``groups`` now (a look at most every
        :attr:`POLL_INTERVAL` s); returns :attr:`compiled`."""
        if jit.is_deferred():
            now = time.monotonic()
            if now >= self._next:
                self._next = now + self.POLL_INTERVAL
                if not is_cold(self.groups):
                    jit.use_compiled(after_python=True)
        return self.compiled


def _background(groups: Sequence[str]) -> None:
    """The detached worker: at low priority, each cold group in turn (the asking run's first),
    so that the command that started it switches as soon as its own kernels are in."""
    with contextlib.suppress(OSError):
        os.nice(10)
    for group in groups:
        if is_cold((group,)):
            precompile(processes=max(cpus() - 1, 1), groups=(group,))


def _main(argv: Sequence[str]) -> int:
    """A worker: ``python -m synergy_kin._kernels.warmup [--background] [--lock-fd N]
    --groups G[,G...] [MODULE...]`` (the modules' calls only, for a parallel precompile)."""
    parser = argparse.ArgumentParser(prog=f"python -m {_MODULE}")
    parser.add_argument("--background", action="store_true")
    parser.add_argument("--lock-fd", type=int, help="the compile lock, held by inheritance")
    parser.add_argument("--groups", required=True)
    parser.add_argument("modules", nargs="*")
    args = parser.parse_args(argv)
    groups = args.groups.split(",")
    if not args.background:
        compile_declared([c for c in declarations(groups) if c.module in args.modules])
        return 0
    if args.lock_fd is not None:  # inherited from the command that started this worker
        _background(groups)
        return 0
    with cache.compile_lock() as lock:
        if lock.mine:
            _background(groups)
    return 0


if __name__ == "__main__":
    sys.exit(_main(sys.argv[1:]))
