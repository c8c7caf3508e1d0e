"""What a hand is: its kinematic tree with joint types, its named fingers, tips, DoF and
enclosing sphere (:func:`describe_hand`), and a config file for it (:mod:`.config_writer`).

Used by ``synergy-kin inspect``; the text is for people, :func:`write_config` for editing.
"""

from __future__ import annotations

import warnings

import numpy as np

from synergy_kin.errors import HandError, SynergyKinError
from synergy_kin.hands.config_writer import HAND_CONFIG, config_text, write_config
from synergy_kin.hands.description import load_structure
from synergy_kin.hands.fingers import HandFingers, name_fingers
from synergy_kin.hands.hand import Hand
from synergy_kin.objects import min_enclosing_sphere

__all__ = [
    "HAND_CONFIG",
    "finger_chains",
    "check_is_hand",
    "describe_hand",
    "arm_note",
    "config_text",
    "write_config",
]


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


def check_is_hand(hand: Hand, fingers: HandFingers) -> None:
    """Raise :class:`~synergy_kin.errors.HandError` when ``hand`` is no hand: a model whose
    movable joints end in fewer than two fingers (one serial chain, as a robot arm's) has no
    fingers to branch, so nothing in it grasps.

    Parameters
    ----------
    hand
        The model.
    fingers
        Its fingers (:func:`~synergy_kin.hands.fingers.name_fingers`).
    """
    if len(fingers.fingers) >= 2:
        return
    tip = f", to {fingers.fingers[0].tip}," if fingers.fingers else ""
    where = f" below link {hand.root_link!r}" if hand.root_link else ""
    fix = (
        "give --root-link the link its fingers branch from, or the URDF of a hand"
        if hand.root_link
        else "give the URDF of a hand, or of a robot that carries one with --root-link the link "
        "its fingers branch from"
    )
    raise HandError(
        f"{hand.name}{where} is not a hand: its {hand.nq} movable joints form one chain{tip} "
        f"with no branch into two or more fingers; {fix}"
    )


def describe_hand(hand: Hand, fingers: HandFingers | None = None) -> str:
    """A readable report: chains from the root with joint types, axes and limits, the named
    fingers (``fingers``, default :func:`~synergy_kin.hands.fingers.name_fingers`), tips, DoF,
    sphere, and a note when an arm seems to carry the hand (:func:`arm_note`). A model that is
    no hand raises :class:`~synergy_kin.errors.HandError` (:func:`check_is_hand`)."""
    fingers = fingers if fingers is not None else name_fingers(hand)
    check_is_hand(hand, fingers)
    mimic = hand.mimic_joints
    lines = [f"{hand.name}: {hand.nq} DoF" + (f" + {len(mimic)} mimic" if mimic else "")]
    if hand.source is not None:
        lines.append(f"  source: {hand.source}")
    if hand.root_link:
        lines.append(f"  root link: {hand.root_link}")
    lines.append("  kinematic chains (root to tip):")
    index = {n: i for i, n in enumerate(hand.joint_names)}
    declared = load_structure(hand.urdf_xml, hand.name).joint_map
    names = {f.tip: f.name for f in fingers.fingers}
    for tip, chain in finger_chains(hand).items():
        lines.append(f"    {tip} ({names[tip]}):" if tip in names else f"    {tip}:")
        for name in chain:
            joint = declared[name]
            axis = ", ".join(f"{v:g}" for v in np.asarray(joint.axis, dtype=float) + 0.0)
            jtype = f"{joint.type} {'along' if joint.type == 'prismatic' else 'about'} ({axis})"
            unit = "m" if joint.type == "prismatic" else "rad"
            if name in index:
                k = index[name]
                lims = f"[{hand.lower[k]: .3f}, {hand.upper[k]: .3f}] {unit}"
                extra = f", start {hand.start[k]: .3f}"
            else:
                master, mult, off = mimic[name]
                lims, extra = f"mimic of {master} (x{mult:g} {off:+g})", ""
            lines.append(f"      {name:<28s} {jtype:<30s} {lims}{extra}")
    lines.append(f"  fingers: {fingers.how}")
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
    hint = arm_note(hand, fingers)
    if hint:
        lines.append(f"  note: {hint}")
    return "\n".join(lines)


def arm_note(hand: Hand, fingers: HandFingers) -> str:
    """A hint, when several movable joints move every finger (the hand hangs from an arm, or a
    wrist), to cut the hand out at the link where the fingers branch; empty otherwise. The
    link is named only once cutting ``hand`` there was tried and keeps every finger."""
    shared = fingers.shared_joints
    if len(shared) < 2:
        return ""
    problem = _cut_problem(hand, fingers)
    cut = (
        f"cut the hand out at the link where the fingers branch with --root-link "
        f"{fingers.branch_link} (root_link)"
        if not problem
        else f"cut the hand out with --root-link at the link it is mounted on (not at "
        f"{fingers.branch_link}, where the fingers branch: {problem})"
    )
    return (
        f"{len(shared)} movable joints before the fingers branch ({', '.join(shared)}) move "
        f"every finger: if they are an arm's or a wrist's, {cut}"
    )


def _cut_problem(hand: Hand, fingers: HandFingers) -> str:
    """Why cutting ``hand`` at its fingers' branch link fails or loses fingers; empty when the
    cut hand has them all."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # the hand's own warnings were shown when it loaded
            cut = Hand(
                hand.urdf_xml,
                name=hand.name,
                mimic=hand.mimic,
                package_dirs=hand.package_dirs,
                source=hand.source,
                root_link=fingers.branch_link,
            )
    except SynergyKinError as exc:
        return str(exc)
    if len(cut.tip_choices) < len(fingers.fingers):
        n = len(cut.tip_choices)
        return f"{n} of the {len(fingers.fingers)} fingers {'is' if n == 1 else 'are'} below it"
    return ""


def _mm(offset: tuple[float, float, float]) -> str:
    return ", ".join(f"{1e3 * v:.1f}" for v in offset)
