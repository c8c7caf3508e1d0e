"""The retargeting settings as command-line options, for a command that runs many retargetings
(``batch``): the options of ``retarget`` that :func:`synergy_kin.cli.retarget.settings_of` turns
into a :class:`~synergy_kin.human.config.RetargetConfig`, with the same names, types and help
(``tests/cli/test_cli_batch.py`` checks them against ``retarget``'s).

For ``batch``, ``--solver`` takes any name, not only the registered ones: a batch's ``--import
MODULE`` may register more, and the batch checks the name once its modules are imported.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence

from synergy_kin.cli.values import nonnegative_float, positive_float, positive_int
from synergy_kin.human.calibrations import CALIBRATIONS
from synergy_kin.human.routes import route_names
from synergy_kin.solvers.qp import QP_BACKENDS

__all__ = ["add_settings_options"]


def add_settings_options(
    p: argparse.ArgumentParser, solvers: Sequence[str] | None = None
) -> None:
    """Add ``--settings`` and every option that sets a retargeting setting (``retarget``'s and
    ``batch``'s); ``solvers``: the names ``--solver`` takes (None: any, checked later)."""
    p.add_argument(
        "--settings", metavar="FILE.toml", help="retargeting settings (options given override)"
    )
    p.add_argument("--route", choices=route_names(), help="(default: object; synergies for angles)")
    p.add_argument("--method", choices=("ellipsoid", "sphere"), help="(default: ellipsoid)")
    if solvers is None:
        p.add_argument(
            "--solver", metavar="NAME", help="(default: qp; pinv, dls, or one registered)"
        )
    else:
        p.add_argument("--solver", choices=solvers, help="(default: qp)")
    p.add_argument(
        "--qp-backend",
        metavar="NAME",
        help=f"QP backend: {', '.join(QP_BACKENDS)} or another qpsolvers backend installed",
    )
    p.add_argument("--damping", type=nonnegative_float, help="DLS/QP damping [m]")
    p.add_argument(
        "--human-keypoints",
        metavar="I,J,...",
        help="landmarks whose virtual object is tracked (default: the tips of the robot's "
        "fingers, paired finger by finger)",
    )
    p.add_argument(
        "--calibration",
        metavar="NAME|FRAME",
        help=f"when the objects coincide: {', '.join(CALIBRATIONS)} or a frame number "
        "(default: reference, the synergies' mean posture)",
    )
    p.add_argument(
        "--robot-q0",
        help="robot configuration at the calibration, comma list or file (default: the "
        "posture that matches the human's calibration posture)",
    )
    p.add_argument(
        "--scale",
        type=positive_float,
        help="the robot's size against the human's (default: their finger lengths' ratio)",
    )
    p.add_argument(
        "--tip-weight",
        type=nonnegative_float,
        metavar="W",
        help="how much of each tip's own motion beyond the object's the robot follows, 0-1 "
        "(default 1; 0: the paper's object alone)",
    )
    p.add_argument(
        "--center-weight",
        type=positive_float,
        help="weight of the object centre against its shape (default 0.3)",
    )
    p.add_argument("--synergies", help="synergy basis file (default: the built-in basis)")
    p.add_argument("--synergies-k", type=positive_int, help="synergies kept (default 5)")
    p.add_argument(
        "--feed-forward",
        action="store_true",
        help="synergies route: a step along the paper's rate map S_r before each correction",
    )
    p.add_argument(
        "--rotation",
        metavar="R11,...,R33",
        help="rotation from the keypoints' frame to the keypoint frame, row by row",
    )
    p.add_argument("--left", action="store_true", help="the keypoints are of a left hand")
    p.add_argument(
        "--no-collisions", action="store_true", help="let the fingers pass through each other"
    )
    p.add_argument(
        "--no-pinch", action="store_true", help="do not close the robot's pinch with the human's"
    )
    p.add_argument(
        "--velocity-scale",
        type=nonnegative_float,
        metavar="S",
        help="the robot's joint velocity limits times S (default 1; 0: none, for offline "
        "retargeting; the position limits always hold)",
    )
