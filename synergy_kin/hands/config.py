"""Hand config files (TOML): a hand's description and the choices made for it.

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
    package_dirs = ["../meshes_root"]    # optional, relative to this file: package://NAME/...
                                         # meshes resolve as DIR/NAME/... (searched first)
    [joint_to_joint]                     # optional: robot joint <- human joint (or [joint, gain])
    f1_j1 = "index_j2"
    [point_pairs]                        # optional: robot point <- human point (fingertip baseline)
    f1_tip = "index_tip"
"""

from __future__ import annotations

import sys
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from synergy_kin.errors import HandError
from synergy_kin.hands.builtin import resolve_source
from synergy_kin.hands.reference import ReferencePoint

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

__all__ = ["HandConfig", "read_config"]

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
    "package_dirs",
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
    given = raw.get("package_dirs", [])
    if not isinstance(given, list) or not all(isinstance(d, str) for d in given):
        raise HandError(
            f"{path.name}: package_dirs must be a list of directory paths (strings); fix the config"
        )
    base = path.parent.resolve()
    package_dirs = [(base / Path(d).expanduser()).resolve() for d in given] + package_dirs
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
