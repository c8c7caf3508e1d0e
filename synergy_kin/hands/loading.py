"""load_hand: the one entry point that builds a :class:`~synergy_kin.hands.Hand`.

A hand is immutable, so a process loads each one once: the same source with the same options
(and the file unchanged: its size and modification time) gives the same :class:`Hand` back, and
the warnings its build gave (meshes not found, a mimic joint kept independent) again.
"""

from __future__ import annotations

import functools
import warnings
from collections.abc import Mapping, Sequence
from pathlib import Path

from synergy_kin.errors import HandError
from synergy_kin.hands.builtin import BUILTIN_HANDS, builtin_config_path, package_dirs_for
from synergy_kin.hands.config import HandConfig, read_config
from synergy_kin.hands.description import read_description
from synergy_kin.hands.hand import Hand
from synergy_kin.hands.reference import ReferencePoint, ReferencePointLike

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
        Start configuration in the hand's joint order [rad]; default: the config's, else chosen
        away from the limits.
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
        The same object for the same arguments while the file is unchanged (hands are
        immutable).
    """
    points = None if reference_points is None else _points_key(reference_points)
    hand, caught = _load(
        str(source), _file_key(source), points,
        tuple(sorted((str(k), str(v)) for k, v in (xacro_args or {}).items())),
        None if start is None else tuple(float(v) for v in start),
        mimic, name, root_link, tuple(str(d) for d in package_dirs or ()),
    )  # fmt: skip
    for warning in caught:
        warnings.warn(warning.message, warning.category, stacklevel=2)
    return hand


def _points_key(points: Sequence[ReferencePointLike] | str) -> tuple[ReferencePoint, ...]:
    return tuple(
        ReferencePoint.coerce(p) for p in ([points] if isinstance(points, str) else points)
    )


def _file_key(source: str | Path) -> tuple[int, int] | None:
    """The file's size and modification time (None for a built-in name or a missing file)."""
    if str(source) in BUILTIN_HANDS:
        return None
    try:
        stat = Path(source).stat()
    except OSError:
        return None
    return stat.st_size, stat.st_mtime_ns


@functools.lru_cache(maxsize=64)
def _load(
    source: str,
    file_key: tuple[int, int] | None,
    reference_points: tuple[ReferencePoint, ...] | None,
    xacro_args: tuple[tuple[str, str], ...],
    start: tuple[float, ...] | None,
    mimic: bool | None,
    name: str | None,
    root_link: str | None,
    package_dirs: tuple[str, ...],
) -> tuple[Hand, tuple[warnings.WarningMessage, ...]]:
    """:func:`load_hand` of hashable arguments, once per process for each (``file_key``: the
    file as it is now), and the warnings of the build."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        hand = _build(source, reference_points, dict(xacro_args), start, mimic, name, root_link,
                      package_dirs)  # fmt: skip
    return hand, tuple(caught)


def _build(
    source: str | Path,
    reference_points: Sequence[ReferencePointLike] | None,
    xacro_args: Mapping[str, str] | None,
    start: Sequence[float] | None,
    mimic: bool | None,
    name: str | None,
    root_link: str | None,
    package_dirs: Sequence[str | Path] | None,
) -> Hand:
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
