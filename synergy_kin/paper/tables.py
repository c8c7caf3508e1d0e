"""Tables I (sphere) and II (cube): the grasp quality of each synergy subset and mapping.

Rows are synergy subsets; columns the paradigmatic hand with its own synergies (P) and the
mappings onto a robot hand (VE, VS, JtJ, F). Each cell is the minimum of SynGrasp's force-closure
cost (:func:`synergy_kin.grasp.analyse_grasp`) over the internal forces the synergy subset can
control, or "-" when force closure is not achievable.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from synergy_kin.errors import MappingError
from synergy_kin.hands import Hand
from synergy_kin.mapping import Mapper
from synergy_kin.paper._shared import prepare
from synergy_kin.paper.analysis import analyse_hand_grasp
from synergy_kin.paper.parameters import QualityParameters
from synergy_kin.paper.setups import TABLE_OBJECTS, GraspSetup, grasp_setup

__all__ = [
    "COLUMNS",
    "COLUMN_METHODS",
    "ROWS",
    "TABLE_NAMES",
    "QualityCell",
    "QualityTable",
    "QualityResults",
    "mapped_synergy_matrices",
    "quality_table",
    "quality_tables",
]

FloatArray = NDArray[np.float64]

#: Table columns: the paradigmatic hand, then the mappings.
COLUMNS: tuple[str, ...] = ("P", "VE", "VS", "JtJ", "F")
#: The :class:`synergy_kin.Mapper` method of each mapped column.
COLUMN_METHODS: dict[str, str] = {
    "VE": "ellipsoid",
    "VS": "sphere",
    "JtJ": "joint_to_joint",
    "F": "fingertip",
}
#: Table rows: label and synergy subset (0-based columns of the basis).
ROWS: tuple[tuple[str, tuple[int, ...]], ...] = (
    ("Syn 1", (0,)),
    ("Syn 2", (1,)),
    ("Syn 3", (2,)),
    ("Syn [1-2]", (0, 1)),
    ("Syn [1-3]", (0, 1, 2)),
)
#: The paper's table of each object.
TABLE_NAMES: dict[str, str] = {"sphere": "Table I", "cube": "Table II"}


def mapped_synergy_matrices(
    setup: GraspSetup,
    S_h: ArrayLike,
    *,
    solver: str = "pinv",
    k_sc: float | None = None,
    methods: Sequence[str] = COLUMNS,
    params: QualityParameters | None = None,
) -> dict[str, FloatArray]:
    """The synergy matrix of each column at the grasp configurations.

    ``P`` is ``S_h`` itself (human nq x nz); the others are the robot's ``S_r`` (robot nq x nz)
    of :meth:`synergy_kin.Mapper.synergy_matrix` for the column's method, with both hands'
    contacts as reference points and the set-up's ``k_sc`` (or ``k_sc``).

    Parameters
    ----------
    setup : GraspSetup
    S_h : array_like, shape (human nq, nz)
        The paradigmatic hand's synergy matrix [rad per synergy unit].
    solver : str
        Solver of the mapping's ``J_r^#``.
    k_sc : float, optional
        Scaling factor of the mapping; default the set-up's.
    methods : sequence of str
        Columns (default :data:`COLUMNS`).
    params : QualityParameters, optional
        Their mapping options (:meth:`QualityParameters.method_options`).

    Returns
    -------
    dict of str to ndarray
        The synergy matrix of each column [rad per synergy unit].
    """
    options = params or QualityParameters()
    S = np.asarray(S_h, dtype=float)
    out: dict[str, FloatArray] = {}
    for col in methods:
        if col == "P":
            out[col] = S.copy()
            continue
        if col not in COLUMN_METHODS:
            raise MappingError(f"unknown column {col!r}; use {', '.join(COLUMNS)}")
        mapper = Mapper(
            setup.human_hand,
            setup.robot_hand,
            COLUMN_METHODS[col],
            solver,
            S,
            human_q0=setup.human.q,
            robot_q0=setup.robot.q,
            k_sc=setup.k_sc if k_sc is None else k_sc,
            **options.method_options(COLUMN_METHODS[col]),
        )
        out[col] = mapper.synergy_matrix()
    return out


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
        the table only with force closure).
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


@dataclass(frozen=True, eq=False)
class QualityTable:
    """Grasp quality of one robot hand and object, rows x columns.

    Attributes
    ----------
    kind : str
        Object.
    robot : str
        Robot hand.
    setup : GraspSetup
    rows : tuple of str
    columns : tuple of str
    cells : tuple of tuple of QualityCell
        ``cells[i][j]`` is row i, column j.
    synergy_matrices : dict of str to ndarray
        The matrix of each column (:func:`mapped_synergy_matrices`).
    """

    kind: str
    robot: str
    setup: GraspSetup
    rows: tuple[str, ...]
    columns: tuple[str, ...]
    cells: tuple[tuple[QualityCell, ...], ...]
    synergy_matrices: dict[str, FloatArray] = field(repr=False)

    def cell(self, row: str, column: str) -> QualityCell:
        """The cell of a row label and a column name."""
        return self.cells[self.rows.index(row)][self.columns.index(column)]

    def value(self, row: str, column: str) -> float | None:
        """The cost with force closure, else None."""
        return self.cell(row, column).value

    def markdown(self) -> str:
        """The table as Markdown."""
        lines = [
            "| Synergies | " + " | ".join(self.columns) + " |",
            "|---|" + "---:|" * len(self.columns),
        ]
        for label, row in zip(self.rows, self.cells, strict=True):
            lines.append(f"| {label} | " + " | ".join(c.text for c in row) + " |")
        return "\n".join(lines)


@dataclass(frozen=True, eq=False)
class QualityResults:
    """Tables I (sphere) and II (cube) for each robot hand, with every parameter.

    Attributes
    ----------
    tables : tuple of QualityTable
    params : QualityParameters
    synergy_name : str
    n_synergies : int
        Columns of the basis.
    elapsed : float
        Computation time [s].
    """

    tables: tuple[QualityTable, ...]
    params: QualityParameters
    synergy_name: str
    n_synergies: int
    elapsed: float

    def table(self, robot: str, kind: str) -> QualityTable:
        """The table of a robot hand and an object."""
        for t in self.tables:
            if t.robot == robot and t.kind == kind:
                return t
        raise MappingError(f"no table for robot {robot!r} and object {kind!r}")


def quality_table(
    setup: GraspSetup,
    S_h: ArrayLike,
    params: QualityParameters | None = None,
    *,
    rows: Sequence[tuple[str, Sequence[int]]] = ROWS,
    columns: Sequence[str] = COLUMNS,
) -> QualityTable:
    """Grasp quality of a set-up for every synergy subset (rows) and mapping (columns).

    Parameters
    ----------
    setup : GraspSetup
    S_h : array_like, shape (human nq, nz)
        The paradigmatic hand's synergy matrix.
    params : QualityParameters, optional
    rows : sequence of (label, subset)
        Subsets as 0-based synergy columns; default :data:`ROWS`.
    columns : sequence of str
        Default :data:`COLUMNS`.

    Returns
    -------
    QualityTable
    """
    params = params or QualityParameters()
    mats = mapped_synergy_matrices(
        setup, S_h, solver=params.solver, methods=columns, params=params
    )
    cells = []
    for label, subset in rows:
        line = []
        for col in columns:
            grasp, hand = (
                (setup.human, setup.human_hand) if col == "P" else (setup.robot, setup.robot_hand)
            )
            res = analyse_hand_grasp(grasp, hand, mats[col], list(subset), params)
            line.append(
                QualityCell(
                    row=label,
                    column=col,
                    synergies=tuple(int(i) + 1 for i in subset),
                    force_closure=res.force_closure,
                    cost=float(res.cost),
                    internal_forces=int(res.E.shape[1]),
                    converged=res.optimum.converged,
                )
            )
        cells.append(tuple(line))
    return QualityTable(
        kind=setup.kind,
        robot=setup.robot.hand,
        setup=setup,
        rows=tuple(label for label, _ in rows),
        columns=tuple(columns),
        cells=tuple(cells),
        synergy_matrices=mats,
    )


def quality_tables(
    *,
    robots: Sequence[str | Hand] = ("modular", "dlr_hit2"),
    objects: Sequence[str] = TABLE_OBJECTS,
    synergies: Any = None,
    synergy_name: str | None = None,
    params: QualityParameters | None = None,
    solver: str | None = None,
) -> QualityResults:
    """Tables I (sphere) and II (cube) of the paper for each robot hand.

    Parameters
    ----------
    robots : sequence of str or Hand
        Robot hands (default the modular and DLR/HIT II hands).
    objects : sequence of str
        Objects (default sphere and cube).
    synergies
        Synergy basis (:func:`resolve_synergies`; default ``default_synergies()``).
    synergy_name : str, optional
        Label of the basis in the report.
    params : QualityParameters, optional
        Default: SynGrasp's parameters (see the class).
    solver : str, optional
        Overrides ``params.solver``.

    Returns
    -------
    QualityResults
    """
    start = time.perf_counter()
    params, human, S_h, mean, label = prepare(params, solver, synergies, synergy_name)
    basis = (S_h, mean)
    tables = []
    for robot in robots:
        for kind in objects:
            setup = grasp_setup(
                robot, kind, synergies=basis, synergy_name=label, params=params, human=human
            )
            tables.append(quality_table(setup, S_h, params))
    return QualityResults(
        tables=tuple(tables),
        params=params,
        synergy_name=label,
        n_synergies=int(S_h.shape[1]),
        elapsed=time.perf_counter() - start,
    )
