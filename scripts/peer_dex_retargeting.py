"""Peer baseline: retarget a human keypoint sequence with dex-retargeting.

Standalone: run it with the interpreter of a separate venv that has
``dex-retargeting`` (and the torch and six it imports without declaring them);
it imports numpy, the standard library and dex_retargeting only.

Input keypoints are (T, 21, 3) metres in MediaPipe landmark order, already
expressed in the frame of ``--base-link`` with the human wrist at its origin,
so none of dex-retargeting's own MediaPipe -> MANO rotation (OPERATOR2MANO) is
applied here. A frame with any non-finite used keypoint counts as tracking
loss: the previous output is held (the initial guess, mid-range of the joint
limits, if no frame has been solved yet).

Reference values follow dex-retargeting's examples: for ``vector`` the vectors
keypoint[0] -> keypoint[i] (the library multiplies them by ``scaling_factor``);
for ``position`` the keypoint positions themselves, which the library does NOT
scale, so this script multiplies them by ``--scale`` about the base-link
origin. If the base link is not the URDF root, keypoints are carried into the
root frame with the base link's pose at the neutral configuration.

Output columns of ``q`` follow dex-retargeting's (pinocchio's) joint order,
which is not necessarily the URDF's (see ``joint_names``), unless
``--joint-order`` asks for another.

Example:
    /work/dexvenv/bin/python scripts/peer_dex_retargeting.py \\
        --keypoints kp.npy --urdf hand.urdf --base-link palm_link \\
        --tip-links link_15.0_tip,link_3.0_tip,link_7.0_tip,link_11.0_tip \\
        --human-tips 4,8,12,16 --type vector --scale 1.6 --out out.npz
"""

from __future__ import annotations

import argparse
import tempfile
import time
import xml.etree.ElementTree as ET
from importlib.metadata import version
from pathlib import Path

import numpy as np
from dex_retargeting.retargeting_config import RetargetingConfig
from dex_retargeting.robot_wrapper import RobotWrapper
from dex_retargeting.seq_retarget import SeqRetargeting

LIBRARY_LOW_PASS_ALPHA = RetargetingConfig.__dataclass_fields__["low_pass_alpha"].default


def kinematic_copy(urdf: Path, out_dir: Path) -> tuple[Path, set[str]]:
    """Write ``urdf`` without <visual>/<collision> (so no mesh is ever needed).

    Returns the new path and the names of the URDF's mimic joints.
    """
    tree = ET.parse(urdf)
    root = tree.getroot()
    for link in root.iter("link"):
        for tag in ("visual", "collision"):
            for element in link.findall(tag):
                link.remove(element)
    mimic = {j.get("name", "") for j in root.iter("joint") if j.find("mimic") is not None}
    path = out_dir / urdf.name
    tree.write(path)
    return path, mimic


def shipped(path: Path) -> dict:
    """A config dex-retargeting ships (its ``configs/`` YAML), as a dict."""
    import yaml

    return dict(yaml.safe_load(path.read_text())["retargeting"])


def build_retargeting(
    urdf: Path, mimic: set[str], args: argparse.Namespace, links: list[str], human: list[int]
) -> SeqRetargeting:
    """Build the dex-retargeting optimiser for ``links`` paired with ``human`` (or, with
    ``--config``, as a config it ships says, on this URDF)."""
    if args.config is not None:
        config = shipped(args.config)
        config["urdf_path"] = str(urdf)
        if config["type"] == "vector":  # its "wrist" is this URDF's base link
            n = len(config["target_task_link_names"])
            config["target_origin_link_names"] = [args.base_link] * n
        return RetargetingConfig.from_dict(config).build()
    # The library refuses mimic joints among the optimised joints: list the others.
    active = [n for n in RobotWrapper(str(urdf)).dof_joint_names if n not in mimic]
    config: dict = dict(
        type=args.type,
        urdf_path=str(urdf),
        add_dummy_free_joint=False,
        target_joint_names=active if mimic else None,
        scaling_factor=args.scale,
        low_pass_alpha=args.low_pass_alpha,
    )
    if args.type == "vector":
        config.update(
            target_origin_link_names=[args.base_link] * len(links),
            target_task_link_names=links,
            target_link_human_indices=[[0] * len(human), human],
        )
    else:
        config.update(target_link_names=links, target_link_human_indices=human)
    return RetargetingConfig.from_dict(config).build()


def base_in_root(retargeting: SeqRetargeting, base_link: str) -> np.ndarray:
    """4x4 pose of ``base_link`` in the URDF root frame at the neutral configuration."""
    robot = retargeting.optimizer.robot
    robot.compute_forward_kinematics(robot.q0)
    return robot.get_link_pose(robot.get_link_index(base_link))


def reference(
    frame: np.ndarray, kind: str, human: list[int], scale: float, pose: np.ndarray
) -> np.ndarray:
    """The reference value dex-retargeting's ``kind`` expects, in the root frame."""
    rotation, translation = pose[:3, :3], pose[:3, 3]
    if kind == "vector":
        return (frame[human] - frame[0]) @ rotation.T
    return (scale * frame[human]) @ rotation.T + translation


def retarget_sequence(
    retargeting: SeqRetargeting,
    keypoints: np.ndarray,
    kind: str,
    human: list[int],
    scale: float,
    pose: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Retarget every frame; return q (T, n), ns per frame (0 if held), held mask."""
    optimizer = retargeting.optimizer
    last = retargeting.get_qpos()
    if optimizer.adaptor is not None:
        last = optimizer.adaptor.forward_qpos(last)
    used = sorted(set(human) | {0})
    frames = len(keypoints)
    q = np.zeros((frames, optimizer.robot.dof))
    ns = np.zeros(frames, dtype=np.int64)
    held = np.zeros(frames, dtype=bool)
    for t, frame in enumerate(keypoints):
        if not np.isfinite(frame[used]).all():
            held[t] = True
        else:
            ref = reference(frame, kind, human, scale, pose)
            start = time.perf_counter_ns()
            last = retargeting.retarget(ref)
            ns[t] = time.perf_counter_ns() - start
        q[t] = last
    return q, ns, held


def split(text: str | None, cast: type = str) -> list:
    return [cast(item) for item in text.split(",") if item] if text else []


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--keypoints", type=Path, required=True, help="(T, 21, 3) .npy [m]")
    p.add_argument("--urdf", type=Path, required=True)
    p.add_argument("--base-link", required=True, help="robot link at the human wrist")
    p.add_argument("--tip-links", required=True, help="comma-separated robot links")
    p.add_argument("--human-tips", required=True, help="keypoint indices, e.g. 4,8,12,16")
    p.add_argument("--type", choices=("vector", "position"), default="vector")
    p.add_argument("--scale", type=float, default=1.0, help="robot/human size ratio")
    p.add_argument(
        "--extra-links",
        "--finger-base-links",
        default="",
        help="more robot links (e.g. finger bases or middle phalanges), used like tips",
    )
    p.add_argument("--human-extra", default="", help="keypoint indices for --extra-links")
    p.add_argument(
        "--low-pass-alpha",
        type=float,
        default=LIBRARY_LOW_PASS_ALPHA,
        help="dex-retargeting's output filter; 1 or any value outside [0, 1] disables it "
        f"(default: the library's {LIBRARY_LOW_PASS_ALPHA})",
    )
    p.add_argument("--joint-order", default="", help="comma-separated joint names for q")
    p.add_argument(
        "--config",
        type=Path,
        help="a config dex-retargeting ships (its configs/*.yml): its type, links, human "
        "indices, scaling and filter, on --urdf (--tip-links, --human-tips: its links, unused)",
    )
    p.add_argument("--out", type=Path, required=True, help="output .npz")
    return p.parse_args(argv)


def main(argv: list[str] | None = None) -> None:
    args = parse_args(argv)
    links = split(args.tip_links) + split(args.extra_links)
    human = split(args.human_tips, int) + split(args.human_extra, int)
    if args.config is not None:  # the shipped config's own links and reference
        config = shipped(args.config)
        args.type = config["type"]
        if args.type == "vector":
            links = list(config["target_task_link_names"])
            human = list(config["target_link_human_indices"][1])
        else:
            links = list(config["target_link_names"])
            human = list(config["target_link_human_indices"])
        args.low_pass_alpha = config.get("low_pass_alpha", LIBRARY_LOW_PASS_ALPHA)
    if len(links) != len(human):
        raise SystemExit(f"{len(links)} robot links but {len(human)} human keypoints")
    keypoints = np.load(args.keypoints).astype(np.float64)
    if keypoints.ndim != 3 or keypoints.shape[1:] != (21, 3):
        raise SystemExit(f"keypoints must be (T, 21, 3), got {keypoints.shape}")

    with tempfile.TemporaryDirectory(prefix="peer_dex_") as tmp:
        urdf, mimic = kinematic_copy(args.urdf, Path(tmp))
        # build() writes its own copy of the URDF to a mkdtemp() it never removes: keep it in tmp.
        tempfile.tempdir = tmp
        try:
            retargeting = build_retargeting(urdf, mimic, args, links, human)
        finally:
            tempfile.tempdir = None
    pose = base_in_root(retargeting, args.base_link)
    q, ns, held = retarget_sequence(retargeting, keypoints, args.type, human, args.scale, pose)

    joint_names = list(retargeting.joint_names)
    if args.joint_order:
        order = split(args.joint_order)
        missing = [n for n in order if n not in joint_names]
        if missing:
            raise SystemExit(f"unknown joints {missing}; dex-retargeting has {joint_names}")
        q = q[:, [joint_names.index(n) for n in order]]
        joint_names = order

    np.savez(
        args.out,
        q=q,
        joint_names=np.array(joint_names),
        ns_per_frame=ns,
        held_mask=held,
        held=int(held.sum()),
        version=version("dex_retargeting"),
        type=args.type,
        scale=args.scale,
        low_pass_alpha=args.low_pass_alpha,
    )
    solved = ns[~held]
    median_us = float(np.median(solved)) / 1e3 if solved.size else float("nan")
    print(
        f"dex-retargeting {version('dex_retargeting')} {args.type}: {len(q)} frames, "
        f"{int(held.sum())} held, median {median_us:.1f} us/frame -> {args.out}"
    )


if __name__ == "__main__":
    main()
