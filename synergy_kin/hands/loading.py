"""load_hand: the one entry point that builds a :class:`~synergy_kin.hands.Hand`."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

from synergy_kin.errors import HandError
from synergy_kin.hands.builtin import BUILTIN_HANDS, builtin_config_path, package_dirs_for
from synergy_kin.hands.config import HandConfig, read_config
from synergy_kin.hands.description import read_description
from synergy_kin.hands.hand import Hand
from synergy_kin.hands.reference import ReferencePointLike

__all__ = ["load_hand"]


def load_hand(
    source: str | Path,
    *,
    reference_points: Sequence[ReferencePointLike] | None = None,
    xacro_args: Mapping[str, str] | None = None,
    start: Sequence[float] | None = None,
    mimic: bool | None = None,
    name: str | None = None,
    root_link: str | None = None,
    package_dirs: Sequence[str | Path] | None = None,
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
    package_dirs
        Directories where the URDF's ``package://NAME/...`` meshes resolve as ``DIR/NAME/...``,
        searched before the config's ``package_dirs`` and the defaults (every directory above
        the URDF, then example-robot-data's).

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
        package_dirs=[*(Path(d) for d in package_dirs or ()), *cfg.package_dirs],
        source=cfg.urdf,
        joint_to_joint=cfg.joint_to_joint,
        point_pairs=cfg.point_pairs,
        hand_frame=cfg.hand_frame,
        root_link=root_link if root_link is not None else cfg.root_link,
    )
