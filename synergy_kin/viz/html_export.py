"""The scene as one self-contained HTML file that opens from ``file://`` (no server, no network)."""

from __future__ import annotations

import html
from collections.abc import Callable
from pathlib import Path
from typing import Any

from synergy_kin._version import __version__
from synergy_kin.hands import Hand
from synergy_kin.io import FileKind, file_head, prepare_output_file, write_atomic
from synergy_kin.mapping import Trajectory
from synergy_kin.viz._checks import check_trajectory
from synergy_kin.viz._meshcat_server import server_call, start_server, stop_server
from synergy_kin.viz.scene import build_scene

__all__ = ["export_html", "HTML_VIEW"]

# Written into every page's <head>: what tells an earlier view (which may be overwritten) from a
# file of the user's (which may not).
_GENERATOR = '<meta name="generator" content="synergy_kin'


def _is_view(path: Path) -> bool:
    return _GENERATOR.encode() in file_head(path)


#: The kind of file :func:`export_html` and :func:`~synergy_kin.viz.export_retarget_html` write:
#: an existing file is overwritten only when its head holds ``<meta name="generator"
#: content="synergy_kin ...">``, or with ``force``.
HTML_VIEW = FileKind(
    "HTML view",
    'a view is recognised by its <meta name="generator" content="synergy_kin ..."> tag',
    _is_view,
)


def _title(traj: Trajectory, human: Hand, robot: Hand) -> str:
    """The page title: both hands and the mapping method."""
    method = traj.meta.get("method", "")
    return f"synergy_kin: {human.name} -> {robot.name}" + (f" ({method})" if method else "")


def export_html(
    traj: Trajectory,
    human: Hand,
    robot: Hand,
    path: str | Path,
    *,
    force: bool = False,
    **options: Any,
) -> Path:
    """Write the scene and its animation as one self-contained HTML file.

    The page embeds meshcat's viewer (JavaScript) and every mesh and command of the scene; it
    needs no server and no network and opens from ``file://``. A temporary meshcat server on
    127.0.0.1 is started to assemble it (``Visualizer.static_html()``) and stopped again. The
    file is written to a temporary sibling and renamed, so a failure leaves no partial file. The
    page carries ``<meta name="generator" content="synergy_kin VERSION">``, by which a later
    export recognises it (:data:`HTML_VIEW`).

    Parameters
    ----------
    traj, human, robot
        As :func:`build_scene`.
    path
        The HTML file to write; missing parent directories are created. An existing file is
        replaced only when it is an earlier view (:data:`HTML_VIEW`), or with ``force``.
    force
        Overwrite an existing file that is not an earlier view.
    **options
        Keyword arguments of :func:`build_scene` (``spacing``, ``max_frames``, ``speed``,
        ``loop``, ``play``, ``human_color``, ``robot_color``, ``point_radius``).

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    OutputError
        ``path`` is a directory, a file that is not an earlier view (without ``force``), or its
        directory cannot be created or written.
    HandError, ConfigurationError
        As :func:`build_scene`.
    """
    path = prepare_output_file(path, HTML_VIEW, force=force)
    check_trajectory(traj, human, robot)  # before a server is started for nothing
    title = _title(traj, human, robot)
    return write_page(path, title, force, build_scene, traj, human, robot, **options)


def write_page(
    path: Path,
    title: str,
    force: bool,
    build: Any,
    *args: Any,
    overlay: Callable[[Any], str] | None = None,
    **options: Any,
) -> Path:
    """Load a scene with ``build(vis, *args, **options)`` into a temporary meshcat server, take
    its static page, titled ``title`` and marked as synergy_kin's, and write it to ``path``
    atomically (the caller has checked ``path`` and the inputs: the server costs seconds to
    start). ``overlay(info)``, given what ``build`` returned, is HTML put at the end of the
    page's body, after the viewer's scripts (so that its own scripts find ``viewer``)."""
    vis = start_server()
    try:
        info = server_call("loading the scene", build, vis, *args, **options)
        page = server_call("exporting the scene", vis.static_html)
    finally:
        stop_server(vis)
    head = f'<title>{html.escape(title)}</title> {_GENERATOR} {html.escape(__version__)}">'
    page = page.replace("<title>MeshCat</title>", head, 1)
    if overlay is not None:
        end = page.rindex("</body>")
        page = page[:end] + overlay(info) + page[end:]
    write_atomic(path, page, HTML_VIEW, force=force)
    return path
