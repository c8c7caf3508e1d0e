"""Tables I-II from grasps made by closing the hands along synergy 1: :func:`closed_quality_tables`.

The hand-placed tables (:mod:`synergy_kin.paper.tables`) put the contacts on the object by a
solver; here every hand makes its grasp itself, as the paper's hands did:

* The paradigmatic hand starts at the set-up's start (the basis's mean posture) and closes
  along synergy 1 of the basis (:func:`synergy_kin.grasp.closing.close_hand`; each link stops its
  joints at its first touch). The sign of synergy 1 is the one that closes the hand: the sign
  for which the contact tips' spread about their centroid (``sum |p_i - c|^2``) decreases at the
  start. Each robot closes from its start along each method's mapped synergy 1 (the columns VE,
  VS, JtJ, F of :func:`synergy_kin.paper.tables.mapped_synergy_matrices`, mapped at the
  hand-placed set-up's grasp with its ``k_sc``) with the human's sign: the mappings are linear,
  so the same synergy rate drives both hands.
* The objects: :func:`synergy_kin.paper.closed_objects.closing_object` (the human's sphere or cube
  where its tips close, halfway through their closure; each robot's the human's scaled by the
  set-up's ``k_sc``, the ratio of the two hands' contact-tip enclosing spheres at their starts).
* Each cell: the minimum force-closure cost of the paper's tables (SynGrasp's ``SGVcost`` over
  the controllable internal forces, :func:`synergy_kin.grasp.closure_analysis.analyse_closure`
  with :class:`~synergy_kin.paper.QualityParameters`) on the closure's contacts, each contact
  fixed to the link that touched, for the row's synergy subset of the column's synergy matrix
  (the human's own for P, the mapped one for the others); "-" without force closure, and for a
  closure with fewer than 3 contacts (or contacts on one line). Each grasp also gets its
  Ferrari-Canny epsilon (:func:`synergy_kin.grasp.epsilon.ferrari_canny`, L1, the tables' mu,
  8-edge cones, torques over the object's radius) and its contacts.
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from synergy_kin.errors import GeometryError, MappingError
from synergy_kin.grasp.closing import CONTACT_TOLERANCE, STEP, Closure, close_hand
from synergy_kin.grasp.closure_analysis import analyse_closure
from synergy_kin.grasp.epsilon import ferrari_canny
from synergy_kin.hands import Hand
from synergy_kin.paper._shared import prepare
from synergy_kin.paper.closed_objects import closing_object
from synergy_kin.paper.parameters import QualityParameters
from synergy_kin.paper.setups import TABLE_OBJECTS, GraspSetup, grasp_setup
from synergy_kin.paper.tables import COLUMNS, ROWS, QualityCell, mapped_synergy_matrices

__all__ = [
    "EPSILON_EDGES",
    "ClosedGrasp",
    "ClosedResults",
    "ClosedTable",
    "closed_quality_table",
    "closed_quality_tables",
    "closing_sign",
]

#: Edges of the linearised friction cones of epsilon.
EPSILON_EDGES = 8


@dataclass(frozen=True, eq=False)
class ClosedGrasp:
    """One hand's grasp of a closed-grasp table (one column).

    Attributes
    ----------
    column : str
        ``P`` or a mapping (``VE``, ``VS``, ``JtJ``, ``F``).
    hand : Hand
        The hand that closed.
    direction : float
        The sign of synergy 1 it closed along (+1 or -1).
    closure : Closure
        :func:`~synergy_kin.grasp.closing.close_hand`'s result: ``q``, the contacts, the object.
    epsilon : float
        Ferrari-Canny epsilon (L1; 0 without force closure or without contacts).
    """

    column: str
    hand: Hand = field(repr=False)
    direction: float
    closure: Closure
    epsilon: float

    @property
    def n_contacts(self) -> int:
        """Number of contacts."""
        return self.closure.contacts.n

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready description (q in the hand's joint order, points in its base frame)."""
        c = self.closure.contacts
        return {
            "column": self.column,
            "hand": self.hand.name,
            "direction": self.direction,
            "joints": list(self.closure.joints),
            "q_rad": self.closure.q.tolist(),
            "contacts": {
                "points_m": c.points.tolist(),
                "normals": c.normals.tolist(),
                "links": list(c.links),
                "distances_m": c.distances.tolist(),
            },
            "formed": self.closure.formed,
            "epsilon": self.epsilon,
            "object": self.closure.object.as_dict(),
        }


@dataclass(frozen=True, eq=False)
class ClosedTable:
    """Quality of the closed grasps of one robot hand and object, rows x columns.

    Attributes
    ----------
    kind : str
        ``"sphere"`` or ``"cube"``.
    robot : str
    rows, columns : tuple of str
    cells : tuple of tuple of QualityCell
        ``cells[i][j]``: row i, column j (cost NaN where there is no analysis).
    grasps : dict of str to ClosedGrasp
        The grasp of each column.
    k_sc : float
        The robot's object is the human's scaled by it.
    synergy_matrices : dict of str to ndarray
        The synergy matrix of each column.
    """

    kind: str
    robot: str
    rows: tuple[str, ...]
    columns: tuple[str, ...]
    cells: tuple[tuple[QualityCell, ...], ...]
    grasps: dict[str, ClosedGrasp]
    k_sc: float
    synergy_matrices: dict[str, np.ndarray] = field(repr=False)

    def cell(self, row: str, column: str) -> QualityCell:
        """The cell of a row label and a column name."""
        return self.cells[self.rows.index(row)][self.columns.index(column)]

    def markdown(self) -> str:
        """The table as Markdown, with the epsilon and the contacts of each column's grasp."""
        lines = [
            "| Synergies | " + " | ".join(self.columns) + " |",
            "|---|" + "---:|" * len(self.columns),
        ]
        for label, row in zip(self.rows, self.cells, strict=True):
            lines.append(f"| {label} | " + " | ".join(c.text for c in row) + " |")
        grasps = [self.grasps[c] for c in self.columns]
        lines.append("| epsilon | " + " | ".join(f"{g.epsilon:.3g}" for g in grasps) + " |")
        lines.append("| contacts | " + " | ".join(str(g.n_contacts) for g in grasps) + " |")
        return "\n".join(lines)


@dataclass(frozen=True, eq=False)
class ClosedResults:
    """The closed-grasp Tables I (sphere) and II (cube) for each robot hand.

    Attributes
    ----------
    tables : tuple of ClosedTable
    params : QualityParameters
    synergy_name : str
    tolerance, step : float
        The closures' contact tolerance [m] and joint step [rad].
    elapsed : float
        Computation time [s].
    """

    tables: tuple[ClosedTable, ...]
    params: QualityParameters
    synergy_name: str
    tolerance: float
    step: float
    elapsed: float

    def table(self, robot: str, kind: str) -> ClosedTable:
        """The table of a robot hand and an object."""
        for t in self.tables:
            if t.robot == robot and t.kind == kind:
                return t
        raise MappingError(f"no closed-grasp table for robot {robot!r} and object {kind!r}")


def closing_sign(hand: Hand, q0: np.ndarray, s: np.ndarray) -> float:
    """+1 or -1: the sign of ``s`` along which the contact tips' spread ``sum |p_i - c|^2``
    about their centroid ``c`` decreases at ``q0`` (+1 when it does not change)."""
    p, J = hand.kinematics(q0)
    v = (J @ s).reshape(-1, 3)
    # d/dt sum |p_i - c|^2 = 2 sum (p_i - c) . v_i (the centroid's own rate cancels)
    rate = float(np.sum((p - p.mean(axis=0)) * v))
    return -1.0 if rate > 0.0 else 1.0


def _cells(
    column: str,
    grasp: ClosedGrasp,
    S: np.ndarray,
    rows: Sequence[tuple[str, Sequence[int]]],
    params: QualityParameters,
) -> list[QualityCell]:
    """The column's cell of every row: the cost on the closure's contacts, or "-"."""
    out = []
    for label, subset in rows:
        numbers = tuple(int(i) + 1 for i in subset)
        try:
            res = analyse_closure(
                grasp.hand, grasp.closure, S, list(subset), **params.grasp_kwargs()
            )
        except GeometryError:  # fewer than 3 contacts, or on one line: no force closure
            out.append(QualityCell(label, column, numbers, False, float("nan"), 0, False))
            continue
        out.append(
            QualityCell(
                label, column, numbers, res.force_closure, float(res.cost), int(res.E.shape[1]),
                res.optimum.converged,
            )
        )  # fmt: skip
    return out


def _grasp(
    column: str, hand: Hand, obj: Any, S: np.ndarray, sign: float, q0: np.ndarray,
    params: QualityParameters, step: float, tolerance: float,
) -> ClosedGrasp:  # fmt: skip
    """Close ``hand`` on ``obj`` along ``sign`` times column 1 of ``S`` and rate it."""
    closure = close_hand(hand, obj, S[:, :1], sign, start=q0, step=step, tolerance=tolerance)
    c = closure.contacts
    eps = 0.0
    if c.n:
        eps = ferrari_canny(c.points, c.normals, obj.center, mu=params.mu, edges=EPSILON_EDGES,
                            length=obj.radius).epsilon  # fmt: skip
    return ClosedGrasp(column, hand, sign, closure, float(eps))


def closed_quality_table(
    setup: GraspSetup,
    S_h: np.ndarray,
    params: QualityParameters | None = None,
    *,
    rows: Sequence[tuple[str, Sequence[int]]] = ROWS,
    columns: Sequence[str] = COLUMNS,
    step: float = STEP,
    tolerance: float = CONTACT_TOLERANCE,
) -> ClosedTable:
    """The closed-grasp table of one set-up (its hands, starts, ``k_sc`` and mapped synergies).

    Parameters
    ----------
    setup : GraspSetup
        The hand-placed set-up (:func:`synergy_kin.paper.grasp_setup`).
    S_h : ndarray, (human nq, nz)
        The paradigmatic hand's synergy matrix.
    params : QualityParameters, optional
    rows : sequence of (label, subset)
        0-based synergy subsets; default :data:`synergy_kin.paper.ROWS`.
    columns : sequence of str
        Default :data:`synergy_kin.paper.COLUMNS` (``P`` first: the robots' objects are scaled
        from the human's).
    step, tolerance : float
        The closures' joint step [rad] and contact tolerance [m].

    Returns
    -------
    ClosedTable
    """
    params = params or QualityParameters()
    cols = list(columns)
    if not cols or cols[0] != "P":
        raise MappingError(f"columns {cols} must start with P (the robots' objects scale its)")
    S_h = np.asarray(S_h, dtype=float)
    mats = mapped_synergy_matrices(setup, S_h, solver=params.solver, methods=cols, params=params)
    human, robot = setup.human_hand, setup.robot_hand
    qh0, qr0 = setup.human.q_start, setup.robot.q_start
    sign = closing_sign(human, qh0, S_h[:, 0])
    human_thumb = [i == 0 for i in range(human.n_points)]
    robot_thumb = [human_thumb[j] for j in setup.pairs]
    obj_h, reach = closing_object(human, setup.kind, qh0, sign * S_h[:, 0], thumb=human_thumb,
                                  tolerance=tolerance)  # fmt: skip
    grasps = {"P": _grasp("P", human, obj_h, S_h, sign, qh0, params, step, tolerance)}
    for col in cols[1:]:
        S = mats[col]
        obj_r, _ = closing_object(
            robot, setup.kind, qr0, sign * S[:, 0], thumb=robot_thumb, tolerance=tolerance,
            size=setup.k_sc * obj_h.size[0], reach=setup.k_sc * reach,
        )  # fmt: skip
        grasps[col] = _grasp(col, robot, obj_r, S, sign, qr0, params, step, tolerance)
    by_column = [_cells(c, grasps[c], mats[c], rows, params) for c in cols]
    cells = tuple(tuple(column[i] for column in by_column) for i in range(len(rows)))
    return ClosedTable(
        kind=setup.kind,
        robot=setup.robot.hand,
        rows=tuple(label for label, _ in rows),
        columns=tuple(cols),
        cells=cells,
        grasps=grasps,
        k_sc=setup.k_sc,
        synergy_matrices=mats,
    )


def closed_quality_tables(
    *,
    robots: Sequence[str | Hand] = ("modular", "dlr_hit2"),
    objects: Sequence[str] = TABLE_OBJECTS,
    synergies: Any = None,
    synergy_name: str | None = None,
    params: QualityParameters | None = None,
    solver: str | None = None,
    setups: Mapping[tuple[str, str], GraspSetup] | None = None,
    step: float = STEP,
    tolerance: float = CONTACT_TOLERANCE,
) -> ClosedResults:
    """Tables I (sphere) and II (cube) from grasps the synergies make, for each robot hand.

    Parameters
    ----------
    robots : sequence of str or Hand
        Default the modular and DLR/HIT II hands.
    objects : sequence of str
        Default sphere and cube.
    synergies
        Synergy basis (:func:`synergy_kin.paper.resolve_synergies`; default the default basis).
    synergy_name : str, optional
        Label of the basis.
    params : QualityParameters, optional
        The tables' parameters (default SynGrasp's).
    solver : str, optional
        Overrides ``params.solver``.
    setups : mapping, optional
        Hand-placed set-ups by ``(robot name, object)`` already built with the same basis and
        parameters (the report's); the others are built.
    step, tolerance : float
        The closures' joint step [rad] and contact tolerance [m].

    Returns
    -------
    ClosedResults
    """
    start = time.perf_counter()
    params, human, S_h, mean, label = prepare(params, solver, synergies, synergy_name)
    known = dict(setups or {})
    tables = []
    for robot in robots:
        name = robot.name if isinstance(robot, Hand) else str(robot)
        for kind in objects:
            setup = known.get((name, kind)) or grasp_setup(
                robot, kind, synergies=(S_h, mean), synergy_name=label, params=params, human=human
            )
            tables.append(closed_quality_table(setup, S_h, params, step=step, tolerance=tolerance))
    return ClosedResults(
        tables=tuple(tables),
        params=params,
        synergy_name=label,
        tolerance=tolerance,
        step=step,
        elapsed=time.perf_counter() - start,
    )
