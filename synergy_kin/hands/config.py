"""Hand config files (TOML) and :func:`load_hand`, the one entry point that builds a :class:`Hand`.

A config file names a hand's description and the choices made for it::

    name = "my_hand"
    urdf = "my_hand.urdf.xacro"          # relative to this file; or project:, example-robot-data:
    xacro_args = { side = "right" }      # optional, for xacro sources
    tip_frames = ["f1_tip", "f2_tip"]    # optional; default: the leaf links
    reference_points = ["f1_tip", { frame = "f2_link3", offset = [0.01, 0, 0], name = "f2_pad" }]
    start = [0.1, 0.2, ...]              # optional, hand joint order [rad]; default: mid-limits
    mimic = true                         # optional; false loads mimic joints as independent joints
    hand_frame = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]   # optional: rows = common x, y, z in base
    root_link = "right_hand_palm_link"   # optional: cut the hand out of a bigger model here
    [joint_to_joint]                     # optional: robot joint <- human joint (or [joint, gain])
    f1_j1 = "index_j2"
    [point_pairs]                        # optional: robot point <- human point (fingertip baseline)
    f1_tip = "index_tip"
"""

from __future__ import annotations

import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from synergy_kin.errors import HandError
from synergy_kin.hands.builtin import (
    BUILTIN_HANDS,
    builtin_config_path,
    package_dirs_for,
    resolve_source,
)
from synergy_kin.hands.hand import Hand, ReferencePoint, read_description

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

__all__ = ["HandConfig", "read_config", "load_hand"]

_KEYS = {
    "name",
    "description",
    "urdf",
    "xacro_args",
    "tip_frames",
    "reference_points",
    "start",
    "mimic",
    "joint_to_joint",
    "point_pairs",
    "hand_frame",
    "root_link",
}


@dataclass
class HandConfig:
    """The contents of a hand config file, with paths resolved."""

    name: str
    urdf: Path
    package_dirs: list[Path] = field(default_factory=list)
    description: str = ""
    xacro_args: dict[str, str] = field(default_factory=dict)
    tip_frames: list[str] | None = None
    reference_points: list[ReferencePoint] | None = None
    start: list[float] | None = None
    mimic: bool = True
    joint_to_joint: dict[str, Any] = field(default_factory=dict)
    point_pairs: dict[str, str] = field(default_factory=dict)
    hand_frame: list[list[float]] | None = None
    root_link: str | None = None


def _point(entry: Any, path: Path) -> ReferencePoint:
    if isinstance(entry, str):
        return ReferencePoint(entry)
    if isinstance(entry, Mapping) and "frame" in entry:
        return ReferencePoint(
            str(entry["frame"]),
            tuple(float(v) for v in entry.get("offset", (0.0, 0.0, 0.0))),  # type: ignore[arg-type]
            str(entry.get("name", "")),
        )
    raise HandError(
        f"{path.name}: reference point {entry!r} is neither a frame name nor a table "
        "with 'frame' (and optional 'offset', 'name'); fix the config"
    )


def read_config(path: str | Path) -> HandConfig:
    """Read a hand config file (TOML); relative paths in it are relative to the file."""
    path = Path(path)
    if not path.is_file():
        raise HandError(f"hand config {str(path)!r} not found; check the path")
    try:
        raw = tomllib.loads(path.read_text())
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise HandError(f"{path.name} is not valid TOML ({exc}); fix the config") from None
    unknown = sorted(set(raw) - _KEYS)
    if unknown:
        raise HandError(
            f"{path.name}: unknown keys {', '.join(unknown)}; allowed: {', '.join(sorted(_KEYS))}"
        )
    if "urdf" not in raw:
        raise HandError(f"{path.name} has no 'urdf' entry; name the hand's URDF or xacro file")
    urdf, package_dirs = resolve_source(str(raw["urdf"]), path.parent.resolve())
    refs = raw.get("reference_points")
    return HandConfig(
        name=str(raw.get("name", path.stem)),
        urdf=urdf,
        package_dirs=package_dirs,
        description=str(raw.get("description", "")),
        xacro_args={str(k): str(v) for k, v in raw.get("xacro_args", {}).items()},
        tip_frames=[str(f) for f in raw["tip_frames"]] if "tip_frames" in raw else None,
        reference_points=[_point(e, path) for e in refs] if refs is not None else None,
        start=[float(v) for v in raw["start"]] if "start" in raw else None,
        mimic=bool(raw.get("mimic", True)),
        joint_to_joint=dict(raw.get("joint_to_joint", {})),
        point_pairs={str(k): str(v) for k, v in raw.get("point_pairs", {}).items()},
        hand_frame=raw.get("hand_frame"),
        root_link=str(raw["root_link"]) if "root_link" in raw else None,
    )


def load_hand(
    source: str | Path,
    *,
    reference_points: Sequence[str | tuple[str, Sequence[float]] | ReferencePoint] | None = None,
    xacro_args: Mapping[str, str] | None = None,
    start: Sequence[float] | None = None,
    mimic: bool | None = None,
    name: str | None = None,
    root_link: str | None = None,
) -> Hand:
    """Load a hand from a built-in name, a URDF or xacro file, or a hand config file (``.toml``).

    Parameters
    ----------
    source
        A built-in name (``paradigmatic``, ``modular``, ``dlr_hit2``, ``allegro_right``,
        ``allegro_left``), or the path of a ``.urdf``, ``.xacro`` or ``.toml`` file.
    reference_points
        Frames or ``(frame, offset [m])`` pairs; default: the config's, else the tip frames.
    xacro_args
        xacro arguments, added to (and overriding) the config's.
    start
        Start configuration in the hand's joint order [rad]; default: the config's, else mid-limits.
    mimic
        ``False`` loads ``<mimic>`` joints as independent joints; default: the config's (True).
    name
        Label of the hand; default: the config's name or the file's stem.
    root_link
        Cut the hand out of a larger model at this link (see :class:`Hand`); default: the
        config's, else the whole model.

    Returns
    -------
    Hand
    """
    text = str(source)
    if text in BUILTIN_HANDS:
        cfg = read_config(builtin_config_path(text))
    elif text.endswith(".toml"):
        cfg = read_config(text)
    else:
        path = Path(text)
        if not path.exists() and "/" not in text and "." not in text:
            raise HandError(
                f"unknown hand {text!r}: not a built-in name ({', '.join(BUILTIN_HANDS)}) "
                "and no such file; give a built-in name or a URDF/xacro path"
            )
        cfg = HandConfig(
            name=path.name.split(".")[0], urdf=path, package_dirs=package_dirs_for(path)
        )
    args = {**cfg.xacro_args, **{str(k): str(v) for k, v in (xacro_args or {}).items()}}
    xml = read_description(cfg.urdf, args)
    return Hand(
        xml,
        name=name or cfg.name,
        reference_points=reference_points if reference_points is not None else cfg.reference_points,
        tip_frames=cfg.tip_frames,
        start=start if start is not None else cfg.start,
        mimic=cfg.mimic if mimic is None else mimic,
        package_dirs=cfg.package_dirs,
        source=cfg.urdf,
        joint_correspondence=cfg.joint_to_joint,
        point_pairs=cfg.point_pairs,
        hand_frame=cfg.hand_frame,
        root_link=root_link if root_link is not None else cfg.root_link,
    )
