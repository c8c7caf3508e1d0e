"""An editable hand config (TOML) written from a hand: its choices, and templates of the
baselines' tables from its named fingers (:mod:`synergy_kin.hands.fingers`).

Written by ``synergy-kin inspect --write-config``. The ``[point_pairs]`` template pairs each
robot reference point with the paradigmatic hand's tip of the same finger (``thumb_tip`` ...
``little_tip``); the ``[joint_to_joint]`` template each robot finger's joints, proximal to
distal, with the paradigmatic finger's (``index_j1`` ... :func:`~synergy_kin.hands.fingers.
paradigmatic_joints`). Pairs are TOML entries; a point or joint without a counterpart is a
comment. A hand that has these tables (a built-in hand's config) keeps its own.

The first line, ``# Hand config written by synergy-kin inspect; sha256 of the lines below:
HEX``, holds the first 16 hex digits of the SHA-256 of the rest: a config whose digest still
matches is one synergy-kin wrote and nobody edited, which a later ``--write-config`` may
replace (:data:`HAND_CONFIG`); an edited one is the user's.
"""

from __future__ import annotations

import hashlib
import json
import re
from pathlib import Path

import numpy as np

from synergy_kin.hands.fingers import (
    FINGER_NAMES,
    HandFingers,
    name_fingers,
    paradigmatic_joints,
    point_fingers,
)
from synergy_kin.hands.hand import Hand
from synergy_kin.io import FileKind, file_head, write_atomic

__all__ = ["HAND_CONFIG", "config_text", "write_config"]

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


def _toml_point(frame: str, offset: tuple[float, float, float], name: str) -> str:
    values = ", ".join(repr(round(float(v), 9)) for v in offset)
    label = f", name = {json.dumps(name)}" if name else ""
    return f"{{ frame = {json.dumps(frame)}, offset = [{values}]{label} }}"


def _toml_list(values: list) -> str:
    return json.dumps(values)


def config_text(hand: Hand, fingers: HandFingers | None = None) -> str:
    """A hand config (TOML) reproducing ``hand``'s choices, with comments to edit them and the
    baselines' tables (the hand's own, else templates from ``fingers``, default
    :func:`~synergy_kin.hands.fingers.name_fingers`); its first line is the digest line (see the
    module docstring)."""
    fingers = fingers if fingers is not None else name_fingers(hand)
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
    out.append(f"# fingers: {fingers.how}")
    out += _joint_to_joint(hand, fingers)
    out.append("")
    out += _point_pairs(hand, fingers)
    body = "\n".join(out) + "\n"
    return _FIRST_LINE.format(_digest(body)) + "\n" + body


def _joint_to_joint(hand: Hand, fingers: HandFingers) -> list[str]:
    out = ["# joint-to-joint baseline: robot joint = human joint, or [human joint, gain]"]
    if hand.joint_to_joint:
        out.append("[joint_to_joint]")
        out += [f"{json.dumps(r)} = {json.dumps(h)}" for r, h in hand.joint_to_joint.items()]
        return out
    out.append(
        "# (a template: each finger's joints, proximal to distal, paired with the paradigmatic"
    )
    out.append("# hand's joints of the same finger; check them)")
    out.append("[joint_to_joint]")
    pairs = paradigmatic_joints(hand, fingers)
    for joint, human in pairs.items():
        finger = fingers.of_joint(joint)
        if human is not None:
            out.append(f"{json.dumps(joint)} = {json.dumps(human)}")
        elif finger is None:
            out.append(f"# {json.dumps(joint)} = ?  (a joint of the palm or an arm: none)")
        else:
            out.append(f"# {json.dumps(joint)} = ?  (no joint of the paradigmatic {finger.name})")
    return out


def _point_pairs(hand: Hand, fingers: HandFingers) -> list[str]:
    out = ["# fingertip baseline: robot reference point = human reference point"]
    if hand.point_pairs:
        out.append("[point_pairs]")
        out += [f"{json.dumps(r)} = {json.dumps(h)}" for r, h in hand.point_pairs.items()]
        return out
    out.append("# (a template: each point paired with the paradigmatic hand's tip of its finger)")
    out.append("[point_pairs]")
    for point, finger in zip(hand.point_names, point_fingers(hand, fingers), strict=True):
        if finger in FINGER_NAMES:
            out.append(f"{json.dumps(point)} = {json.dumps(f'{finger}_tip')}")
        else:
            where = "not on a finger" if finger is None else f"on {finger}"
            out.append(f"# {json.dumps(point)} = ?  ({where}: no paradigmatic tip)")
    return out


def write_config(
    hand: Hand, path: str | Path, *, force: bool = False, fingers: HandFingers | None = None
) -> Path:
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
    fingers
        The hand's named fingers, when the caller has them (default: named here).
    """
    return write_atomic(path, config_text(hand, fingers), HAND_CONFIG, force=force)
