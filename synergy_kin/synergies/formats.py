"""Synergy basis files: reading and writing every format, chosen by the file's suffix.

:meth:`SynergyBasis.load <synergy_kin.synergies.SynergyBasis.load>` and
:meth:`~synergy_kin.synergies.SynergyBasis.save` delegate here. Reading returns the fields of a
basis as a plain dict (the class builds and checks the object), so this module needs the class
only for type hints.

File formats
------------
``.csv`` (or ``.txt``)
    Comma-separated; rows are joints, columns synergies. Lines starting with ``#`` are comments,
    except ``# explained_variance: v1, v2, ...`` and ``# explained_variance_ratio: ...``, which
    carry those values. An optional header row (any row whose cells after the first are not all
    numbers) labels the columns; a column labelled ``mean`` is the mean posture. When the first
    cell of the data rows is not a number, the first column holds the joint names. So both
    SynGrasp's plain ``20 x 15`` matrix (the mean posture in a separate file: ``load(path,
    mean=path2)``, a CSV of one row or one column of numbers) and ::

        # my synergies
        joint,s1,s2,mean
        thumb_j1,-0.08,0.10,-0.98
        ...

    are read. :meth:`~synergy_kin.synergies.SynergyBasis.save` writes the second form (names and
    mean when it has them).
``.npy``
    The matrix ``S`` alone (saving to ``.npy`` keeps only ``S`` and warns).
``.npz``
    Arrays ``S``; optional ``mean`` (or ``qm``), ``joint_names`` (strings),
    ``explained_variance``, ``explained_variance_ratio``; other arrays are ignored. Written with
    fixed archive timestamps, so the same arrays give the same bytes (:func:`npz_bytes`).
``.mat``
    MATLAB (v5/v7, as SynGrasp saves): variable ``S`` and optional ``qm`` (the mean posture), or a
    struct (e.g. SynGrasp's ``hand``) with those fields; optional ``joint_names`` (cell array of
    strings), ``explained_variance``, ``explained_variance_ratio``.

SynGrasp puts a virtual wrist joint first in a hand's joint vector, so its ``S`` has a zero first
row and its ``qm`` an extra first entry. When a file without joint names has a mean of one entry
more than ``S`` has rows, or an ``S`` of one row more than the mean has entries and that row is
zero, the extra entry is dropped on reading with a :class:`~synergy_kin.errors.SynergyWarning`
saying so. (A zero extra first row of a basis used with a hand is
:meth:`~synergy_kin.synergies.SynergyBasis.for_hand`'s to drop.)
"""

from __future__ import annotations

import csv
import io
import os
import zipfile
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from synergy_kin._files import numpy_read_error, open_npz
from synergy_kin._text import counted
from synergy_kin._version import __version__
from synergy_kin.errors import SynergyError
from synergy_kin.io import FileKind, file_head, npz_has_array, write_atomic
from synergy_kin.synergies._shared import csv_rows, is_number, numbers, read_npy, warn

__all__ = ["BasisFields", "read_basis", "read_mean", "write_basis", "basis_file_kind", "npz_bytes"]


class BasisFields(Protocol):
    """What a basis written here holds (a :class:`~synergy_kin.synergies.SynergyBasis`, which is
    built on these readers and so is not imported by them)."""

    @property
    def S(self) -> np.ndarray: ...
    @property
    def mean(self) -> np.ndarray | None: ...
    @property
    def joint_names(self) -> tuple[str, ...] | None: ...
    @property
    def explained_variance(self) -> np.ndarray | None: ...
    @property
    def explained_variance_ratio(self) -> np.ndarray | None: ...
    @property
    def source(self) -> str: ...
    @property
    def nq(self) -> int: ...
    @property
    def nz(self) -> int: ...

_FORMATS = (".csv", ".txt", ".npy", ".npz", ".mat")
# the earliest date a zip entry can carry, fixed: the archive's bytes depend on the data only
_ZIP_DATE = (1980, 1, 1, 0, 0, 0)


def _suffix(path: Path) -> str:
    suffix = path.suffix.lower()
    if suffix not in _FORMATS:
        raise SynergyError(
            f"cannot tell the format of {path.name!r} from its suffix; use {', '.join(_FORMATS)}"
        )
    return suffix


# ---------------------------------------------------------------------------------- reading
def read_basis(path: str | os.PathLike, mean: Any = None) -> dict[str, Any]:
    """Read the fields of a synergy basis from ``path`` (format by suffix: see the module).

    Parameters
    ----------
    path
        A ``.csv``/``.txt``, ``.npy``, ``.npz`` or ``.mat`` file.
    mean
        The mean posture, overriding any in the file: a file (CSV of one row or column, or
        ``.npy``) or the values [rad].

    Returns
    -------
    dict
        Keyword arguments of :class:`~synergy_kin.synergies.SynergyBasis`: ``S`` and ``source``
        (the file's name), and whichever of ``mean``, ``joint_names``, ``explained_variance``,
        ``explained_variance_ratio`` the file holds. SynGrasp's virtual wrist entry is dropped
        with a :class:`~synergy_kin.errors.SynergyWarning`.
    """
    path = Path(path)
    suffix = _suffix(path)
    if not path.is_file():
        raise SynergyError(f"synergy file {str(path)!r} not found; check the path")
    reader: dict[str, Callable[[Path], dict[str, Any]]] = {
        ".csv": _read_csv,
        ".txt": _read_csv,
        ".npy": _read_npy,
        ".npz": _read_npz,
    }
    fields = reader.get(suffix, _read_mat)(path)
    fields["source"] = path.name
    if mean is not None:
        fields["mean"] = read_mean(mean)
    try:
        s = np.asarray(fields["S"], dtype=float)
    except (TypeError, ValueError):
        raise SynergyError(f"S in {path.name} is not numeric; store numbers") from None
    rows = s.shape[0] if s.ndim else 0
    m = fields.get("mean")
    if m is not None and s.ndim == 2 and fields.get("joint_names") is None:
        m = np.asarray(m, dtype=float).reshape(-1)
        # stacklevel 4: warn, this function, SynergyBasis.load, then the caller of load
        if m.size == rows + 1:
            warn(
                f"{path.name}: dropped the first entry of the mean posture, SynGrasp's "
                "virtual wrist, to match the rows of S",
                stacklevel=4,
            )
            m = m[1:]
        elif m.size + 1 == rows and not s[0].any():
            warn(
                f"{path.name}: dropped the zero first row of S, SynGrasp's virtual wrist, "
                "to match the mean posture",
                stacklevel=4,
            )
            s = s[1:]
        fields["S"], fields["mean"] = s, m
    return fields


def read_mean(mean: Any) -> np.ndarray:
    """A mean posture [rad] from a file path (CSV of one row or one column, optionally of
    ``name,value`` rows; or ``.npy``) or from the values, flattened."""
    if not isinstance(mean, (str, os.PathLike)):
        try:
            return np.asarray(mean, dtype=float).reshape(-1)
        except (TypeError, ValueError):
            raise SynergyError(
                f"mean posture {mean!r} is not numeric; give numbers or a file"
            ) from None
    path = Path(mean)
    if not path.is_file():
        raise SynergyError(f"mean posture file {str(path)!r} not found; check the path")
    suffix = _suffix(path)
    if suffix == ".npy":
        return np.asarray(read_npy(path), dtype=float).reshape(-1)
    if suffix not in (".csv", ".txt"):
        raise SynergyError(f"read the mean posture from a .csv or .npy file, not {path.name}")
    rows, _ = csv_rows(path)
    if len(rows) > 1 and all(len(c) == 2 and not is_number(c[0]) for _, c in rows):
        return np.array([numbers(c[1:], path, n)[0] for n, c in rows])
    return np.array([x for n, c in rows for x in numbers(c, path, n)])


def _read_csv(path: Path) -> dict[str, Any]:
    rows, meta = csv_rows(path)
    first = rows[0][1]
    header = None
    # a header: labels after the first cell, or a named first cell over rows of numbers only
    if any(not is_number(c) for c in first[1:]) or (
        not is_number(first[0]) and len(rows) > 1 and is_number(rows[1][1][0])
    ):
        header = rows.pop(0)[1]
    if not rows:
        raise SynergyError(f"{path.name} has a header but no rows; give one row per joint")
    named = not is_number(rows[0][1][0])
    names, values = [], []
    for lineno, cells in rows:
        if (not is_number(cells[0])) != named:
            raise SynergyError(
                f"{path.name} line {lineno}: the first column mixes joint names and numbers; "
                "name every row or none"
            )
        if named:
            names.append(cells[0])
            cells = cells[1:]
        values.append((lineno, numbers(cells, path, lineno)))
    width = len(values[0][1])
    for lineno, v in values:
        if len(v) != width:
            raise SynergyError(
                f"{path.name} line {lineno} has {counted(len(v), 'value')}, the first row {width}; "
                "give every "
                "row the same number of columns"
            )
    table = np.array([v for _, v in values], dtype=float).reshape(len(values), width)
    fields: dict[str, Any] = {"joint_names": tuple(names) if named else None}
    labels = None
    if header is not None:
        labels = [c.lower() for c in (header[1:] if named else header)]
        if len(labels) != width:
            raise SynergyError(
                f"{path.name}: the header labels {counted(len(labels), 'column')} but the rows "
                f"have {width}; label every value column"
            )
    if labels is not None and "mean" in labels:
        j = labels.index("mean")
        fields["mean"] = table[:, j]
        table = np.delete(table, j, axis=1)
    if table.shape[1] == 0:
        raise SynergyError(f"{path.name} has no synergy columns; give one column per synergy")
    fields["S"] = table
    for key, (lineno, text) in meta.items():
        cells = [c.strip() for c in text.split(",") if c.strip()]
        fields[key] = numbers(cells, path, lineno)
    return fields


def _read_npy(path: Path) -> dict[str, Any]:
    return {"S": read_npy(path)}


def _read_npz(path: Path) -> dict[str, Any]:
    give = "a numpy archive of numeric arrays"
    with open_npz(path, SynergyError, give) as npz:
        try:
            arrays = {k: npz[k] for k in npz.files}
        except (OSError, ValueError, zipfile.BadZipFile) as exc:
            raise SynergyError(numpy_read_error(path, ".npz", exc, give)) from None
    if "S" not in arrays:
        raise SynergyError(
            f"{path.name} has no array 'S' (found: {', '.join(sorted(arrays)) or 'none'}); store "
            "the synergy matrix as S"
        )
    fields: dict[str, Any] = {"S": arrays["S"]}
    for key in ("mean", "qm"):
        if key in arrays:
            fields["mean"] = arrays[key]
            break
    if "joint_names" in arrays:
        fields["joint_names"] = tuple(str(n) for n in np.asarray(arrays["joint_names"]).reshape(-1))
    for key in ("explained_variance", "explained_variance_ratio"):
        if key in arrays:
            fields[key] = arrays[key]
    return fields


def _mat_strings(value: Any) -> tuple[str, ...]:
    # a MATLAB cell array of strings loads as an object array of 1-element string arrays
    flat = np.asarray(value, dtype=object).reshape(-1)
    return tuple(str(np.asarray(v).reshape(-1)[0]) if np.size(v) else "" for v in flat)


def _read_mat(path: Path) -> dict[str, Any]:
    from scipy.io import loadmat  # lazily: scipy.io is only needed for .mat files

    try:
        mat = loadmat(path, struct_as_record=False)
    except NotImplementedError:
        raise SynergyError(
            f"{path.name} is a MATLAB v7.3 (HDF5) file; save it with save(..., '-v7')"
        ) from None
    except Exception as exc:  # scipy raises MatReadError, ValueError, TypeError, OSError
        msg = " ".join(str(exc).split()) or type(exc).__name__
        raise SynergyError(
            f"cannot read {path.name} as a .mat file ({msg}); check the file"
        ) from None
    variables = {k: v for k, v in mat.items() if not k.startswith("__")}
    scope: dict[str, Any] = variables
    if "S" not in variables:
        for value in variables.values():
            # a struct loads as a 1x1 object array holding a scipy mat_struct
            item: Any = (
                value.reshape(-1)[0] if isinstance(value, np.ndarray) and value.size == 1 else None
            )
            if hasattr(item, "_fieldnames") and "S" in item._fieldnames:
                scope = {f: getattr(item, f) for f in item._fieldnames}
                break
        else:
            found = ", ".join(sorted(variables)) or "none"
            raise SynergyError(
                f"{path.name} has no variable 'S' (found: {found}); save the synergy matrix as S "
                "(joints x synergies)"
            )
    fields: dict[str, Any] = {}
    try:
        fields["S"] = np.asarray(scope["S"], dtype=float)
        for key, name in (
            ("qm", "mean"),
            ("explained_variance", None),
            ("explained_variance_ratio", None),
        ):
            if key in scope and np.size(scope[key]):
                fields[name or key] = np.asarray(scope[key], dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise SynergyError(
            f"{path.name}: S, qm and the variances must be numeric; fix the file"
        ) from None
    if "joint_names" in scope:
        fields["joint_names"] = _mat_strings(scope["joint_names"])
    return fields


# ------------------------------------------------------------------- recognising our files
# What write_basis puts in each format so that a later save may overwrite the file: the CSV's
# first comment, an entry named _MARK in an archive; a .npy holds a bare array and no mark.
_CSV_FIRST = "# synergy basis ("
_MARK = "synergy_kin"


def _is_our_csv(path: Path) -> bool:
    return file_head(path, len(_CSV_FIRST)) == _CSV_FIRST.encode()


def _is_our_npz(path: Path) -> bool:
    return npz_has_array(path, _MARK)


def _is_our_mat(path: Path) -> bool:
    from scipy.io import whosmat  # lazily, as for reading

    try:
        return any(name == _MARK for name, _, _ in whosmat(path))
    except Exception:  # scipy raises assorted errors on files that are not .mat
        return False


_KINDS = {
    ".csv": FileKind(
        "synergy basis file", f"a CSV basis is recognised by its first line {_CSV_FIRST}...",
        _is_our_csv,
    ),
    ".npz": FileKind(
        "synergy basis file", f"a .npz basis is recognised by its array {_MARK!r}", _is_our_npz
    ),
    ".mat": FileKind(
        "synergy basis file", f"a .mat basis is recognised by its variable {_MARK!r}", _is_our_mat
    ),
    ".npy": FileKind(
        "synergy basis file", "a .npy file holds a bare array, with no mark to recognise",
        lambda _path: False,
    ),
}  # fmt: skip


def basis_file_kind(path: str | os.PathLike) -> FileKind:
    """How an existing basis file at ``path`` (format by suffix) is recognised as one
    :func:`write_basis` wrote, which a later save may overwrite: a CSV by its first line ``#
    synergy basis (``, a ``.npz`` by its array ``synergy_kin`` (the version), a ``.mat`` by its
    variable ``synergy_kin``; a ``.npy`` never is (overwriting one takes ``force``)."""
    suffix = _suffix(Path(path))
    return _KINDS[".csv" if suffix == ".txt" else suffix]


# ---------------------------------------------------------------------------------- writing
def write_basis(
    basis: BasisFields,
    path: str | os.PathLike,
    extra: Mapping[str, Any] | None = None,
    *,
    force: bool = False,
) -> Path:
    """Write ``basis`` to ``path`` (format by suffix), atomically (:func:`synergy_kin.io.
    write_atomic`: a temporary file in the same directory renamed onto ``path``). An existing
    file is overwritten only when it is a basis written so (:func:`basis_file_kind`), or with
    ``force``.

    Parameters
    ----------
    basis
        The basis to write.
    path
        A ``.csv``/``.txt``, ``.npy`` (the matrix only, with a
        :class:`~synergy_kin.errors.SynergyWarning` naming what is left out), ``.npz`` or ``.mat``
        file; its directory must exist.
    extra
        Arrays stored alongside the basis (``.npz`` only), under names the basis does not use.
    force
        Overwrite an existing file that is not a basis written by synergy_kin.

    Returns
    -------
    Path
        ``path``.
    """
    path = Path(path)
    suffix = _suffix(path)
    kind = basis_file_kind(path)
    if extra and suffix != ".npz":
        raise SynergyError(f"extra arrays can only be saved to .npz, not {suffix}; use .npz")
    if not path.parent.is_dir():
        raise SynergyError(
            f"directory {str(path.parent)!r} does not exist; create it or choose another path"
        )
    if suffix in (".csv", ".txt"):
        data = _csv_text(basis).encode()
    elif suffix == ".npy":
        lost = [
            n
            for n, v in (
                ("mean", basis.mean),
                ("joint names", basis.joint_names),
                ("explained variance", basis.explained_variance),
            )
            if v is not None
        ]
        if lost:
            # stacklevel 4: warn, this function, SynergyBasis.save, then the caller of save
            warn(
                f"{path.name}: .npy holds the matrix only; not saved: {', '.join(lost)}",
                stacklevel=4,
            )
        buf = io.BytesIO()
        np.save(buf, np.asarray(basis.S), allow_pickle=False)
        data = buf.getvalue()
    elif suffix == ".npz":
        arrays = _arrays(basis)
        arrays[_MARK] = np.array(_version())
        for key, value in (extra or {}).items():
            if key in arrays:
                raise SynergyError(f"extra array name {key!r} is taken; choose another name")
            arrays[key] = np.asarray(value)
        data = npz_bytes(arrays)
    else:
        data = _mat_bytes(basis)
    write_atomic(path, data, kind, force=force)
    return path


def _version() -> str:
    return f"synergy_kin {__version__}"


def npz_bytes(arrays: Mapping[str, np.ndarray]) -> bytes:
    """A compressed ``.npz`` archive of ``arrays`` (as :func:`numpy.savez_compressed`), with fixed
    timestamps so that the same arrays always give the same bytes.

    Parameters
    ----------
    arrays
        Name -> array; each is stored as ``<name>.npy``. Object arrays are refused.

    Returns
    -------
    bytes
        The archive.
    """
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", compression=zipfile.ZIP_DEFLATED) as zf:
        for key in arrays:
            info = zipfile.ZipInfo(f"{key}.npy", date_time=_ZIP_DATE)
            info.external_attr = 0o644 << 16
            info.compress_type = zipfile.ZIP_DEFLATED
            member = io.BytesIO()
            try:
                np.lib.format.write_array(member, np.asarray(arrays[key]), allow_pickle=False)
            except ValueError:
                raise SynergyError(
                    f"array {key!r} holds Python objects; store numbers or strings"
                ) from None
            zf.writestr(info, member.getvalue())
    return buf.getvalue()


def _arrays(basis: BasisFields) -> dict[str, np.ndarray]:
    arrays: dict[str, np.ndarray] = {"S": np.asarray(basis.S)}
    if basis.mean is not None:
        arrays["mean"] = np.asarray(basis.mean)
    if basis.joint_names is not None:
        arrays["joint_names"] = np.array(basis.joint_names, dtype=str)
    for attr in ("explained_variance", "explained_variance_ratio"):
        if getattr(basis, attr) is not None:
            arrays[attr] = np.asarray(getattr(basis, attr))
    return arrays


def _csv_text(basis: BasisFields) -> str:
    out = io.StringIO()
    out.write(
        f"# synergy basis ({basis.source}): {basis.nq} joints (rows) x {basis.nz} synergies "
        "(columns) [rad per unit synergy]; column 'mean': mean posture [rad]\n"
    )
    for attr in ("explained_variance", "explained_variance_ratio"):
        v = getattr(basis, attr)
        if v is not None:
            # repr: the shortest text that reads back as the same float
            out.write(f"# {attr}: {', '.join(repr(float(x)) for x in v)}\n")
    writer = csv.writer(out, lineterminator="\n")
    cols = [f"s{k + 1}" for k in range(basis.nz)] + (["mean"] if basis.mean is not None else [])
    names = basis.joint_names
    writer.writerow((["joint"] if names is not None else []) + cols)
    for i in range(basis.nq):
        row = [repr(float(x)) for x in basis.S[i]]
        if basis.mean is not None:
            row.append(repr(float(basis.mean[i])))
        writer.writerow(([names[i]] if names is not None else []) + row)
    return out.getvalue()


def _mat_bytes(basis: BasisFields) -> bytes:
    from scipy.io import savemat  # lazily: scipy.io is only needed for .mat files

    arrays: dict[str, Any] = {"S": np.asarray(basis.S), _MARK: _version()}
    if basis.mean is not None:
        # a column, as SynGrasp stores qm
        arrays["qm"] = np.asarray(basis.mean).reshape(-1, 1)
    if basis.joint_names is not None:
        arrays["joint_names"] = np.array(basis.joint_names, dtype=object)
    for attr in ("explained_variance", "explained_variance_ratio"):
        if getattr(basis, attr) is not None:
            arrays[attr] = np.asarray(getattr(basis, attr))
    buf = io.BytesIO()
    savemat(buf, arrays)
    return buf.getvalue()
