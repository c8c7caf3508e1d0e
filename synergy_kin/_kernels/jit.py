"""How the compiled numerics run: numba's machine code, or the same functions as plain Python
until that code exists.

Every kernel is a plain Python function decorated with :func:`kernel`. By default the decorator
returns numba's dispatcher (``njit(cache=True)``): a kernel compiles at its first call and its
machine code is cached on disk, where later processes load it. Compiling costs tens of seconds
the first time after an install, so a command line process may call :func:`defer` before any
kernel module is imported: the kernels then stay the Python functions they are (numba is not even
imported), and :func:`use_compiled` later swaps every one of them for its dispatcher in every
``synergy_kin`` module that holds it, e.g. once :mod:`synergy_kin.warmup` has filled the cache in
a background process.

The Python functions compute what the machine code computes (the same operations on the same
float64 arrays). Where numba's semantics differ from Python's on a domain error, the deferred
kernels see numba's: their modules' ``math`` is :data:`NUMBA_MATH` (``sqrt`` of a negative
number and ``acos``/``asin`` outside [-1, 1] give NaN, ``log`` of 0 gives -inf, instead of
raising).
"""

from __future__ import annotations

import math
import sys
import time
import types
from collections.abc import Callable, Iterable
from typing import Any, TypeVar

__all__ = [
    "kernel",
    "defer",
    "is_deferred",
    "use_compiled",
    "kernels",
    "is_cached",
    "describe",
    "NUMBA_MATH",
]

F = TypeVar("F", bound=Callable[..., Any])

#: Every kernel's Python function, by ``module:qualname``.
_FUNCTIONS: dict[str, Callable[..., Any]] = {}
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


def _numba_domain(name: str, fallback: Callable[[float], float]) -> Callable[..., float]:
    real = getattr(math, name)

    def wrapped(*args: float) -> float:
        try:
            return float(real(*args))
        except ValueError:  # numba gives the C library's value where Python raises
            return fallback(*args)

    wrapped.__name__ = name
    return wrapped


#: ``math`` with numba's results on domain errors, for the deferred kernels' modules.
NUMBA_MATH = types.ModuleType("synergy_kin._kernels.numba_math")
NUMBA_MATH.__dict__.update({k: v for k, v in vars(math).items() if not k.startswith("__")})
NUMBA_MATH.sqrt = _numba_domain("sqrt", lambda x: math.nan)  # type: ignore[attr-defined]
NUMBA_MATH.acos = _numba_domain("acos", lambda x: math.nan)  # type: ignore[attr-defined]
NUMBA_MATH.asin = _numba_domain("asin", lambda x: math.nan)  # type: ignore[attr-defined]
NUMBA_MATH.log = _numba_domain(  # type: ignore[attr-defined]
    "log", lambda x, *base: -math.inf if x == 0 else math.nan
)


def kernel(func: F) -> F:
    """Decorator of a compiled kernel: numba's cached dispatcher, or (after :func:`defer`) the
    function itself until :func:`use_compiled`."""
    _FUNCTIONS[_key(func)] = func
    if _deferred:
        module = sys.modules.get(func.__module__)
        if module is not None and getattr(module, "math", None) is math:
            module.math = NUMBA_MATH  # type: ignore[attr-defined]
        return func
    return _dispatcher(func)


def defer() -> bool:
    """Run the kernels as plain Python until :func:`use_compiled`. Only a process that has not
    yet imported a kernel can defer them; returns whether they are deferred."""
    global _deferred, _deferred_at
    if not _FUNCTIONS:
        _deferred, _deferred_at = True, time.monotonic()
    return _deferred


def is_deferred() -> bool:
    """Whether the kernels run as plain Python now."""
    return _deferred


def kernels() -> dict[str, Callable[..., Any]]:
    """Every kernel's Python function (its ``py_func``), by ``module:qualname``."""
    return dict(_FUNCTIONS)


def use_compiled(after_python: bool = False) -> None:
    """Swap every deferred kernel for numba's dispatcher, in every ``synergy_kin`` module that
    holds it (by name or ``from`` import); a no-op unless deferred. The dispatchers load cached
    machine code at their first call (compiling what the cache lacks). ``after_python``: a run
    has gone on with the plain Python kernels so far (for :func:`describe`)."""
    global _deferred, _compiled_at
    if not _deferred:
        return
    by_id = {id(f): f for f in _FUNCTIONS.values()}
    compiled = {id(f): _dispatcher(f) for f in _FUNCTIONS.values()}
    for name, module in list(sys.modules.items()):
        if not (name == "synergy_kin" or name.startswith("synergy_kin.")) or module is None:
            continue
        namespace = vars(module)
        if namespace.get("math") is NUMBA_MATH:
            namespace["math"] = math
        for attr, value in list(namespace.items()):
            if id(value) in by_id and by_id[id(value)] is value:
                namespace[attr] = compiled[id(value)]
    _deferred = False
    _compiled_at = time.monotonic() if after_python else None


def describe() -> str:
    """How the kernels have run in this process, for a run's record."""
    if _deferred:
        return "plain Python (numba's machine code was not cached yet)"
    if _compiled_at is None or _deferred_at is None:
        return "compiled (numba)"
    return f"plain Python for {_compiled_at - _deferred_at:.1f} s, then compiled (numba)"


def is_cached(functions: Iterable[Callable[..., Any]]) -> bool | None:
    """Whether numba's on-disk cache holds machine code of each function (any signature, these
    sources); None when that cannot be told (caching impossible here, numba's internals
    differ)."""
    try:
        from numba.core.caching import FunctionCache

        for func in functions:
            py_func = getattr(func, "py_func", func)
            if not FunctionCache(py_func)._cache_file._load_index():
                return False
    except (AttributeError, ImportError, OSError, RuntimeError, TypeError):
        return None
    return True
