"""Benchmark retargeting a human hand onto robot hands (not a test: run it and read it).

Usage: python scripts/bench_retarget.py [--recordings REC.npz ...] [--robots allegro_right,...]
       [--peer-python /path/to/venv/bin/python] [--no-synthetic] [--seconds 4] [--seed 3]
       python scripts/bench_retarget.py --ab /path/to/other/checkout/.venv/bin/python
       [--rounds 3] [--recordings REC.npz ...] [--robots ...]

The first table is real: recordings of a real hand, tracked keypoints in the wrist frame [m]
(``synergy-kin track`` output or any keypoint file ``read_keypoints`` reads); by default the shared
video ``../shared/video/human_hand_video.mp4`` is tracked first (needs the video extra and its
model). The second is synthetic: keypoints made from the paradigmatic hand itself along synergy
motions, single-finger motions, pinches and power grasps (2 mm noise, 2 % dropped frames): the same
model the calibration and the fit use, so it flatters the synergies route.

Per robot and method: Pearson r, human against robot, of the thumb-index distance (aperture) and
of the tips' mean distance from their centroid (spread); the RMS third difference of the robot
joints (jerk) [rad per frame³]; the pinch (in the frames where the human's thumb and index tips
are within 30 mm, the share where the robot's fingertips are within 5 mm of touching, by their
collision geometry); the deepest penetration of one finger's link into another's [mm]; median
and p90 time per frame [µs]; frames held; whether every joint stayed inside its limits; the share
of frames with three or more joints at a position limit. A last row per robot, ``per-frame shape
fit``, is no method but the robot's kinematic ceiling: each frame's posture fitted on its own to
the human's tips at the same scale (the best shape within the joint limits, no smoothness).
After the real table, the synergies route's loss is split in two: the paradigmatic hand rebuilt
from K synergies (the robot's input) against the human, and the robot against that input.

With ``--peer-python`` (a venv with ``pip install dex-retargeting``, not a dependency of this
project), dex-retargeting runs in the same run on the same keypoints with the configs it ships
for the robot (``configs/offline/<hand>.yml``, position; ``configs/teleop/<hand>.yml``, vector),
on our URDF (``scripts/peer_dex_retargeting.py``); keypoints reach it in the robot's base frame
through both hands' common frames, at our scale for position (which does not scale).

With ``--ab PYTHON`` (the venv of another checkout, e.g. today's main), only the time per frame
of both routes (their defaults) on the real recordings is measured, by this checkout and by that
one in alternating fresh processes (``--rounds`` of each, ``scripts/ab.py``), and the ratios
printed.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

import synergy_kin as sk
from synergy_kin.human import MOTIONS, Retargeter, read_keypoints, synthetic_recording
from synergy_kin.human import fidelity as fd
from synergy_kin.human.calibration import fit_posture
from synergy_kin.human.hand_fit import HandFit
from synergy_kin.human.landmarks import INDEX_TIP, THUMB_TIP, TIPS

PEER = Path(__file__).with_name("peer_dex_retargeting.py")
SHARED = Path(__file__).resolve().parents[2] / "shared" / "video"
# dex-retargeting's configs for our robots (its hand names)
PEER_HANDS = {"allegro_right": "allegro_hand_right", "allegro_left": "allegro_hand_left"}
# our methods: label -> Retargeter settings
METHODS: dict[str, dict] = {
    "object (default)": {},
    "object, paper's object alone (tip_weight 0)": {"tip_weight": 0.0},
    "object, no pinch, no collision limit": {"pinch": False, "collisions": False},
    "synergies K=5": {"route": "synergies"},
    "synergies K=20": {"route": "synergies", "synergies_k": 20},
}


def track_shared_video(out: Path) -> bool:
    """Track the shared video into the keypoint file ``out`` (by ``synergy-kin track`` in a
    process of its own: after MediaPipe has run in a process, the retargeting in that process
    runs about 1.8 times slower, which would bias every timing of ours); False where the shared
    video is missing."""
    video, model = SHARED / "human_hand_video.mp4", SHARED / "hand_landmarker.task"
    if not (video.is_file() and model.is_file()):
        return False
    subprocess.run([sys.executable, "-m", "synergy_kin.cli", "track", "--video", str(video),
                    "--hand-model", str(model), "--out", str(out), "--quiet"],
                   check=True, capture_output=True)  # fmt: skip
    return True


def real_set(paths: list[str]) -> list[tuple[str, sk.Recording]]:
    """The real recordings: the files given, else the shared video tracked now."""
    if paths:
        return [(Path(p).stem, read_keypoints(p)) for p in paths]
    with tempfile.TemporaryDirectory(prefix="bench_retarget_track_") as tmp:
        out = Path(tmp) / "tracked.npz"
        return [("human_hand_video", read_keypoints(out))] if track_shared_video(out) else []


def frame_times(paths: list[str], robots: list[str], runs: int = 3) -> dict[str, float]:
    """The median time per frame [µs] of both routes with their defaults, per robot, over the
    recordings (the best of ``runs`` runs each): the child of an A/B, so only what both
    checkouts' API has (``Retargeter(robot, route).run``, the trajectory's ``ns``)."""
    import warnings

    warnings.simplefilter("ignore")  # a recording's warnings are the same on both sides
    recordings = [read_keypoints(p) for p in paths]
    times: dict[str, float] = {}
    for name in robots:
        for route in ("object", "synergies"):
            rt = Retargeter(name, route)
            per_run = []
            for _ in range(runs):
                ns = np.concatenate([rt.run(rec).ns for rec in recordings])
                per_run.append(float(np.median(ns)) / 1e3)
            times[f"{name} {route}"] = min(per_run)
    return times


def ab(args: argparse.Namespace) -> None:
    """The frame times of this checkout against ``args.ab``'s, in alternating processes."""
    sys.path.insert(0, str(Path(__file__).parent))
    import ab as ab_runs

    with tempfile.TemporaryDirectory(prefix="bench_retarget_ab_") as tmp:
        paths = list(args.recordings)
        if not paths:
            tracked = Path(tmp) / "tracked.npz"
            if not track_shared_video(tracked):
                raise SystemExit("no recording: give --recordings (or put ../shared/video next "
                                 "to the checkout)")  # fmt: skip
            paths = [str(tracked)]
        child = ["--robots", args.robots, "--recordings", *paths]
        pythons = {"this": sys.executable, "other": args.ab}
        found = ab_runs.alternate(Path(__file__), pythons, child, args.rounds)
    ab_runs.report(found, "µs per frame (median of a run, best of 3 runs)")


def synthetic_set(seconds: float, seed: int) -> list[tuple[str, sk.Recording]]:
    return [(m, synthetic_recording(m, seconds=seconds, seed=seed + i)[0])
            for i, m in enumerate(MOTIONS)]  # fmt: skip


class Tally:
    """A method's runs over a set: pooled measures, times, limits."""

    def __init__(self, robot: sk.Hand) -> None:
        self.robot = robot
        self.thumb, self.index = fd.thumb_and_index(robot)
        self.landmarks: list[np.ndarray] = []
        self.points: list[np.ndarray] = []
        self.q: list[np.ndarray] = []
        self.us: list[np.ndarray] = []
        self.held = 0

    def add(self, landmarks: np.ndarray, q: np.ndarray, us: np.ndarray, held: int) -> None:
        robot = self.robot
        points = np.array([robot.positions(np.clip(x, robot.lower, robot.upper)) for x in q])
        self.landmarks.append(landmarks)
        self.points.append(points)
        self.q.append(q)
        self.us.append(us)
        self.held += held

    def result(self) -> dict:
        robot = self.robot
        lm, pr = np.concatenate(self.landmarks), np.concatenate(self.points)
        q = np.concatenate(self.q)
        third = np.concatenate([np.diff(x, 3, axis=0) for x in self.q])
        t = np.concatenate(self.us) if self.us else np.empty(0)
        excess = float(max(0.0, np.max(q - robot.upper), np.max(robot.lower - q)))
        pinned = np.mean(((q <= robot.lower + 1e-6) | (q >= robot.upper - 1e-6)).sum(1) >= 3)
        out = {
            "aperture_r": fd.pearson(fd.aperture(lm, THUMB_TIP, INDEX_TIP),
                                     fd.aperture(pr, self.thumb, self.index)),
            "spread_r": fd.pearson(fd.spread(lm[:, list(TIPS)]), fd.spread(pr)),
            "jerk": float(np.sqrt(np.mean(third**2))),
            "median_us": float(np.median(t)) if t.size else float("nan"),
            "p90_us": float(np.percentile(t, 90)) if t.size else float("nan"),
            "held": self.held, "excess": excess, "pinned": float(pinned),
            "pinch": float("nan"), "gap_mm": float("nan"), "penetration_mm": float("nan"),
        }  # fmt: skip
        if robot.has_geometry():
            qc = np.clip(q, robot.lower, robot.upper)
            pinch = fd.pinch_closure(robot, qc, lm, self.thumb, self.index)
            out.update(pinch=pinch["closed"], gap_mm=1e3 * pinch["median_gap"],
                       penetration_mm=1e3 * fd.penetration(robot, qc))  # fmt: skip
        return out


def ours(robot: sk.Hand, data: list, settings: dict) -> dict:
    """One of our methods on every recording of a set."""
    tally = Tally(robot)
    for _, rec in data:
        rt = Retargeter(robot, **settings)
        rt.run(rec.frames[:3], t=rec.t[:3])  # warm: the first call of a kernel loads it
        traj = rt.run(rec)
        tally.add(rec.frames, traj.q_r, traj.ns[~traj.held] / 1e3, int(traj.held.sum()))
    return tally.result()


def shape_ceiling(robot: sk.Hand, data: list) -> dict:
    """Each frame's posture fitted on its own to the human's paired tips at the hands' scale."""
    tally = Tally(robot)
    for _, rec in data:
        rt = Retargeter(robot)
        rt.run(rec.frames[:2], t=rec.t[:2])  # the scale and the pairs
        tracked, to_common, scale = rt.human_keypoints[rt.pairs], rt.human.to_common, rt.scale
        q, out = robot.start.copy(), []
        for frame in rec.frames:
            if np.isfinite(frame[tracked]).all():
                targets = (frame[tracked] @ to_common) * scale @ robot.hand_frame
                q, _, _ = fit_posture(robot, targets, q_init=q, iterations=30)
            out.append(q)
        tally.add(rec.frames, np.array(out), np.zeros(0), 0)
    return tally.result()


def synergy_split(robot: sk.Hand, data: list, k: int) -> tuple[dict, dict]:
    """Where the synergies route loses: the hand it rebuilds from K synergies (the paradigmatic
    hand's landmarks, the robot's input) against the human, and the robot against that input."""
    thumb, index = fd.thumb_and_index(robot)
    human, rebuilt, points, q = [], [], [], []
    for _, rec in data:
        traj = Retargeter(robot, "synergies", synergies_k=k).run(rec)
        human.append(rec.frames.reshape(len(rec.frames), -1, 3))
        rebuilt.append(traj.landmarks)
        points.append(traj.p_r)
        q.append(traj.q_r)
    lm, rb, pr = np.concatenate(human), np.concatenate(rebuilt), np.concatenate(points)
    tips = rb[:, list(TIPS)]  # the rebuilt hand's tips, as a robot's points (thumb first)
    return (fd.fidelity(lm, tips, np.concatenate(q), 0, 1),
            fd.fidelity(rb, pr, np.concatenate(q), thumb, index))  # fmt: skip


def split_table(data: list, robots: list[str]) -> None:
    print("\nthe synergies route's loss, split (real recordings): the hand rebuilt from K "
          "synergies against the human, and the robot against that hand (its input)\n")
    print("| robot | K | rebuilt hand vs human: aperture r | spread r "
          "| robot vs rebuilt hand: aperture r | spread r |")
    print("|---|---|---|---|---|---|")
    for name in robots:
        robot = sk.load_hand(name)
        for k in (5, 20):
            given, followed = synergy_split(robot, data, k)
            print(f"| {name} | {k} | {given['aperture_r']:.3f} | {given['spread_r']:.3f} "
                  f"| {followed['aperture_r']:.3f} | {followed['spread_r']:.3f} |", flush=True)


def _root_link(urdf_xml: str) -> str:
    root = ET.fromstring(urdf_xml)
    children = {
        j.find("child").get("link") for j in root.iter("joint") if j.find("child") is not None
    }
    return next(link.get("name") for link in root.iter("link") if link.get("name") not in children)


def peer(python: str, robot: sk.Hand, data: list, kind: str) -> dict | None:
    """dex-retargeting with the config it ships for ``robot`` (``offline``: position,
    ``teleop``: vector), None when it has none or fails."""
    hand = PEER_HANDS.get(robot.name)
    if hand is None:
        return None
    where = subprocess.run([python, "-c", "import dex_retargeting, os; "
                            "print(os.path.dirname(dex_retargeting.__file__))"],
                           capture_output=True, text=True)  # fmt: skip
    config = Path(where.stdout.strip()) / "configs" / kind / f"{hand}.yml"
    if not config.is_file():
        return None
    fit = HandFit()
    to_base = fit.keypoint_to_common.T @ robot.hand_frame  # rows: kp -> common -> base
    scale = Retargeter(robot)
    tally = Tally(robot)
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    with tempfile.TemporaryDirectory(prefix="bench_retarget_") as tmp:
        urdf = Path(tmp) / f"{robot.name}.urdf"
        urdf.write_text(robot.urdf_xml)
        for _, rec in data:
            scale.run(rec.frames[:2], t=rec.t[:2])
            np.save(Path(tmp) / "kp.npy", rec.frames @ to_base)
            out = Path(tmp) / "out.npz"
            cmd = [python, str(PEER), "--keypoints", str(Path(tmp) / "kp.npy"), "--urdf", str(urdf),
                   "--base-link", _root_link(robot.urdf_xml), "--config", str(config),
                   "--tip-links", "x", "--human-tips", "4", "--scale", str(scale.scale),
                   "--joint-order", ",".join(robot.joint_names), "--out", str(out)]  # fmt: skip
            run = subprocess.run(cmd, capture_output=True, text=True, env=env)
            if run.returncode != 0:
                print(f"peer {kind} failed on {robot.name}: {run.stderr.strip()[-400:]}",
                      file=sys.stderr)  # fmt: skip
                return None
            with np.load(out) as result:
                q, ns, lost = result["q"], result["ns_per_frame"], result["held_mask"]
            tally.add(rec.frames, q, ns[~lost][1:] / 1e3, int(lost.sum()))  # 1st warms torch
    return tally.result()


def _us(value: float) -> str:
    return "—" if np.isnan(value) else f"{value:.0f}"


def _row(name: str, label: str, r: dict) -> str:
    limits = "yes" if r["excess"] <= 1e-9 else f"no, by {r['excess']:.3g} rad"
    cells = [f"{r['aperture_r']:.3f}", f"{r['spread_r']:.3f}", f"{r['jerk']:.3f}",
             f"{r['pinch']:.0%} ({r['gap_mm']:.1f} mm)", f"{r['penetration_mm']:.1f}",
             _us(r["median_us"]), _us(r["p90_us"]), str(r["held"]), limits,
             f"{r['pinned']:.0%}"]  # fmt: skip
    return f"| {name} | {label} | " + " | ".join(cells) + " |"


def table(title: str, data: list, robots: list[str], peer_python: str | None) -> None:
    frames = sum(len(rec) for _, rec in data)
    print(f"\n{title}: {', '.join(n for n, _ in data)}; {frames} frames\n")
    print("| robot | method | aperture r | spread r | jerk | pinch within 5 mm (median gap) "
          "| deepest penetration [mm] | median µs | p90 µs | held | in limits "
          "| frames with 3+ joints at a limit |")  # fmt: skip
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for name in robots:
        robot = sk.load_hand(name)
        for label, settings in METHODS.items():
            print(_row(name, f"synergy_kin {label}", ours(robot, data, settings)), flush=True)
        for kind, label in (("offline", "position"), ("teleop", "vector")):
            if peer_python:
                result = peer(peer_python, robot, data, kind)
                if result is not None:
                    print(_row(name, f"dex-retargeting {label} (its {kind} config)", result))
        print(_row(name, "per-frame shape fit (the kinematic ceiling)",
                   shape_ceiling(robot, data)), flush=True)  # fmt: skip


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--recordings", nargs="*", default=[], help="real keypoint recordings")
    p.add_argument("--robots", default="allegro_right,modular,dlr_hit2")
    p.add_argument("--seconds", type=float, default=4.0, help="per synthetic motion [s]")
    p.add_argument("--seed", type=int, default=3)
    p.add_argument("--peer-python", help="python of a venv with dex-retargeting")
    p.add_argument("--no-synthetic", action="store_true", help="the real recordings only")
    p.add_argument("--ab", metavar="PYTHON", help="python of another checkout to A/B against")
    p.add_argument("--rounds", type=int, default=3, help="rounds of the A/B (each side once)")
    p.add_argument("--json", action="store_true", help="the frame times only, as JSON")
    args = p.parse_args()
    robots = args.robots.split(",")
    if args.ab:
        ab(args)
        return
    if args.json:
        print(json.dumps(frame_times(args.recordings, robots)))
        return
    real = real_set(args.recordings)
    if real:
        table("real recordings", real, robots, args.peer_python)
        split_table(real, robots)
    else:
        print("no real recording (give --recordings, or put ../shared/video next to the checkout)")
    if not args.no_synthetic:
        table("synthetic motions of the paradigmatic hand (second table)",
              synthetic_set(args.seconds, args.seed), robots, args.peer_python)  # fmt: skip


if __name__ == "__main__":
    main()
