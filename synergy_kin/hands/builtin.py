"""Built-in hand names and where their files are.

Each built-in hand is a TOML config file under ``synergy_kin/data/hands/`` (the format of
:mod:`synergy_kin.hands.config`). Their ``urdf`` entries use two prefixes that this module resolves:

- ``project:`` a path under the project's own URDFs (the checkout's ``urdf/``, generated from
  ``xacro/``; an installed package carries both as ``synergy_kin/urdf`` and ``synergy_kin/xacro``);
- ``example-robot-data:`` a path under the installed ``example-robot-data`` package's ``robots/``.
"""

from __future__ import annotations

import functools
from importlib import metadata, util
from pathlib import Path

from synergy_kin.errors import HandError

__all__ = [
    "BUILTIN_HANDS",
    "project_sources",
    "builtin_config_path",
    "resolve_source",
    "example_robot_data_dir",
    "package_dirs_for",
]

_DATA = Path(__file__).resolve().parent.parent / "data" / "hands"
_PROJECT_ROOT = Path(__file__).resolve().parents[2]


@functools.cache
def project_sources(kind: str) -> Path:
    """The directory of the project's own hand sources, ``kind`` ``"urdf"`` or ``"xacro"``: in
    the installed package (a wheel, or an editable install mapping it to the checkout), else the
    checkout's top-level directory (a source tree on ``sys.path``)."""
    spec = util.find_spec(f"synergy_kin.{kind}")  # a namespace package: no __init__.py
    locations = list(spec.submodule_search_locations or ()) if spec is not None else []
    return Path(locations[0]) if locations else _PROJECT_ROOT / kind


#: Names accepted by :func:`synergy_kin.load_hand` in place of a path.
BUILTIN_HANDS: tuple[str, ...] = (
    "paradigmatic",
    "modular",
    "dlr_hit2",
    "allegro_right",
    "allegro_left",
)


def builtin_config_path(name: str) -> Path:
    """The config file of built-in hand ``name``."""
    if name not in BUILTIN_HANDS:
        raise HandError(f"unknown built-in hand {name!r}; choose one of {', '.join(BUILTIN_HANDS)}")
    return _DATA / f"{name}.toml"


def example_robot_data_dir() -> Path:
    """The ``share`` dir of the installed example-robot-data, where ``package://`` resolves."""
    try:
        dist = metadata.distribution("example-robot-data")
    except metadata.PackageNotFoundError:
        raise HandError(
            "example-robot-data is not installed; run pip install example-robot-data"
        ) from None
    for f in dist.files or ():
        parts = Path(str(f)).parts
        if "example-robot-data" in parts and "robots" in parts:
            full = Path(str(dist.locate_file(f))).resolve()
            while full.name != "example-robot-data":
                full = full.parent
            return full.parent
    raise HandError("example-robot-data is installed without its robots/ data; reinstall it")


def resolve_source(source: str, base: Path) -> tuple[Path, list[Path]]:
    """Resolve a config's ``urdf`` entry into a file path and the ``package://`` search dirs.

    Plain relative paths are relative to ``base`` (the config file's directory).
    """
    if source.startswith("project:"):
        path = project_sources("urdf") / source.removeprefix("project:")
        if not path.exists():
            raise HandError(
                f"built-in URDF {path.name} is missing from {path.parent}; reinstall synergy_kin "
                "(or run python scripts/build_urdf.py in the project checkout)"
            )
        return path, []
    if source.startswith("example-robot-data:"):
        share = example_robot_data_dir()
        return share / "example-robot-data" / "robots" / source.removeprefix(
            "example-robot-data:"
        ), [share]
    path = Path(source).expanduser()
    path = path if path.is_absolute() else base / path
    return path, package_dirs_for(path)


def package_dirs_for(path: Path) -> list[Path]:
    """Where ``package://NAME/...`` URIs of a URDF file may resolve: every directory above it
    (a package tree holds its URDFs below the package directory), then example-robot-data's."""
    dirs = list(path.resolve().parents)
    try:
        dirs.append(example_robot_data_dir())
    except HandError:
        pass
    return dirs
