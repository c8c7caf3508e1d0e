"""How the compiled numerics run: numba's machine code, or the same functions as plain Python
until that code is cached; and the calls a run makes to them, declared next to the kernels.

Every kernel is a plain Python function decorated with :func:`kernel`. In a normal process the
decorator returns numba's dispatcher itself (``njit(cache=True)``), which callers call directly:
a kernel compiles at its first call and its machine code is cached on disk, where later
processes load it. Compiling costs tens of seconds the first time after an install, so a command
line process may call :func:`defer` before any kernel module is imported: each kernel is then a
:class:`DeferredKernel`, a thin indirection that runs the Python function (numba is not even
imported) until :func:`use_compiled` points it at numba's dispatcher, e.g. once
:mod:`synergy_kin._kernels.warmup` has filled the cache in a background process. No module's
namespace changes: whoever holds a kernel (``from synergy_kin._kernels.tracking import
usable_points``) or its module (``kernels.dls(...)``) calls the same object before and after.
A compiled kernel that calls another one sees, through the indirection, the callee's dispatcher
(numba's typing is told so by ``typeof_impl``, its public extension API).

The Python functions compute what the machine code computes: the same operations on the same
float64 values, with every domain made explicit in the kernels themselves (a square root of what
rounding may leave negative is written ``sqrt(max(x, 0.0))``, or with the NaN numba would give,
whichever its callers expect), so no module of this package needs numba's ``math``.

Each kernel module also declares, with :func:`calls`, the calls a mapping or a retargeting run
makes to its kernels from Python: example arguments of the types those calls pass (dtype, number
of dimensions, C or Fortran order, read-only where the caller's arrays are). The warm-up compiles
from these declarations alone; ``tests/test_warmup.py`` checks that a real run compiles nothing
more.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable
from typing import Any, NamedTuple, TypeVar

__all__ = [
    "RUNS",
    "DeferredKernel",
    "kernel",
    "calls",
    "Examples",
    "Calls",
    "declared",
    "defer",
    "is_deferred",
    "use_compiled",
    "kernels",
    "reach",
    "python_seconds",
    "describe",
]

F = TypeVar("F", bound=Callable[..., Any])

#: Argument tuples of calls to a kernel (:func:`calls`).
Examples = list[tuple[Any, ...]]
#: The runs whose calls the kernel modules declare (:func:`calls`).
RUNS: tuple[str, ...] = ("mapping", "retargeting")

#: Every kernel (numba's dispatcher, or a :class:`DeferredKernel`), by ``module:qualname``.
_KERNELS: dict[str, Any] = {}
#: Every declaration of calls, in the order the modules made them.
_CALLS: list[Calls] = []
#: Whether kernels are deferred (plain Python) rather than compiled.
_deferred = False
#: When they were deferred, and switched to machine code [s, monotonic clock].
_deferred_at: float | None = None
_compiled_at: float | None = None


def _key(func: Callable[..., Any]) -> str:
    return f"{func.__module__}:{func.__qualname__}"


def _dispatcher(func: Callable[..., Any]) -> Any:
    from numba import njit

    return njit(cache=True)(func)


class DeferredKernel:
    """A kernel of a deferred process: calls its Python function (:attr:`py_func`, as numba's
    dispatcher names it) until :func:`use_compiled` gives it numba's dispatcher, then that.

    Only the command line's first run after an install makes these; elsewhere a kernel is the
    dispatcher itself, without this extra call.
    """

    def __init__(self, func: Callable[..., Any]) -> None:
        self.py_func = func
        self.target: Callable[..., Any] = func
        self.__name__ = func.__name__
        self.__qualname__ = func.__qualname__
        self.__module__ = func.__module__
        self.__doc__ = func.__doc__
        self.__wrapped__ = func

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        return self.target(*args, **kwargs)

    @property
    def compiled(self) -> bool:
        """Whether calls run numba's machine code now."""
        return self.target is not self.py_func

    def __repr__(self) -> str:
        how = "compiled" if self.compiled else "plain Python"
        return f"<kernel {self.__module__}.{self.__qualname__} ({how})>"


def kernel(func: F) -> F:
    """Decorator of a compiled kernel: numba's cached dispatcher, or (after :func:`defer`) a
    :class:`DeferredKernel` running the function itself until :func:`use_compiled`."""
    made: Any = DeferredKernel(func) if _deferred else _dispatcher(func)
    _KERNELS[_key(func)] = made
    typed: F = made
    return typed


class Calls(NamedTuple):
    """The calls a run makes to one kernel (:func:`calls`)."""

    #: The kernel called (a dispatcher or a :class:`DeferredKernel`).
    kernel: Any
    #: Makes the argument tuples, fresh at each call (a kernel may write into one).
    examples: Callable[[], Examples]
    #: The runs that make these calls (of :data:`RUNS`).
    runs: tuple[str, ...]
    #: The kernel's module (``synergy_kin._kernels.NAME``).
    module: str


def calls(
    target: Any, *, runs: Iterable[str] = RUNS
) -> Callable[[Callable[[], Examples]], Callable[[], Examples]]:
    """Declare the calls ``runs`` make to the kernel ``target``: the decorated function returns
    argument tuples of the types they pass (its docstring names the call sites). Compiling the
    kernel for them compiles what those runs need of it, callees included."""
    wanted = tuple(runs)
    unknown = [r for r in wanted if r not in RUNS]
    if unknown or not wanted:
        raise ValueError(f"unknown runs {unknown or wanted}; choose from {', '.join(RUNS)}")

    def register(examples: Callable[[], Examples]) -> Callable[[], Examples]:
        _CALLS.append(Calls(target, examples, wanted, target.__module__))
        return examples

    return register


def declared(runs: Iterable[str] = RUNS) -> list[Calls]:
    """The declared calls of ``runs``, of the kernel modules imported so far."""
    wanted = set(runs)
    return [c for c in _CALLS if wanted.intersection(c.runs)]


def defer() -> bool:
    """Run the kernels as plain Python until :func:`use_compiled`. Only a process that has not
    yet imported a kernel can defer them; returns whether they are deferred."""
    global _deferred, _deferred_at
    if not _KERNELS:
        _deferred, _deferred_at = True, time.monotonic()
    return _deferred


def is_deferred() -> bool:
    """Whether the kernels run as plain Python now."""
    return _deferred


def kernels() -> dict[str, Callable[..., Any]]:
    """Every kernel's Python function (its ``py_func``), by ``module:qualname``."""
    return {name: k.py_func for name, k in _KERNELS.items()}


def reach(target: Any) -> list[Any]:
    """The kernel ``target`` and every kernel it calls, directly or through others (what numba
    compiles for a call of it: their bytecode's size is a fair measure of how long)."""
    known = {id(k) for k in _KERNELS.values()}
    found: dict[int, Any] = {}
    todo = [target]
    while todo:
        k = todo.pop()
        if id(k) in found:
            continue
        found[id(k)] = k
        names, env = k.py_func.__code__.co_names, k.py_func.__globals__
        todo += [env[n] for n in names if n in env and id(env[n]) in known]
    return list(found.values())


def _register_typeof() -> None:
    """Let numba type a deferred kernel as its dispatcher (a compiled caller's callee)."""
    from numba import typeof
    from numba.extending import typeof_impl

    @typeof_impl.register(DeferredKernel)
    def _typeof_deferred(val: DeferredKernel, c: Any) -> Any:
        return typeof(val.target, c.purpose)


def use_compiled(after_python: bool = False) -> None:
    """Point every deferred kernel at numba's dispatcher; a no-op unless deferred. The
    dispatchers load cached machine code at their first call (compiling what the cache lacks).
    ``after_python``: a run has gone on with the plain Python kernels so far (for
    :func:`describe`)."""
    global _deferred, _compiled_at
    if not _deferred:
        return
    _register_typeof()
    for made in _KERNELS.values():
        made.target = _dispatcher(made.py_func)
    _deferred = False
    _compiled_at = time.monotonic() if after_python else None


def python_seconds() -> float | None:
    """How long this process has run its kernels as plain Python [s]: None if never, the time so
    far while still deferred."""
    if _deferred_at is None or (not _deferred and _compiled_at is None):
        return None
    end = time.monotonic() if _deferred else _compiled_at
    assert end is not None
    return end - _deferred_at


def describe() -> str:
    """How the kernels have run in this process, for a run's record."""
    if _deferred:
        return "plain Python (numba's machine code was not cached yet)"
    seconds = python_seconds()
    if seconds is None:
        return "compiled (numba)"
    return f"plain Python for {seconds:.1f} s, then compiled (numba)"
