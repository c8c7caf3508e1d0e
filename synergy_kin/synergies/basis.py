"""Synergy bases: the matrix S_h (joints x synergies) and the mean posture of a hand.

A :class:`SynergyBasis` holds ``S`` (``nq x nz``, column ``k`` the joint-space direction of synergy
``k`` [rad per unit synergy]), optionally the ``mean`` posture (``nq``, [rad]) the synergies act
around, the ``joint_names`` of its rows and, when it was learnt, the variance each synergy explains.
Bases come from files (:meth:`SynergyBasis.load`), from postures by PCA
(:meth:`SynergyBasis.from_postures`), or ship with the project (:func:`default_synergies`, the PCA
of the simulated grasps of `scripts/posture_corpus.py`).

File formats (:meth:`SynergyBasis.load` / :meth:`SynergyBasis.save`, chosen by the suffix)
-------------------------------------------------------------------------------------------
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

    are read. :meth:`~SynergyBasis.save` writes the second form (names and mean when it has them).
``.npy``
    The matrix ``S`` alone (saving to ``.npy`` keeps only ``S`` and warns).
``.npz``
    Arrays ``S``; optional ``mean`` (or ``qm``), ``joint_names`` (strings),
    ``explained_variance``, ``explained_variance_ratio``; other arrays are ignored. Written with
    fixed archive timestamps, so the same arrays give the same bytes.
``.mat``
    MATLAB (v5/v7, as SynGrasp saves): variable ``S`` and optional ``qm`` (the mean posture), or a
    struct (e.g. SynGrasp's ``hand``) with those fields; optional ``joint_names`` (cell array of
    strings), ``explained_variance``, ``explained_variance_ratio``.

SynGrasp puts a virtual wrist joint first in a hand's joint vector, so its ``S`` has a zero first
row and its ``qm`` an extra first entry. When a basis has one row more than the hand it is used with
and that row is zero, or its mean one entry more than ``S`` has rows, the extra entry is dropped
with a :class:`SynergyWarning` saying so.

Sign convention of learnt bases: synergy 1 has a positive sum of entries (so for hands whose
flexion is positive, as all built-in hands, it closes the hand when flexion dominates it); every
other synergy has its largest-magnitude entry positive.
"""

from __future__ import annotations

import csv
import functools
import io
import math
import os
import warnings
import zipfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from synergy_kin.errors import SynergyError, SynergyWarning
from synergy_kin.io.atomic import write_atomic

__all__ = [
    "SynergyBasis",
    "SynergyWarning",
    "default_synergies",
    "read_postures",
    "learn_synergies",
    "npz_bytes",
    "DEFAULT_SYNERGIES_PATH",
]

#: The committed default basis of the paradigmatic hand (``scripts/build_default_synergies.py``).
DEFAULT_SYNERGIES_PATH = Path(__file__).resolve().parent.parent / "data" / "default_synergies.npz"

_FORMATS = (".csv", ".txt", ".npy", ".npz", ".mat")
_ZIP_DATE = (1980, 1, 1, 0, 0, 0)


def _warn(message: str) -> None:
    warnings.warn(message, SynergyWarning, stacklevel=3)


def _readonly(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float, copy=True)
    a.setflags(write=False)
    return a


def _vector(values: Any, n: int, what: str, where: str) -> np.ndarray:
    try:
        v = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise SynergyError(f"{what} of {where} is not numeric; give {n} numbers") from None
    if v.ndim > 1 and max(v.shape) == v.size:
        v = v.reshape(-1)
    if v.shape != (n,):
        raise SynergyError(f"{what} of {where} has shape {v.shape}, expected ({n},): one per entry")
    if not np.all(np.isfinite(v)):
        raise SynergyError(f"{what} of {where} contains NaN or inf; give finite values")
    return v


def _hand_of(hand: Any):
    """A Hand from a Hand, a built-in name or a description path."""
    if isinstance(hand, (str, os.PathLike)):
        from synergy_kin.hands import load_hand

        return load_hand(hand)
    if not hasattr(hand, "joint_names"):
        raise SynergyError(f"{hand!r} is not a hand; give a Hand, a built-in name or a path")
    return hand


@dataclass(frozen=True, eq=False)
class SynergyBasis:
    """A synergy matrix with its optional mean posture, joint names and explained variance.

    Parameters
    ----------
    S
        Synergy matrix, ``nq x nz`` (one row per joint, one column per synergy) [rad per unit
        synergy]; a 1-D array is one synergy.
    mean
        The mean posture the synergies act around, ``nq`` values [rad], or None.
    joint_names
        The joint of each row, or None (then the rows must follow the hand's joint order).
    explained_variance
        Variance of the postures along each synergy [rad^2], when the basis was learnt.
    explained_variance_ratio
        That variance as a fraction of the postures' total variance (all components).
    source
        Where the basis came from, for messages.

    The arrays are stored as read-only copies.
    """

    S: np.ndarray
    mean: np.ndarray | None = None
    joint_names: tuple[str, ...] | None = None
    explained_variance: np.ndarray | None = None
    explained_variance_ratio: np.ndarray | None = None
    source: str = "synergy basis"

    def __post_init__(self) -> None:
        where = self.source
        try:
            s = np.asarray(self.S, dtype=float)
        except (TypeError, ValueError):
            raise SynergyError(f"synergy matrix of {where} is not numeric; give numbers") from None
        if s.ndim == 1:
            s = s[:, None]
        if s.ndim != 2 or s.size == 0:
            raise SynergyError(
                f"synergy matrix of {where} has shape {s.shape}; give a 2-D array, one row per "
                "joint and one column per synergy"
            )
        if not np.all(np.isfinite(s)):
            r, c = np.argwhere(~np.isfinite(s))[0]
            raise SynergyError(
                f"synergy matrix of {where} contains NaN or inf (row {r + 1}, column {c + 1}); "
                "give finite values"
            )
        zero = np.flatnonzero(~s.any(axis=0))
        if zero.size:
            raise SynergyError(f"synergy {zero[0] + 1} of {where} is all zeros; drop that column")
        nq, nz = s.shape
        object.__setattr__(self, "S", _readonly(s))
        if self.mean is not None:
            object.__setattr__(
                self, "mean", _readonly(_vector(self.mean, nq, "mean posture", where))
            )
        if self.joint_names is not None:
            names = tuple(str(n).strip() for n in self.joint_names)
            if len(names) != nq:
                raise SynergyError(
                    f"{where} names {len(names)} joints but its matrix has {nq} rows; give one "
                    "name per row"
                )
            dup = sorted({n for n in names if names.count(n) > 1})
            if dup:
                raise SynergyError(
                    f"{where} has duplicate joint names ({', '.join(dup)}); name each row once"
                )
            if "" in names:
                raise SynergyError(
                    f"{where} has an empty joint name (row {names.index('') + 1}); name every row"
                )
            object.__setattr__(self, "joint_names", names)
        for attr in ("explained_variance", "explained_variance_ratio"):
            value = getattr(self, attr)
            if value is None:
                continue
            v = _vector(value, nz, attr.replace("_", " "), where)
            if np.any(v < 0) or (attr.endswith("ratio") and np.any(v > 1 + 1e-9)):
                raise SynergyError(
                    f"{attr.replace('_', ' ')} of {where} must be >= 0 (a ratio <= 1); fix it"
                )
            object.__setattr__(self, attr, _readonly(v))

    # ------------------------------------------------------------------------------ shape
    @property
    def nq(self) -> int:
        """Number of joints (rows)."""
        return int(self.S.shape[0])

    @property
    def nz(self) -> int:
        """Number of synergies (columns)."""
        return int(self.S.shape[1])

    def __repr__(self) -> str:
        extra = []
        if self.mean is not None:
            extra.append("mean")
        if self.joint_names is not None:
            extra.append("joint names")
        if self.explained_variance_ratio is not None:
            extra.append(f"variance ratio {self.explained_variance_ratio[:3].round(3).tolist()}")
        with_ = f", with {', '.join(extra)}" if extra else ""
        return f"SynergyBasis({self.source!r}: {self.nq} joints x {self.nz} synergies{with_})"

    def _replace(self, **changes: Any) -> SynergyBasis:
        fields = {
            "S": self.S,
            "mean": self.mean,
            "joint_names": self.joint_names,
            "explained_variance": self.explained_variance,
            "explained_variance_ratio": self.explained_variance_ratio,
            "source": self.source,
        }
        fields.update(changes)
        return SynergyBasis(**fields)

    # ----------------------------------------------------------------------- selections
    def subset(self, indices: Sequence[int]) -> SynergyBasis:
        """The synergies at ``indices`` (0-based, in the order given)."""
        arr = np.atleast_1d(np.asarray(list(indices) if isinstance(indices, range) else indices))
        if arr.ndim != 1 or (arr.size and arr.dtype.kind not in "iu"):
            raise SynergyError(
                f"synergy indices {indices!r} are not integers; give 0-based column numbers"
            )
        idx = [int(i) for i in arr]
        if not idx:
            raise SynergyError("no synergies selected; give at least one 0-based index")
        bad = [i for i in idx if not 0 <= i < self.nz]
        if bad:
            raise SynergyError(
                f"synergy index {bad[0]} is out of range for {self.source} ({self.nz} synergies); "
                f"give 0-based indices 0 .. {self.nz - 1}"
            )
        if len(set(idx)) != len(idx):
            raise SynergyError(f"synergy indices {idx} repeat a synergy; select each once")

        def pick(v: np.ndarray | None) -> np.ndarray | None:
            return None if v is None else v[idx]

        return self._replace(
            S=self.S[:, idx],
            explained_variance=pick(self.explained_variance),
            explained_variance_ratio=pick(self.explained_variance_ratio),
        )

    def first(self, k: int) -> SynergyBasis:
        """The first ``k`` synergies."""
        if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or not 1 <= k <= self.nz:
            raise SynergyError(
                f"cannot take the first {k!r} synergies of {self.source}; give 1 .. {self.nz}"
            )
        return self.subset(range(int(k)))

    def with_mean(self, mean: Any) -> SynergyBasis:
        """This basis with another mean posture: a file (CSV of one row or column, ``.npy``) or
        the values, one per row of ``S``."""
        return self._replace(mean=_read_mean(mean))

    def posture(self, z: Sequence[float] | np.ndarray) -> np.ndarray:
        """The posture ``mean + S z`` [rad] for synergy values ``z`` (needs a mean)."""
        if self.mean is None:
            raise SynergyError(
                f"{self.source} has no mean posture; load one (mean=...) or learn the basis"
            )
        return self.mean + self.S @ _vector(z, self.nz, "synergy vector", self.source)

    # ----------------------------------------------------------------------------- hands
    def for_hand(self, hand: Any) -> SynergyBasis:
        """This basis with its rows in ``hand``'s joint order and named after its joints.

        A basis that names its joints is matched by name (every hand joint once, no others). An
        unnamed one must have one row per joint in the hand's order; a zero extra first row
        (SynGrasp's virtual wrist) is dropped with a :class:`SynergyWarning`.

        ``hand`` is a :class:`synergy_kin.Hand`, a built-in hand name or a description path.
        """
        hand = _hand_of(hand)
        names = tuple(hand.joint_names)
        if self.joint_names is not None:
            missing = [n for n in names if n not in self.joint_names]
            extra = [n for n in self.joint_names if n not in names]
            if missing or extra:
                parts = []
                if missing:
                    parts.append(f"lacks hand joints {', '.join(missing[:6])}")
                if extra:
                    parts.append(f"has joints {', '.join(extra[:6])} that {hand.name} has not")
                more = " (...)" if max(len(missing), len(extra)) > 6 else ""
                raise SynergyError(
                    f"{self.source} does not fit hand {hand.name}: it {' and '.join(parts)}{more}; "
                    "give one row per joint of the hand, named as in Hand.joint_names"
                )
            order = [self.joint_names.index(n) for n in names]
            return self._replace(
                S=self.S[order],
                mean=None if self.mean is None else self.mean[order],
                joint_names=names,
            )
        basis = self
        if self.nq == len(names) + 1 and not self.S[0].any():
            _warn(
                f"{self.source}: dropped the zero first row of S, SynGrasp's virtual wrist, "
                f"to fit the {len(names)} joints of {hand.name}"
                + (" (and the mean's first entry)" if self.mean is not None else "")
            )
            basis = self._replace(S=self.S[1:], mean=None if self.mean is None else self.mean[1:])
        if basis.nq != len(names):
            hint = (
                "; it looks transposed: rows must be joints"
                if basis.S.shape[1] == len(names)
                else ""
            )
            raise SynergyError(
                f"{self.source} has {basis.nq} rows but hand {hand.name} has {len(names)} joints"
                f"{hint}; give one row per joint in the hand's order ({names[0]}, {names[1]}, ...) "
                "or name the rows"
            )
        return basis._replace(joint_names=names)

    # ------------------------------------------------------------------------------- PCA
    @classmethod
    def from_postures(
        cls,
        postures: Any,
        joint_names: Sequence[str] | None = None,
        n_components: int | None = None,
        *,
        source: str = "PCA of postures",
    ) -> SynergyBasis:
        """Learn a basis by principal component analysis of ``postures``.

        Parameters
        ----------
        postures
            One posture per row (``m x nq``) [rad].
        joint_names
            The joint of each column, or None.
        n_components
            How many synergies to keep; default: every component of non-zero variance. At most
            ``min(m - 1, nq)``.

        Returns
        -------
        SynergyBasis
            ``S`` the principal directions (orthonormal columns) by decreasing variance, signed by
            the module's convention; ``mean`` the mean posture; the variance of the postures along
            each direction and its ratio to their total variance.
        """
        try:
            q = np.asarray(postures, dtype=float)
        except (TypeError, ValueError):
            raise SynergyError(
                "postures are not numeric; give one posture (angles) per row"
            ) from None
        if q.ndim != 2 or q.shape[1] == 0:
            raise SynergyError(
                f"postures have shape {q.shape}; give a 2-D array, one posture per row and one "
                "column per joint"
            )
        if not np.all(np.isfinite(q)):
            r, c = np.argwhere(~np.isfinite(q))[0]
            raise SynergyError(
                f"postures contain NaN or inf (posture {r + 1}, joint {c + 1}); fix or drop them"
            )
        m, nq = q.shape
        limit = min(m - 1, nq)
        if n_components is not None:
            if isinstance(n_components, bool) or not isinstance(n_components, (int, np.integer)):
                raise SynergyError(
                    f"n_components {n_components!r} is not an integer; give 1 .. {nq}"
                )
            if n_components < 1 or n_components > nq:
                raise SynergyError(
                    f"cannot learn {n_components} synergies for {nq} joints; give 1 .. {nq}"
                )
            if n_components > m - 1:
                raise SynergyError(
                    f"fewer postures ({m}) than needed for {n_components} synergies; give at least "
                    f"{n_components + 1} postures or ask for fewer components"
                )
        elif m < 2:
            raise SynergyError(f"PCA needs at least 2 postures, got {m}; give more postures")
        mean = q.mean(axis=0)
        _, sv, vt = np.linalg.svd(q - mean, full_matrices=False)
        total = float(np.sum(sv**2))
        if total <= 0.0 or sv[0] <= 1e-12 * math.sqrt(nq):
            raise SynergyError("all postures are the same; PCA needs postures that differ")
        rank = int(np.sum(sv > sv[0] * max(m, nq) * np.finfo(float).eps))
        k = min(rank, limit) if n_components is None else int(n_components)
        comps = vt[:k].T.copy()
        for j in range(k):
            c = comps[:, j]
            s = float(c.sum())
            if j > 0 or abs(s) <= 1e-9 * np.abs(c).sum():
                s = float(c[np.argmax(np.abs(c))])
            if s < 0:
                comps[:, j] = -c
        var = sv[:k] ** 2 / (m - 1)
        return cls(
            comps,
            mean,
            None if joint_names is None else tuple(joint_names),
            var,
            sv[:k] ** 2 / total,
            source,
        )

    # -------------------------------------------------------------------------------- I/O
    @classmethod
    def load(cls, path: str | os.PathLike, hand: Any = None, mean: Any = None) -> SynergyBasis:
        """Read a basis from ``path`` (format by suffix: see the module documentation).

        Parameters
        ----------
        path
            A ``.csv``/``.txt``, ``.npy``, ``.npz`` or ``.mat`` file.
        hand
            When given (a Hand, built-in name or path), the basis is returned
            :meth:`for_hand`.
        mean
            The mean posture, overriding any in the file: a file (CSV of one row or column, or
            ``.npy``) or the values.
        """
        path = Path(path)
        suffix = _suffix(path)
        if not path.is_file():
            raise SynergyError(f"synergy file {str(path)!r} not found; check the path")
        reader = {".csv": _read_csv, ".txt": _read_csv, ".npy": _read_npy, ".npz": _read_npz}
        fields = reader.get(suffix, _read_mat)(path)
        fields["source"] = path.name
        if mean is not None:
            fields["mean"] = _read_mean(mean)
        try:
            s = np.asarray(fields["S"], dtype=float)
        except (TypeError, ValueError):
            raise SynergyError(f"S in {path.name} is not numeric; store numbers") from None
        rows = s.shape[0] if s.ndim else 0
        m = fields.get("mean")
        if m is not None and s.ndim == 2 and fields.get("joint_names") is None:
            m = np.asarray(m, dtype=float).reshape(-1)
            if m.size == rows + 1:
                _warn(
                    f"{path.name}: dropped the first entry of the mean posture, SynGrasp's "
                    "virtual wrist, to match the rows of S"
                )
                m = m[1:]
            elif m.size + 1 == rows and not s[0].any():
                _warn(
                    f"{path.name}: dropped the zero first row of S, SynGrasp's virtual wrist, "
                    "to match the mean posture"
                )
                s = s[1:]
            fields["S"], fields["mean"] = s, m
        basis = cls(**fields)
        return basis if hand is None else basis.for_hand(hand)

    def save(self, path: str | os.PathLike, *, extra: Mapping[str, Any] | None = None) -> Path:
        """Write the basis to ``path`` (format by suffix), atomically: a temporary file in the same
        directory is renamed onto ``path`` once complete.

        ``extra`` arrays (``.npz`` only) are stored alongside, e.g. the postures it was learnt from.
        Returns the path.
        """
        path = Path(path)
        suffix = _suffix(path)
        if extra and suffix != ".npz":
            raise SynergyError(f"extra arrays can only be saved to .npz, not {suffix}; use .npz")
        if not path.parent.is_dir():
            raise SynergyError(
                f"directory {str(path.parent)!r} does not exist; create it or choose another path"
            )
        if suffix in (".csv", ".txt"):
            data = self._csv_text().encode()
        elif suffix == ".npy":
            lost = [
                n
                for n, v in (
                    ("mean", self.mean),
                    ("joint names", self.joint_names),
                    ("explained variance", self.explained_variance),
                )
                if v is not None
            ]
            if lost:
                _warn(f"{path.name}: .npy holds the matrix only; not saved: {', '.join(lost)}")
            buf = io.BytesIO()
            np.save(buf, np.asarray(self.S), allow_pickle=False)
            data = buf.getvalue()
        elif suffix == ".npz":
            arrays = self._arrays()
            for key, value in (extra or {}).items():
                if key in arrays:
                    raise SynergyError(f"extra array name {key!r} is taken; choose another name")
                arrays[key] = np.asarray(value)
            data = npz_bytes(arrays)
        else:
            data = self._mat_bytes()
        write_atomic(path, data, "synergy basis file")
        return path

    def _arrays(self) -> dict[str, np.ndarray]:
        arrays: dict[str, np.ndarray] = {"S": np.asarray(self.S)}
        if self.mean is not None:
            arrays["mean"] = np.asarray(self.mean)
        if self.joint_names is not None:
            arrays["joint_names"] = np.array(self.joint_names, dtype=str)
        for attr in ("explained_variance", "explained_variance_ratio"):
            if getattr(self, attr) is not None:
                arrays[attr] = np.asarray(getattr(self, attr))
        return arrays

    def _csv_text(self) -> str:
        out = io.StringIO()
        out.write(
            f"# synergy basis ({self.source}): {self.nq} joints (rows) x {self.nz} synergies "
            "(columns) [rad per unit synergy]; column 'mean': mean posture [rad]\n"
        )
        for attr in ("explained_variance", "explained_variance_ratio"):
            v = getattr(self, attr)
            if v is not None:
                out.write(f"# {attr}: {', '.join(repr(float(x)) for x in v)}\n")
        writer = csv.writer(out, lineterminator="\n")
        cols = [f"s{k + 1}" for k in range(self.nz)] + (["mean"] if self.mean is not None else [])
        named = self.joint_names is not None
        writer.writerow((["joint"] if named else []) + cols)
        for i in range(self.nq):
            row = [repr(float(x)) for x in self.S[i]]
            if self.mean is not None:
                row.append(repr(float(self.mean[i])))
            writer.writerow(([self.joint_names[i]] if named else []) + row)
        return out.getvalue()

    def _mat_bytes(self) -> bytes:
        from scipy.io import savemat

        arrays: dict[str, Any] = {"S": np.asarray(self.S)}
        if self.mean is not None:
            arrays["qm"] = np.asarray(self.mean).reshape(-1, 1)
        if self.joint_names is not None:
            arrays["joint_names"] = np.array(self.joint_names, dtype=object)
        for attr in ("explained_variance", "explained_variance_ratio"):
            if getattr(self, attr) is not None:
                arrays[attr] = np.asarray(getattr(self, attr))
        buf = io.BytesIO()
        savemat(buf, arrays)
        return buf.getvalue()


# ---------------------------------------------------------------------------------- helpers
def _suffix(path: Path) -> str:
    suffix = path.suffix.lower()
    if suffix not in _FORMATS:
        raise SynergyError(
            f"cannot tell the format of {path.name!r} from its suffix; use {', '.join(_FORMATS)}"
        )
    return suffix


def npz_bytes(arrays: Mapping[str, np.ndarray]) -> bytes:
    """A compressed ``.npz`` archive of ``arrays`` (as :func:`numpy.savez_compressed`), with fixed
    timestamps so that the same arrays always give the same bytes."""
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


def _is_number(cell: str) -> bool:
    try:
        float(cell)
    except ValueError:
        return False
    return True


def _csv_rows(path: Path) -> tuple[list[tuple[int, list[str]]], dict[str, tuple[int, str]]]:
    """Non-comment rows of a CSV file (with line numbers) and its ``# key: values`` comments."""
    try:
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as exc:
        raise SynergyError(f"cannot read {path.name}: {exc}; give a text CSV file") from None
    rows, meta = [], {}
    for lineno, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if not stripped:
            continue
        if stripped.startswith("#"):
            key, sep, value = stripped[1:].partition(":")
            if sep and key.strip() in ("explained_variance", "explained_variance_ratio"):
                meta[key.strip()] = (lineno, value)
            continue
        cells = [c.strip() for c in next(csv.reader([line]))]
        while cells and cells[-1] == "":
            cells.pop()
        if cells:
            rows.append((lineno, cells))
    if not rows:
        raise SynergyError(f"{path.name} holds no numbers; give comma-separated rows")
    return rows, meta


def _numbers(cells: list[str], path: Path, lineno: int) -> list[float]:
    try:
        return [float(c) for c in cells]
    except ValueError:
        bad = next(c for c in cells if not _is_number(c))
        raise SynergyError(
            f"{path.name} line {lineno}: {bad!r} is not a number; fix the file "
            "(comments start with '#')"
        ) from None


def _read_csv(path: Path) -> dict[str, Any]:
    rows, meta = _csv_rows(path)
    first = rows[0][1]
    header = None
    if any(not _is_number(c) for c in first[1:]) or (
        not _is_number(first[0]) and len(rows) > 1 and _is_number(rows[1][1][0])
    ):
        header = rows.pop(0)[1]
    if not rows:
        raise SynergyError(f"{path.name} has a header but no rows; give one row per joint")
    named = not _is_number(rows[0][1][0])
    names, values = [], []
    for lineno, cells in rows:
        if (not _is_number(cells[0])) != named:
            raise SynergyError(
                f"{path.name} line {lineno}: the first column mixes joint names and numbers; "
                "name every row or none"
            )
        if named:
            names.append(cells[0])
            cells = cells[1:]
        values.append((lineno, _numbers(cells, path, lineno)))
    width = len(values[0][1])
    for lineno, v in values:
        if len(v) != width:
            raise SynergyError(
                f"{path.name} line {lineno} has {len(v)} values, the first row {width}; give every "
                "row the same number of columns"
            )
    table = np.array([v for _, v in values], dtype=float).reshape(len(values), width)
    fields: dict[str, Any] = {"joint_names": tuple(names) if named else None}
    labels = None
    if header is not None:
        labels = [c.lower() for c in (header[1:] if named else header)]
        if len(labels) != width:
            raise SynergyError(
                f"{path.name}: the header labels {len(labels)} columns but the rows have {width}; "
                "label every value column"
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
        fields[key] = _numbers(cells, path, lineno)
    return fields


def _read_npy(path: Path) -> dict[str, Any]:
    try:
        return {"S": np.load(path, allow_pickle=False)}
    except (OSError, ValueError) as exc:
        raise SynergyError(
            f"cannot read {path.name} as .npy ({exc}); give a numeric array file"
        ) from None


def _read_npz(path: Path) -> dict[str, Any]:
    try:
        with np.load(path, allow_pickle=False) as npz:
            arrays = {k: npz[k] for k in npz.files}
    except (OSError, ValueError, zipfile.BadZipFile) as exc:
        raise SynergyError(
            f"cannot read {path.name} as .npz ({exc}); give a numpy archive"
        ) from None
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
    flat = np.asarray(value, dtype=object).reshape(-1)
    return tuple(str(np.asarray(v).reshape(-1)[0]) if np.size(v) else "" for v in flat)


def _read_mat(path: Path) -> dict[str, Any]:
    from scipy.io import loadmat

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
            item = (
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


def _read_mean(mean: Any) -> np.ndarray:
    """A mean posture from a file path or values."""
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
        return np.asarray(_read_npy(path)["S"], dtype=float).reshape(-1)
    if suffix not in (".csv", ".txt"):
        raise SynergyError(f"read the mean posture from a .csv or .npy file, not {path.name}")
    rows, _ = _csv_rows(path)
    if len(rows) > 1 and all(len(c) == 2 and not _is_number(c[0]) for _, c in rows):
        return np.array([_numbers(c[1:], path, n)[0] for n, c in rows])
    return np.array([x for n, c in rows for x in _numbers(c, path, n)])


def read_postures(path: str | os.PathLike) -> tuple[np.ndarray, tuple[str, ...] | None]:
    """Read postures, one per row [rad], and the joint names of the columns when given.

    ``.csv``/``.txt``: comma-separated, ``#`` comments, an optional header row of joint names;
    ``.npy``: a 2-D array.
    """
    path = Path(path)
    if not path.is_file():
        raise SynergyError(f"postures file {str(path)!r} not found; check the path")
    suffix = path.suffix.lower()
    if suffix == ".npy":
        q = np.asarray(_read_npy(path)["S"], dtype=float)
        return q, None
    if suffix not in (".csv", ".txt"):
        raise SynergyError(f"read postures from a .csv or .npy file, not {path.name}")
    rows, _ = _csv_rows(path)
    names = None
    if not all(_is_number(c) for c in rows[0][1]):
        names = tuple(rows.pop(0)[1])
    if not rows:
        raise SynergyError(f"{path.name} has a header but no postures; give one posture per row")
    values = [(n, _numbers(c, path, n)) for n, c in rows]
    width = len(names) if names is not None else len(values[0][1])
    for lineno, v in values:
        if len(v) != width:
            raise SynergyError(
                f"{path.name} line {lineno} has {len(v)} values, expected {width} (one per joint); "
                "give every posture the same joints"
            )
    return np.array([v for _, v in values], dtype=float).reshape(len(values), width), names


def learn_synergies(
    postures: str | os.PathLike | Any,
    hand: Any,
    n_components: int | None = None,
    joint_names: Sequence[str] | None = None,
) -> SynergyBasis:
    """Learn a basis for ``hand`` by PCA of ``postures``.

    ``postures`` is a file (:func:`read_postures`; a header of joint names is matched to the
    hand's joints) or an array, one posture per row (columns: ``joint_names``, or the hand's joint
    order). The basis comes in the hand's joint order (:meth:`SynergyBasis.for_hand`); postures
    outside the hand's joint limits are reported with a :class:`SynergyWarning`.
    """
    hand = _hand_of(hand)
    source = "PCA of postures"
    if isinstance(postures, (str, os.PathLike)):
        source = f"PCA of {Path(postures).name}"
        postures, names = read_postures(postures)
        joint_names = names if joint_names is None else joint_names
    basis = SynergyBasis.from_postures(postures, joint_names, n_components, source=source)
    basis = basis.for_hand(hand)
    q = np.asarray(postures, dtype=float)
    if joint_names is not None:
        names = [str(n).strip() for n in joint_names]
        q = q[:, [names.index(n) for n in hand.joint_names]]
    outside = np.any((q < hand.lower - 1e-9) | (q > hand.upper + 1e-9), axis=1)
    if outside.any():
        _warn(
            f"{int(outside.sum())} of {len(q)} postures lie outside the joint limits of "
            f"{hand.name} (first: posture {int(np.argmax(outside)) + 1}); check the units (rad) "
            "and the joint order"
        )
    return basis


@functools.lru_cache(maxsize=1)
def default_synergies() -> SynergyBasis:
    """The project's synergy basis of the paradigmatic hand (read once, then cached).

    It is the PCA of the simulated grasps of `scripts/posture_corpus.py`
    (``scripts/build_default_synergies.py`` regenerates it): 20 synergies in the paradigmatic
    hand's joint order, named, with the corpus' mean posture and the explained variance.
    """
    if not DEFAULT_SYNERGIES_PATH.is_file():
        raise SynergyError(
            f"the default synergy file {DEFAULT_SYNERGIES_PATH} is missing; regenerate it with "
            "python scripts/build_default_synergies.py"
        )
    basis = SynergyBasis.load(DEFAULT_SYNERGIES_PATH)
    return basis._replace(source="default synergies (paradigmatic hand, simulated grasps)")
