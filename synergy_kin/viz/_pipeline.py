"""Commands to a meshcat server without waiting for each reply: what lets a live view keep up
with a camera.

meshcat's own window sends a command and waits for the server's "ok" before the next one (a zmq
REQ socket): about 240 us a command on the test machine, 17 ms for the 70-odd commands of one
pose of a hand and a skeleton. :class:`_Pipeline` sends them all on a zmq DEALER socket of its
own to the same server (whose REP socket answers each in turn) and collects the answers later,
so that the caller returns as soon as the commands are packed; the server works through them in
its own process. A caller that finds answers still outstanding knows that the server has not
caught up, and skips a frame rather than queue it (:class:`~synergy_kin.viz.LiveRetargetView`).

Most of an update is ``set_transform`` commands, and meshcat's pure-Python msgpack packs one in
about 60 us; :func:`transform_message` writes the same message (the matrix as 32-bit floats,
which meshcat's viewer reads as it reads 64-bit ones) in a few.

A visualizer without a server (a test's recording window) gets :class:`_Direct`, which hands
each command to the window as it comes.
"""

from __future__ import annotations

import contextlib
import time
from typing import Any, Protocol

import meshcat
import numpy as np
import umsgpack
import zmq
from meshcat.commands import SetTransform
from meshcat.path import Path

from synergy_kin.errors import SynergyKinError
from synergy_kin.viz._meshcat_server import SERVER_TIMEOUT_MS

__all__ = ["Sender", "sender_for", "transform_message"]

# msgpack of a float32 (0xca, then 4 bytes big-endian) for each of a matrix's 16 numbers
_FLOAT32_ITEM = np.dtype([("tag", "u1"), ("value", ">f4")])


def _msgpack_str(text: str) -> bytes:
    raw = text.encode()
    if len(raw) < 32:
        return bytes([0xA0 | len(raw)]) + raw
    if len(raw) < 256:
        return b"\xd9" + bytes([len(raw)]) + raw
    return b"\xda" + len(raw).to_bytes(2, "big") + raw


def transform_message(path: str, matrix: np.ndarray) -> bytes:
    """The msgpack of meshcat's ``set_transform`` of ``path`` to the 4 x 4 ``matrix``, as
    ``umsgpack.packb(SetTransform(matrix, path).lower())`` packs it but for the matrix's
    numbers, which are 32-bit floats (column-major, as three.js reads it)."""
    items = np.empty(16, dtype=_FLOAT32_ITEM)
    items["tag"] = 0xCA
    items["value"] = np.asarray(matrix, dtype=float).T.reshape(16)
    return b"".join(
        (
            b"\x83", _msgpack_str("type"), _msgpack_str("set_transform"),
            _msgpack_str("path"), _msgpack_str(path),
            _msgpack_str("matrix"), b"\xdc\x00\x10", items.tobytes(),
        )
    )  # fmt: skip


class Sender(Protocol):
    def send(self, command: Any) -> None: ...
    def transform(self, path: Path, matrix: np.ndarray) -> None: ...
    def outstanding(self) -> int: ...
    def flush(self) -> None: ...
    def close(self) -> None: ...


class _Direct:
    """Each command handed to the visualizer's window at once (it answers before returning)."""

    def __init__(self, vis: meshcat.Visualizer) -> None:
        self.window = vis.window

    def send(self, command: Any) -> None:
        self.window.send(command)

    def transform(self, path: Path, matrix: np.ndarray) -> None:
        self.window.send(SetTransform(matrix, path))

    def outstanding(self) -> int:
        return 0

    def flush(self) -> None:
        pass

    def close(self) -> None:
        pass


class _Pipeline:
    """Commands sent to the meshcat server at ``zmq_url`` without waiting; answers collected by
    :meth:`outstanding` (without waiting) and :meth:`flush` (waiting)."""

    def __init__(self, zmq_url: str) -> None:
        self.socket: zmq.Socket[bytes] = zmq.Context.instance().socket(zmq.DEALER)
        self.socket.setsockopt(zmq.LINGER, 0)
        self.socket.setsockopt(zmq.SNDTIMEO, SERVER_TIMEOUT_MS)
        self.socket.connect(zmq_url)
        self._pending = 0
        self._since = 0.0  # when the oldest unanswered command was sent [s, monotonic]

    def send(self, command: Any) -> None:
        """Pack and send ``command`` (a meshcat command: ``lower()`` gives its message)."""
        data = command.lower()
        self._send(data["type"], data["path"], umsgpack.packb(data))

    def transform(self, path: Path, matrix: np.ndarray) -> None:
        """Send ``set_transform`` of the node at ``path`` to the 4 x 4 ``matrix``."""
        text = path.lower()
        self._send("set_transform", text, transform_message(text, matrix))

    def _send(self, kind: str, path: str, message: bytes) -> None:
        # a DEALER talking to a REP: an empty delimiter frame, then meshcat's three frames
        frames = [b"", kind.encode(), path.encode(), message]
        try:
            self.socket.send_multipart(frames)
        except zmq.Again:
            raise SynergyKinError(
                f"the meshcat server took no command within {SERVER_TIMEOUT_MS // 1000} s; "
                "start the view again"
            ) from None
        if self._pending == 0:
            self._since = time.monotonic()
        self._pending += 1

    def _receive(self, flags: int) -> bool:
        try:
            self.socket.recv_multipart(flags)
        except zmq.Again:
            return False
        self._pending -= 1
        self._since = time.monotonic()
        return True

    def outstanding(self) -> int:
        """The commands not answered yet, after taking every answer already there.

        Raises
        ------
        SynergyKinError
            Nothing was answered for :data:`SERVER_TIMEOUT_MS`.
        """
        while self._pending and self._receive(zmq.NOBLOCK):
            pass
        if self._pending and time.monotonic() - self._since > SERVER_TIMEOUT_MS / 1000:
            raise SynergyKinError(
                f"the meshcat server answered nothing for {SERVER_TIMEOUT_MS // 1000} s; "
                "start the view again"
            )
        return self._pending

    def flush(self) -> None:
        """Wait until every command is answered (raises as :meth:`outstanding`)."""
        while self.outstanding():
            if self.socket.poll(100, zmq.POLLIN):
                self._receive(zmq.NOBLOCK)

    def close(self) -> None:
        with contextlib.suppress(Exception):
            self.socket.close(linger=0)


def sender_for(vis: meshcat.Visualizer) -> Sender:
    """A pipeline to the visualizer's server, or :class:`_Direct` for a window without one."""
    url = getattr(vis.window, "zmq_url", None)
    return _Pipeline(url) if isinstance(url, str) else _Direct(vis)
