"""Closed grasps of the paper's set-ups along mapped synergy 1: mapped once at the start (as
``quality --closed`` closes) against mapped anew at every step (``RemappedSynergies``).

Not a test: run it and read it. Each robot closes from its set-up's start, for the columns VE,
VS and F: mapped once, on the object ``quality --closed`` places for it (on the straight path of
the fixed direction); remapped, on that same object; and remapped, on the object placed by the
same rule on the remapped motion's own path (:func:`synergy_kin.paper.closed_objects.field_path`).

    python scripts/compare_remapped_closures.py [--synergies FILE --mean FILE]
"""

from __future__ import annotations

import argparse
import warnings

import synergy_kin as sk
from synergy_kin.grasp.closing import CONTACT_TOLERANCE, Closure, close_hand
from synergy_kin.grasp.epsilon import ferrari_canny
from synergy_kin.grasp.remapped import RemappedSynergies
from synergy_kin.paper import (
    COLUMN_METHODS,
    QualityParameters,
    closing_sign,
    grasp_setup,
    mapped_synergy_matrices,
)
from synergy_kin.paper.closed_objects import closing_object, field_path
from synergy_kin.paper.common import prepare
from synergy_kin.synergies import SynergyBasis

COLUMNS = ("VE", "VS", "F")


def _epsilon(closure: Closure, mu: float) -> float:
    c = closure.contacts
    if not c.n:
        return 0.0
    obj = closure.object
    return ferrari_canny(c.points, c.normals, obj.center, mu=mu, length=obj.radius).epsilon


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--synergies", help="synergy basis file (default: the default basis)")
    parser.add_argument("--mean", help="mean posture file for --synergies")
    args = parser.parse_args()
    warnings.simplefilter("ignore")
    basis = SynergyBasis.load(args.synergies, mean=args.mean) if args.synergies else None
    params, human, S_h, mean, label = prepare(QualityParameters(), None, basis, args.synergies)
    print(f"basis: {label}; contacts / fingers touched / epsilon (mu {params.mu})")
    print(f"{'robot':9s} {'object':6s} col  {'mapped once':>22s}   {'remapped':>22s}   "
          f"{'remapped, its object':>22s}")  # fmt: skip
    for robot in ("modular", "dlr_hit2"):
        for kind in ("sphere", "cube"):
            setup = grasp_setup(robot, kind, synergies=(S_h, mean), synergy_name=label,
                                params=params, human=human)  # fmt: skip
            mats = mapped_synergy_matrices(setup, S_h, solver=params.solver,
                                           methods=["P", *COLUMNS], params=params)  # fmt: skip
            hand_h, hand_r = setup.human_hand, setup.robot_hand
            qh0, qr0 = setup.human.q_start, setup.robot.q_start
            sign = closing_sign(hand_h, qh0, S_h[:, 0])
            thumb = [i == 0 for i in range(hand_h.n_points)]
            obj_h, reach = closing_object(hand_h, kind, qh0, sign * S_h[:, 0], thumb=thumb,
                                          tolerance=CONTACT_TOLERANCE)  # fmt: skip
            for col in COLUMNS:
                S = mats[col]
                obj, _ = closing_object(
                    hand_r, kind, qr0, sign * S[:, 0], thumb=[thumb[j] for j in setup.pairs],
                    tolerance=CONTACT_TOLERANCE, size=setup.k_sc * obj_h.size[0],
                    reach=setup.k_sc * reach,
                )  # fmt: skip
                once = close_hand(hand_r, obj, S[:, :1], sign, start=qr0)
                method = COLUMN_METHODS[col]
                mapper = sk.Mapper(hand_h, hand_r, method, params.solver, S_h[:, :1],
                                   human_q0=qh0, robot_q0=qr0, k_sc=setup.k_sc,
                                   **params.method_options(method))  # fmt: skip
                field = RemappedSynergies(mapper)
                again = close_hand(hand_r, obj, field, sign, start=qr0)
                own, _ = closing_object(
                    hand_r, kind, qr0, field_path(hand_r, field, qr0, [sign]),
                    thumb=[thumb[j] for j in setup.pairs], tolerance=CONTACT_TOLERANCE,
                    size=setup.k_sc * obj_h.size[0], reach=setup.k_sc * reach,
                )  # fmt: skip
                placed = close_hand(hand_r, own, field, sign, start=qr0)
                cells = [
                    f"{c.contacts.n} / {sum(c.touched)} / {_epsilon(c, params.mu):.3f}"
                    for c in (once, again, placed)
                ]
                print(f"{robot:9s} {kind:6s} {col:3s}  " + "   ".join(f"{c:>22s}" for c in cells))


if __name__ == "__main__":
    main()
