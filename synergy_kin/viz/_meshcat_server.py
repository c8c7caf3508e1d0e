"""The meshcat server process behind :func:`~synergy_kin.viz.export_html` and
:func:`~synergy_kin.viz.show`: start it on 127.0.0.1, call it with a deadline, stop it."""

from __future__ import annotations

import contextlib
import io
from collections.abc import Iterator
from typing import Any

import meshcat
import zmq

from synergy_kin.errors import SynergyKinError

__all__ = ["SERVER_TIMEOUT_MS", "server_call", "start_server", "stop_server"]

SERVER_TIMEOUT_MS = 60_000


@contextlib.contextmanager
def _quiet() -> Iterator[None]:
    """Silence meshcat's prints (it announces its URL on stdout)."""
    with contextlib.redirect_stdout(io.StringIO()):
        yield


def start_server() -> meshcat.Visualizer:
    """A meshcat.Visualizer with its own zmq + web server on 127.0.0.1 (a subprocess)."""
    try:
        with _quiet():
            vis = meshcat.Visualizer()
    except (RuntimeError, OSError, zmq.ZMQError) as exc:
        msg = " ".join(str(exc).split())
        raise SynergyKinError(
            f"cannot start the meshcat server ({msg}); check that ports 6000+ and 7000+ on "
            "127.0.0.1 are free"
        ) from None
    # A server that stops answering must not hang the caller forever.
    sock = vis.window.zmq_socket
    sock.setsockopt(zmq.RCVTIMEO, SERVER_TIMEOUT_MS)
    sock.setsockopt(zmq.SNDTIMEO, SERVER_TIMEOUT_MS)
    sock.setsockopt(zmq.LINGER, 0)
    return vis


def stop_server(vis: meshcat.Visualizer) -> None:
    """Close the socket, kill the server process and close its pipes (never raises)."""
    window = vis.window
    with contextlib.suppress(Exception):
        window.zmq_socket.close(linger=0)
    proc = getattr(window, "server_proc", None)
    if proc is not None and proc.poll() is None:
        proc.kill()
        with contextlib.suppress(Exception):
            proc.wait(timeout=10)
    if proc is not None:
        for stream in (proc.stdout, proc.stderr):
            with contextlib.suppress(Exception):
                stream.close()


def server_call(what: str, fn: Any, *args: Any, **kwargs: Any) -> Any:
    """``fn(*args, **kwargs)``, a server timeout turned into a one-line SynergyKinError that
    says ``what`` was being done."""
    try:
        return fn(*args, **kwargs)
    except zmq.Again:
        raise SynergyKinError(
            f"the meshcat server did not answer while {what} within "
            f"{SERVER_TIMEOUT_MS // 1000} s; try again"
        ) from None
