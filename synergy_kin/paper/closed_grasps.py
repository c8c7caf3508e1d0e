"""Tables I-II on grasps made by closing the hands along synergy 1: :class:`ClosedGrasps`.

The hand-placed tables (:mod:`synergy_kin.paper.placed_grasps`) put the contacts on the object by
a solver; here every hand makes its grasp itself, as the paper's hands did:

* The paradigmatic hand starts at the set-up's start (the basis's mean posture) and closes
  along synergy 1 of the basis (:func:`synergy_kin.grasp.closing.close_hand`; each link stops its
  joints at its first touch). The sign of synergy 1 is the one that closes the hand: the sign
  for which the contact tips' spread about their centroid (``sum |p_i - c|^2``) decreases at the
  start. Each robot closes from its start along each method's mapped synergy 1 (the columns VE,
  VS, JtJ, F of :func:`synergy_kin.paper.mapped_synergy_matrices`, mapped at the hand-placed
  set-up's grasp with its ``k_sc``) with the human's sign: the mappings are linear, so the same
  synergy rate drives both hands.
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

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from synergy_kin.errors import GeometryError, MappingError
from synergy_kin.grasp import GraspAnalysis
from synergy_kin.grasp.closing import CONTACT_TOLERANCE, STEP, Closure, close_hand
from synergy_kin.grasp.closure_analysis import analyse_closure
from synergy_kin.grasp.epsilon import ferrari_canny
from synergy_kin.grasp.objects import GraspObject
from synergy_kin.hands import Hand
from synergy_kin.paper.closed_objects import closing_object
from synergy_kin.paper.columns import TABLE_NAMES
from synergy_kin.paper.common import ROBOT_TITLES
from synergy_kin.paper.parameters import QualityParameters
from synergy_kin.paper.quality import (
    FloatArray,
    GraspSource,
    QualityResults,
    QualityTable,
    TableGrasp,
)
from synergy_kin.paper.setups import GraspSetup

__all__ = ["EPSILON_EDGES", "ClosedGrasp", "ClosedGrasps", "closing_sign"]

#: Edges of the linearised friction cones of epsilon.
EPSILON_EDGES = 8


@dataclass(frozen=True, eq=False)
class ClosedGrasp(TableGrasp):
    """One column's grasp made by closing its hand.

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

    def analyse(
        self, S: FloatArray, subset: Sequence[int], params: QualityParameters
    ) -> GraspAnalysis | None:
        """:func:`~synergy_kin.grasp.closure_analysis.analyse_closure` on the closure's contacts;
        None with fewer than 3 contacts or contacts on one line (no force closure)."""
        try:
            return analyse_closure(
                self.hand, self.closure, S, list(subset), **params.grasp_kwargs()
            )
        except GeometryError:
            return None

    def summary(self) -> dict[str, str]:
        """The epsilon and the number of contacts."""
        return {"epsilon": f"{self.epsilon:.3g}", "contacts": str(self.n_contacts)}

    def fields(self) -> dict[str, Any]:
        """The number of contacts and the epsilon at full precision."""
        return {"contacts": self.n_contacts, "epsilon": repr(self.epsilon)}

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


def closing_sign(hand: Hand, q0: np.ndarray, s: np.ndarray) -> float:
    """+1 or -1: the sign of ``s`` along which the contact tips' spread ``sum |p_i - c|^2``
    about their centroid ``c`` decreases at ``q0`` (+1 when it does not change)."""
    p, J = hand.kinematics(q0)
    v = (J @ s).reshape(-1, 3)
    # d/dt sum |p_i - c|^2 = 2 sum (p_i - c) . v_i (the centroid's own rate cancels)
    rate = float(np.sum((p - p.mean(axis=0)) * v))
    return -1.0 if rate > 0.0 else 1.0


def _object_text(obj: GraspObject) -> str:
    c = ", ".join(f"{1e3 * v:.1f}" for v in obj.center)
    size = f"radius {1e3 * obj.size[0]:.2f} mm" if obj.kind == "sphere" else (
        f"side {1e3 * obj.size[0]:.2f} mm"
    )  # fmt: skip
    return f"{obj.kind} {size} at ({c}) mm"


@dataclass(frozen=True)
class ClosedGrasps(GraspSource[ClosedGrasp]):
    """Grasps the hands make by closing along synergy 1 (the module docstring).

    Attributes
    ----------
    step : float
        The closures' joint step [rad].
    tolerance : float
        Their contact tolerance [m].
    """

    step: float = STEP
    tolerance: float = CONTACT_TOLERANCE

    noun = "closed-grasp table"
    key = "closed"
    prefix = "closed_"
    cell_columns = (
        "object", "hand", "synergies", "column", "contacts", "epsilon", "force_closure",
        "cost_if_force_closure", "optimum_cost", "internal_force_dim",
    )  # fmt: skip
    legend = (
        "Each column is its own grasp: the hand closed from its start along that column's "
        "synergy 1 (P: the paradigmatic hand's own; VE, VS, JtJ, F: mapped onto the robot), each "
        "link stopping its joints at first touch. Cells: minimum force-closure cost [1/N^2] on "
        "that grasp's contacts (lower is better); -: no force closure, or fewer than 3 contacts. "
        f"epsilon: Ferrari-Canny (L1, mu of the tables, {EPSILON_EDGES}-edge cones, torques over "
        "the object's radius; 0 without force closure). contacts: their number."
    )

    def _grasp(
        self, column: str, hand: Hand, obj: GraspObject, S: FloatArray, sign: float,
        q0: np.ndarray, params: QualityParameters,
    ) -> ClosedGrasp:  # fmt: skip
        """Close ``hand`` on ``obj`` along ``sign`` times column 1 of ``S`` and rate it."""
        closure = close_hand(hand, obj, S[:, :1], sign, start=q0, step=self.step,
                             tolerance=self.tolerance)  # fmt: skip
        c = closure.contacts
        eps = 0.0
        if c.n:
            eps = ferrari_canny(c.points, c.normals, obj.center, mu=params.mu,
                                edges=EPSILON_EDGES, length=obj.radius).epsilon  # fmt: skip
        return ClosedGrasp(column, hand, sign, closure, float(eps))

    def grasps(
        self, setup: GraspSetup, matrices: dict[str, FloatArray], params: QualityParameters
    ) -> dict[str, ClosedGrasp]:
        """The human closes first (the robots' objects are its object scaled by ``k_sc``), then
        the robot along each mapping's synergy 1; ``P`` must be the first column."""
        cols = list(matrices)
        if not cols or cols[0] != "P":
            raise MappingError(
                f"columns {cols} must start with P (the robots' objects are the human's, scaled)"
            )
        S_h = matrices["P"]
        human, robot = setup.human_hand, setup.robot_hand
        qh0, qr0 = setup.human.q_start, setup.robot.q_start
        sign = closing_sign(human, qh0, S_h[:, 0])
        human_thumb = [i == 0 for i in range(human.n_points)]
        robot_thumb = [human_thumb[j] for j in setup.pairs]
        obj_h, reach = closing_object(human, setup.kind, qh0, sign * S_h[:, 0], thumb=human_thumb,
                                      tolerance=self.tolerance)  # fmt: skip
        grasps = {"P": self._grasp("P", human, obj_h, S_h, sign, qh0, params)}
        for col in cols[1:]:
            S = matrices[col]
            obj_r, _ = closing_object(
                robot, setup.kind, qr0, sign * S[:, 0], thumb=robot_thumb,
                tolerance=self.tolerance, size=setup.k_sc * obj_h.size[0],
                reach=setup.k_sc * reach,
            )  # fmt: skip
            grasps[col] = self._grasp(col, robot, obj_r, S, sign, qr0, params)
        return grasps

    def heading(self, results: QualityResults[ClosedGrasp]) -> list[str]:
        """The section's title, where the rule is told, the basis and the closures' settings."""
        return [
            "## Tables I-II from grasps made by closing the hands",
            "",
            "Objects, starts and directions: `synergy_kin.paper.closed_grasps` and "
            "`synergy_kin.paper.closed_objects` docstrings. Synergy basis: "
            f"{results.synergy_name}; contact tolerance {1e3 * self.tolerance:g} mm, joint step "
            f"{self.step:g} rad; the tables' parameters above.",
            "",
        ]

    def table_heading(self, table: QualityTable[ClosedGrasp]) -> str:
        """``### Table I (closed), modular hand``."""
        return (
            f"### {TABLE_NAMES.get(table.kind, table.kind)} (closed), "
            f"{ROBOT_TITLES.get(table.robot, table.robot)}"
        )

    def notes(self, table: QualityTable[ClosedGrasp]) -> list[str]:
        """Each column's grasp: its hand, direction, contacts and object; ``k_sc``."""
        lines = []
        for col in table.columns:
            g = table.grasps[col]
            links = ", ".join(g.closure.contacts.links) or "none"
            plural = "" if g.n_contacts == 1 else "s"
            lines.append(
                f"- {col} (`{g.hand.name}`, synergy 1 x {g.direction:+.0f}): {g.n_contacts} "
                f"contact{plural} ({links}); {_object_text(g.closure.object)}, base frame"
            )
        lines.append(
            f"- k_sc = {table.k_sc:.4f} (the robot's objects are the human's scaled by it)"
        )
        return lines

    def record(self, results: QualityResults[ClosedGrasp]) -> dict[str, Any]:
        """The basis, the closures' settings, epsilon's and the time."""
        return {
            "synergies": results.synergy_name,
            "tolerance_m": self.tolerance,
            "step_rad": self.step,
            "epsilon": {"metric": "L1", "mu": results.params.mu, "edges": EPSILON_EDGES},
            "elapsed_s": results.elapsed,
        }

    def table_record(self, table: QualityTable[ClosedGrasp]) -> dict[str, Any]:
        """Rows, columns and values, ``k_sc`` and every grasp (q, contacts, object)."""
        return {
            "table": TABLE_NAMES.get(table.kind, table.kind),
            "object": table.kind,
            "robot": table.robot,
            "k_sc": table.k_sc,
            "rows": list(table.rows),
            "columns": list(table.columns),
            "values": [[c.value for c in row] for row in table.cells],
            "grasps": {col: table.grasps[col].as_dict() for col in table.columns},
        }
