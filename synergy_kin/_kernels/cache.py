"""What the warm-up knows of numba's on-disk cache: a stamp per run it compiled the kernels for,
and the lock of the one background compilation at a time.

numba keeps no public record of what its cache holds, so the warm-up keeps its own: after it has
compiled (or loaded) every declared call of a run (:func:`synergy_kin._kernels.jit.calls`), it
writes a stamp named by a key of everything that makes numba's cached code stale or elsewhere:
the kernels' sources (content, size, modification time, which numba's index checks), the numba
and Python builds, and ``NUMBA_CACHE_DIR``. The stamps live where numba keeps the kernels' cache
(``NUMBA_CACHE_DIR``, else ``__pycache__`` next to the kernels when writable, else the user's cache
folder), so that deleting the cache deletes them too. A stamp whose numba cache was deleted apart
from it only costs a compilation on demand (said once, see :mod:`synergy_kin.cli.console`).
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import importlib.util
import json
import os
import sys
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import IO, NamedTuple

__all__ = ["key", "folder", "is_marked", "mark", "Lock", "compile_lock", "lock_file"]

_KERNELS_DIR = Path(__file__).resolve().parent


def _numba_build() -> bytes:
    """The installed numba's identity, without importing it (an import takes a second)."""
    spec = importlib.util.find_spec("numba")
    if spec is None or not spec.submodule_search_locations:
        return b"no numba"
    root = Path(next(iter(spec.submodule_search_locations)))
    version = root / "_version.py"  # its version and revision, as versioneer writes them
    try:
        return str(root).encode() + version.read_bytes()
    except OSError:
        return str(root).encode()


@functools.cache
def key() -> str:
    """The key of the current kernels' machine code (hex)."""
    h = hashlib.sha256()
    for path in sorted(_KERNELS_DIR.glob("*.py")):
        st = path.stat()
        h.update(f"{path.name}:{st.st_size}:{st.st_mtime_ns}:".encode())
        h.update(path.read_bytes())
    h.update(sys.version.encode())
    h.update(_numba_build())
    h.update(os.environ.get("NUMBA_CACHE_DIR", "").encode())
    return h.hexdigest()[:20]


def _writable(path: Path) -> bool:
    while not path.exists():
        path = path.parent
    return os.access(path, os.W_OK)


@functools.cache
def folder() -> Path | None:
    """Where the stamps and the lock live (numba's cache folder of the kernels, as its
    documentation describes it); None where nowhere is writable."""
    given = os.environ.get("NUMBA_CACHE_DIR")
    if given:
        where = Path(given) / "synergy_kin"
    elif _writable(_KERNELS_DIR / "__pycache__"):
        where = _KERNELS_DIR / "__pycache__"
    else:
        cache_home = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
        where = Path(cache_home) / "synergy_kin"
    return where if _writable(where) else None


def _stamp(run: str) -> Path | None:
    where = folder()
    return None if where is None else where / f"kernels-{key()}.{run}"


def is_marked(run: str) -> bool | None:
    """Whether the kernels of ``run`` were compiled into the cache (None: stamps cannot be kept
    here, so nothing is known)."""
    stamp = _stamp(run)
    return None if stamp is None else stamp.exists()


def mark(run: str) -> None:
    """Record that the cache holds the kernels of ``run`` (atomically), and drop the stamps of
    older kernels for it."""
    stamp = _stamp(run)
    if stamp is None:
        return
    stamp.parent.mkdir(parents=True, exist_ok=True)
    for old in stamp.parent.glob(f"kernels-*.{run}"):
        if old != stamp:
            with contextlib.suppress(OSError):
                old.unlink()
    record = {"run": run, "python": sys.version, "cache": os.environ.get("NUMBA_CACHE_DIR")}
    fd, tmp = tempfile.mkstemp(dir=stamp.parent, prefix=".stamp-")
    with os.fdopen(fd, "w") as handle:
        json.dump(record, handle)
    os.replace(tmp, stamp)


def lock_file() -> Path | None:
    """The background compilation's lock file (None where stamps cannot be kept)."""
    where = folder()
    return None if where is None else where / "compile.lock"


class Lock(NamedTuple):
    """The compile lock as :func:`compile_lock` found it."""

    #: No other process holds it (also where no lock can be had: compiling twice is only time).
    mine: bool
    #: The held lock's open file, whose descriptor a child may inherit, and the lock with it.
    handle: IO[str] | None


@contextlib.contextmanager
def compile_lock() -> Iterator[Lock]:
    """Take the cache's compile lock unless another process holds it, until the block ends."""
    path = lock_file()
    try:
        import fcntl

        assert path is not None
        path.parent.mkdir(parents=True, exist_ok=True)
        handle = open(path, "w")  # noqa: SIM115 (closed below)
    except (ImportError, AssertionError, OSError):
        yield Lock(True, None)
        return
    with handle:
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            yield Lock(False, None)
            return
        yield Lock(True, handle)
