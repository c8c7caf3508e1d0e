"""The synergies route on real recordings with the default basis and with a person's own basis,
learnt from another recording than the one retargeted (not a test: run it).

Usage::

    python scripts/bench_learned_synergies.py [--recordings A.npz B.npz ...]
        [--robots allegro_right,modular,dlr_hit2] [--k 5]

The recordings are those of ``scripts/bench_retarget.py`` (the files given, else the shared video
tracked now). With several recordings each is retargeted with the basis learnt from all the others;
with one, its two halves stand for two recordings (each learnt from and retargeted on the other).
The basis is learnt as ``synergy-kin synergies learn --keypoints`` learns it
(:func:`synergy_kin.human.postures_from_keypoints`, then PCA); the row "own" learns it from the
recording retargeted itself, the best a person's basis can do. Measures: those of
``bench_retarget.py`` (:mod:`synergy_kin.human.fidelity`), and the fit's median landmark error.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import numpy as np

import synergy_kin as sk
from synergy_kin.human import Recording, RetargetConfig, Retargeter, postures_from_keypoints
from synergy_kin.human.fidelity import fidelity, thumb_and_index
from synergy_kin.synergies import learn_synergies

sys.path.insert(0, str(Path(__file__).parent))
from bench_retarget import real_set  # noqa: E402


def _halves(name: str, rec: Recording) -> list[tuple[str, Recording]]:
    h = len(rec) // 2
    return [
        (f"{name} [{label}]", Recording("keypoints", rec.frames[s], rec.t[s], rec.source))
        for label, s in (("first half", slice(0, h)), ("second half", slice(h, None)))
    ]


def _basis(recordings: list[Recording], k: int, where: Path) -> tuple[str, float]:
    fitted = postures_from_keypoints(recordings)
    basis = learn_synergies(fitted.postures, "paradigmatic", k, joint_names=fitted.joint_names)
    basis.save(where)
    return str(where), 1e3 * float(np.median(fitted.residual))


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--recordings", nargs="*", default=[], help="real keypoint recordings")
    p.add_argument("--robots", default="allegro_right,modular,dlr_hit2")
    p.add_argument("--k", type=int, default=5, help="synergies kept")
    args = p.parse_args()
    data = real_set(args.recordings)
    if not data:
        sys.exit("no recording: give --recordings, or put ../shared/video beside the checkout")
    sets = _halves(*data[0]) if len(data) == 1 else data
    print(f"synergies route, K = {args.k}; recordings: {', '.join(n for n, _ in sets)}\n")
    print("| robot | retargeted | basis | aperture r | spread r | jerk | fit error [mm] |")
    print("|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory(prefix="bench_learned_") as tmp:
        bases = {}
        for i, (name, rec) in enumerate(sets):
            others = [r for j, (_, r) in enumerate(sets) if j != i]
            bases[name] = {
                "default": (None, float("nan")),
                "learnt from the others": _basis(others, args.k, Path(tmp) / f"o{i}.npz"),
                "own (learnt from itself)": _basis([rec], args.k, Path(tmp) / f"s{i}.npz"),
            }
        for robot_name in args.robots.split(","):
            robot = sk.load_hand(robot_name)
            thumb, index = thumb_and_index(robot)
            for name, rec in sets:
                for label, (path, error) in bases[name].items():
                    config = RetargetConfig(route="synergies", synergies=path, synergies_k=args.k)
                    traj = Retargeter(robot, config=config).run(rec)
                    f = fidelity(rec.frames, traj.p_r, traj.q_r, thumb, index)
                    fit = "" if np.isnan(error) else f"{error:.1f}"
                    cells = f"{f['aperture_r']:.3f} | {f['spread_r']:.3f} | {f['jerk']:.3f}"
                    print(f"| {robot_name} | {name} | {label} | {cells} | {fit} |", flush=True)


if __name__ == "__main__":
    main()
