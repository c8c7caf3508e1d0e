"""What a hand is: its kinematic tree, tips, DoF and enclosing sphere, and a config file for it.

Used by ``synergy-kin inspect``; the text is for people, :func:`write_config` for editing.
"""

from __future__ import annotations

import hashlib
import json
import re
from pathlib import Path

import numpy as np

from synergy_kin.hands.hand import Hand
from synergy_kin.io import FileKind, file_head, write_atomic
from synergy_kin.objects import min_enclosing_sphere

__all__ = ["HAND_CONFIG", "finger_chains", "describe_hand", "config_text", "write_config"]

# The first line of a written config: the digest of the lines below it tells a config as written
# (which a later run may overwrite) from one the user has edited (theirs from then on).
_FIRST_LINE = "# Hand config written by synergy-kin inspect; sha256 of the lines below: {}"
_FIRST_LINE_RE = re.compile(re.escape(_FIRST_LINE).replace(r"\{\}", "([0-9a-f]{16})") + "\n")


def _digest(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _is_unedited_config(path: Path) -> bool:
    try:
        text = file_head(path, 1 << 20).decode()
    except UnicodeDecodeError:
        return False
    match = _FIRST_LINE_RE.match(text)
    return match is not None and match.group(1) == _digest(text[match.end() :])


#: The kind of file :func:`write_config` writes: an existing file is overwritten only when it is
#: a config written so and not edited since (its first line's digest matches), or with ``force``.
HAND_CONFIG = FileKind(
    "hand config",
    "a config is recognised by its first line '# Hand config written by synergy-kin inspect; "
    "sha256 ...', whose digest an edit no longer matches",
    _is_unedited_config,
)


def finger_chains(hand: Hand) -> dict[str, list[str]]:
    """For each tip frame, the movable joints from the root to it (the hand's joint names)."""
    model = hand.model
    movable = set(hand.joint_names) | set(hand.mimic_joint_names)
    chains = {}
    for tip in hand.tip_frames:
        joint = model.frames[model.getFrameId(tip)].parentJoint
        chain = [model.names[j] for j in model.supports[joint] if j > 0]
        chains[tip] = [n for n in chain if n in movable]
    return chains


def describe_hand(hand: Hand) -> str:
    """A readable report: chains from the root with joint types and limits, tips, DoF, sphere."""
    mimic = hand.mimic_joints
    lines = [f"{hand.name}: {hand.nq} DoF" + (f" + {len(mimic)} mimic" if mimic else "")]
    if hand.source is not None:
        lines.append(f"  source: {hand.source}")
    if hand.root_link:
        lines.append(f"  root link: {hand.root_link}")
    lines.append("  kinematic chains (root to tip):")
    index = {n: i for i, n in enumerate(hand.joint_names)}
    for tip, chain in finger_chains(hand).items():
        lines.append(f"    {tip}:")
        for name in chain:
            jtype = hand.model.joints[hand.model.getJointId(name)].shortname()
            if name in index:
                k = index[name]
                lims = f"[{hand.lower[k]: .3f}, {hand.upper[k]: .3f}] rad"
                extra = f", start {hand.start[k]: .3f}"
            else:
                master, mult, off = mimic[name]
                lims, extra = f"mimic of {master} (x{mult:g} {off:+g})", ""
            lines.append(f"      {name:<28s} {jtype:<22s} {lims}{extra}")
    if hand.coupling.declared:
        lines.append("  joint coupling (follower = multiplier x leader + offset):")
        for name, m in hand.coupling.declared.items():
            line = f"    {name} = {m.multiplier:g} x {m.leader} {m.offset:+g}"
            resolved = hand.coupling.resolved[name]
            if resolved.leader != m.leader:
                leader = resolved.leader or "(fixed, outside the root link)"
                line += f"  (= {resolved.multiplier:g} x {leader} {resolved.offset:+g})"
            lines.append(line)
    lines.append("  fingertips:")
    for choice in hand.tip_choices:
        at = "" if not any(choice.offset) else f" + ({_mm(choice.offset)}) mm"
        lines.append(f"    {choice.frame}{at}: {choice.reason}")
    lines.append(f"  reference points: {', '.join(hand.point_names)}")
    rows = "; ".join(" ".join(f"{v:+.3f}" for v in row) for row in hand.hand_frame)
    lines.append(
        f"  hand frame (rows x, y, z in base coordinates): [{rows}], {hand.hand_frame_source}"
    )
    pos = hand.positions(hand.start)
    center, radius = min_enclosing_sphere(pos)
    lines.append(
        f"  minimum enclosing sphere of the reference points at the start: radius "
        f"{radius * 1e3:.1f} mm, centre ({', '.join(f'{c * 1e3:.1f}' for c in center)}) mm"
    )
    lines.append(f"  Jacobian generic rank: {hand.generic_rank} of {3 * hand.n_points} point rows")
    for note in hand.notes:
        lines.append(f"  note: {note}")
    return "\n".join(lines)


def _mm(offset: tuple[float, float, float]) -> str:
    return ", ".join(f"{1e3 * v:.1f}" for v in offset)


def _toml_point(frame: str, offset: tuple[float, float, float], name: str) -> str:
    values = ", ".join(repr(round(float(v), 9)) for v in offset)
    label = f", name = {json.dumps(name)}" if name else ""
    return f"{{ frame = {json.dumps(frame)}, offset = [{values}]{label} }}"


def _toml_list(values: list) -> str:
    return json.dumps(values)


def config_text(hand: Hand) -> str:
    """A hand config (TOML) reproducing ``hand``'s choices, with comments to edit them.

    Its first line, ``# Hand config written by synergy-kin inspect; sha256 of the lines below:
    HEX``, holds the first 16 hex digits of the SHA-256 of the rest: a config whose digest still
    matches is one synergy-kin wrote and nobody edited (:data:`HAND_CONFIG`).
    """
    urdf = str(hand.source.resolve()) if hand.source is not None else "EDIT: path of the URDF"
    out = [
        f"# for {hand.name}: edit it and pass it with --config (or load_hand); once edited, it",
        "# is not overwritten without --force. Vectors are in the hand's joint order, [rad].",
        f"name = {json.dumps(hand.name)}",
        f"urdf = {json.dumps(urdf)}",
    ]
    if hand.root_link:
        out.append(f"root_link = {json.dumps(hand.root_link)}")
    for tip in hand.tip_choices:
        out.append(f"# tip {tip.frame}: {tip.reason}")
    out.append(f"tip_frames = {_toml_list(list(hand.tip_frames))}")
    points = [(r.frame, r.offset, r.name) for r in hand.reference_points]
    if any(any(offset) for _, offset, _ in points) or [p[0] for p in points] != list(
        hand.tip_frames
    ):
        out.append("reference_points = [")
        out += [f"  {_toml_point(*p)}," for p in points]
        out.append("]")
    if not hand.mimic:
        out.append("mimic = false")
    out.append("# joint order: " + ", ".join(hand.joint_names))
    out.append(f"start = {_toml_list([round(float(v), 6) for v in hand.start])}")
    out.append(
        "# rows: the common hand frame's x (thumb side to little finger), y (along the fingers)"
    )
    out.append("# and z (out of the back of the hand) in this hand's base frame")
    out.append(f"# {hand.hand_frame_source}")
    out.append(f"hand_frame = {_toml_list(np.round(hand.hand_frame, 12).tolist())}")
    out.append("")
    out.append("# joint-to-joint baseline: robot joint = human joint, or [human joint, gain]")
    out.append("[joint_to_joint]")
    for name in hand.joint_names:
        out.append(f'# "{name}" = "index_j2"')
    body = "\n".join(out) + "\n"
    return _FIRST_LINE.format(_digest(body)) + "\n" + body


def write_config(hand: Hand, path: str | Path, *, force: bool = False) -> Path:
    """Write :func:`config_text` to ``path`` atomically; returns the path.

    Parameters
    ----------
    hand
        The hand whose choices the config reproduces.
    path
        The ``.toml`` file. An existing file is replaced only when it is a config written so and
        unedited (:data:`HAND_CONFIG`), or with ``force``.
    force
        Overwrite an existing file that is not an unedited config.
    """
    return write_atomic(path, config_text(hand), HAND_CONFIG, force=force)
