"""Write the grasp-quality report (Tables I-II, Fig. 4) of synergy_kin.quality into a directory.

    python scripts/quality_tables.py --out quality_out
    python scripts/quality_tables.py --out quality_out --synergies S.csv --mean qm.csv --solver dls

Without ``--synergies`` the library's default synergy basis is used. A synergy file is a CSV of the
paradigmatic hand's synergy matrix (20 joint rows x nz columns, ``#`` comment lines allowed), the
optional mean posture a CSV of 20 joint angles [rad]. A thin wrapper: everything is in
:func:`synergy_kin.quality.write_quality_report`.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Sequence

import numpy as np

from synergy_kin.errors import SynergyKinError
from synergy_kin.quality import write_quality_report
from synergy_kin.solvers import SOLVERS


def main(argv: Sequence[str] | None = None) -> int:
    """Parse the arguments, write the report, print where it went; returns the exit code."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, help="output directory (replaced if it exists)")
    parser.add_argument("--synergies", help="CSV synergy matrix (20 x nz); default: the library's")
    parser.add_argument("--mean", help="CSV mean posture (20 angles, rad) for --synergies")
    parser.add_argument("--solver", choices=SOLVERS, default="pinv", help="J_r^# of the mapping")
    parser.add_argument("--no-fig4", action="store_true", help="skip the rigid-body experiment")
    args = parser.parse_args(argv)
    synergies = None
    name = None
    if args.synergies:
        S = np.loadtxt(args.synergies, delimiter=",", comments="#", ndmin=2)
        mean = np.loadtxt(args.mean, delimiter=",", comments="#") if args.mean else None
        synergies, name = (S, mean), args.synergies + (f" (mean {args.mean})" if args.mean else "")
    start = time.perf_counter()
    try:
        out = write_quality_report(
            args.out,
            synergies=synergies,
            synergy_name=name,
            solver=args.solver,
            rigid_body=not args.no_fig4,
            progress=lambda msg: print(f"... {msg}", file=sys.stderr),
        )
    except SynergyKinError as exc:
        print(f"quality_tables: error: {exc}", file=sys.stderr)
        return 2
    print(f"wrote {out} in {time.perf_counter() - start:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
