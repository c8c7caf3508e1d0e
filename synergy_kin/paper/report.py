"""The report of Tables I-II and Fig. 4 (Markdown, CSV, JSON): :func:`write_quality_report`.

One writer for the tables of every grasp source (:class:`~synergy_kin.paper.GraspSource`): each
:class:`~synergy_kin.paper.QualityResults` becomes a section of ``quality_report.md``, one CSV per
object as printed, a cells file at full precision and an entry of ``parameters.json``; what a
source adds (headings, notes, rows under its tables, its files' names) it says itself.
"""

from __future__ import annotations

import csv
import json
import time
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

from synergy_kin.hands import Hand
from synergy_kin.io import atomic_directory, prepare_output_dir
from synergy_kin.paper.columns import TABLE_NAMES
from synergy_kin.paper.figure import plot_rigid_body
from synergy_kin.paper.parameters import QualityParameters
from synergy_kin.paper.quality import QualityResults
from synergy_kin.paper.rigid_body import RigidBodyResults, rigid_body_experiment
from synergy_kin.paper.rigid_body_report import rigid_markdown, rigid_record, write_rigid_csv
from synergy_kin.paper.setups import TABLE_OBJECTS
from synergy_kin.paper.tables import closed_quality_tables, quality_tables

__all__ = ["tables_markdown", "tables_record", "write_quality_report", "write_tables_csv"]


def tables_markdown(results: QualityResults[Any]) -> list[str]:
    """The report's section of one source's tables, as Markdown lines."""
    source = results.source
    out = source.heading(results)
    for kind in (k for k in TABLE_OBJECTS if any(t.kind == k for t in results.tables)):
        out.extend(source.object_heading(kind))
        for table in (t for t in results.tables if t.kind == kind):
            out.extend([source.table_heading(table), "", table.markdown(), "", source.legend, ""])
            out.extend(source.notes(table))
            out.append("")
        out.extend(source.object_footer(results))
    return out


def write_tables_csv(results: QualityResults[Any], out: Path) -> list[str]:
    """One source's tables in ``out``: one CSV per object kind as printed
    (``{prefix}table_i_sphere.csv``, ...: each table's rows with the robot and the row label,
    then the rows under them) and every cell at full precision (``{key}_cells.csv``, the columns
    the source names); their names."""
    source = results.source
    names = []
    for kind in TABLE_OBJECTS:
        of_kind = [t for t in results.tables if t.kind == kind]
        if not of_kind:
            continue
        table_name = TABLE_NAMES.get(kind, kind).replace(" ", "_").lower()
        name = f"{source.prefix}{table_name}_{kind}.csv"
        with open(out / name, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["hand", "synergies", *of_kind[0].columns])
            for t in of_kind:
                for label, row in zip(t.rows, t.cells, strict=True):
                    w.writerow([t.robot, label, *[c.text for c in row]])
                w.writerows([t.robot, label, *texts] for label, texts in t.summary_rows())
        names.append(name)
    cells = f"{source.key}_cells.csv"
    with open(out / cells, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(source.cell_columns)
        for t in results.tables:
            for row in t.cells:
                for c in row:
                    values = {"object": t.kind, "hand": t.robot, **c.fields(),
                              **t.grasps[c.column].fields()}  # fmt: skip
                    w.writerow([values[name] for name in source.cell_columns])
    names.append(cells)
    return names


def tables_record(results: QualityResults[Any]) -> dict[str, Any]:
    """One source's entry of ``parameters.json``: its settings and its tables."""
    source = results.source
    return {**source.record(results), "tables": [source.table_record(t) for t in results.tables]}


def write_quality_report(
    out_dir: str | Path,
    *,
    results: QualityResults[Any] | None = None,
    rigid: RigidBodyResults | None = None,
    closed: QualityResults[Any] | None = None,
    synergies: Any = None,
    synergy_name: str | None = None,
    params: QualityParameters | None = None,
    solver: str | None = None,
    robots: Sequence[str | Hand] = ("modular", "dlr_hit2"),
    rigid_body: bool = True,
    rigid_options: Mapping[str, Any] | None = None,
    closed_grasps: bool = False,
    progress: Callable[[str], None] | None = None,
    force: bool = False,
) -> Path:
    """Compute (unless given) and write Tables I-II and Fig. 4 into a directory, atomically.

    Files: ``quality_report.md`` (tables, set-ups, every parameter, the Fig. 4 table),
    ``table_i_sphere.csv`` and ``table_ii_cube.csv`` (the tables as printed),
    ``quality_cells.csv`` (every cell at full precision, with the optimum cost also where force
    closure fails), ``fig4_rigid_body.png``, ``fig4_rms.csv``, ``fig4_paths.csv`` and
    ``parameters.json`` (everything, machine-readable); with the closed-grasp tables also
    ``closed_table_i_sphere.csv``, ``closed_table_ii_cube.csv`` and ``closed_cells.csv`` (their
    grasps under ``closed`` in ``parameters.json``). All are written into a temporary sibling
    directory swapped onto ``out_dir`` at the end, so a failure leaves no partial output; an
    existing directory is replaced only when it is empty or an earlier ``quality`` output (any
    synergy_kin output with ``force``), as :mod:`synergy_kin.io.atomic` says.

    Parameters
    ----------
    out_dir : str or Path
    results : QualityResults, optional
        Precomputed tables; default :func:`quality_tables` with the arguments below.
    rigid : RigidBodyResults, optional
        Precomputed Fig. 4; default :func:`rigid_body_experiment` (when ``rigid_body``).
    closed : QualityResults, optional
        Precomputed tables from closed grasps (or another source's, written after the
        hand-placed ones); default :func:`closed_quality_tables` on the hand-placed set-ups
        (when ``closed_grasps``).
    synergies, synergy_name, params, solver, robots
        As :func:`quality_tables`.
    rigid_body : bool
        Include Fig. 4.
    rigid_options : mapping, optional
        Extra keyword arguments of :func:`rigid_body_experiment`.
    closed_grasps : bool
        Include Tables I-II from grasps made by closing the hands along synergy 1
        (:mod:`synergy_kin.paper.closed_grasps`), after the hand-placed ones.
    progress : callable, optional
        Called with a short message before each stage.
    force : bool
        Let an earlier output of another command be replaced.

    Returns
    -------
    Path
        The output directory.
    """
    from synergy_kin._version import versions

    # fail before the computation, not after it
    out = prepare_output_dir(out_dir, "quality", force=force)
    say = progress or (lambda _msg: None)
    start = time.perf_counter()
    if results is None:
        say("grasp-quality tables")
        results = quality_tables(
            robots=robots,
            synergies=synergies,
            synergy_name=synergy_name,
            params=params,
            solver=solver,
        )
    if rigid is None and rigid_body:
        say("rigid-body experiment (Fig. 4)")
        rigid = rigid_body_experiment(
            robots=robots,
            synergies=synergies,
            synergy_name=synergy_name,
            params=params,
            solver=solver,
            **dict(rigid_options or {}),
        )
    if closed is None and closed_grasps:
        say("tables from grasps made by closing the hands")
        closed = closed_quality_tables(
            robots=robots,
            synergies=synergies,
            synergy_name=synergy_name,
            params=results.params,
            setups={(t.robot, t.kind): t.setup for t in results.tables},
        )
    say(f"writing {out}")
    with atomic_directory(out, "quality", force=force) as tmp:
        sections = [results, *([closed] if closed is not None else [])]
        files: list[str] = []
        md = [
            "# Grasp quality of the mapped synergies (Gioioso et al., section IV)",
            "",
            "Generated by `synergy_kin.paper.write_quality_report`. Units: SI (m, rad, N); "
            "costs in 1/N^2. Set-ups and their construction: `synergy_kin.paper.setups` "
            "docstring.",
            "",
        ]
        for section in sections:
            files.extend(write_tables_csv(section, tmp))
            md.extend(tables_markdown(section))
        if rigid is not None:
            plot_rigid_body(rigid, tmp / "fig4_rigid_body.png")
            files.extend(write_rigid_csv(rigid, tmp))
            files.append("fig4_rigid_body.png")
            md.extend(rigid_markdown(rigid, "fig4_rigid_body.png"))
        elapsed = time.perf_counter() - start
        # the hand-placed tables first, then Fig. 4, then the other sources
        record: dict[str, Any] = {results.source.key: tables_record(results)}
        if rigid is not None:
            record["rigid_body"] = rigid_record(rigid)
        record.update({s.source.key: tables_record(s) for s in sections[1:]})
        record["versions"] = versions()
        record["elapsed_s"] = elapsed
        (tmp / "parameters.json").write_text(json.dumps(record, indent=2))
        files.append("parameters.json")
        md.append(
            f"Computed in {elapsed:.1f} s ("
            + ", ".join(f"{s.source.noun}s {s.elapsed:.1f} s" for s in sections)
            + (f", Fig. 4 {rigid.elapsed:.1f} s" if rigid is not None else "")
            + "). Files: "
            + ", ".join(f"`{f}`" for f in ["quality_report.md", *files])
            + "."
        )
        md.append("")
        (tmp / "quality_report.md").write_text("\n".join(md))
    return out
