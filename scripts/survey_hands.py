"""Load, inspect, map and draw the public hand URDFs the project knows of, from the URDF alone.

Usage: python scripts/survey_hands.py [--no-view]

For each hand (example-robot-data's Allegro hands; the Unitree G1's right hand cut out at its
palm; the Psyonic Ability hands of Alex, cut out at their bases): DoF, coupled joints, the tips
chosen and why, the common hand frame found and its angle to the built-in config's hand-written
frame where there is one, the generic rank of the tips' Jacobian at the start, a short mapping
(paradigmatic -> hand, ellipsoid + qp), and a static browser view written to a temporary file.
"""

from __future__ import annotations

import argparse
import math
import tempfile
import warnings
from pathlib import Path

import numpy as np

import synergy_kin as sk
from synergy_kin import viz
from synergy_kin.hands import builtin_config_path, read_config

ROBOTS = "example-robot-data/robots"
HANDS: list[tuple[str, str, str | None, str | None]] = [
    # label, URDF under example-robot-data, root link, built-in config with a hand-written frame
    ("Allegro right", "allegro_hand_description/urdf/allegro_right_hand.urdf", None,
     "allegro_right"),
    ("Allegro left", "allegro_hand_description/urdf/allegro_left_hand.urdf", None,
     "allegro_left"),
    ("G1 right hand (Dex3)", "g1_description/urdf/g1_29dof_with_hand_rev_1_0.urdf",
     "right_hand_palm_link", None),
    ("Alex, right Psyonic", "alex_description/urdf/alex_psyonic_hands.urdf",
     "RightPsyonicAbilityBaseLink", None),
    ("Alex, left Psyonic", "alex_description/urdf/alex_psyonic_hands.urdf",
     "LeftPsyonicAbilityBaseLink", None),
]  # fmt: skip


def _angle(a: np.ndarray, b: np.ndarray) -> float:
    c = (np.trace(a @ b.T) - 1.0) / 2.0
    return math.degrees(math.acos(float(np.clip(c, -1.0, 1.0))))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-view", action="store_true", help="skip the browser views")
    args = parser.parse_args()
    share = sk.example_robot_data_dir()
    human = sk.load_hand("paradigmatic")
    for label, rel, root, config in HANDS:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", sk.SynergyKinWarning)
            hand = sk.load_hand(share / ROBOTS / rel, root_link=root)
            mapper = sk.Mapper(human, hand, "ellipsoid", "qp")
            zdot = np.zeros(mapper.nz)
            zdot[:2] = [1.0, 0.5]
            traj = mapper.run(zdot, duration=0.3, dt=0.01)
            view = "skipped"
            if not args.no_view:
                with tempfile.TemporaryDirectory() as tmp:
                    page = viz.export_html(traj, human, hand, Path(tmp) / "view.html")
                    view = f"{page.stat().st_size // 1024} KB"
        print(f"== {label}: {hand.nq} DoF" + (f", root link {root}" if root else ""))
        for name, m in hand.coupling.declared.items():
            print(f"   coupled: {name} = {m.multiplier:g} x {m.leader} {m.offset:+g}")
        for w in caught:
            print(f"   warning: {w.message}")
        for tip in hand.tip_choices:
            print(f"   tip {tip.frame}: {tip.reason}")
        print(f"   hand frame: {np.round(hand.hand_frame, 3).tolist()} ({hand.hand_frame_source})")
        if config is not None:
            written = np.asarray(read_config(builtin_config_path(config)).hand_frame, dtype=float)
            angle = _angle(hand.hand_frame, written)
            print(f"   angle to the hand-written frame of {config}: {angle:.2f} deg")
        print(f"   generic rank {hand.generic_rank} of {3 * hand.n_points} point rows")
        inside = bool(np.all((traj.q_r >= hand.lower - 1e-12) & (traj.q_r <= hand.upper + 1e-12)))
        print(
            f"   map (ellipsoid + qp, 0.3 s): finite {bool(np.all(np.isfinite(traj.q_r)))}, "
            f"within limits {inside}; view: {view}"
        )


if __name__ == "__main__":
    main()
