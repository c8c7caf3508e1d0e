"""A quality table and where its grasps come from: :class:`GraspSource`, :class:`QualityTable`.

Tables I-II rate one grasp per column (the paradigmatic hand's for P, a robot's for each mapping)
with every synergy subset of the rows. How those grasps are made is a :class:`GraspSource`: the
contacts placed on the object (:class:`~synergy_kin.paper.placed_grasps.PlacedGrasps`), the hands
closed along synergy 1 (:class:`~synergy_kin.paper.closed_grasps.ClosedGrasps`), or any other
(a subclass and its :class:`TableGrasp`). The source also says what its tables print besides the
cells (rows under the table, the report's headings and notes, its files' names and records), so
that one builder (:func:`synergy_kin.paper.quality_tables`) and one report writer
(:func:`synergy_kin.paper.write_quality_report`) serve every source.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Generic, TypeVar

import numpy as np
from numpy.typing import NDArray

from synergy_kin.errors import MappingError
from synergy_kin.grasp import GraspAnalysis
from synergy_kin.hands import Hand
from synergy_kin.paper.parameters import QualityParameters
from synergy_kin.paper.setups import GraspSetup

__all__ = [
    "GraspSource",
    "QualityCell",
    "QualityResults",
    "QualityTable",
    "TableGrasp",
    "quality_cell",
]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class QualityCell:
    """One cell of a quality table.

    Attributes
    ----------
    row, column : str
    synergies : tuple of int
        1-based synergy numbers.
    force_closure : bool
    cost : float
        Minimum force-closure cost [1/N^2] over the controllable internal forces (reported in
        the table only with force closure; NaN where the grasp has no analysis).
    internal_forces : int
        Dimension of the controllable internal forces (columns of E).
    converged : bool
        Whether the optimiser's stopping test was met.
    """

    row: str
    column: str
    synergies: tuple[int, ...]
    force_closure: bool
    cost: float
    internal_forces: int
    converged: bool

    @property
    def value(self) -> float | None:
        """The table value: the cost with force closure, else None."""
        return self.cost if self.force_closure else None

    @property
    def text(self) -> str:
        """The table text: the cost to 3 significant digits, or ``-``."""
        return f"{self.cost:.3g}" if self.force_closure else "-"

    def fields(self) -> dict[str, Any]:
        """The cell's values in a cells file, by column name, at full precision."""
        return {
            "synergies": self.row,
            "column": self.column,
            "force_closure": int(self.force_closure),
            "cost_if_force_closure": "" if self.value is None else repr(self.value),
            "optimum_cost": repr(self.cost),
            "internal_force_dim": self.internal_forces,
            "optimiser_converged": int(self.converged),
        }


def quality_cell(
    row: str, column: str, subset: Sequence[int], analysis: GraspAnalysis | None
) -> QualityCell:
    """The cell of a grasp analysis with the 0-based synergy ``subset`` (None: no analysis, so
    no force closure)."""
    numbers = tuple(int(i) + 1 for i in subset)
    if analysis is None:
        return QualityCell(row, column, numbers, False, float("nan"), 0, False)
    return QualityCell(
        row=row,
        column=column,
        synergies=numbers,
        force_closure=analysis.force_closure,
        cost=float(analysis.cost),
        internal_forces=int(analysis.E.shape[1]),
        converged=analysis.optimum.converged,
    )


class TableGrasp(ABC):
    """One column's grasp: a hand holding its object, analysed for any synergy subset.

    Attributes
    ----------
    column : str
        ``P`` or a mapping (``VE``, ``VS``, ``JtJ``, ``F``).
    hand : Hand
        The hand that grasps.
    """

    column: str
    hand: Hand

    @abstractmethod
    def analyse(
        self, S: FloatArray, subset: Sequence[int], params: QualityParameters
    ) -> GraspAnalysis | None:
        """The grasp analysed with the columns ``subset`` (0-based) of the synergy matrix ``S``
        (this hand's, nq x nz), or None where the grasp admits none (then no force closure)."""

    def summary(self) -> dict[str, str]:
        """Rows printed under the table's (label -> this column's text); none by default."""
        return {}

    def fields(self) -> dict[str, Any]:
        """This grasp's values in the cells file, by column name; none by default."""
        return {}


G = TypeVar("G", bound=TableGrasp)


@dataclass(frozen=True, eq=False)
class QualityTable(Generic[G]):
    """Grasp quality of one robot hand and object, rows x columns.

    Attributes
    ----------
    kind : str
        Object (``"sphere"`` or ``"cube"``).
    robot : str
        Robot hand.
    setup : GraspSetup
        The set-up: its hands, starts, hand-placed grasps and ``k_sc``.
    rows : tuple of str
    columns : tuple of str
    cells : tuple of tuple of QualityCell
        ``cells[i][j]`` is row i, column j.
    grasps : dict of str to TableGrasp
        The grasp of each column.
    synergy_matrices : dict of str to ndarray
        The matrix of each column (:func:`~synergy_kin.paper.mapped_synergy_matrices`).
    """

    kind: str
    robot: str
    setup: GraspSetup
    rows: tuple[str, ...]
    columns: tuple[str, ...]
    cells: tuple[tuple[QualityCell, ...], ...]
    grasps: dict[str, G]
    synergy_matrices: dict[str, FloatArray] = field(repr=False)

    @property
    def k_sc(self) -> float:
        """The set-up's scaling factor (the robot's object is the human's scaled by it)."""
        return self.setup.k_sc

    def cell(self, row: str, column: str) -> QualityCell:
        """The cell of a row label and a column name."""
        return self.cells[self.rows.index(row)][self.columns.index(column)]

    def value(self, row: str, column: str) -> float | None:
        """The cost with force closure, else None."""
        return self.cell(row, column).value

    def summary_rows(self) -> list[tuple[str, list[str]]]:
        """The rows printed under the cells: each label with every column's text."""
        grasps = [self.grasps[c] for c in self.columns]
        labels = list(grasps[0].summary()) if grasps else []
        return [(label, [g.summary()[label] for g in grasps]) for label in labels]

    def markdown(self) -> str:
        """The table as Markdown, with the source's rows under the cells."""
        lines = [
            "| Synergies | " + " | ".join(self.columns) + " |",
            "|---|" + "---:|" * len(self.columns),
        ]
        for label, row in zip(self.rows, self.cells, strict=True):
            lines.append(f"| {label} | " + " | ".join(c.text for c in row) + " |")
        for label, texts in self.summary_rows():
            lines.append(f"| {label} | " + " | ".join(texts) + " |")
        return "\n".join(lines)


@dataclass(frozen=True, eq=False)
class QualityResults(Generic[G]):
    """Tables I (sphere) and II (cube) for each robot hand from one grasp source.

    Attributes
    ----------
    tables : tuple of QualityTable
    params : QualityParameters
    synergy_name : str
    n_synergies : int
        Columns of the basis.
    elapsed : float
        Computation time [s].
    source : GraspSource
        Where the grasps came from.
    """

    tables: tuple[QualityTable[G], ...]
    params: QualityParameters
    synergy_name: str
    n_synergies: int
    elapsed: float
    source: GraspSource[G]

    def table(self, robot: str, kind: str) -> QualityTable[G]:
        """The table of a robot hand and an object."""
        for t in self.tables:
            if t.robot == robot and t.kind == kind:
                return t
        raise MappingError(f"no {self.source.noun} for robot {robot!r} and object {kind!r}")


class GraspSource(ABC, Generic[G]):
    """Where a table's grasps come from, and how its tables are told apart in the report.

    Attributes
    ----------
    noun : str
        What one of its tables is called in messages (``"table"``, ``"closed-grasp table"``).
    key : str
        Its entry in ``parameters.json``; its cells file is ``{key}_cells.csv``.
    prefix : str
        Prefix of its tables' CSV files (``{prefix}table_i_sphere.csv``, ...).
    cell_columns : tuple of str
        The columns of its cells file: the table's ``object`` and ``hand``, then names of
        :meth:`QualityCell.fields` or of its grasps' :meth:`TableGrasp.fields`.
    legend : str
        Printed under each of its tables in the report.
    """

    noun: str
    key: str
    prefix: str
    cell_columns: tuple[str, ...]
    legend: str

    @abstractmethod
    def grasps(
        self, setup: GraspSetup, matrices: dict[str, FloatArray], params: QualityParameters
    ) -> dict[str, G]:
        """The grasp of each column of ``matrices`` (the columns' synergy matrices, in column
        order) on the set-up's hands and object."""

    @abstractmethod
    def table_heading(self, table: QualityTable[G]) -> str:
        """The report's heading of one table."""

    @abstractmethod
    def notes(self, table: QualityTable[G]) -> list[str]:
        """The report's lines after one table's legend (its grasps)."""

    @abstractmethod
    def record(self, results: QualityResults[G]) -> dict[str, Any]:
        """The source's entry in ``parameters.json`` without its tables: its settings."""

    @abstractmethod
    def table_record(self, table: QualityTable[G]) -> dict[str, Any]:
        """One table in ``parameters.json``."""

    def heading(self, results: QualityResults[G]) -> list[str]:
        """The report's lines before the source's tables; none by default."""
        return []

    def object_heading(self, kind: str) -> list[str]:
        """The report's lines before the tables of one object; none by default."""
        return []

    def object_footer(self, results: QualityResults[G]) -> list[str]:
        """The report's lines after the tables of one object; none by default."""
        return []
