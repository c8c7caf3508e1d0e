"""Small hand URDFs that reproduce patterns of real robot hands (issue "Real hand URDFs").

Every hand is a right hand built the same way, in its base (root or palm) frame unless a pattern
says otherwise: the fingers spread along x (index at -x, little at +x), extend along +y and flex
toward -z (the palm faces -z, the back of the hand +z); the thumb sits at -x on the palm side,
yawed toward -x and rolled so that it flexes across the palm, toward the fingers. So the common
hand frame (rows: x from the thumb side to the little finger, y along the fingers, z out of the
back of the hand) is the identity in the base frame, except where :data:`DESIGNS` says otherwise.

Joints are revolute with ``<limit lower upper effort velocity>`` and ``<axis>``; links have
inertials, and box (or cylinder, or mesh) geometry along the finger. The patterns:

- :func:`cross_finger_mimic`: Schunk SVH. The index and ring spreads mimic the little finger's
  spread (declared later in the file, on another finger, x0.5); the distal joints mimic the middle
  ones (x1). The index spread's and the index distal's own limits are narrower than multiplier x
  leader range, so the leaders' ranges must be cut.
- :func:`missing_mimic_leader`: the Psyonic hand of Alex (example-robot-data): ``Right_index_q2``
  mimics ``index_q1``, which does not exist; the other fingers' q2 mimic their q1 correctly.
- :func:`mimic_chain`: a follower of a follower (j4 mimics j3 x0.8 +0.1, j3 mimics j2 x0.5);
  :func:`mimic_cycle`: j3 mimics j4 mimics j3.
- :func:`fixed_non_finger_leaves`: Shadow hand: a forearm root, two wrist joints, five fingers
  with fixed tip frames, and leaf links that are not fingertips (``ee_link`` on the forearm,
  ``imu`` and ``palm_camera`` on the palm). Its palm is turned: the fingers point along the
  forearm's +z.
- :func:`tipless_distal`: Barrett / Unitree G1 Dex3: the distal links have no tip frame (the leaf
  link's origin is on its joint's axis); the tip can only come from the link's geometry.
- :func:`hand_in_arm`: a three-joint arm with a three-finger hand at its end, root
  ``hand_palm_link``, to be cut out with ``root_link``.

:data:`DESIGNS` lists what each hand was designed to be (tips, finger chains, the true common
frame, the distal geometry's reach), for the tests to compare with what the library finds.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

__all__ = [
    "DESIGNS",
    "Design",
    "cross_finger_mimic",
    "fixed_non_finger_leaves",
    "hand_in_arm",
    "mimic_chain",
    "mimic_cycle",
    "missing_mimic_leader",
    "tipless_distal",
    "write_ascii_stl_box",
    "write_pattern",
]

#: The distal link's length along the finger in :func:`tipless_distal` [m] (box, cylinder, mesh).
DISTAL_LENGTH = 0.02
#: The mesh file :func:`tipless_distal` ("mesh") references, relative to the URDF's directory.
DISTAL_MESH = "meshes/distal.stl"

# flexion toward -z for positive angles: a rotation about -x turns +y toward -z
_FLEX = (-1.0, 0.0, 0.0)
# spread (abduction) of the index side, positive away from the middle finger (toward -x)
_SPREAD_OUT_MINUS_X = (0.0, 0.0, 1.0)
# spread of the ring / little side, positive away from the middle finger (toward +x)
_SPREAD_OUT_PLUS_X = (0.0, 0.0, -1.0)
# the thumb's base: at -x, on the palm side, yawed toward -x and rolled to flex across the palm
_THUMB_XYZ = (-0.03, 0.02, -0.012)
_THUMB_RPY = (0.0, -1.0, 0.6)


# --------------------------------------------------------------------------------- building


def _f(v: float) -> str:
    return f"{v:.9g}"


def _vec(v: Sequence[float]) -> str:
    return " ".join(_f(x) for x in v)


def _origin(xyz: Sequence[float] = (0, 0, 0), rpy: Sequence[float] = (0, 0, 0)) -> str:
    return f'<origin xyz="{_vec(xyz)}" rpy="{_vec(rpy)}"/>'


def _geometry(kind: str, length: float, width: float = 0.016, thick: float = 0.014) -> str:
    """Visual and collision elements of a link of ``length`` along its +y (none for "none")."""
    if kind == "none" or length <= 0:
        return ""
    if kind == "box":
        origin = _origin((0, length / 2, 0))
        geom = f'<box size="{_vec((width, length, thick))}"/>'
    elif kind == "cylinder":  # a cylinder lies along its z: turn it about x onto +y
        origin = _origin((0, length / 2, 0), (math.pi / 2, 0, 0))
        geom = f'<cylinder radius="{_f(width / 2)}" length="{_f(length)}"/>'
    elif kind == "mesh":  # the STL spans y in [0, length] in the link's own frame
        origin = _origin()
        geom = f'<mesh filename="{DISTAL_MESH}"/>'
    else:
        raise ValueError(f"unknown geometry kind {kind!r}")
    return (
        f"<visual>{origin}<geometry>{geom}</geometry></visual>"
        f"<collision>{origin}<geometry>{geom}</geometry></collision>"
    )


def _inertial(length: float, mass: float = 0.02) -> str:
    i = max(mass * max(length, 0.01) ** 2 / 12.0, 1e-7)
    return (
        f'<inertial>{_origin((0, length / 2, 0))}<mass value="{_f(mass)}"/>'
        f'<inertia ixx="{_f(i)}" ixy="0" ixz="0" iyy="{_f(i / 4)}" iyz="0" izz="{_f(i)}"/>'
        "</inertial>"
    )


def _link(name: str, length: float = 0.0, kind: str = "box", mass: float = 0.02) -> str:
    return f'<link name="{name}">{_inertial(length, mass)}{_geometry(kind, length)}</link>'


def _joint(
    name: str,
    parent: str,
    child: str,
    xyz: Sequence[float] = (0, 0, 0),
    rpy: Sequence[float] = (0, 0, 0),
    axis: Sequence[float] | None = None,
    limits: tuple[float, float] | None = None,
    mimic: tuple[str, float, float] | None = None,
    jtype: str = "revolute",
) -> str:
    parts = [
        f'<joint name="{name}" type="{jtype}">',
        f'<parent link="{parent}"/><child link="{child}"/>',
        _origin(xyz, rpy),
    ]
    if jtype != "fixed":
        assert axis is not None and limits is not None
        parts.append(f'<axis xyz="{_vec(axis)}"/>')
        parts.append(
            f'<limit lower="{_f(limits[0])}" upper="{_f(limits[1])}" effort="2.0" velocity="3.0"/>'
        )
        if mimic is not None:
            leader, mult, off = mimic
            parts.append(f'<mimic joint="{leader}" multiplier="{_f(mult)}" offset="{_f(off)}"/>')
    parts.append("</joint>")
    return "".join(parts)


@dataclass(frozen=True)
class J:
    """One joint of a finger and the link it moves.

    ``axis`` is in the finger's own frame (+y along the finger); ``length`` is the moved link's
    length along +y [m] (0: a knuckle, the next joint at the same place).
    """

    name: str
    link: str
    axis: tuple[float, float, float]
    lower: float
    upper: float
    length: float
    mimic: tuple[str, float, float] | None = None
    #: the joint origin's rotation on its parent link (the first joint of a finger takes the
    #: finger's placement instead)
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)


def _finger(
    parent: str,
    xyz: Sequence[float],
    rpy: Sequence[float],
    joints: Sequence[J],
    tip: str | None,
    kind: str = "box",
    distal_kind: str | None = None,
) -> list[str]:
    """Links and joints of one finger; ``tip`` names a fixed tip frame at the distal end (None:
    no tip frame, the distal link is the leaf)."""
    out: list[str] = []
    link, offset, origin_rpy = parent, tuple(xyz), tuple(rpy)
    for k, j in enumerate(joints):
        last = k == len(joints) - 1
        geom = distal_kind if (last and distal_kind is not None) else kind
        if geom == "mesh" and not last:
            geom = "box"
        out.append(_link(j.link, j.length, geom))
        out.append(
            _joint(j.name, link, j.link, offset, origin_rpy, j.axis, (j.lower, j.upper), j.mimic)
        )
        link, offset = j.link, (0.0, j.length, 0.0)
        origin_rpy = joints[k + 1].rpy if not last else (0.0, 0.0, 0.0)
    if tip is not None:
        out.append(f'<link name="{tip}"/>')
        out.append(_joint(f"{tip}_joint", link, tip, offset, jtype="fixed"))
    return out


def _robot(name: str, parts: Sequence[str]) -> str:
    body = "\n  ".join(parts)
    return f'<?xml version="1.0"?>\n<robot name="{name}">\n  {body}\n</robot>\n'


def _palm(name: str, length: float = 0.095) -> str:
    """The palm link: a box from the wrist (y = 0) to the knuckles (y = length)."""
    return (
        f'<link name="{name}">{_inertial(length, 0.3)}'
        f"<visual>{_origin((0, length / 2, 0))}<geometry>"
        f'<box size="0.085 {_f(length)} 0.022"/></geometry></visual>'
        f"<collision>{_origin((0, length / 2, 0))}<geometry>"
        f'<box size="0.085 {_f(length)} 0.022"/></geometry></collision></link>'
    )


# finger bases on the palm (palm frame): index at -x ... little at +x
_BASES = {
    "index": (-0.027, 0.095, 0.0),
    "middle": (-0.009, 0.097, 0.0),
    "ring": (0.009, 0.095, 0.0),
    "little": (0.027, 0.088, 0.0),
}
_LENGTHS = (0.045, 0.028, 0.022)  # proximal, middle, distal phalanges [m]
_THUMB_LENGTHS = (0.04, 0.032, 0.025)


def _thumb(
    palm: str, names: Sequence[str], limits: Sequence[tuple[float, float]], tip: str | None
) -> list[str]:
    """A three-joint thumb: abduction (about its own z), then two flexions."""
    a, b, c = names
    joints = [
        J(a, "thumb_base", (0.0, 0.0, 1.0), *limits[0], 0.0),
        J(b, "thumb_proximal", _FLEX, *limits[1], _THUMB_LENGTHS[0] + _THUMB_LENGTHS[1]),
        J(c, "thumb_distal", _FLEX, *limits[2], _THUMB_LENGTHS[2]),
    ]
    return _finger(palm, _THUMB_XYZ, _THUMB_RPY, joints, tip)


# ---------------------------------------------------------------------------------- patterns


def cross_finger_mimic() -> str:
    """Schunk SVH: spreads coupled across fingers to a leader declared later, distal mimics.

    ``index_spread`` (limits [0, 0.2]) and ``ring_spread`` ([0, 0.3]) mimic ``little_spread``
    ([0, 0.5], declared last) x0.5: the index's own limits cut the leader to [0, 0.4].
    ``X_j3`` mimics ``X_j2`` x1; ``index_j3``'s limits [0, 1.3] cut ``index_j2`` from [0, 1.6].
    """
    parts = [_palm("palm")]
    parts += _thumb(
        "palm", ("thumb_j1", "thumb_j2", "thumb_j3"), [(0.0, 0.99), (0.0, 0.97), (0.0, 1.33)],
        "thumb_tip",
    )  # fmt: skip
    L1, L2, L3 = _LENGTHS
    spread_mimic = ("little_spread", 0.5, 0.0)
    fingers = {
        "index": (J("index_spread", "index_knuckle", _SPREAD_OUT_MINUS_X, 0.0, 0.2, 0.0,
                    spread_mimic), (0.0, 1.6), (0.0, 1.3)),
        "middle": (None, (0.0, 1.6), (0.0, 1.6)),
        "ring": (J("ring_spread", "ring_knuckle", _SPREAD_OUT_PLUS_X, 0.0, 0.3, 0.0,
                   spread_mimic), (0.0, 1.6), (0.0, 1.6)),
        "little": (J("little_spread", "little_knuckle", _SPREAD_OUT_PLUS_X, 0.0, 0.5, 0.0),
                   (0.0, 1.6), (0.0, 1.6)),
    }  # fmt: skip
    for f, (spread, lim2, lim3) in fingers.items():
        joints = [spread] if spread is not None else []
        joints += [
            J(f"{f}_j1", f"{f}_proximal", _FLEX, 0.0, 0.8, L1),
            J(f"{f}_j2", f"{f}_middle", _FLEX, *lim2, L2),
            J(f"{f}_j3", f"{f}_distal", _FLEX, *lim3, L3, (f"{f}_j2", 1.0, 0.0)),
        ]
        parts += _finger("palm", _BASES[f], (0, 0, 0), joints, f"{f}_tip")
    return _robot("svh_like", parts)


def missing_mimic_leader() -> str:
    """Psyonic hand (Alex in example-robot-data): ``Right_index_q2`` mimics ``index_q1``, a joint
    that does not exist; the middle, ring and pinky q2 mimic their own q1 (x1.05851325
    +0.72349796, which cuts q1 to [0, 1.828] inside the q2 limits [0, 2.6586]).

    As on the real hand, q2's zero is not the straight finger: its origin is turned so that the
    finger is straight at q2 = 0.72349796, the value the coupling gives at q1 = 0. (With its
    broken tag, the index's q2 is free and at 0 its distal link is bent back by 0.72 rad.)"""
    parts = [_palm("Right_palm")]
    fingers = {"index": "index_q1", "middle": "Right_middle_q1", "ring": "Right_ring_q1",
               "pinky": "Right_pinky_q1"}  # fmt: skip
    bases = dict(zip(fingers, _BASES.values(), strict=True))
    for f, leader in fingers.items():
        joints = [
            J(f"Right_{f}_q1", f"Right_{f}_L1", _FLEX, 0.0, 2.0943951, 0.038),
            J(f"Right_{f}_q2", f"Right_{f}_L2", _FLEX, 0.0, 2.6586, 0.032,
              (leader, 1.05851325, 0.72349796), (0.72349796, 0.0, 0.0)),
        ]  # fmt: skip
        parts += _finger("Right_palm", bases[f], (0, 0, 0), joints, f"Right_{f}_tip")
    thumb = [
        J("Right_thumb_q1", "Right_thumb_L1", (0.0, 0.0, 1.0), -2.0943951, 0.0, 0.04),
        J("Right_thumb_q2", "Right_thumb_L2", _FLEX, 0.0, 2.0943951, 0.045),
    ]
    parts += _finger("Right_palm", _THUMB_XYZ, _THUMB_RPY, thumb, "Right_thumb_tip")
    return _robot("psyonic_like", parts)


def _chain_hand(name: str, index_tags: dict[str, tuple[str, float, float]]) -> str:
    """Thumb, index and middle with four joints (spread, three flexions), ring with three."""
    parts = [_palm("palm")]
    parts += _thumb(
        "palm", ("thumb_j1", "thumb_j2", "thumb_j3"), [(-0.3, 0.8), (0.0, 1.2), (0.0, 1.4)],
        "thumb_tip",
    )  # fmt: skip
    L1, L2, L3 = _LENGTHS
    chain = {"j3": ("j2", 0.5, 0.0), "j4": ("j3", 0.8, 0.1)}
    for f in ("index", "middle"):
        tags = index_tags if f == "index" else chain
        mimic = {j: (f"{f}_{lead}", m, o) for j, (lead, m, o) in tags.items()}
        spread_axis = _SPREAD_OUT_MINUS_X if f == "index" else _SPREAD_OUT_PLUS_X
        # the index's j4 limits [0.1, 0.6] cut index_j2 to (0.6 - 0.1) / 0.4 = 1.25
        lim4 = (0.1, 0.6) if f == "index" else (0.0, 1.0)
        joints = [
            J(f"{f}_j1", f"{f}_knuckle", spread_axis, -0.35, 0.35, 0.0),
            J(f"{f}_j2", f"{f}_proximal", _FLEX, 0.0, 1.6, L1),
            J(f"{f}_j3", f"{f}_middle", _FLEX, 0.0, 0.8, L2, mimic.get("j3")),
            J(f"{f}_j4", f"{f}_distal", _FLEX, *lim4, L3, mimic.get("j4")),
        ]
        parts += _finger("palm", _BASES[f], (0, 0, 0), joints, f"{f}_tip")
    ring = [
        J("ring_j1", "ring_knuckle", _SPREAD_OUT_PLUS_X, -0.35, 0.35, 0.0),
        J("ring_j2", "ring_proximal", _FLEX, 0.0, 1.6, L1),
        J("ring_j3", "ring_distal", _FLEX, 0.0, 1.6, L2 + L3),
    ]
    parts += _finger("palm", _BASES["ring"], (0, 0, 0), ring, "ring_tip")
    return _robot(name, parts)


def mimic_chain() -> str:
    """A follower of a follower: ``X_j4`` mimics ``X_j3`` (x0.8 +0.1), which mimics ``X_j2``
    (x0.5), on the index and middle fingers; ``index_j4``'s limits [0.1, 0.6] cut ``index_j2``
    to [0, 1.25]."""
    return _chain_hand("chain_hand", {"j3": ("j2", 0.5, 0.0), "j4": ("j3", 0.8, 0.1)})


def mimic_cycle() -> str:
    """``index_j3`` mimics ``index_j4``, which mimics ``index_j3``: no joint leads."""
    return _chain_hand("cycle_hand", {"j3": ("j4", 1.0, 0.0), "j4": ("j3", 0.8, 0.1)})


def fixed_non_finger_leaves() -> str:
    """Shadow hand: forearm root, two wrist joints, five fingers with fixed tip frames, and leaf
    links fixed to the forearm (``ee_link``) and to the palm (``imu``, ``palm_camera``).

    The palm is turned by the wrist's mounting (rpy = (pi/2, 0, 0)): in the forearm's frame the
    fingers point along +z and the palm faces +y (the back of the hand -y), the little finger at
    +x. Fingers: J4 spread, J3 and J2 flexion, J1 mimicking J2 (x1); the thumb has four joints.
    """
    parts = [
        _link("forearm", 0.2, "none", 1.5),
        '<link name="ee_link"/>',
        _joint("ee_fixed_joint", "forearm", "ee_link", (0, 0, 0.0), (0, -math.pi / 2, 0),
               jtype="fixed"),
        _link("wrist", 0.03, "box", 0.1),
        # WRJ2 (radial/ulnar deviation, about the palm's normal); its origin turns the hand
        _joint("WRJ2", "forearm", "wrist", (0, 0, 0.2), (math.pi / 2, 0, 0), (0, 0, 1),
               (-0.523599, 0.174533)),
        _palm("palm"),
        _joint("WRJ1", "wrist", "palm", (0, 0.03, 0), (0, 0, 0), (1, 0, 0), (-0.698132, 0.488692)),
        '<link name="imu"/>',
        _joint("imu_joint", "palm", "imu", (0.01, 0.04, 0.004), jtype="fixed"),
        '<link name="palm_camera"/>',
        # in the palm, looking out of it (its z along the palm's -z)
        _joint("palm_camera_joint", "palm", "palm_camera", (0, 0.05, -0.011), (math.pi, 0, 0),
               jtype="fixed"),
    ]  # fmt: skip
    thumb = [
        J("THJ4", "thumb_base", (0.0, 0.0, 1.0), -0.3, 1.05, 0.0),
        J("THJ3", "thumb_proximal", (0.0, 1.0, 0.0), -0.7, 0.7, _THUMB_LENGTHS[0]),
        J("THJ2", "thumb_middle", _FLEX, 0.0, 1.2, _THUMB_LENGTHS[1]),
        J("THJ1", "thumb_distal", _FLEX, 0.0, 1.57, _THUMB_LENGTHS[2]),
    ]
    parts += _finger("palm", _THUMB_XYZ, _THUMB_RPY, thumb, "thumb_tip")
    L1, L2, L3 = _LENGTHS
    prefix = {"index": "FF", "middle": "MF", "ring": "RF", "little": "LF"}
    for f, p in prefix.items():
        spread_axis = _SPREAD_OUT_MINUS_X if f in ("index", "middle") else _SPREAD_OUT_PLUS_X
        joints = [
            J(f"{p}J4", f"{f}_knuckle", spread_axis, -0.349066, 0.349066, 0.0),
            J(f"{p}J3", f"{f}_proximal", _FLEX, 0.0, 1.5708, L1),
            J(f"{p}J2", f"{f}_middle", _FLEX, 0.0, 1.5708, L2),
            J(f"{p}J1", f"{f}_distal", _FLEX, 0.0, 1.5708, L3, (f"{p}J2", 1.0, 0.0)),
        ]
        parts += _finger("palm", _BASES[f], (0, 0, 0), joints, f"{f}_tip")
    return _robot("shadow_like", parts)


def write_ascii_stl_box(
    path: str | Path, lo: Sequence[float], hi: Sequence[float], name: str = "box"
) -> Path:
    """Write an axis-aligned box [lo, hi] (metres) as an ASCII STL of 12 outward triangles."""
    lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    corner = lambda i, j, k: np.array([(lo, hi)[i][0], (lo, hi)[j][1], (lo, hi)[k][2]])  # noqa: E731
    faces = []  # each face: outward normal and its 4 corners counter-clockwise seen from outside
    for axis in range(3):
        for side in (0, 1):
            n = np.zeros(3)
            n[axis] = 1.0 if side else -1.0
            u, v = (axis + 1) % 3, (axis + 2) % 3
            quad = []
            for a, b in ((0, 0), (1, 0), (1, 1), (0, 1)):
                idx = [0, 0, 0]
                idx[axis], idx[u], idx[v] = side, a, b
                quad.append(corner(*idx))
            if not side:  # the -axis face: reverse to keep the normal outward
                quad = quad[::-1]
            faces.append((n, quad))
    lines = [f"solid {name}"]
    for n, (p0, p1, p2, p3) in faces:
        for tri in ((p0, p1, p2), (p0, p2, p3)):
            lines.append(f"  facet normal {_vec(n)}")
            lines.append("    outer loop")
            lines += [f"      vertex {_vec(p)}" for p in tri]
            lines.append("    endloop")
            lines.append("  endfacet")
    lines.append(f"endsolid {name}")
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n")
    return path


TIPLESS_KINDS = ("box", "cylinder", "mesh", "none")


def tipless_distal(kind: str, directory: str | Path | None = None) -> str:
    """Unitree G1 Dex3 / Barrett: a thumb of three joints and two fingers of two, whose distal
    links are leaves attached by their revolute joints (no tip frame). The distal links are
    :data:`DISTAL_LENGTH` long along the finger, with geometry ``kind``: ``"box"`` (offset half a
    length along the finger), ``"cylinder"`` (turned onto the finger), ``"mesh"`` (``meshes/
    distal.stl``, written into ``directory``: the URDF must be written there too) or ``"none"``
    (no geometry anywhere)."""
    if kind not in TIPLESS_KINDS:
        raise ValueError(f"kind must be one of {TIPLESS_KINDS}, got {kind!r}")
    if kind == "mesh":
        if directory is None:
            raise ValueError("the mesh kind writes its STL: give the URDF's directory")
        write_ascii_stl_box(
            Path(directory) / DISTAL_MESH, (-0.007, 0.0, -0.006), (0.007, DISTAL_LENGTH, 0.006),
            "distal",
        )  # fmt: skip
    link_kind = "none" if kind == "none" else ("box" if kind == "mesh" else kind)
    palm = "right_hand_palm_link"
    parts = [_palm(palm, 0.09) if kind != "none" else _link(palm, 0.09, "none", 0.3)]
    p = "right_hand_"
    thumb = [
        J(f"{p}thumb_0_joint", f"{p}thumb_0_link", (0.0, 0.0, 1.0), -1.0472, 1.0472, 0.0),
        J(f"{p}thumb_1_joint", f"{p}thumb_1_link", _FLEX, -0.724312, 0.920257, 0.045),
        J(f"{p}thumb_2_joint", f"{p}thumb_2_link", _FLEX, 0.0, 1.74533, DISTAL_LENGTH),
    ]
    parts += _finger(palm, _THUMB_XYZ, _THUMB_RPY, thumb, None, link_kind, kind)
    for f, x in (("index", -0.015), ("middle", 0.015)):
        joints = [
            J(f"{p}{f}_0_joint", f"{p}{f}_0_link", _FLEX, 0.0, 1.5708, 0.045),
            J(f"{p}{f}_1_joint", f"{p}{f}_1_link", _FLEX, 0.0, 1.74533, DISTAL_LENGTH),
        ]
        parts += _finger(palm, (x, 0.09, 0.0), (0, 0, 0), joints, None, link_kind, kind)
    return _robot(f"dex3_like_{kind}", parts)


def hand_in_arm() -> str:
    """A three-joint arm (shoulder, elbow, wrist; an arm flange ``tool0``) carrying a three-finger
    hand whose root is ``hand_palm_link``, mounted turned (in the world the hand is not aligned
    with any axis; in its palm's frame it is built like the others). ``middle_j3`` mimics
    ``middle_j2``."""
    parts = [
        _link("base_link", 0.1, "none", 2.0),
        _link("upper_arm_link", 0.3, "none", 1.0),
        _joint("shoulder_pan_joint", "base_link", "upper_arm_link", (0, 0, 0.1), (0, 0, 0),
               (0, 0, 1), (-3.14159, 3.14159)),
        _link("forearm_link", 0.25, "none", 0.8),
        _joint("elbow_joint", "upper_arm_link", "forearm_link", (0, 0, 0.3), (0, 0, 0),
               (1, 0, 0), (-2.5, 2.5)),
        _link("wrist_link", 0.05, "none", 0.3),
        _joint("wrist_joint", "forearm_link", "wrist_link", (0, 0, 0.25), (0, 0, 0), (0, 1, 0),
               (-1.8, 1.8)),
        '<link name="tool0"/>',
        _joint("tool0_joint", "wrist_link", "tool0", (0, 0, 0.05), jtype="fixed"),
        _palm("hand_palm_link", 0.09),
        _joint("hand_mount_joint", "wrist_link", "hand_palm_link", (0, 0, 0.06), (1.2, 0.3, -0.5),
               jtype="fixed"),
    ]  # fmt: skip
    parts += _thumb(
        "hand_palm_link", ("thumb_j1", "thumb_j2", "thumb_j3"),
        [(-0.3, 0.8), (0.0, 1.2), (0.0, 1.4)], "thumb_tip",
    )  # fmt: skip
    L1, L2, L3 = _LENGTHS
    for f, x, axis in (
        ("index", -0.015, _SPREAD_OUT_MINUS_X),
        ("middle", 0.015, _SPREAD_OUT_PLUS_X),
    ):
        joints = [
            J(f"{f}_j1", f"{f}_knuckle", axis, -0.35, 0.35, 0.0),
            J(f"{f}_j2", f"{f}_proximal", _FLEX, 0.0, 1.6, L1),
            J(f"{f}_j3", f"{f}_distal", _FLEX, 0.0, 1.6, L2 + L3,
              ("middle_j2", 1.0, 0.0) if f == "middle" else None),
        ]  # fmt: skip
        parts += _finger("hand_palm_link", (x, 0.09, 0.0), (0, 0, 0), joints, f"{f}_tip")
    return _robot("arm_with_hand", parts)


# ------------------------------------------------------------------------ what was designed


@dataclass(frozen=True)
class Design:
    """What a pattern's hand was built to be.

    Attributes
    ----------
    build
        ``build(directory) -> xml`` (the directory receives any mesh files).
    fingers
        Tip frame -> the finger's own movable joints, root to tip (the last one ends the finger).
    root_link
        The ``root_link`` to load it with (None: the whole file is the hand).
    hand_frame
        The true common frame: rows x (thumb side to little finger), y (along the fingers), z
        (out of the back of the hand), in the base (root link) frame's coordinates.
    tip_reach
        For tip frames with no tip frame below them (tipless distal links): frame -> the length
        of the link's geometry along the finger [m] (0: no geometry); empty for fixed tips.
    coupled
        Whether the hand has (valid) mimic joints.
    """

    build: Callable[[Path], str]
    fingers: dict[str, tuple[str, ...]]
    root_link: str | None = None
    hand_frame: np.ndarray = field(default_factory=lambda: np.eye(3))
    tip_reach: dict[str, float] = field(default_factory=dict)
    coupled: bool = False


def _five(prefix: str = "", joints: dict[str, tuple[str, ...]] | None = None) -> dict:
    return {f"{prefix}{f}_tip": js for f, js in (joints or {}).items()}


_DEX3 = {
    "right_hand_thumb_2_link": tuple(f"right_hand_thumb_{i}_joint" for i in range(3)),
    "right_hand_index_1_link": tuple(f"right_hand_index_{i}_joint" for i in range(2)),
    "right_hand_middle_1_link": tuple(f"right_hand_middle_{i}_joint" for i in range(2)),
}


def _tipless(kind: str) -> Design:
    reach = 0.0 if kind == "none" else DISTAL_LENGTH
    return Design(
        build=lambda d: tipless_distal(kind, d),
        fingers=dict(_DEX3),
        tip_reach={frame: reach for frame in _DEX3},
    )


_THUMB3 = ("thumb_j1", "thumb_j2", "thumb_j3")

#: Every pattern that loads as a hand, by name (:func:`mimic_cycle` is the one that must not).
DESIGNS: dict[str, Design] = {
    "cross_finger_mimic": Design(
        build=lambda d: cross_finger_mimic(),
        fingers=_five(joints={
            "thumb": _THUMB3,
            "index": ("index_spread", "index_j1", "index_j2", "index_j3"),
            "middle": ("middle_j1", "middle_j2", "middle_j3"),
            "ring": ("ring_spread", "ring_j1", "ring_j2", "ring_j3"),
            "little": ("little_spread", "little_j1", "little_j2", "little_j3"),
        }),
        coupled=True,
    ),
    "missing_mimic_leader": Design(
        build=lambda d: missing_mimic_leader(),
        fingers=_five("Right_", {
            f: (f"Right_{f}_q1", f"Right_{f}_q2") for f in ("index", "middle", "ring", "pinky",
                                                           "thumb")
        }),
        coupled=True,
    ),
    "mimic_chain": Design(
        build=lambda d: mimic_chain(),
        fingers=_five(joints={
            "thumb": _THUMB3,
            "index": ("index_j1", "index_j2", "index_j3", "index_j4"),
            "middle": ("middle_j1", "middle_j2", "middle_j3", "middle_j4"),
            "ring": ("ring_j1", "ring_j2", "ring_j3"),
        }),
        coupled=True,
    ),
    "fixed_non_finger_leaves": Design(
        build=lambda d: fixed_non_finger_leaves(),
        fingers=_five(joints={
            "thumb": ("THJ4", "THJ3", "THJ2", "THJ1"),
            **{f: tuple(f"{p}J{i}" for i in (4, 3, 2, 1))
               for f, p in (("index", "FF"), ("middle", "MF"), ("ring", "RF"), ("little", "LF"))},
        }),
        # the palm turned by rpy (pi/2, 0, 0): fingers along +z, back of the hand along -y
        hand_frame=np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]]),
        coupled=True,
    ),
    **{f"tipless_distal_{kind}": _tipless(kind) for kind in TIPLESS_KINDS},
    "hand_in_arm": Design(
        build=lambda d: hand_in_arm(),
        fingers=_five(joints={
            "thumb": _THUMB3,
            "index": ("index_j1", "index_j2", "index_j3"),
            "middle": ("middle_j1", "middle_j2", "middle_j3"),
        }),
        root_link="hand_palm_link",
        coupled=True,
    ),
}  # fmt: skip


def write_pattern(name: str, directory: str | Path) -> Path:
    """Write pattern ``name``'s URDF (and its meshes) into ``directory``; returns the URDF path.
    ``name`` is a key of :data:`DESIGNS` or ``"mimic_cycle"``."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    xml = mimic_cycle() if name == "mimic_cycle" else DESIGNS[name].build(directory)
    path = directory / f"{name}.urdf"
    path.write_text(xml)
    return path
