"""Output paths, written atomically: a failed run leaves nothing half-written behind.

A directory is filled as a temporary sibling and renamed onto its path at the end
(:func:`atomic_directory`); a file is written next to its path and renamed (:func:`write_atomic`).
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path

from synergy_kin.errors import OutputError

__all__ = [
    "prepare_output_dir",
    "prepare_output_file",
    "atomic_directory",
    "write_atomic",
]


def _check_parent(path: Path) -> None:
    """Fail now if ``path``'s directory could not be made later (nothing is created here: a
    refused run leaves no empty directories behind)."""
    ancestor = path.parent
    while not ancestor.exists() and ancestor != ancestor.parent:
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise OutputError(
            f"cannot create the directory of {str(path)!r} ({str(ancestor)!r} is a file); "
            "choose another path"
        )
    if not os.access(ancestor, os.W_OK | os.X_OK):
        raise OutputError(
            f"cannot create the directory of {str(path)!r} ({str(ancestor)!r} is not "
            "writable); choose a writable path"
        )


def _make_parent(path: Path) -> None:
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(
            f"cannot create the directory of {str(path)!r} ({exc.strerror or exc}); "
            "choose a writable path"
        ) from None


def prepare_output_dir(out: str | Path) -> Path:
    """Check that ``out`` can become an output directory (its parents are made when it is
    written); returns it.

    An existing directory is replaced at the end of the run; a file is an error.
    """
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise OutputError(f"output path {str(out)!r} is a file; give a directory path")
    _check_parent(out)
    return out


def prepare_output_file(path: str | Path, what: str = "output file") -> Path:
    """Check that ``path`` can become an output file (its parents are made when it is
    written); returns it."""
    path = Path(path)
    if path.is_dir():
        raise OutputError(f"{what} {str(path)!r} is a directory; give a file path")
    _check_parent(path)
    return path


@contextlib.contextmanager
def atomic_directory(out: str | Path) -> Iterator[Path]:
    """Yield a temporary directory that replaces ``out`` when the block ends without error.

    On an error the temporary directory is removed and ``out`` is left as it was.
    """
    out = prepare_output_dir(out)
    _make_parent(out)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.", dir=out.parent))
    try:
        os.chmod(tmp, 0o777 & ~_umask())  # mkdtemp's 0700 is for a temporary, not an output
        yield tmp
        if out.exists():
            shutil.rmtree(out)
        os.replace(tmp, out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def write_atomic(path: str | Path, data: str | bytes, what: str = "output file") -> Path:
    """Write ``data`` to ``path`` through a temporary file renamed onto it; returns the path."""
    path = prepare_output_file(path, what)
    _make_parent(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data.encode() if isinstance(data, str) else data)
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except OSError as exc:
        Path(tmp).unlink(missing_ok=True)
        raise OutputError(
            f"cannot write {str(path)!r} ({exc.strerror or exc}); choose a writable path"
        ) from None
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask
