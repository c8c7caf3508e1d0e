"""Tables I-II on the hand-placed grasps of the set-ups: :class:`PlacedGrasps`.

Every column rates the set-up's grasp (:func:`synergy_kin.paper.grasp_setup`: the contacts placed
on the object by the library's solver): P the paradigmatic hand's, each mapping the robot's, with
that column's synergy matrix. Each cell is the minimum of SynGrasp's force-closure cost
(:func:`synergy_kin.grasp.analyse_grasp`) over the internal forces the synergy subset can
control, or "-" when force closure is not achievable.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from synergy_kin._text import counted
from synergy_kin.grasp import GraspAnalysis
from synergy_kin.hands import Hand
from synergy_kin.paper.analysis import analyse_hand_grasp
from synergy_kin.paper.columns import TABLE_NAMES
from synergy_kin.paper.common import ROBOT_TITLES, format_vector
from synergy_kin.paper.parameters import QualityParameters
from synergy_kin.paper.quality import (
    FloatArray,
    GraspSource,
    QualityResults,
    QualityTable,
    TableGrasp,
)
from synergy_kin.paper.setups import GraspSetup, HandGrasp

__all__ = ["PlacedGrasp", "PlacedGrasps"]


@dataclass(frozen=True, eq=False)
class PlacedGrasp(TableGrasp):
    """One column's hand-placed grasp: the set-up's grasp of its hand.

    Attributes
    ----------
    column : str
    hand : Hand
        Its reference points are the grasp's contacts.
    grasp : HandGrasp
        The set-up's grasp of that hand.
    """

    column: str
    hand: Hand = field(repr=False)
    grasp: HandGrasp

    def analyse(
        self, S: FloatArray, subset: Sequence[int], params: QualityParameters
    ) -> GraspAnalysis:
        """:func:`~synergy_kin.paper.analyse_hand_grasp` with the columns ``subset`` of ``S``."""
        return analyse_hand_grasp(self.grasp, self.hand, S, list(subset), params)


def _setup_lines(setup: GraspSetup) -> list[str]:
    lines = []
    for role, g in (("human", setup.human), ("robot", setup.robot)):
        obj = g.object
        size = (
            f"radius {1e3 * obj.size[0]:.3f} mm"
            if obj.kind == "sphere"
            else (
                f"side {1e3 * obj.size[0]:.3f} mm, axes (columns d, u, v) "
                f"{obj.rotation.round(4).tolist()}"
            )
        )
        lines.append(
            f"- {role} `{g.hand}`: contacts {', '.join(g.points)}; object {obj.kind} centre "
            f"{format_vector(1e3 * obj.center, 3)} mm (base frame), {size}"
        )
        lines.append(
            f"  - q start [rad] {format_vector(g.q_start)}; q grasp [rad] {format_vector(g.q)} "
            f"(joint order {', '.join(g.joint_names)})"
        )
        faces = "" if obj.kind == "sphere" else f"; faces {list(g.faces)}"
        lines.append(
            f"  - placement: residual {g.residual:.2e} m after {g.iterations} DLS steps, surface "
            f"distance {g.surface_distance:.2e} m, joint-limit margin {g.limit_margin:.4f} rad"
            f"{faces}"
        )
    pairs = ", ".join(
        f"{setup.robot.points[i]}<-{setup.human.points[j]}" for i, j in enumerate(setup.pairs)
    )
    angle = (
        ""
        if math.isnan(setup.axis_angle)
        else (
            f"; angle between the cubes' thumb axes in the common frame {setup.axis_angle:.1f} deg"
        )
    )
    lines.append(
        f"- k_sc = {setup.k_sc:.4f} (start configurations; {setup.k_sc_grasp:.4f} at the grasp "
        f"configurations); fingertip pairs {pairs}{angle}"
    )
    return lines


@dataclass(frozen=True)
class PlacedGrasps(GraspSource[PlacedGrasp]):
    """The grasps of the set-ups, their contacts placed on the objects (the module docstring).

    The report's main tables: it lists the set-ups under each table and every parameter after
    each object's tables.
    """

    noun = "table"
    key = "quality"
    prefix = ""
    cell_columns = (
        "object", "hand", "synergies", "column", "force_closure", "cost_if_force_closure",
        "optimum_cost", "internal_force_dim", "optimiser_converged",
    )  # fmt: skip
    legend = (
        "P: paradigmatic hand with its own synergies, VE: virtual ellipsoid, VS: virtual sphere, "
        "JtJ: joint to joint, F: fingertip. Cells: minimum force-closure cost [1/N^2] (lower is "
        "better); -: no force closure with those synergies."
    )

    def grasps(
        self, setup: GraspSetup, matrices: dict[str, FloatArray], params: QualityParameters
    ) -> dict[str, PlacedGrasp]:
        """The human's grasp for P, the robot's for every mapping."""
        return {
            col: PlacedGrasp(col, setup.human_hand, setup.human)
            if col == "P"
            else PlacedGrasp(col, setup.robot_hand, setup.robot)
            for col in matrices
        }

    def object_heading(self, kind: str) -> list[str]:
        """``## Table I: grasp quality evaluation for the spherical object``."""
        shape = "spherical" if kind == "sphere" else "cubic"
        return [
            f"## {TABLE_NAMES.get(kind, kind)}: grasp quality evaluation for the {shape} object",
            "",
        ]

    def table_heading(self, table: QualityTable[PlacedGrasp]) -> str:
        """``### modular hand``."""
        return f"### {ROBOT_TITLES.get(table.robot, table.robot)}"

    def notes(self, table: QualityTable[PlacedGrasp]) -> list[str]:
        """The set-up: each hand's contacts, object, configurations and placement; ``k_sc``."""
        return ["Set-up:", "", *_setup_lines(table.setup)]

    def object_footer(self, results: QualityResults[PlacedGrasp]) -> list[str]:
        """Every parameter of the tables."""
        return [
            "Parameters:",
            "",
            f"- synergy basis: {results.synergy_name} "
            f"({counted(results.n_synergies, 'synergy', 'synergies')})",
            *results.params.describe(),
            "- external wrench: none (w = 0); contacts: hard finger",
            "",
        ]

    def record(self, results: QualityResults[PlacedGrasp]) -> dict[str, Any]:
        """The parameters, the basis and the time."""
        return {
            "parameters": results.params.as_dict(),
            "synergies": results.synergy_name,
            "n_synergies": results.n_synergies,
            "elapsed_s": results.elapsed,
        }

    def table_record(self, table: QualityTable[PlacedGrasp]) -> dict[str, Any]:
        """Rows, columns, values and optimum costs of every cell, and the set-up."""
        return {
            "table": TABLE_NAMES.get(table.kind, table.kind),
            "object": table.kind,
            "robot": table.robot,
            "rows": list(table.rows),
            "columns": list(table.columns),
            "values": [[c.value for c in row] for row in table.cells],
            "optimum_costs": [[c.cost for c in row] for row in table.cells],
            "setup": table.setup.as_dict(),
        }
