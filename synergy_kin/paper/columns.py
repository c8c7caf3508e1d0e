"""The rows and columns of Tables I-II, and the synergy matrix of each column.

Rows are synergy subsets; columns the paradigmatic hand with its own synergies (P) and the
mappings onto a robot hand (VE, VS, JtJ, F). Whatever grasp a table rates (placed on the object,
closed by the hand, ...), the columns' synergy matrices are mapped at the set-up's grasp:
:func:`mapped_synergy_matrices`.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from synergy_kin.errors import MappingError
from synergy_kin.mapping import Mapper
from synergy_kin.paper.parameters import QualityParameters
from synergy_kin.paper.setups import GraspSetup

__all__ = ["COLUMNS", "COLUMN_METHODS", "ROWS", "TABLE_NAMES", "mapped_synergy_matrices"]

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
        The synergy matrix of each column [rad per synergy unit], in the order of ``methods``.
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
