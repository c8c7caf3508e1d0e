"""One table builder and one report for every grasp source: a source of its own (the hand-placed
grasps, counted and filed under another name) goes through both unchanged."""

from __future__ import annotations

import csv
import json
from dataclasses import dataclass
from typing import Any

import numpy as np
import paper_cases as cases
import pytest

from synergy_kin.errors import MappingError
from synergy_kin.paper import (
    COLUMNS,
    ROWS,
    PlacedGrasp,
    PlacedGrasps,
    QualityResults,
    QualityTable,
    quality_tables,
    write_quality_report,
)
from synergy_kin.paper.report import tables_markdown, write_tables_csv


@dataclass(frozen=True, eq=False)
class CountedGrasp(PlacedGrasp):
    """A hand-placed grasp that also prints and files its number of contacts."""

    def summary(self) -> dict[str, str]:
        return {"contacts": str(len(self.grasp.points))}

    def fields(self) -> dict[str, Any]:
        return {"contacts": len(self.grasp.points)}


@dataclass(frozen=True)
class Counted(PlacedGrasps):
    noun = "counted table"
    key = "counted"
    prefix = "counted_"
    cell_columns = ("object", "hand", "synergies", "column", "contacts", "optimum_cost")
    legend = "Counted: the hand-placed grasps with their contacts."

    def grasps(self, setup, matrices, params) -> dict[str, CountedGrasp]:
        return {
            col: CountedGrasp(g.column, g.hand, g.grasp)
            for col, g in super().grasps(setup, matrices, params).items()
        }

    def table_heading(self, table: QualityTable[Any]) -> str:
        return f"### counted {table.robot} {table.kind}"

    def object_heading(self, kind: str) -> list[str]:
        return []

    def object_footer(self, results: QualityResults[Any]) -> list[str]:
        return []


@pytest.fixture(scope="module")
def counted() -> QualityResults[Any]:
    return quality_tables(
        source=Counted(), robots=("modular",), objects=("sphere",), synergies=cases.basis(),
        synergy_name="test basis",
    )  # fmt: skip


def test_a_source_of_its_own_gets_the_same_cells_from_the_same_grasps(counted):
    placed = cases.small_results()
    assert counted.source == Counted() and placed.source == PlacedGrasps()
    mine, theirs = counted.table("modular", "sphere"), placed.table("modular", "sphere")
    assert mine.cells == theirs.cells  # the same grasps, the same analysis
    assert all(isinstance(g, CountedGrasp) for g in mine.grasps.values())
    for col in COLUMNS:
        np.testing.assert_array_equal(mine.synergy_matrices[col], theirs.synergy_matrices[col])
    with pytest.raises(MappingError, match="no counted table for robot 'dlr_hit2'"):
        counted.table("dlr_hit2", "sphere")
    with pytest.raises(MappingError, match="no table for robot 'dlr_hit2'"):
        placed.table("dlr_hit2", "sphere")


def test_the_report_prints_and_files_what_the_source_says(tmp_path, counted):
    table = counted.tables[0]
    md = table.markdown().splitlines()
    assert md[-1] == "| contacts | 4 | 3 | 3 | 3 | 3 |" and len(md) == 2 + len(ROWS) + 1
    section = tables_markdown(counted)
    assert section[:4] == ["### counted modular sphere", "", table.markdown(), ""]
    assert "Counted: the hand-placed grasps with their contacts." in section
    assert "Set-up:" in section  # the hand-placed notes, inherited
    assert not any(ln.startswith("## ") or ln == "Parameters:" for ln in section)
    tmp_path.joinpath("files").mkdir()
    names = write_tables_csv(counted, tmp_path / "files")
    assert names == ["counted_table_i_sphere.csv", "counted_cells.csv"]
    with open(tmp_path / "files" / names[0], newline="") as fh:
        rows = list(csv.reader(fh))
    assert rows[-1] == ["modular", "contacts", "4", "3", "3", "3", "3"]
    with open(tmp_path / "files" / names[1], newline="") as fh:
        cells = list(csv.reader(fh))
    assert cells[0] == list(Counted.cell_columns)
    first = table.cells[0][0]
    assert cells[1] == ["sphere", "modular", "Syn 1", "P", "4", repr(first.cost)]
    assert len(cells) == 1 + len(ROWS) * len(COLUMNS)


def test_a_source_of_its_own_joins_the_report_after_the_hand_placed_tables(tmp_path, counted):
    out = write_quality_report(
        tmp_path / "q", results=cases.small_results(), closed=counted, rigid_body=False
    )
    md = (out / "quality_report.md").read_text()
    assert md.index("## Table I") < md.index("### counted modular sphere")
    assert "counted tables " in md.splitlines()[-1]  # its time in the closing line
    record = json.loads((out / "parameters.json").read_text())
    assert list(record) == ["quality", "counted", "versions", "elapsed_s"]
    assert record["counted"]["tables"][0]["setup"] == counted.tables[0].setup.as_dict()
    assert {"counted_table_i_sphere.csv", "counted_cells.csv", "quality_cells.csv"} <= {
        p.name for p in out.iterdir()
    }
