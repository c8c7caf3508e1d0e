"""The report of Tables I-II and Fig. 4 (Markdown, CSV, JSON): :func:`write_quality_report`."""

from __future__ import annotations

import csv
import json
import math
import time
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from synergy_kin._text import counted
from synergy_kin.hands import Hand
from synergy_kin.io import atomic_directory, prepare_output_dir
from synergy_kin.paper._shared import ROBOT_TITLES
from synergy_kin.paper.closed_report import closed_json, closed_markdown, write_closed_csv
from synergy_kin.paper.closed_tables import ClosedResults, closed_quality_tables
from synergy_kin.paper.figure import plot_rigid_body
from synergy_kin.paper.parameters import QualityParameters
from synergy_kin.paper.rigid_body import RigidBodyResults, rigid_body_experiment
from synergy_kin.paper.setups import TABLE_OBJECTS, GraspSetup
from synergy_kin.paper.table_csv import write_object_tables_csv
from synergy_kin.paper.tables import TABLE_NAMES, QualityResults, quality_tables

__all__ = ["write_quality_report"]

# printed under every table
_COLUMN_LEGEND = (
    "P: paradigmatic hand with its own synergies, VE: virtual ellipsoid, VS: virtual sphere, "
    "JtJ: joint to joint, F: fingertip. Cells: minimum force-closure cost [1/N^2] (lower is "
    "better); -: no force closure with those synergies."
)

# one line per field of QualityParameters in the report's parameter list
_PARAMETER_DOC = {
    "mu": "friction coefficient",
    "fmin": "minimum normal contact force [N]",
    "fmax": "maximum contact force [N]",
    "k": "SGVcost penalty margin [N]",
    "Ks": "contact stiffness [N/m] (SynGrasp's 1 N/mm)",
    "Kq": "joint stiffness [N m/rad] (SynGrasp's 1 N mm/rad)",
    "Kz": "synergy stiffness [N m/unit] (SynGrasp's 1 N mm/unit)",
    "solver": "inverse J_r^# of the mapping",
    "ik_solver": "solver placing the contacts on the objects",
    "ik_tol": "placement tolerance [m]",
    "ik_max_iter": "placement iteration cap",
    "face_margin": "cube contacts kept this fraction of the half side inside the face edges",
    "move_object": "placement also solves for the object's pose (not its size)",
    "length_scale": "placement: object translation [m] weighing like 1 rad of joint motion",
    "ellipsoid_pad": "the virtual ellipsoid's strain pad, a share of its largest semi-axis (0: "
    "the paper's strains as they are)",
}


def _fmt_vec(values: ArrayLike, digits: int = 4) -> str:
    return "[" + ", ".join(f"{v:.{digits}f}" for v in np.asarray(values).reshape(-1)) + "]"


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
            f"{_fmt_vec(1e3 * obj.center, 3)} mm (base frame), {size}"
        )
        lines.append(
            f"  - q start [rad] {_fmt_vec(g.q_start)}; q grasp [rad] {_fmt_vec(g.q)} (joint order "
            f"{', '.join(g.joint_names)})"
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


def _parameter_lines(params: QualityParameters, synergy_name: str, n_syn: int) -> list[str]:
    lines = [f"- synergy basis: {synergy_name} ({counted(n_syn, 'synergy', 'synergies')})"]
    for key, value in params.as_dict().items():
        lines.append(f"- {key} = {value!r}: {_PARAMETER_DOC.get(key, '')}")
    lines.append("- external wrench: none (w = 0); contacts: hard finger")
    return lines


def _quality_markdown(results: QualityResults) -> list[str]:
    out = []
    kinds = [k for k in TABLE_OBJECTS if any(t.kind == k for t in results.tables)]
    for kind in kinds:
        out.append(
            f"## {TABLE_NAMES.get(kind, kind)}: grasp quality evaluation for the "
            f"{'spherical' if kind == 'sphere' else 'cubic'} object"
        )
        out.append("")
        for table in (t for t in results.tables if t.kind == kind):
            out.append(f"### {ROBOT_TITLES.get(table.robot, table.robot)}")
            out.append("")
            out.append(table.markdown())
            out.append("")
            out.append(_COLUMN_LEGEND)
            out.append("")
            out.append("Set-up:")
            out.append("")
            out.extend(_setup_lines(table.setup))
            out.append("")
        out.append("Parameters:")
        out.append("")
        out.extend(_parameter_lines(results.params, results.synergy_name, results.n_synergies))
        out.append("")
    return out


def _rigid_markdown(rigid: RigidBodyResults, image: str) -> list[str]:
    methods = list(rigid.runs[0].rms) if rigid.runs else []
    own = "VS, own sphere centres" if "VS" in methods else None
    head = [*methods, *([own] if own else []), "P path length"]
    out = [
        "## Fig. 4: rigid-body motion mapped onto the robot hands",
        "",
        f"![Fig. 4]({image})",
        "",
        "RMS deviation [mm] of each mapping's robot virtual-ellipsoid centre path from the "
        "paradigmatic hand's (P), both as displacements from the start in the common hand frame"
        + (
            "; the VS column after the mappings compares the robot's and the human's virtual "
            "*sphere* centres instead (the object VS imposes the motion of)"
            if own
            else ""
        )
        + ":",
        "",
        "| Hand | " + " | ".join(head) + " |",
        "|---|" + "---:|" * len(head),
    ]
    for run in rigid.runs:
        vals = [f"{1e3 * run.rms[m]:.3f}" for m in methods]
        if own:
            vals.append(f"{1e3 * run.rms_own_object['VS']:.3f}")
        vals.append(f"{1e3 * run.travel:.3f}")
        out.append(f"| {ROBOT_TITLES.get(run.robot, run.robot)} | " + " | ".join(vals) + " |")
    out.append("")
    out.append(
        "RMS deviation [deg] of the robot's rotation from the human's (best rigid fits of the "
        "reference points from the start, common hand frame):"
    )
    out.append("")
    out.append("| Hand | " + " | ".join(methods) + " | P final rotation [deg] |")
    out.append("|---|" + "---:|" * (len(methods) + 1))
    for run in rigid.runs:
        vals = [f"{math.degrees(run.rotation_rms[m]):.3f}" for m in methods]
        vals.append(f"{math.degrees(float(np.linalg.norm(run.twist[3:])) * rigid.duration):.2f}")
        out.append(f"| {ROBOT_TITLES.get(run.robot, run.robot)} | " + " | ".join(vals) + " |")
    out.append("")
    out.append("Runs:")
    out.append("")
    for run in rigid.runs:
        out.append(
            f"- {run.robot}: human contacts {', '.join(run.human_contacts)}; synergies "
            f"1-{len(run.synergy_indices)}; dim null(P) = {run.null_dim}; zdot = "
            f"{_fmt_vec(run.zdot, 5)} /s; |P zdot| / (|P| |zdot|) = {run.force_change:.1e}; "
            f"human object twist V zdot = {_fmt_vec(run.twist, 5)} (m/s, rad/s; base frame); "
            f"human contacts' largest RMS departure from a rigid motion along the run "
            f"{1e3 * run.human_nonrigidity:.3f} mm"
        )
        out.append(
            "  - final deviation [mm]: "
            + ", ".join(f"{m} {1e3 * v:.3f}" for m, v in run.final_error.items())
            + "; largest robot joint-limit excess along the run [rad]: "
            + ", ".join(f"{m} {v:.3f}" for m, v in run.limit_excess.items())
        )
    out.append(
        f"- solver {rigid.solver}, k_sc = {rigid.k_sc:g}, duration {rigid.duration:g} s, "
        f"dt {rigid.dt:g} s, constant zdot scaled so that the fastest human contact moves "
        f"{1e3 * rigid.tip_travel:g} mm at first order; synergies: {rigid.synergy_name}; grasp "
        "configurations from the sphere set-ups above"
    )
    out.append("")
    return out


def _write_tables_csv(results: QualityResults, out: Path) -> list[str]:
    names = write_object_tables_csv(results.tables, out)
    with open(out / "quality_cells.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(
            [
                "object",
                "hand",
                "synergies",
                "column",
                "force_closure",
                "cost_if_force_closure",
                "optimum_cost",
                "internal_force_dim",
                "optimiser_converged",
            ]
        )
        for t in results.tables:
            for row in t.cells:
                for c in row:
                    w.writerow(
                        [
                            t.kind,
                            t.robot,
                            c.row,
                            c.column,
                            int(c.force_closure),
                            "" if c.value is None else repr(c.value),
                            repr(c.cost),
                            c.internal_forces,
                            int(c.converged),
                        ]
                    )
    names.append("quality_cells.csv")
    return names


def _write_rigid_csv(rigid: RigidBodyResults, out: Path) -> list[str]:
    with open(out / "fig4_rms.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(
            [
                "hand",
                "method",
                "rms_deviation_mm",
                "final_deviation_mm",
                "rms_deviation_own_object_mm",
                "rms_rotation_deviation_deg",
                "robot_joint_limit_excess_rad",
                "p_path_mm",
            ]
        )
        for run in rigid.runs:
            for m in run.rms:
                w.writerow(
                    [
                        run.robot,
                        m,
                        1e3 * run.rms[m],
                        1e3 * run.final_error[m],
                        1e3 * run.rms_own_object[m],
                        math.degrees(run.rotation_rms[m]),
                        run.limit_excess[m],
                        1e3 * run.travel,
                    ]
                )
    with open(out / "fig4_paths.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["hand", "method", "t_s", "x_mm", "y_mm", "z_mm"])
        for run in rigid.runs:
            for m, xyz in run.paths.items():
                for t, p in zip(run.t, 1e3 * xyz, strict=True):
                    w.writerow([run.robot, m, t, *p])
    return ["fig4_rms.csv", "fig4_paths.csv"]


def _json_ready(results: QualityResults | None, rigid: RigidBodyResults | None) -> dict[str, Any]:
    out: dict[str, Any] = {}
    if results is not None:
        out["quality"] = {
            "parameters": results.params.as_dict(),
            "synergies": results.synergy_name,
            "n_synergies": results.n_synergies,
            "elapsed_s": results.elapsed,
            "tables": [
                {
                    "table": TABLE_NAMES.get(t.kind, t.kind),
                    "object": t.kind,
                    "robot": t.robot,
                    "rows": list(t.rows),
                    "columns": list(t.columns),
                    "values": [[c.value for c in row] for row in t.cells],
                    "optimum_costs": [[c.cost for c in row] for row in t.cells],
                    "setup": t.setup.as_dict(),
                }
                for t in results.tables
            ],
        }
    if rigid is not None:
        out["rigid_body"] = {
            "solver": rigid.solver,
            "k_sc": rigid.k_sc,
            "duration_s": rigid.duration,
            "dt_s": rigid.dt,
            "tip_travel_m": rigid.tip_travel,
            "synergies": rigid.synergy_name,
            "elapsed_s": rigid.elapsed,
            "runs": [
                {
                    "robot": r.robot,
                    "human_contacts": list(r.human_contacts),
                    "synergies_1_based": [i + 1 for i in r.synergy_indices],
                    "zdot": r.zdot.tolist(),
                    "null_dim": r.null_dim,
                    "force_change": r.force_change,
                    "human_object_twist": r.twist.tolist(),
                    "rms_m": r.rms,
                    "final_deviation_m": r.final_error,
                    "rms_own_object_m": r.rms_own_object,
                    "rms_rotation_rad": r.rotation_rms,
                    "human_nonrigidity_m": r.human_nonrigidity,
                    "robot_joint_limit_excess_rad": r.limit_excess,
                    "p_path_length_m": r.travel,
                }
                for r in rigid.runs
            ],
        }
    return out


def write_quality_report(
    out_dir: str | Path,
    *,
    results: QualityResults | None = None,
    rigid: RigidBodyResults | None = None,
    closed: ClosedResults | None = None,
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
    closed : ClosedResults, optional
        Precomputed tables from closed grasps; default :func:`closed_quality_tables` on the
        hand-placed set-ups (when ``closed_grasps``).
    synergies, synergy_name, params, solver, robots
        As :func:`quality_tables`.
    rigid_body : bool
        Include Fig. 4.
    rigid_options : mapping, optional
        Extra keyword arguments of :func:`rigid_body_experiment`.
    closed_grasps : bool
        Include Tables I-II from grasps made by closing the hands along synergy 1
        (:mod:`synergy_kin.paper.closed_tables`), after the hand-placed ones.
    progress : callable, optional
        Called with a short message before each stage.
    force : bool
        Let an earlier output of another command be replaced.

    Returns
    -------
    Path
        The output directory.
    """
    from synergy_kin.io.mapping_json import versions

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
        files = _write_tables_csv(results, tmp)
        md = [
            "# Grasp quality of the mapped synergies (Gioioso et al., section IV)",
            "",
            "Generated by `synergy_kin.paper.write_quality_report`. Units: SI (m, rad, N); "
            "costs in 1/N^2. Set-ups and their construction: `synergy_kin.paper.setups` "
            "docstring.",
            "",
        ]
        md.extend(_quality_markdown(results))
        if closed is not None:
            files.extend(write_closed_csv(closed, tmp))
            md.extend(closed_markdown(closed))
        if rigid is not None:
            plot_rigid_body(rigid, tmp / "fig4_rigid_body.png")
            files.extend(_write_rigid_csv(rigid, tmp))
            files.append("fig4_rigid_body.png")
            md.extend(_rigid_markdown(rigid, "fig4_rigid_body.png"))
        elapsed = time.perf_counter() - start
        record = _json_ready(results, rigid)
        if closed is not None:
            record["closed"] = closed_json(closed)
        record["versions"] = versions()
        record["elapsed_s"] = elapsed
        (tmp / "parameters.json").write_text(json.dumps(record, indent=2))
        files.append("parameters.json")
        md.append(
            f"Computed in {elapsed:.1f} s (tables {results.elapsed:.1f} s"
            + (f", closed-grasp tables {closed.elapsed:.1f} s" if closed is not None else "")
            + (f", Fig. 4 {rigid.elapsed:.1f} s" if rigid is not None else "")
            + "). Files: "
            + ", ".join(f"`{f}`" for f in ["quality_report.md", *files])
            + "."
        )
        md.append("")
        (tmp / "quality_report.md").write_text("\n".join(md))
    return out
