"""Small helpers shared by the file readers of several stages (one definition each)."""

from __future__ import annotations

import zipfile
from pathlib import Path

import numpy as np

__all__ = ["is_number", "numpy_file_problem", "numpy_read_error", "read_npy", "open_npz"]

_NPY_MAGIC = b"\x93NUMPY"
_ZIP_MAGICS = (b"PK\x03\x04", b"PK\x05\x06")  # a zip's first entry, or an empty zip
_KINDS = {".npy": "a NumPy .npy array file", ".npz": "a NumPy .npz archive"}
#: How many leading bytes tell a file's format (and give a line of text to quote).
_HEAD = 64
_QUOTE = 24


def is_number(cell: str) -> bool:
    """Whether a text cell reads as a float."""
    try:
        float(cell)
    except ValueError:
        return False
    return True


def _text_of(head: bytes) -> str | None:
    """The first bytes as text when they are text (UTF-8, no control characters but white
    space), else None; a character cut at the end of ``head`` does not count."""
    for cut in range(4):
        try:
            text = head[: len(head) - cut].decode("utf-8")
        except UnicodeDecodeError:
            continue
        return text if all(c.isprintable() or c in "\t\n\r" for c in text) else None
    return None


def numpy_file_problem(path: Path, kind: str) -> str | None:
    """What a file named as a NumPy file of ``kind`` (``".npy"`` or ``".npz"``) is instead, from
    its first bytes (e.g. ``"it looks like text: '1,2,3'"``), or None when it starts as one.

    Parameters
    ----------
    path
        The file (it must exist).
    kind
        ``".npy"`` or ``".npz"``: what its name says it is.

    Returns
    -------
    str or None
        A clause for a message, or None.
    """
    with open(path, "rb") as fh:
        head = fh.read(_HEAD)
    is_npy, is_zip = head.startswith(_NPY_MAGIC), head.startswith(_ZIP_MAGICS)
    if (kind == ".npy" and is_npy) or (kind == ".npz" and is_zip):
        return None
    if not head:
        return "it is empty"
    if is_npy or is_zip:
        other = ".npy" if is_npy else ".npz"
        return f"it is {_KINDS[other]}: name it {path.with_suffix(other).name}"
    if head[:1] == b"\x80" and head[1:2] in (b"\x02", b"\x03", b"\x04", b"\x05"):
        return "it is a Python pickle, which is never read: loading one can run any code"
    text = _text_of(head)
    if text is None:
        return "it is binary data of another format"
    line = next((ln.strip() for ln in text.splitlines() if ln.strip()), "")
    quoted = line if len(line) <= _QUOTE else line[:_QUOTE] + "..."
    return f"it looks like text: {quoted!r}" if line else "it is blank text"


def numpy_read_error(path: Path, kind: str, exc: Exception, give: str) -> str:
    """The one-line message for a NumPy file of ``kind`` whose contents numpy could not read
    (``exc``): an object array said as such (numpy's own text advises ``allow_pickle``, which
    this project never sets), else numpy's reason; followed by what to ``give``."""
    if "pickle" in str(exc):
        return (
            f"cannot read {path.name} as {kind}: it holds Python objects (an object array), "
            f"which are never unpickled (loading one can run any code); give {give}"
        )
    return f"cannot read {path.name} as {kind} ({exc}); give {give}"


def _refuse_other(path: Path, kind: str, error: type[Exception], give: str) -> None:
    """Raise ``error`` when ``path``'s first bytes are not those of a NumPy file of ``kind``."""
    problem = numpy_file_problem(path, kind) if path.is_file() else None
    if problem is not None:
        raise error(f"cannot read {path.name}: it is not {_KINDS[kind]} ({problem}); give {give}")


def read_npy(path: Path, error: type[Exception], give: str) -> np.ndarray:
    """The array of a ``.npy`` file, never unpickled; a file that is not one, or that numpy
    cannot read, raises ``error`` naming it, what it is instead and what to ``give``."""
    _refuse_other(path, ".npy", error, give)
    try:
        return np.load(path, allow_pickle=False)
    except (OSError, ValueError, EOFError) as exc:
        raise error(numpy_read_error(path, ".npy", exc, give)) from None


def open_npz(path: Path, error: type[Exception], give: str) -> np.lib.npyio.NpzFile:
    """The open archive of a ``.npz`` file (a context manager), never unpickled; a file that is
    not one raises ``error`` as :func:`read_npy` does. Reading an object array from it raises
    numpy's ``ValueError``: give that to :func:`numpy_read_error`."""
    _refuse_other(path, ".npz", error, give)
    try:
        npz: np.lib.npyio.NpzFile = np.load(path, allow_pickle=False)
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as exc:
        raise error(numpy_read_error(path, ".npz", exc, give)) from None
    return npz
