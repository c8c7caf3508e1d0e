"""The closed-grasp tables in the quality report (Markdown, CSV, JSON) and ``quality --closed``."""

from __future__ import annotations

import csv
import json

import paper_cases as cases
import pytest
from conftest import SYNGRASP

from synergy_kin.cli import main
from synergy_kin.paper import COLUMNS, ROWS, write_quality_report

SANTELLO = SYNGRASP / "santello_synergies.csv"
MEAN = SYNGRASP / "santello_mean_posture.csv"
needs_santello = pytest.mark.skipif(
    not (SANTELLO.is_file() and MEAN.is_file()), reason=f"Santello synergies not in {SYNGRASP}"
)


@needs_santello
def test_report_puts_the_closed_tables_beside_the_hand_placed_ones(tmp_path):
    closed = cases.closed_results()
    out = write_quality_report(
        tmp_path / "q", results=cases.small_results(), rigid_body=False, closed=closed
    )
    md = (out / "quality_report.md").read_text()
    assert md.index("## Table I") < md.index("## Tables I-II from grasps made by closing")
    for table in closed.tables:
        assert table.markdown() in md
    with open(out / "closed_table_i_sphere.csv", newline="") as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == ["hand", "synergies", *COLUMNS]
    per_robot = len(ROWS) + 2  # the rows, epsilon, contacts
    assert len(rows) == 1 + per_robot * len(cases.ROBOTS)
    sphere = closed.table("modular", "sphere")
    printed = zip(sphere.rows, sphere.cells, strict=True)
    expected = [["modular", label, *[c.text for c in row]] for label, row in printed]
    assert rows[1 : 1 + len(ROWS)] == expected
    assert (out / "closed_table_ii_cube.csv").is_file() and (out / "closed_cells.csv").is_file()
    record = json.loads((out / "parameters.json").read_text())["closed"]
    first = record["tables"][0]
    assert first["rows"] == list(sphere.rows) and first["columns"] == list(COLUMNS)
    grasp = first["grasps"]["P"]
    assert len(grasp["q_rad"]) == len(grasp["joints"]) == 20
    assert len(grasp["contacts"]["points_m"]) == sphere.grasps["P"].n_contacts


@needs_santello
def test_quality_closed_on_the_command_line(capsys, tmp_path):
    code = main(["quality", "--closed", "--no-fig4", "--synergies", str(SANTELLO), "--mean",
                 str(MEAN), "--out", str(tmp_path / "q")])  # fmt: skip
    _, err = capsys.readouterr()
    assert code == 0, err
    md = (tmp_path / "q" / "quality_report.md").read_text()
    assert "## Tables I-II from grasps made by closing the hands" in md
    assert "| epsilon |" in md and (tmp_path / "q" / "closed_cells.csv").is_file()


def test_quality_closed_with_a_bad_basis_is_a_one_line_error(capsys, tmp_path):
    code = main(["quality", "--closed", "--synergies", str(tmp_path / "missing.csv"), "--out",
                 str(tmp_path / "q")])  # fmt: skip
    _, err = capsys.readouterr()
    assert code == 2
    assert len([ln for ln in err.splitlines() if "error" in ln]) == 1
