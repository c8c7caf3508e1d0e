"""Reading a hand description: URDF or xacro files, their structure, their meshes.

Units are SI: positions in metres [m], joint values in radians [rad] (metres for prismatic joints).
"""

from __future__ import annotations

import io
import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from pathlib import Path

import yourdfpy

from synergy_kin.errors import HandError

__all__ = [
    "MESH_DIRS_HINT",
    "expand_xacro",
    "read_description",
    "load_structure",
    "resolve_mesh",
    "missing_meshes",
    "missing_meshes_message",
    "subtree_joints",
    "without_meshes",
]


# each way of giving a package directory DIR, for messages
_WAYS = (
    "with --package-dir DIR, package_dirs in the hand's config, or load_hand(package_dirs=[DIR])"
)
#: What a user gives to find a URDF's meshes: a directory DIR where ``package://NAME/...``
#: resolves as ``DIR/NAME/...`` (each way of giving it, for messages).
MESH_DIRS_HINT = (
    f"give the directory that holds the mesh package (package://NAME/... is DIR/NAME/...) {_WAYS}"
)


def expand_xacro(path: str | Path, args: Mapping[str, str] | None = None) -> str:
    """Expand a xacro file into URDF XML.

    Parameters
    ----------
    path
        The ``.xacro`` file; includes are resolved relative to it.
    args
        xacro arguments (``<xacro:arg>``), name to value.

    Returns
    -------
    str
        The URDF document.
    """
    import xacro  # imported here: xacro is slow to import and only xacro sources need it

    path = Path(path)
    if not path.is_file():
        raise HandError(f"xacro file {str(path)!r} not found; check the path")
    try:
        mappings = {k: str(v) for k, v in (args or {}).items()}
        doc = xacro.process_file(str(path), mappings=mappings)  # type: ignore[attr-defined]
    except Exception as exc:  # xacro raises XacroException, XML and name errors alike
        msg = " ".join(str(exc).split()) or type(exc).__name__
        hint = (
            "pass it with xacro_args / --xacro-arg NAME=VALUE"
            if "arg" in msg.lower()
            else ("fix the xacro source")
        )
        raise HandError(f"cannot expand xacro file {path.name}: {msg}; {hint}") from None
    return doc.toprettyxml(indent="  ")


def read_description(source: str | Path, xacro_args: Mapping[str, str] | None = None) -> str:
    """Read a URDF or xacro file and return checked URDF XML text.

    Files whose name ends in ``.xacro`` are expanded with :func:`expand_xacro`; xacro arguments
    given for any other file are an error (they would be ignored). The text must be well-formed
    XML whose root element is ``<robot>``.
    """
    path = Path(source)
    if not path.exists():
        raise HandError(
            f"hand description {str(path)!r} not found; check the path or give a built-in hand name"
        )
    if not path.is_file():
        raise HandError(f"hand description {str(path)!r} is not a file; give a URDF or xacro file")
    if path.name.endswith(".xacro"):
        text = expand_xacro(path, xacro_args)
    elif xacro_args:
        raise HandError(
            f"{path.name} is a URDF, not a .xacro file, so the xacro arguments "
            f"{', '.join(sorted(xacro_args))} do not apply; drop them (--xacro-arg, xacro_args)"
        )
    else:
        try:
            text = path.read_text()
        except (OSError, UnicodeDecodeError) as exc:
            raise HandError(f"cannot read {path.name}: {exc}; give a text URDF file") from None
    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        raise HandError(f"{path.name} is not well-formed XML ({exc}); fix the file") from None
    if root.tag != "robot":
        raise HandError(
            f"{path.name} is XML but not a URDF (root element <{root.tag}>, expected <robot>); "
            "give a URDF or xacro file"
        )
    return text


def load_structure(urdf_xml: str, name: str) -> yourdfpy.URDF:
    """The URDF's links and joints as yourdfpy reads them (no meshes loaded)."""
    try:
        return yourdfpy.URDF.load(
            io.BytesIO(urdf_xml.encode()),
            build_scene_graph=False,
            build_collision_scene_graph=False,
            load_meshes=False,
            load_collision_meshes=False,
        )
    except Exception as exc:  # yourdfpy raises assorted errors on schema violations
        msg = " ".join(str(exc).split()) or type(exc).__name__
        raise HandError(f"{name} is not a valid URDF ({msg}); fix the file") from None


def resolve_mesh(uri: str, package_dirs: Sequence[str], base: Path | None) -> Path | None:
    """The file a URDF mesh URI names, or None when it cannot be found."""
    if uri.startswith("package://"):
        rest = uri.removeprefix("package://")
        hits = (Path(d) / rest for d in package_dirs)
        return next((p for p in hits if p.is_file()), None)
    path = Path(uri.removeprefix("file://"))
    if not path.is_absolute() and base is not None:
        path = base.parent / path
    return path if path.is_file() else None


def missing_meshes(
    structure: yourdfpy.URDF, package_dirs: Sequence[str], source: Path | None
) -> list[str]:
    missing = []
    for link in structure.link_map.values():
        for item in [*link.visuals, *link.collisions]:
            mesh = item.geometry.mesh if item.geometry is not None else None
            if mesh is not None and resolve_mesh(mesh.filename, package_dirs, source) is None:
                missing.append(mesh.filename)
    return sorted(set(missing))


def missing_meshes_message(
    name: str, missing: Sequence[str], package_dirs: Sequence[str], source: Path | None
) -> str:
    """The warning for a hand whose meshes ``missing`` (URIs as the URDF gives them) were not
    found, following the URDF: for ``package://NAME/...`` URIs it names the package and the
    ways to give its directory (:data:`MESH_DIRS_HINT`) and where it looked; for plain paths it
    says that a relative one was resolved against the URDF's directory, where it looked, and to
    put the meshes there or fix the path.

    Parameters
    ----------
    name
        The hand's name.
    missing
        The mesh URIs not found (:func:`missing_meshes`), at least one.
    package_dirs
        The directories ``package://`` URIs were looked for in.
    source
        The URDF (or xacro) file relative paths were resolved against; None for a URDF given as
        text.

    Returns
    -------
    str
        One line.
    """
    packages = sorted({u.removeprefix("package://").split("/")[0] for u in missing if _pkg(u)})
    paths = [u for u in missing if not _pkg(u)]
    fixes = []
    if packages:
        pattern = f"package://{packages[0]}/... is DIR/{packages[0]}/..."
        dirs = list(dict.fromkeys(str(d) for d in package_dirs))
        more = f" and {len(dirs) - _LISTED} more" if len(dirs) > _LISTED else ""
        looked = (
            f"looked for in {', '.join(dirs[:_LISTED])}{more}"
            if dirs
            else "no package directory was given"
        )
        fixes.append(
            f"give the directory DIR that holds {' and '.join(packages)} ({pattern}; {looked}) "
            f"{_WAYS}"
        )
    if paths:
        first = Path(paths[0].removeprefix("file://"))
        if first.is_absolute():
            where = f"{paths[0]} is an absolute path, not a file"
        elif source is None:
            where = (
                f"{paths[0]} is relative, and a URDF given as text has no directory to resolve "
                "it against: load the URDF from its file"
            )
        else:
            where = (
                f"{paths[0]} was resolved against the URDF's directory, as {source.parent / first}"
            )
        fixes.append(f"{where}; put the meshes there, or fix the mesh paths in the URDF")
    return (
        f"{name}: meshes not found ({len(missing)}, first {missing[0]}); the kinematics work and "
        f"a view draws the hand from its kinematics (links as sticks): to see the meshes, "
        + "; ".join(fixes)
    )


#: How many of the package directories looked in a message lists.
_LISTED = 3


def _pkg(uri: str) -> bool:
    return uri.startswith("package://")


def subtree_joints(robot: yourdfpy.URDF, root_link: str) -> set[str]:
    """Names of the joints below ``root_link`` in the kinematic tree."""
    children: dict[str, list[yourdfpy.Joint]] = {}
    for joint in robot.joint_map.values():
        children.setdefault(joint.parent, []).append(joint)
    found, stack = set(), [root_link]
    while stack:
        for joint in children.get(stack.pop(), []):
            found.add(joint.name)
            stack.append(joint.child)
    return found


def without_meshes(urdf_xml: str) -> str:
    """The URDF with every visual and collision element that is a mesh removed (its primitive
    shapes kept)."""
    root = ET.fromstring(urdf_xml)
    for link in root.iter("link"):
        for item in [*link.findall("visual"), *link.findall("collision")]:
            if item.find("geometry/mesh") is not None:
                link.remove(item)
    return ET.tostring(root, encoding="unicode")
