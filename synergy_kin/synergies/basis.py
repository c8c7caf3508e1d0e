"""The synergy basis of a hand: the matrix S_h (joints x synergies) and its mean posture.

A :class:`SynergyBasis` holds ``S`` (``nq x nz``, column ``k`` the joint-space direction of synergy
``k`` [rad per unit synergy]), optionally the ``mean`` posture (``nq``, [rad]) the synergies act
around, the ``joint_names`` of its rows and, when it was learnt, the variance each synergy explains.
Bases come from files (:meth:`SynergyBasis.load`, formats in :mod:`synergy_kin.synergies.formats`),
from postures by PCA (:meth:`SynergyBasis.from_postures`, :mod:`synergy_kin.synergies.pca`), or
ship with the project (:func:`synergy_kin.synergies.default_synergies`, the PCA of the simulated
grasps of `scripts/posture_corpus.py`).

SynGrasp puts a virtual wrist joint first in a hand's joint vector, so its ``S`` has a zero first
row. When a basis without joint names has one row more than the hand it is used with
(:meth:`SynergyBasis.for_hand`) and that row is zero, the row is dropped with a
:class:`~synergy_kin.errors.SynergyWarning` saying so.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from synergy_kin._text import counted
from synergy_kin.errors import SynergyError
from synergy_kin.synergies._shared import hand_of, warn
from synergy_kin.synergies.formats import read_basis, read_mean, write_basis
from synergy_kin.synergies.pca import principal_components

__all__ = ["SynergyBasis"]


def _readonly(a: np.ndarray) -> np.ndarray:
    """A read-only float copy: a frozen basis must not change through its arrays."""
    a = np.array(a, dtype=float, copy=True)
    a.setflags(write=False)
    return a


def _vector(values: Any, n: int, what: str, where: str) -> np.ndarray:
    """``values`` as ``n`` finite floats (a row or column is flattened), else a SynergyError."""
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
                    f"{where} names {counted(len(names), 'joint')} but its matrix has "
                    f"{counted(nq, 'row')}; give one "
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
        """A copy with ``changes`` (field name -> value), checked again."""
        fields: dict[str, Any] = {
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
        return self._replace(mean=read_mean(mean))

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
        hand = hand_of(hand)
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
            warn(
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
        source
            Where the basis came from, for messages.

        Returns
        -------
        SynergyBasis
            ``S`` the principal directions (orthonormal columns) by decreasing variance, signed by
            the convention of :mod:`synergy_kin.synergies.pca`; ``mean`` the mean posture; the
            variance of the postures along each direction and its ratio to their total variance.
        """
        comps, mean, var, ratio = principal_components(postures, n_components)
        return cls(
            comps,
            mean,
            None if joint_names is None else tuple(joint_names),
            var,
            ratio,
            source,
        )

    # -------------------------------------------------------------------------------- I/O
    @classmethod
    def load(cls, path: str | os.PathLike, hand: Any = None, mean: Any = None) -> SynergyBasis:
        """Read a basis from ``path`` (format by suffix: see :mod:`synergy_kin.synergies.formats`).

        Parameters
        ----------
        path
            A ``.csv``/``.txt``, ``.npy``, ``.npz`` or ``.mat`` file.
        hand
            When given (a Hand, built-in name or path), the basis is returned
            :meth:`for_hand`.
        mean
            The mean posture, overriding any in the file: a file (CSV of one row or column, or
            ``.npy``) or the values [rad].
        """
        basis = cls(**read_basis(path, mean))
        return basis if hand is None else basis.for_hand(hand)

    def save(
        self,
        path: str | os.PathLike,
        *,
        extra: Mapping[str, Any] | None = None,
        force: bool = False,
    ) -> Path:
        """Write the basis to ``path`` (format by suffix), atomically: a temporary file in the same
        directory is renamed onto ``path`` once complete.

        ``extra`` arrays (``.npz`` only) are stored alongside, e.g. the postures it was learnt from.
        An existing file is overwritten only when it is a basis synergy_kin wrote
        (:func:`~synergy_kin.synergies.formats.basis_file_kind`), or with ``force``. Returns the
        path.
        """
        return write_basis(self, path, extra, force=force)
