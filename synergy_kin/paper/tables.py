"""Tables I (sphere) and II (cube) from any grasp source: :func:`quality_tables`.

Rows are synergy subsets; columns the paradigmatic hand with its own synergies (P) and the
mappings onto a robot hand (VE, VS, JtJ, F). Each cell is the minimum of SynGrasp's force-closure
cost (:func:`synergy_kin.grasp.analyse_grasp`) over the internal forces the synergy subset can
control, on the column's grasp, or "-" when force closure is not achievable. The grasps come from
a :class:`~synergy_kin.paper.GraspSource`: by default the set-ups' hand-placed grasps
(:class:`~synergy_kin.paper.PlacedGrasps`); :class:`~synergy_kin.paper.ClosedGrasps` closes the
hands along synergy 1 instead (:func:`closed_quality_tables`).
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from synergy_kin.grasp.closing import CONTACT_TOLERANCE, STEP
from synergy_kin.hands import Hand
from synergy_kin.paper.closed_grasps import ClosedGrasp, ClosedGrasps
from synergy_kin.paper.columns import COLUMNS, ROWS, mapped_synergy_matrices
from synergy_kin.paper.common import prepare
from synergy_kin.paper.parameters import QualityParameters
from synergy_kin.paper.placed_grasps import PlacedGrasps
from synergy_kin.paper.quality import GraspSource, QualityResults, QualityTable, quality_cell
from synergy_kin.paper.setups import TABLE_OBJECTS, GraspSetup, grasp_setup

__all__ = ["closed_quality_tables", "quality_table", "quality_tables"]


def quality_table(
    setup: GraspSetup,
    S_h: ArrayLike,
    params: QualityParameters | None = None,
    *,
    source: GraspSource[Any] | None = None,
    rows: Sequence[tuple[str, Sequence[int]]] = ROWS,
    columns: Sequence[str] = COLUMNS,
) -> QualityTable[Any]:
    """Grasp quality of a set-up for every synergy subset (rows) and mapping (columns).

    Parameters
    ----------
    setup : GraspSetup
        Its hands, starts, hand-placed grasps and ``k_sc`` (:func:`~synergy_kin.paper.grasp_setup`).
    S_h : array_like, shape (human nq, nz)
        The paradigmatic hand's synergy matrix.
    params : QualityParameters, optional
    source : GraspSource, optional
        Where each column's grasp comes from; default :class:`~synergy_kin.paper.PlacedGrasps`.
    rows : sequence of (label, subset)
        Subsets as 0-based synergy columns; default :data:`~synergy_kin.paper.ROWS`.
    columns : sequence of str
        Default :data:`~synergy_kin.paper.COLUMNS`.

    Returns
    -------
    QualityTable
    """
    params = params or QualityParameters()
    source = PlacedGrasps() if source is None else source
    S_h = np.asarray(S_h, dtype=float)
    mats = mapped_synergy_matrices(setup, S_h, solver=params.solver, methods=columns, params=params)
    grasps = source.grasps(setup, mats, params)
    cells = tuple(
        tuple(
            quality_cell(label, col, subset, grasps[col].analyse(mats[col], subset, params))
            for col in columns
        )
        for label, subset in rows
    )
    return QualityTable(
        kind=setup.kind,
        robot=setup.robot.hand,
        setup=setup,
        rows=tuple(label for label, _ in rows),
        columns=tuple(columns),
        cells=cells,
        grasps=grasps,
        synergy_matrices=mats,
    )


def quality_tables(
    *,
    source: GraspSource[Any] | None = None,
    robots: Sequence[str | Hand] = ("modular", "dlr_hit2"),
    objects: Sequence[str] = TABLE_OBJECTS,
    synergies: Any = None,
    synergy_name: str | None = None,
    params: QualityParameters | None = None,
    solver: str | None = None,
    setups: Mapping[tuple[str, str], GraspSetup] | None = None,
) -> QualityResults[Any]:
    """Tables I (sphere) and II (cube) of the paper for each robot hand.

    Parameters
    ----------
    source : GraspSource, optional
        Where the grasps come from; default the set-ups' hand-placed grasps
        (:class:`~synergy_kin.paper.PlacedGrasps`).
    robots : sequence of str or Hand
        Robot hands (default the modular and DLR/HIT II hands).
    objects : sequence of str
        Objects (default sphere and cube).
    synergies
        Synergy basis (:func:`~synergy_kin.paper.resolve_synergies`; default
        ``default_synergies()``).
    synergy_name : str, optional
        Label of the basis in the report.
    params : QualityParameters, optional
        Default: SynGrasp's parameters (see the class).
    solver : str, optional
        Overrides ``params.solver``.
    setups : mapping, optional
        Set-ups by ``(robot name, object)`` already built with the same basis and parameters
        (another source's tables'); the others are built.

    Returns
    -------
    QualityResults
    """
    start = time.perf_counter()
    source = PlacedGrasps() if source is None else source
    params, human, S_h, mean, label = prepare(params, solver, synergies, synergy_name)
    known = dict(setups or {})
    tables = []
    for robot in robots:
        name = robot.name if isinstance(robot, Hand) else str(robot)
        for kind in objects:
            setup = known.get((name, kind)) or grasp_setup(
                robot, kind, synergies=(S_h, mean), synergy_name=label, params=params, human=human
            )
            tables.append(quality_table(setup, S_h, params, source=source))
    return QualityResults(
        tables=tuple(tables),
        params=params,
        synergy_name=label,
        n_synergies=int(S_h.shape[1]),
        elapsed=time.perf_counter() - start,
        source=source,
    )


def closed_quality_tables(
    *,
    step: float = STEP,
    tolerance: float = CONTACT_TOLERANCE,
    **options: Any,
) -> QualityResults[ClosedGrasp]:
    """Tables I (sphere) and II (cube) from grasps the synergies make, for each robot hand:
    :func:`quality_tables` with ``source=ClosedGrasps(step, tolerance)``.

    Parameters
    ----------
    step, tolerance : float
        The closures' joint step [rad] and contact tolerance [m].
    **options
        The other arguments of :func:`quality_tables` (robots, objects, synergies,
        synergy_name, params, solver, setups).

    Returns
    -------
    QualityResults
    """
    return quality_tables(source=ClosedGrasps(step=step, tolerance=tolerance), **options)
