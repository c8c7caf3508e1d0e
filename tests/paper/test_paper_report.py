"""The report writer: its files and contents, and its atomic output."""

from __future__ import annotations

import json

import paper_cases as cases
import pytest

import synergy_kin.paper.report as report_module
from synergy_kin.io import MARKER
from synergy_kin.paper import (
    ROWS,
    QualityParameters,
    QualityResults,
    RigidBodyResults,
    write_quality_report,
)


@pytest.fixture(scope="module")
def small_results() -> QualityResults:
    return cases.small_results()


@pytest.fixture(scope="module")
def rigid() -> RigidBodyResults:
    return cases.rigid()


def test_write_quality_report_writes_tables_figure_and_parameters(tmp_path, small_results, rigid):
    out = write_quality_report(tmp_path / "q", results=small_results, rigid=rigid)
    names = {p.name for p in out.iterdir()}
    assert {
        "quality_report.md",
        "table_i_sphere.csv",
        "quality_cells.csv",
        "fig4_rigid_body.png",
        "fig4_rms.csv",
        "fig4_paths.csv",
        "parameters.json",
    } <= names
    md = (out / "quality_report.md").read_text()
    assert "## Table I" in md and "### modular hand" in md and "## Fig. 4" in md
    for key, value in small_results.params.as_dict().items():
        (line,) = [ln for ln in md.splitlines() if ln.startswith(f"- {key} = {value!r}")]
        assert len(line.partition(": ")[2].strip()) > 5, line  # each parameter said, none blank
    table = small_results.tables[0]
    assert table.markdown() in md
    assert f"k_sc = {table.setup.k_sc:.4f}" in md and "test basis" in md
    csv_lines = (out / "table_i_sphere.csv").read_text().splitlines()
    assert csv_lines[0] == "hand,synergies,P,VE,VS,JtJ,F"
    assert len(csv_lines) == 1 + len(ROWS)
    assert (out / "fig4_rigid_body.png").read_bytes()[:4] == b"\x89PNG"
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".q.")]


def test_write_quality_report_is_atomic(tmp_path, small_results, rigid, monkeypatch):
    def broken(*_args, **_kwargs):
        raise RuntimeError("plot failed")

    monkeypatch.setattr(report_module, "plot_rigid_body", broken)
    with pytest.raises(RuntimeError, match="plot failed"):
        write_quality_report(tmp_path / "new", results=small_results, rigid=rigid)
    assert list(tmp_path.iterdir()) == []  # neither the directory nor a temporary one
    old = tmp_path / "old"
    old.mkdir()  # an earlier report: its files and its marker
    (old / "keep.txt").write_text("previous run")
    (old / MARKER).write_text(json.dumps({"command": "quality", "files": ["keep.txt"]}))
    with pytest.raises(RuntimeError, match="plot failed"):
        write_quality_report(old, results=small_results, rigid=rigid)
    assert [p.name for p in tmp_path.iterdir()] == ["old"]
    assert (old / "keep.txt").read_text() == "previous run"


def test_every_parameter_line_says_what_the_parameter_means(tmp_path, small_results):
    """Each parameter is listed as ``- name = value: meaning`` with a meaning (the ellipsoid's
    pad was listed as a bare ``- ellipsoid_pad = 0.0: ``)."""
    out = write_quality_report(tmp_path / "q", results=small_results, rigid_body=False)
    lines = (out / "quality_report.md").read_text().splitlines()
    for key, value in small_results.params.as_dict().items():
        listed = [ln for ln in lines if ln.startswith(f"- {key} = {value!r}: ")]
        assert listed, key
        assert all(ln.split(": ", 1)[1].strip() for ln in listed), listed
    pad = [ln for ln in lines if ln.startswith("- ellipsoid_pad = ")]
    assert pad and all(ln.endswith("none, the paper's set-up (each strain as it is)") for ln in pad)


def test_a_padded_ellipsoid_is_said_with_its_pad():
    lines = QualityParameters(ellipsoid_pad=0.3).describe()
    assert len(lines) == len(QualityParameters().as_dict())
    assert [ln for ln in lines if ln.startswith("- ellipsoid_pad = ")] == [
        "- ellipsoid_pad = 0.3: virtual-ellipsoid strain pad: each strain passed on as the rate of "
        "its semi-axis padded by 0.3 times the largest (the paper's set-up: none)"
    ]
