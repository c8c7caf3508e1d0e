"""``synergy-kin quality``: the paper's Tables I-II and Fig. 4 (:mod:`synergy_kin.paper`)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from synergy_kin.cli.console import note, start_kernels, warnings_to_stderr
from synergy_kin.cli.outputs import add_force_option, check_run_outputs
from synergy_kin.cli.values import nonnegative_float
from synergy_kin.solvers.solver import solver_names

__all__ = ["register"]


def _cmd_quality(args: argparse.Namespace) -> int:
    from synergy_kin.paper import QualityParameters, write_quality_report
    from synergy_kin.synergies import SynergyBasis
    from synergy_kin.warmup import MAPPING

    check_run_outputs(args.out, None, "quality", args.force)
    with warnings_to_stderr():
        basis = SynergyBasis.load(args.synergies, mean=args.mean) if args.synergies else None
    params = QualityParameters(solver=args.solver, ellipsoid_pad=args.ellipsoid_pad)
    start_kernels(MAPPING)
    out = write_quality_report(
        args.out, synergies=basis, synergy_name=args.synergies, params=params,
        rigid_body=not args.no_fig4, closed_grasps=args.closed, force=args.force, progress=note,
    )  # fmt: skip
    print(f"quality report: {Path(out) / 'quality_report.md'}")
    return 0


def register(sub: Any) -> None:
    """Add ``quality`` to the subcommands ``sub``."""
    p = sub.add_parser("quality", help="grasp quality of the mapped synergies: Tables I-II, Fig. 4")
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--synergies", help="synergy basis file (default: the embedded default)")
    p.add_argument("--mean", help="mean posture file for --synergies")
    p.add_argument("--solver", choices=solver_names(), default="pinv", help="J_r^# (default: pinv)")
    p.add_argument("--no-fig4", action="store_true", help="skip the rigid-body experiment")
    p.add_argument(
        "--closed",
        action="store_true",
        help="also the tables from grasps made by closing the hands along synergy 1",
    )
    p.add_argument(
        "--ellipsoid-pad",
        type=nonnegative_float,
        default=0.0,
        metavar="FRACTION",
        help="the virtual ellipsoid's strains on semi-axes padded by this fraction of the "
        "largest (default 0: the paper's)",
    )
    add_force_option(p)
    p.set_defaults(func=_cmd_quality)
