"""Fig. 4 in the quality report: Markdown, CSV and JSON of
:class:`~synergy_kin.paper.rigid_body.RigidBodyResults` (called by
:func:`synergy_kin.paper.write_quality_report`)."""

from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Any

import numpy as np

from synergy_kin.paper.common import ROBOT_TITLES, format_vector
from synergy_kin.paper.rigid_body import RigidBodyResults

__all__ = ["rigid_markdown", "rigid_record", "write_rigid_csv"]


def rigid_markdown(rigid: RigidBodyResults, image: str) -> list[str]:
    """The report's Fig. 4 section (``image`` the figure's file), as Markdown lines."""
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
            f"{format_vector(run.zdot, 5)} /s; |P zdot| / (|P| |zdot|) = {run.force_change:.1e}; "
            f"human object twist V zdot = {format_vector(run.twist, 5)} (m/s, rad/s; base frame); "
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


def write_rigid_csv(rigid: RigidBodyResults, out: Path) -> list[str]:
    """``fig4_rms.csv`` (each run's deviations) and ``fig4_paths.csv`` (the paths) in ``out``;
    their names."""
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


def rigid_record(rigid: RigidBodyResults) -> dict[str, Any]:
    """Fig. 4 in ``parameters.json``: the experiment's settings and every run's results."""
    return {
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
