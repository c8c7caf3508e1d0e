"""The closed-grasp tables in the quality report: Markdown, CSV and JSON of
:class:`~synergy_kin.paper.closed_tables.ClosedResults` (called by
:func:`synergy_kin.paper.write_quality_report`)."""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

from synergy_kin.paper._shared import ROBOT_TITLES
from synergy_kin.paper.closed_tables import EPSILON_EDGES, ClosedResults, ClosedTable
from synergy_kin.paper.setups import TABLE_OBJECTS
from synergy_kin.paper.table_csv import write_object_tables_csv
from synergy_kin.paper.tables import TABLE_NAMES

__all__ = ["closed_json", "closed_markdown", "write_closed_csv"]

_LEGEND = (
    "Each column is its own grasp: the hand closed from its start along that column's synergy 1 "
    "(P: the paradigmatic hand's own; VE, VS, JtJ, F: mapped onto the robot), each link stopping "
    "its joints at first touch. Cells: minimum force-closure cost [1/N^2] on that grasp's "
    "contacts (lower is better); -: no force closure, or fewer than 3 contacts. epsilon: "
    "Ferrari-Canny (L1, mu of the tables, {edges}-edge cones, torques over the object's radius; "
    "0 without force closure). contacts: their number."
)


def _object_text(table: ClosedTable, column: str) -> str:
    obj = table.grasps[column].closure.object
    c = ", ".join(f"{1e3 * v:.1f}" for v in obj.center)
    size = f"radius {1e3 * obj.size[0]:.2f} mm" if obj.kind == "sphere" else (
        f"side {1e3 * obj.size[0]:.2f} mm"
    )  # fmt: skip
    return f"{obj.kind} {size} at ({c}) mm"


def _grasp_lines(table: ClosedTable) -> list[str]:
    lines = []
    for col in table.columns:
        g = table.grasps[col]
        links = ", ".join(g.closure.contacts.links) or "none"
        plural = "" if g.n_contacts == 1 else "s"
        lines.append(
            f"- {col} (`{g.hand.name}`, synergy 1 x {g.direction:+.0f}): {g.n_contacts} "
            f"contact{plural} ({links}); {_object_text(table, col)}, base frame"
        )
    lines.append(f"- k_sc = {table.k_sc:.4f} (the robot's objects are the human's scaled by it)")
    return lines


def closed_markdown(closed: ClosedResults) -> list[str]:
    """The report's section of the closed-grasp tables, as Markdown lines."""
    out = [
        "## Tables I-II from grasps made by closing the hands",
        "",
        "Objects, starts and directions: `synergy_kin.paper.closed_tables` and "
        "`synergy_kin.paper.closed_objects` docstrings. Synergy basis: "
        f"{closed.synergy_name}; contact tolerance {1e3 * closed.tolerance:g} mm, joint step "
        f"{closed.step:g} rad; the tables' parameters above.",
        "",
    ]
    for kind in TABLE_OBJECTS:
        for table in (t for t in closed.tables if t.kind == kind):
            out.append(
                f"### {TABLE_NAMES.get(kind, kind)} (closed), "
                f"{ROBOT_TITLES.get(table.robot, table.robot)}"
            )
            out.append("")
            out.append(table.markdown())
            out.append("")
            out.append(_LEGEND.format(edges=EPSILON_EDGES))
            out.append("")
            out.extend(_grasp_lines(table))
            out.append("")
    return out


def write_closed_csv(closed: ClosedResults, out: Path) -> list[str]:
    """``closed_table_i_sphere.csv``, ``closed_table_ii_cube.csv`` (as printed, with the epsilon and
    contact rows) and ``closed_cells.csv`` (full precision) in ``out``; their names."""
    def quality_rows(t: ClosedTable) -> list[list[Any]]:
        grasps = [t.grasps[c] for c in t.columns]
        return [[t.robot, "epsilon", *[f"{g.epsilon:.3g}" for g in grasps]],
                [t.robot, "contacts", *[g.n_contacts for g in grasps]]]  # fmt: skip

    names = write_object_tables_csv(closed.tables, out, "closed_", quality_rows)
    with open(out / "closed_cells.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(
            ["object", "hand", "synergies", "column", "contacts", "epsilon", "force_closure",
             "cost_if_force_closure", "optimum_cost", "internal_force_dim"]
        )  # fmt: skip
        for t in closed.tables:
            for row in t.cells:
                for c in row:
                    g = t.grasps[c.column]
                    w.writerow(
                        [t.kind, t.robot, c.row, c.column, g.n_contacts, repr(g.epsilon),
                         int(c.force_closure), "" if c.value is None else repr(c.value),
                         repr(c.cost), c.internal_forces]
                    )  # fmt: skip
    names.append("closed_cells.csv")
    return names


def closed_json(closed: ClosedResults) -> dict[str, Any]:
    """The closed-grasp tables and every grasp (q, contacts, object), JSON-ready."""
    return {
        "synergies": closed.synergy_name,
        "tolerance_m": closed.tolerance,
        "step_rad": closed.step,
        "epsilon": {"metric": "L1", "mu": closed.params.mu, "edges": EPSILON_EDGES},
        "elapsed_s": closed.elapsed,
        "tables": [
            {
                "table": TABLE_NAMES.get(t.kind, t.kind),
                "object": t.kind,
                "robot": t.robot,
                "k_sc": t.k_sc,
                "rows": list(t.rows),
                "columns": list(t.columns),
                "values": [[c.value for c in row] for row in t.cells],
                "grasps": {col: t.grasps[col].as_dict() for col in t.columns},
            }
            for t in closed.tables
        ],
    }
