"""Learning a hand's synergy basis from recorded postures: reading posture files, PCA, fitting.

:func:`learn_synergies` is what ``synergy-kin synergies learn`` runs: the postures (a file read
by :func:`read_postures`, or an array) go through :meth:`SynergyBasis.from_postures
<synergy_kin.synergies.SynergyBasis.from_postures>` and come out in the hand's joint order.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from synergy_kin._text import counted
from synergy_kin.errors import SynergyError
from synergy_kin.synergies._shared import csv_rows, hand_of, is_number, numbers, read_npy, warn
from synergy_kin.synergies.basis import SynergyBasis

__all__ = ["read_postures", "learn_synergies"]


def read_postures(path: str | os.PathLike) -> tuple[np.ndarray, tuple[str, ...] | None]:
    """Read postures, one per row [rad], and the joint names of the columns when given.

    ``.csv``/``.txt``: comma-separated, ``#`` comments, an optional header row of joint names;
    ``.npy``: a 2-D array.

    Parameters
    ----------
    path
        The postures file.

    Returns
    -------
    postures : ndarray
        ``m x nq`` [rad].
    joint_names : tuple of str or None
        The header's names, or None without a header (and for ``.npy``).
    """
    path = Path(path)
    if not path.is_file():
        raise SynergyError(f"postures file {str(path)!r} not found; check the path")
    suffix = path.suffix.lower()
    if suffix == ".npy":
        q = np.asarray(read_npy(path), dtype=float)
        return q, None
    if suffix not in (".csv", ".txt"):
        raise SynergyError(f"read postures from a .csv or .npy file, not {path.name}")
    rows, _ = csv_rows(path)
    names = None
    if not all(is_number(c) for c in rows[0][1]):
        names = tuple(rows.pop(0)[1])
    if not rows:
        raise SynergyError(f"{path.name} has a header but no postures; give one posture per row")
    values = [(n, numbers(c, path, n)) for n, c in rows]
    width = len(names) if names is not None else len(values[0][1])
    for lineno, v in values:
        if len(v) != width:
            raise SynergyError(
                f"{path.name} line {lineno} has {counted(len(v), 'value')}, expected {width} (one "
                "per joint); "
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

    Parameters
    ----------
    postures
        A postures file, or ``m x nq`` postures [rad].
    hand
        A :class:`synergy_kin.Hand`, a built-in hand name or a description path.
    n_components
        How many synergies to keep; default: every component of non-zero variance.
    joint_names
        The joint of each column of ``postures``, overriding a file's header.

    Returns
    -------
    SynergyBasis
        The learnt basis, fitted to ``hand``.
    """
    hand = hand_of(hand)
    source = "PCA of postures"
    if isinstance(postures, (str, os.PathLike)):
        source = f"PCA of {Path(postures).name}"
        postures, header = read_postures(postures)
        joint_names = header if joint_names is None else joint_names
    basis = SynergyBasis.from_postures(postures, joint_names, n_components, source=source)
    basis = basis.for_hand(hand)
    q = np.asarray(postures, dtype=float)
    if joint_names is not None:
        columns = [str(n).strip() for n in joint_names]
        q = q[:, [columns.index(n) for n in hand.joint_names]]
    # a small slack: postures recorded at a limit may exceed it by rounding
    outside = np.any((q < hand.lower - 1e-9) | (q > hand.upper + 1e-9), axis=1)
    if outside.any():
        warn(
            f"{int(outside.sum())} of {len(q)} postures {'lies' if outside.sum() == 1 else 'lie'} "
            "outside the joint limits of "
            f"{hand.name} (first: posture {int(np.argmax(outside)) + 1}); check the units (rad) "
            "and the joint order"
        )
    return basis
