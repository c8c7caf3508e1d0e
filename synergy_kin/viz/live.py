"""A live view: a meshcat server on 127.0.0.1 showing the scene, for as long as it is kept up."""

from __future__ import annotations

import time
import webbrowser
from dataclasses import dataclass, field
from typing import Any

import meshcat

from synergy_kin.hands import Hand
from synergy_kin.mapping import Trajectory
from synergy_kin.viz._checks import check_trajectory
from synergy_kin.viz._meshcat_server import server_call, start_server, stop_server
from synergy_kin.viz.scene import SceneInfo, build_scene

__all__ = ["LiveView", "show"]


@dataclass
class LiveView:
    """A running meshcat server showing a scene; close it with :meth:`close` (or ``with``).

    Attributes
    ----------
    url
        The viewer's address (``http://127.0.0.1:PORT/static/``).
    visualizer
        The ``meshcat.Visualizer`` connected to the server (send more to it if you like).
    info
        What :func:`build_scene` loaded.
    """

    url: str
    visualizer: meshcat.Visualizer = field(repr=False)
    info: SceneInfo = field(repr=False)
    _closed: bool = field(default=False, repr=False)

    def close(self) -> None:
        """Stop the server (idempotent)."""
        if not self._closed:
            stop_server(self.visualizer)
            self._closed = True

    @property
    def closed(self) -> bool:
        """Whether :meth:`close` was called."""
        return self._closed

    def serve_forever(self, poll: float = 0.5) -> None:
        """Keep the server up until Ctrl-C (KeyboardInterrupt) or its process ends, then close.

        Returns normally on Ctrl-C, so a command line can exit with status 0.
        """
        proc = getattr(self.visualizer.window, "server_proc", None)
        try:
            while not self._closed and (proc is None or proc.poll() is None):
                time.sleep(poll)
        except KeyboardInterrupt:
            pass
        finally:
            self.close()

    def __enter__(self) -> LiveView:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def show(
    traj: Trajectory,
    human: Hand,
    robot: Hand,
    *,
    open_browser: bool = False,
    **options: Any,
) -> LiveView:
    """Start a meshcat server on 127.0.0.1, load the scene and its animation, return its URL.

    The server is a subprocess that lives until :meth:`LiveView.close` (or the end of this
    Python process). Every browser that opens ``LiveView.url`` gets the whole scene.

    Parameters
    ----------
    traj, human, robot
        As :func:`build_scene`.
    open_browser
        Also open the URL in the default web browser (``webbrowser.open``).
    **options
        Keyword arguments of :func:`build_scene`.

    Returns
    -------
    LiveView
        ``url``, the visualizer, the scene info; ``close()`` stops the server,
        ``serve_forever()`` blocks until Ctrl-C.
    """
    check_trajectory(traj, human, robot)
    vis = start_server()
    try:
        info = server_call("loading the scene", build_scene, vis, traj, human, robot, **options)
    except BaseException:
        stop_server(vis)
        raise
    view = LiveView(url=vis.url(), visualizer=vis, info=info)
    if open_browser:
        webbrowser.open(view.url, new=2)
    return view
