"""Output paths, written atomically, that never delete or overwrite what synergy_kin did not write.

A directory is filled as a temporary sibling and swapped onto its path at the end
(:func:`atomic_directory`): the old directory is renamed away, the new one renamed in, then the
old one deleted, so a failed or interrupted run leaves the earlier output as it was. A file is
written next to its path and renamed onto it (:func:`write_atomic`).

What may be replaced
--------------------
An output directory is recognised by its marker file ``.synergy_kin_output`` (:data:`MARKER`),
written last: JSON with the ``command`` that wrote it, the synergy_kin ``version``, the ``time``
(UTC, ISO 8601) and the ``files`` it wrote. An existing directory is replaced only when

- it is empty, or
- it holds that marker and nothing the marker does not list (a file added to an output since is
  the user's), and the marker names the same command, or ``force`` is given (``--force``: an
  earlier output of *another* command may then be replaced; a directory without the marker never).

An existing file is overwritten only when its :class:`FileKind` recognises it as one synergy_kin
wrote (each writer says how: a generator tag, a first-line comment, a marker entry), or with
``force``. A symlink is judged by its target, and an output through it is written at the
target (the link is kept). The current directory, any directory that contains it or the home
directory, and the filesystem root are never an output directory. Every refusal and every
path that cannot be written (read-only, under a file, ``/proc/...``) is an
:class:`~synergy_kin.errors.OutputError` raised before any work: :func:`prepare_output_dir` and
:func:`prepare_output_file` check a path and create nothing, and the writers check again just
before they swap.

Just before it commits (the swap, the rename), each writer calls the checks that its caller
gave :func:`checked_commits`: the command line stops there an interrupted command that a C
callback or a guarded import kept running (:mod:`synergy_kin.cli.signals`), so that it never
writes.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import tempfile
import time
from collections.abc import Callable, Iterator
from contextvars import ContextVar
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from synergy_kin._version import __version__
from synergy_kin.errors import OutputError

__all__ = [
    "MARKER",
    "FileKind",
    "read_marker",
    "file_head",
    "npz_has_array",
    "prepare_output_dir",
    "prepare_output_file",
    "atomic_directory",
    "write_atomic",
    "checked_commits",
]

#: The marker file of an output directory, written last (see the module docstring).
MARKER = ".synergy_kin_output"
_FORCE = "give --force (force=True) to replace it"
#: What is called just before an output is committed (:func:`checked_commits`).
_COMMIT_CHECKS: ContextVar[tuple[Callable[[], None], ...]] = ContextVar(
    "synergy_kin_commit_checks", default=()
)


@contextlib.contextmanager
def checked_commits(check: Callable[[], None]) -> Iterator[None]:
    """Call ``check()`` just before each output written in the block (in this thread or task)
    is committed: a directory swapped in, a file renamed onto its path. An exception it raises
    stops that commit: the temporary is removed and the earlier output is left as it was.

    Parameters
    ----------
    check
        Raises to stop the commit (the command line: an interruption that was swallowed on its
        way, :func:`synergy_kin.cli.signals.raise_pending`).
    """
    token = _COMMIT_CHECKS.set((*_COMMIT_CHECKS.get(), check))
    try:
        yield
    finally:
        _COMMIT_CHECKS.reset(token)


def _before_commit() -> None:
    for check in _COMMIT_CHECKS.get():
        check()


@dataclass(frozen=True)
class FileKind:
    """A kind of output file, and how an existing file is recognised as one synergy_kin wrote.

    Attributes
    ----------
    what
        Its name in messages (``"HTML view"``).
    mark
        How it is recognised, a clause for messages (``'a view is recognised by its <meta
        name="generator"> tag'``).
    recognise
        Whether the file at a path is one synergy_kin wrote of this kind (an unreadable file is
        not); the writer of the kind writes what it looks for.
    """

    what: str
    mark: str
    recognise: Callable[[Path], bool]


def file_head(path: Path, size: int = 4096) -> bytes:
    """The first ``size`` bytes of a file; empty when it cannot be read (it is then no one's
    output that a recogniser could vouch for)."""
    try:
        with open(path, "rb") as fh:
            return fh.read(size)
    except OSError:
        return b""


def npz_has_array(path: Path, name: str) -> bool:
    """Whether the ``.npz`` at ``path`` holds an array ``name`` (a writer's mark); False for a
    file that is no zip archive."""
    import zipfile

    try:
        with zipfile.ZipFile(path) as zf:
            return f"{name}.npy" in zf.namelist()
    except (OSError, zipfile.BadZipFile):
        return False


def read_marker(directory: str | Path) -> dict[str, Any] | None:
    """The marker of an output directory (:data:`MARKER`), or None when it has no valid one."""
    path = Path(directory) / MARKER
    if path.is_symlink() or not path.is_file():
        return None
    try:
        record = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, ValueError):
        return None
    ok = (
        isinstance(record, dict)
        and isinstance(record.get("command"), str)
        and isinstance(record.get("files"), list)
        and all(isinstance(f, str) for f in record["files"])
    )
    return record if ok else None


# ------------------------------------------------------------------------------ the checks
def _target(path: Path, what: str) -> Path:
    """Where an output at ``path`` goes: the path with its symlinks resolved (a link is judged by
    its target, and written through)."""
    if path.is_symlink() and not path.exists():
        raise OutputError(
            f"{what} {str(path)!r} is a symlink to {os.readlink(path)!r}, which does not exist; "
            "give a real path, or remove the broken symlink"
        )
    try:
        return path.resolve()
    except (OSError, RuntimeError) as exc:  # a symlink loop
        raise OutputError(
            f"{what} {str(path)!r} cannot be resolved ({exc}); give a real path"
        ) from None


def _shown(path: Path, target: Path) -> str:
    """The path as given, for messages, with the target of a symlink."""
    return f"{str(path)!r} (a symlink to {str(target)!r})" if path.is_symlink() else repr(str(path))


def _protected(target: Path, shown: str) -> None:
    """Refuse the places an output directory never replaces."""
    try:
        cwd = Path.cwd().resolve()
    except OSError:  # the current directory was deleted: nothing of it to protect
        cwd = Path(target.anchor)
    home = Path.home().resolve()
    if target == Path(target.anchor):
        why = "the filesystem root"
    elif target == home:
        why = "the home directory"
    elif target == cwd:
        why = "the current directory"
    elif target in cwd.parents:
        why = "a directory that holds the current directory"
    elif target in home.parents:
        why = "a directory that holds the home directory"
    else:
        return
    raise OutputError(
        f"output directory {shown} is {why}, which is never replaced (not even with --force); "
        "give a new directory (e.g. run1)"
    )


def _writable(ancestor: Path, shown: str, what: str) -> None:
    """Fail now if nothing can be created in ``ancestor`` (the nearest existing directory of the
    output): tried for real with a temporary directory, removed at once, since permission bits
    do not tell for root or for read-only and virtual filesystems."""
    if not ancestor.is_dir():
        raise OutputError(
            f"cannot create {what} {shown}: {str(ancestor)!r} is a file; choose another path"
        )
    try:
        os.rmdir(tempfile.mkdtemp(prefix=".synergy_kin_probe.", dir=ancestor))
    except OSError as exc:
        raise OutputError(
            f"cannot create {what} {shown}: {str(ancestor)!r} does not accept new files "
            f"({exc.strerror or exc}); choose a writable path"
        ) from None


def _nearest_existing(path: Path) -> Path:
    ancestor = path.parent
    while not ancestor.exists() and ancestor != ancestor.parent:
        ancestor = ancestor.parent
    return ancestor


def _check_existing_dir(target: Path, shown: str, command: str, force: bool) -> list[str]:
    """The entries of an existing directory that may be replaced by ``command``'s output (empty:
    an empty directory); raises when it may not."""
    if not target.is_dir():
        raise OutputError(
            f"output path {shown} is a file, which an output directory never replaces (not even "
            "with --force); give a directory path, or remove the file"
        )
    try:
        entries = sorted(os.listdir(target))
    except OSError as exc:
        raise OutputError(
            f"cannot read output directory {shown} ({exc.strerror or exc}); choose another path"
        ) from None
    if not entries:
        return []
    record = read_marker(target)
    if record is None:
        listed = ", ".join(entries[:3]) + (", ..." if len(entries) > 3 else "")
        raise OutputError(
            f"output directory {shown} is not empty ({listed}) and is not a synergy_kin output "
            f"(no {MARKER} file); it is never replaced (not even with --force): give a new or "
            "empty directory, or remove this one"
        )
    foreign = [e for e in entries if e != MARKER and e not in record["files"]]
    if foreign:
        listed = ", ".join(foreign[:3]) + (", ..." if len(foreign) > 3 else "")
        raise OutputError(
            f"output directory {shown} is a synergy_kin output but holds files it did not "
            f"write ({listed}), which are never replaced (not even with --force); move them out "
            "or give a new directory"
        )
    if record["command"] != command and not force:
        raise OutputError(
            f"output directory {shown} holds an earlier {record['command']!r} output, not a "
            f"{command!r} one; {_FORCE}, or give a new directory"
        )
    if not os.access(target, os.W_OK | os.X_OK):
        raise OutputError(
            f"cannot replace output directory {shown}: it is not writable; choose another path, "
            "or make it writable"
        )
    return entries


def prepare_output_dir(out: str | Path, command: str, *, force: bool = False) -> Path:
    """Check that ``out`` may become ``command``'s output directory; create nothing.

    Parameters
    ----------
    out
        The directory. An existing one may be replaced only as the module docstring says; a
        symlink is judged by its target.
    command
        What writes it (``"map"``, ``"retarget"``, ``"quality"``, ...), as the marker records.
    force
        Let an earlier output of another command be replaced (never a directory that is not a
        synergy_kin output).

    Returns
    -------
    Path
        ``out`` as given.

    Raises
    ------
    OutputError
        The directory may not be replaced, or cannot be written.
    """
    out = Path(out)
    target = _target(out, "output directory")
    shown = _shown(out, target)
    _protected(target, shown)
    if target.exists():
        _check_existing_dir(target, shown, command, force)
        _writable(target.parent, shown, "output directory")
    else:
        _writable(_nearest_existing(target), shown, "output directory")
    return out


def prepare_output_file(path: str | Path, kind: FileKind, *, force: bool = False) -> Path:
    """Check that ``path`` may become an output file of ``kind``; create nothing.

    An existing file is overwritten only when ``kind`` recognises it as one synergy_kin wrote,
    or with ``force``; a symlink is judged (and later written) by its target.

    Returns
    -------
    Path
        ``path`` as given.

    Raises
    ------
    OutputError
        ``path`` is a directory, an existing file that is not recognised (without ``force``), or
        cannot be written.
    """
    path = Path(path)
    target = _target(path, kind.what)
    shown = _shown(path, target)
    if target.is_dir():
        raise OutputError(
            f"{kind.what} {shown} is a directory, which a file never replaces (not even with "
            "--force); give a file path"
        )
    if target.exists():
        if not force and not kind.recognise(target):
            raise OutputError(
                f"{kind.what} {shown} exists and is not one synergy_kin wrote ({kind.mark}); "
                "give another path, or --force (force=True) to overwrite it"
            )
        _writable(target.parent, shown, kind.what)
    else:
        _writable(_nearest_existing(target), shown, kind.what)
    return path


# ---------------------------------------------------------------------------- the writers
def _make_parents(target: Path, shown: str) -> None:
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(
            f"cannot create the directory of {shown} ({exc.strerror or exc}); "
            "choose a writable path"
        ) from None


def _marker_text(command: str, files: list[str]) -> str:
    stamp = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
    record = {"command": command, "version": __version__, "time": stamp, "files": files}
    return json.dumps(record, indent=2) + "\n"


def _remove_output(old: Path, entries: list[str]) -> None:
    """Delete a replaced output, renamed away: the entries it was checked to hold, then the
    directory. Anything that appeared in it since is left there, with the directory."""
    for name in entries:
        item = old / name
        if item.is_dir() and not item.is_symlink():
            shutil.rmtree(item, ignore_errors=True)
        else:
            with contextlib.suppress(OSError):
                item.unlink()
    with contextlib.suppress(OSError):
        old.rmdir()


@contextlib.contextmanager
def atomic_directory(out: str | Path, command: str, *, force: bool = False) -> Iterator[Path]:
    """Yield a temporary directory that replaces ``out`` when the block ends without error.

    The files the block writes are listed in the marker (:data:`MARKER`), written last. ``out``
    is checked as :func:`prepare_output_dir` does, before and again just before the swap (old
    renamed away, new renamed in, old deleted). On an error the temporary directory is removed
    and ``out`` is left as it was.

    Parameters
    ----------
    out, command, force
        As :func:`prepare_output_dir`.
    """
    prepare_output_dir(out, command, force=force)
    target = _target(Path(out), "output directory")
    shown = _shown(Path(out), target)
    _make_parents(target, shown)
    try:
        tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.", dir=target.parent))
    except OSError as exc:
        raise OutputError(
            f"cannot write output directory {shown} ({exc.strerror or exc}); "
            "choose a writable path"
        ) from None
    try:
        os.chmod(tmp, 0o777 & ~_umask())  # mkdtemp's 0700 is for a temporary, not an output
        yield tmp
        _before_commit()  # e.g. an interruption a C callback swallowed: stopped before the swap
        files = sorted(os.listdir(tmp))
        (tmp / MARKER).write_text(_marker_text(command, files))
        _swap(tmp, target, shown, command, force)
    except OSError as exc:
        shutil.rmtree(tmp, ignore_errors=True)
        raise OutputError(
            f"cannot write output directory {shown} ({exc.strerror or exc}); "
            "choose a writable path"
        ) from None
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def _swap(tmp: Path, target: Path, shown: str, command: str, force: bool) -> None:
    """Put the finished ``tmp`` at ``target``: the old directory renamed away, the new one
    renamed in, the old one deleted; the old one is put back when the new one cannot go in."""
    if not target.exists():
        os.rename(tmp, target)  # fails, deleting nothing, if a non-empty directory appeared
        return
    entries = _check_existing_dir(target, shown, command, force)  # it may have changed
    old = Path(tempfile.mkdtemp(prefix=f".{target.name}.old.", dir=target.parent))
    os.rename(target, old)  # onto the empty reserved name
    try:
        os.rename(tmp, target)
    except BaseException:
        os.rename(old, target)
        raise
    _remove_output(old, entries)


def write_atomic(
    path: str | Path, data: str | bytes, kind: FileKind, *, force: bool = False
) -> Path:
    """Write ``data`` to ``path`` through a temporary file renamed onto it; returns the path.

    ``path`` is checked as :func:`prepare_output_file` does (an existing file is overwritten only
    when ``kind`` recognises it, or with ``force``), again just before the rename.
    """
    prepare_output_file(path, kind, force=force)
    target = _target(Path(path), kind.what)
    shown = _shown(Path(path), target)
    _make_parents(target, shown)
    tmp = None
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
        with os.fdopen(fd, "wb") as fh:
            fh.write(data.encode() if isinstance(data, str) else data)
        os.chmod(tmp, 0o666 & ~_umask())
        prepare_output_file(path, kind, force=force)  # it may have changed while we wrote
        _before_commit()
        os.replace(tmp, target)
    except OSError as exc:
        if tmp is not None:
            Path(tmp).unlink(missing_ok=True)
        raise OutputError(
            f"cannot write {kind.what} {shown} ({exc.strerror or exc}); choose a writable path"
        ) from None
    except BaseException:
        if tmp is not None:
            Path(tmp).unlink(missing_ok=True)
        raise
    return Path(path)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask
