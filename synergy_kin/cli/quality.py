"""``synergy-kin quality``: the paper's Tables I-II and Fig. 4 (:mod:`synergy_kin.paper`)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from synergy_kin._kernels.warmup import precompile
from synergy_kin.cli.console import warnings_to_stderr
from synergy_kin.cli.outputs import add_force_option, check_run_outputs
from synergy_kin.solvers import solver_names
from synergy_kin.synergies import SynergyBasis

__all__ = ["register"]


def _cmd_quality(args: argparse.Namespace) -> int:
    from synergy_kin.paper import write_quality_report

    check_run_outputs(args.out, None, "quality", args.force)
    with warnings_to_stderr():
        basis = SynergyBasis.load(args.synergies, mean=args.mean) if args.synergies else None
    precompile()  # a first run: the mapping kernels, in parallel
    out = write_quality_report(
        args.out, synergies=basis, synergy_name=args.synergies, solver=args.solver,
        rigid_body=not args.no_fig4, force=args.force,
        progress=lambda msg: print(f"synergy-kin: {msg}", file=sys.stderr),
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
    add_force_option(p)
    p.set_defaults(func=_cmd_quality)
