"""The tables' CSV files, one per object kind, shared by the hand-placed and the closed report."""

from __future__ import annotations

import csv
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from synergy_kin.paper.setups import TABLE_OBJECTS
from synergy_kin.paper.tables import TABLE_NAMES

__all__ = ["write_object_tables_csv"]


def write_object_tables_csv(
    tables: Sequence[Any],
    out: Path,
    prefix: str = "",
    extra_rows: Callable[[Any], list[list[Any]]] | None = None,
) -> list[str]:
    """One CSV per object kind in ``out`` (``{prefix}table_i_sphere.csv``, ...): each table's
    rows as printed, with the robot and the row label, then ``extra_rows(table)``; their names.
    ``tables`` have ``kind``, ``robot``, ``rows``, ``columns`` and ``cells`` (with ``text``)."""
    names = []
    for kind in TABLE_OBJECTS:
        of_kind = [t for t in tables if t.kind == kind]
        if not of_kind:
            continue
        name = f"{prefix}{TABLE_NAMES.get(kind, kind).replace(' ', '_').lower()}_{kind}.csv"
        with open(out / name, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["hand", "synergies", *of_kind[0].columns])
            for t in of_kind:
                for label, row in zip(t.rows, t.cells, strict=True):
                    w.writerow([t.robot, label, *[c.text for c in row]])
                w.writerows(extra_rows(t) if extra_rows is not None else [])
        names.append(name)
    return names
