"""Benchmark retargeting a human hand onto robot hands (not a test: run it and read it).

Usage: python scripts/bench_retarget.py [--robots allegro_right,modular] [--seconds 4]
       [--peer-python /path/to/venv/bin/python] [--seed 3] [--calibrations first,open]

The benchmark set is made from the paradigmatic hand itself (no human recording ships):
keypoints from its joints and tips along synergy motions, single-finger motions, pinches and power
grasps (:mod:`synergy_kin.human.synthetic`) at 30 fps, with 2 mm Gaussian noise and 2 % dropped
frames, and the matching joint angles. Printed per robot and method, over the whole set (all
motions concatenated; per motion in the second table): Pearson r of the thumb-index aperture and
of the tips' spread, human against robot, the RMS of the robot joints' third difference (jerk,
rad per frame³), the median and p90 time per frame [µs], frames held, whether every joint stayed
inside its limits.

With ``--peer-python`` (a venv with ``pip install dex-retargeting``, not a dependency of this
project), dex-retargeting's vector and position optimisers run on the same keypoints and robots in
the same run (``scripts/peer_dex_retargeting.py``): the keypoints are carried into the robot's
base frame through both hands' common frames, the wrist at the base origin, scaled by the ratio
of the robot's mean tip distance from its base at its start to the human's from the wrist at the
synergies' mean posture; its low-pass filter is off (alpha 1, the raw solver, as ours) and, in a
third row, at the library's default.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

import synergy_kin as sk
from synergy_kin.human import MOTIONS, Retargeter, synthetic_recording
from synergy_kin.human.fidelity import aperture, pearson, spread, thumb_and_index
from synergy_kin.human.hand_fit import HandFit
from synergy_kin.human.landmarks import INDEX_TIP, THUMB_TIP, TIPS

PEER = Path(__file__).with_name("peer_dex_retargeting.py")


def benchmark_set(seconds: float, seed: int) -> list[tuple[str, sk.Recording, sk.Recording]]:
    """(motion, keypoints, angles) of every motion."""
    return [
        (m, *synthetic_recording(m, seconds=seconds, seed=seed + i)) for i, m in enumerate(MOTIONS)
    ]


def measures(landmarks: list[np.ndarray], robot_points: list[np.ndarray], qs: list[np.ndarray],
             thumb: int, index: int) -> dict[str, float]:  # fmt: skip
    """Aperture r, spread r over the concatenated runs; jerk pooled over the runs."""
    lm, pr = np.concatenate(landmarks), np.concatenate(robot_points)
    third = np.concatenate([np.diff(q, 3, axis=0) for q in qs])
    return {
        "aperture_r": pearson(aperture(lm, THUMB_TIP, INDEX_TIP), aperture(pr, thumb, index)),
        "spread_r": pearson(spread(lm[:, list(TIPS)]), spread(pr)),
        "jerk": float(np.sqrt(np.mean(third**2))),
    }


class Tally:
    """A method's runs over the benchmark set: pooled and per-motion measures, times, limits."""

    def __init__(self, robot: sk.Hand) -> None:
        self.robot = robot
        self.thumb, self.index = thumb_and_index(robot)
        self.landmarks: list[np.ndarray] = []
        self.points: list[np.ndarray] = []
        self.q: list[np.ndarray] = []
        self.us: list[np.ndarray] = []
        self.held = 0
        self.excess = 0.0
        self.per: dict[str, dict[str, float]] = {}

    def add(self, motion: str, landmarks: np.ndarray, q: np.ndarray, us: np.ndarray,
            held: np.ndarray) -> None:  # fmt: skip
        """One motion's run: its human landmarks, the robot joints, µs per solved frame, held."""
        robot = self.robot
        finite = np.isfinite(q).all()
        self.excess = max(self.excess, _excess(robot, q) if finite else float("inf"))
        points = np.array([robot.positions(np.clip(x, robot.lower, robot.upper)) for x in q])
        self.landmarks.append(landmarks)
        self.points.append(points)
        self.q.append(q)
        self.us.append(us)
        self.held += int(held.sum())
        self.per[motion] = measures([landmarks], [points], [q], self.thumb, self.index)

    def result(self) -> dict:
        t = np.concatenate(self.us)
        pooled = measures(self.landmarks, self.points, self.q, self.thumb, self.index)
        return {**pooled, "median_us": float(np.median(t)), "p90_us": float(np.percentile(t, 90)),
                "held": self.held, "excess": self.excess, "per": self.per}  # fmt: skip


def ours(robot: sk.Hand, data: list, route: str, inputs: str, calibration: str = "reference"
         ) -> dict:  # fmt: skip
    """One of our methods on every motion of the set."""
    tally = Tally(robot)
    for motion, kp, ang in data:
        frames = kp.frames if inputs == "keypoints" else ang.frames
        rt = Retargeter(robot, route=route, calibration=calibration)
        rt.run(frames[:3], t=kp.t[:3])  # warm: the first call of a kernel compiles or loads it
        traj = rt.run(frames, t=kp.t)
        tally.add(motion, kp.frames, traj.q_r, traj.ns[~traj.held] / 1e3, traj.held)
    return tally.result()


def ceiling(data: list, pad: float = 0.3) -> dict[str, float]:
    """What the human object itself carries, before any robot: the human's calibration tips
    (the synergies' mean posture at the person's size) moved by the human object's motion since
    then (as the object route moves the robot's), against the human's tips."""
    from synergy_kin._kernels.tracking import carried_points
    from synergy_kin.human.tracking import Calibration
    from synergy_kin.objects import fit_shape, fit_virtual_object
    from synergy_kin.synergies import default_synergies

    fit, tips = HandFit(), list(TIPS)
    mean = default_synergies().for_hand(fit.hand).mean
    assert mean is not None
    q_ref = np.clip(mean, fit.hand.lower, fit.hand.upper)
    landmarks, carried = [], []
    for _, kp, _ in data:
        fit.reset()
        fit.to_model(kp.frames[0])
        start = np.ascontiguousarray((fit.hand.positions(q_ref) @ fit.frame.T * fit.scale)[tips])
        obj = fit_virtual_object("ellipsoid", start)
        cal = Calibration(obj, start, obj, start, np.eye(3), pad)
        out = np.full((len(kp), len(tips), 3), np.nan)
        for i, frame in enumerate(kp.frames):
            points = np.ascontiguousarray(frame[tips])
            if np.isfinite(points).all():
                now = fit_shape("ellipsoid", points)
                out[i] = carried_points(
                    points, now.center, now.axes, now.semi_axes, pad * float(now.semi_axes.max()),
                    cal.human_points, cal.human_center, cal.human_inverse_shape, cal.robot_points,
                    cal.robot_center, 1.0, np.eye(3),
                )  # fmt: skip
        landmarks.append(kp.frames)
        carried.append(out)
    lm, cr = np.concatenate(landmarks), np.concatenate(carried)
    return {
        "aperture_r": pearson(aperture(lm, THUMB_TIP, INDEX_TIP), aperture(cr, 0, 1)),
        "spread_r": pearson(spread(lm[:, tips]), spread(cr)),
    }


def _excess(robot: sk.Hand, q: np.ndarray) -> float:
    """The largest excursion of q (T, nq) beyond the joint limits [rad]."""
    return float(max(0.0, np.max(q - robot.upper), np.max(robot.lower - q)))


def _root_link(urdf_xml: str) -> str:
    root = ET.fromstring(urdf_xml)
    children = {
        j.find("child").get("link") for j in root.iter("joint") if j.find("child") is not None
    }
    return next(link.get("name") for link in root.iter("link") if link.get("name") not in children)


def peer_setup(robot: sk.Hand, fit: HandFit) -> tuple[list[str], list[int], np.ndarray, float]:
    """Robot tip links, the human tips that drive them, keypoint frame -> robot base, scale."""
    thumb, _ = thumb_and_index(robot)
    common = robot.positions(robot.start) @ robot.hand_frame.T
    fingers = sorted((i for i in range(robot.n_points) if i != thumb), key=lambda i: common[i, 0])
    order = [thumb, *fingers]
    human_tips = [THUMB_TIP] + [8, 12, 16, 20][: len(fingers)]
    to_base = fit.keypoint_to_common.T @ robot.hand_frame  # rows: kp -> common -> base
    from synergy_kin.synergies import default_synergies

    basis = default_synergies()
    assert basis.mean is not None
    q_ref = np.clip(basis.mean, fit.hand.lower, fit.hand.upper)
    model = fit.hand.positions(q_ref)  # the 21 landmarks, model base frame, wrist at the origin
    human = np.linalg.norm(model[human_tips] - model[0], axis=1).mean()
    tips = robot.positions(robot.start)[order]
    scale = float(np.linalg.norm(tips, axis=1).mean() / human)
    return [robot.point_names[i] for i in order], human_tips, to_base, scale


def peer(python: str, robot: sk.Hand, data: list, kind: str, alpha: float) -> dict | None:
    """dex-retargeting's ``kind`` optimiser on every motion of the set (None if it fails)."""
    fit = HandFit()
    links, human_tips, to_base, scale = peer_setup(robot, fit)
    tally = Tally(robot)
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    with tempfile.TemporaryDirectory(prefix="bench_retarget_") as tmp:
        urdf = Path(tmp) / f"{robot.name}.urdf"
        urdf.write_text(robot.urdf_xml)
        for motion, kp, _ in data:
            fit.reset()
            fit.to_model(kp.frames[0])  # the person's size against the model's
            frames = kp.frames @ to_base / fit.scale  # at the model's size, robot base frame
            np.save(Path(tmp) / "kp.npy", frames)
            out = Path(tmp) / "out.npz"
            cmd = [python, str(PEER), "--keypoints", str(Path(tmp) / "kp.npy"), "--urdf", str(urdf),
                   "--base-link", _root_link(robot.urdf_xml), "--tip-links", ",".join(links),
                   "--human-tips", ",".join(map(str, human_tips)), "--type", kind,
                   "--scale", str(scale), "--low-pass-alpha", str(alpha),
                   "--joint-order", ",".join(robot.joint_names), "--out", str(out)]  # fmt: skip
            run = subprocess.run(cmd, capture_output=True, text=True, env=env)
            if run.returncode != 0:
                print(
                    f"peer {kind} failed on {robot.name}: {run.stderr.strip()[-400:]}",
                    file=sys.stderr,
                )
                return None
            with np.load(out) as result:
                q, ns, lost = result["q"], result["ns_per_frame"], result["held_mask"]
            # its first frame warms torch up
            tally.add(motion, kp.frames, q, ns[~lost][1:] / 1e3, lost)
    return tally.result()


def _limits(excess: float) -> str:
    return "yes" if excess <= 1e-9 else f"no, by {excess:.3g} rad"


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--robots", default="allegro_right,modular")
    p.add_argument("--seconds", type=float, default=4.0, help="per motion [s] (default 4)")
    p.add_argument("--seed", type=int, default=3)
    p.add_argument("--peer-python", help="python of a venv with dex-retargeting")
    p.add_argument(
        "--calibrations",
        default="",
        help="more calibrations of the object route to compare, e.g. first,open",
    )
    args = p.parse_args()
    data = benchmark_set(args.seconds, args.seed)
    frames = sum(len(kp) for _, kp, _ in data)
    print(f"benchmark set: {', '.join(m for m, _, _ in data)}; {frames} frames at 30 fps, "
          "2 mm noise, 2 % dropped\n")  # fmt: skip
    rows = []
    peers = (("vector", 1.0), ("position", 1.0), ("vector", 0.1)) if args.peer_python else ()
    for name in args.robots.split(","):
        robot = sk.load_hand(name)
        for route, inputs in (("object", "keypoints"), ("synergies", "keypoints"),
                              ("synergies", "angles")):  # fmt: skip
            rows.append((name, f"synergy_kin {route} ({inputs})", ours(robot, data, route, inputs)))
        for cal in filter(None, args.calibrations.split(",")):
            rows.append((name, f"synergy_kin object (keypoints, calibration {cal})",
                         ours(robot, data, "object", "keypoints", cal)))  # fmt: skip
        for kind, alpha in peers:
            result = peer(args.peer_python, robot, data, kind, alpha)
            if result is not None:
                rows.append((name, f"dex-retargeting {kind} (alpha {alpha:g})", result))
    print(
        "| robot | method | aperture r | spread r | jerk | median µs | p90 µs | held | in limits |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    for name, label, r in rows:
        cells = [f"{r['aperture_r']:.3f}", f"{r['spread_r']:.3f}", f"{r['jerk']:.3f}",
                 f"{r['median_us']:.0f}", f"{r['p90_us']:.0f}", str(r["held"]),
                 _limits(r["excess"])]  # fmt: skip
        print(f"| {name} | {label} | " + " | ".join(cells) + " |")
    top = ceiling(data)
    print(
        f"\nthe human object's own ceiling (the human's calibration tips carried by its motion, "
        f"no robot): aperture r {top['aperture_r']:.3f}, spread r {top['spread_r']:.3f}"
    )
    print("\nper motion, aperture r / spread r:\n")
    print("| robot | method | " + " | ".join(MOTIONS) + " |")
    print("|---|---|" + "---|" * len(MOTIONS))
    for name, label, r in rows:
        cells = " | ".join(
            f"{r['per'][m]['aperture_r']:.2f} / {r['per'][m]['spread_r']:.2f}" for m in MOTIONS
        )
        print(f"| {name} | {label} | {cells} |")


if __name__ == "__main__":
    main()
