"""Headless Chromium for the browser tests: page screenshots over the DevTools protocol.

Chromium is driven through ``--remote-debugging-pipe`` (JSON messages separated by NUL bytes on
file descriptors 3 and 4), so no Python package beyond the standard library is needed. Every wait
has a deadline, and the browser process is killed when the :class:`Chromium` context ends.
"""

from __future__ import annotations

import base64
import fcntl
import json
import os
import select
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from typing import Any

__all__ = ["CHROMIUM_FLAGS", "Chromium", "PageShot", "chromium_path", "meshcat_ready_js"]

#: Flags that make Chromium render WebGL headless on this kind of machine (software GL).
CHROMIUM_FLAGS = (
    "--headless",
    "--no-sandbox",
    "--enable-unsafe-swiftshader",
    "--use-angle=swiftshader",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--no-first-run",
    "--no-default-browser-check",
    "--mute-audio",
    "--hide-scrollbars",
)


_TRAMPOLINE = (
    "import os, sys; r, w = int(sys.argv[1]), int(sys.argv[2]); os.dup2(r, 3); os.dup2(w, 4); "
    "os.close(r); os.close(w); os.execv(sys.argv[3], sys.argv[3:])"
)


def chromium_path() -> str | None:
    """The Chromium executable on PATH (``chromium``, as Debian names it), or None."""
    return shutil.which("chromium")


def meshcat_ready_js(min_meshes: int) -> str:
    """A JS expression: true once the meshcat viewer holds ``min_meshes`` meshes and an
    animation (works for the static HTML export and for the live server's page alike)."""
    return (
        "(() => { if (typeof viewer === 'undefined' || !viewer.scene) return false;"
        " let n = 0; viewer.scene.traverse(o => { if (o.isMesh) n++; });"
        f" return n >= {int(min_meshes)} && viewer.animator.actions.length > 0; }})()"
    )


@dataclass
class PageShot:
    """A screenshot and what the page did while loading."""

    png: bytes
    requests: list[str] = field(default_factory=list)  # URLs the page requested
    exceptions: list[str] = field(default_factory=list)  # uncaught JS exceptions
    seconds: float = 0.0  # time from navigation to screenshot
    value: Any = None  # what read_js evaluated to, just before the screenshot


class _Timeout(AssertionError):
    pass


class Chromium:
    """A headless Chromium process driven over the DevTools pipe; use as a context manager.

    Parameters
    ----------
    binary
        The Chromium executable.
    timeout
        Seconds allowed for the whole session (start, load, screenshot).
    """

    def __init__(self, binary: str, timeout: float = 60.0) -> None:
        self.binary = binary
        self.deadline = time.monotonic() + timeout
        self.profile = tempfile.mkdtemp(prefix="synergy-kin-chromium-")
        self._id = 0
        self._buf = b""
        self._events: list[dict[str, Any]] = []
        to_child_r, self._to_child = os.pipe()
        self._from_child, from_child_w = os.pipe()
        # Chromium reads commands on fd 3 and writes replies on fd 4. The pipe ends are moved
        # above 9, and a small Python trampoline puts them on 3 and 4 and execs Chromium (no
        # preexec_fn in this multi-threaded process; /bin/sh cannot name fds above 9).
        hi_r = fcntl.fcntl(to_child_r, fcntl.F_DUPFD_CLOEXEC, 10)
        hi_w = fcntl.fcntl(from_child_w, fcntl.F_DUPFD_CLOEXEC, 10)
        os.close(to_child_r)
        os.close(from_child_w)
        args = [
            binary,
            *CHROMIUM_FLAGS,
            f"--user-data-dir={self.profile}",
            "--remote-debugging-pipe",
            "about:blank",
        ]
        self.proc = subprocess.Popen(
            [sys.executable, "-c", _TRAMPOLINE, str(hi_r), str(hi_w), *args],
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            pass_fds=(hi_r, hi_w),
        )
        os.close(hi_r)
        os.close(hi_w)

    # ------------------------------------------------------------------------------ protocol
    def _remaining(self) -> float:
        left = self.deadline - time.monotonic()
        if left <= 0:
            raise _Timeout("Chromium did not finish within its time limit")
        return left

    def _read_message(self) -> dict[str, Any]:
        while b"\0" not in self._buf:
            ready, _, _ = select.select([self._from_child], [], [], min(self._remaining(), 1.0))
            if not ready:
                if self.proc.poll() is not None:
                    raise AssertionError(f"Chromium exited with code {self.proc.returncode}")
                continue
            chunk = os.read(self._from_child, 1 << 20)
            if not chunk:
                raise AssertionError("Chromium closed the DevTools pipe")
            self._buf += chunk
        raw, self._buf = self._buf.split(b"\0", 1)
        return json.loads(raw)

    def send(self, method: str, params: dict | None = None, session: str | None = None) -> dict:
        """Send a DevTools command and return its result (events seen meanwhile are kept)."""
        self._id += 1
        msg: dict[str, Any] = {"id": self._id, "method": method, "params": params or {}}
        if session is not None:
            msg["sessionId"] = session
        os.write(self._to_child, json.dumps(msg).encode() + b"\0")
        while True:
            reply = self._read_message()
            if reply.get("id") == self._id:
                if "error" in reply:
                    raise AssertionError(f"DevTools {method} failed: {reply['error']}")
                return reply.get("result", {})
            self._events.append(reply)

    def wait_event(self, method: str, session: str) -> dict:
        """Wait for an event of ``method`` in ``session``; returns its params."""
        while True:
            for i, ev in enumerate(self._events):
                if ev.get("method") == method and ev.get("sessionId") == session:
                    return self._events.pop(i).get("params", {})
            self._events.append(self._read_message())

    def _drain(self, method: str, session: str) -> list[dict]:
        out = [
            e for e in self._events if e.get("method") == method and e.get("sessionId") == session
        ]
        self._events = [e for e in self._events if e not in out]
        return [e.get("params", {}) for e in out]

    # ------------------------------------------------------------------------------- pages
    def screenshot(
        self,
        url: str,
        *,
        width: int = 1200,
        height: int = 800,
        ready_js: str = "true",
        script: str | None = None,
        settle: float = 0.5,
        read_js: str | None = None,
    ) -> PageShot:
        """Open ``url`` in a new tab, wait until ``ready_js`` is true, and screenshot it.

        Parameters
        ----------
        url
            The page (``file://`` or ``http://127.0.0.1:...``).
        width, height
            Viewport size [px].
        ready_js
            A JS expression polled until it evaluates to true.
        script
            JS run once the page is ready (e.g. to pause and seek an animation).
        settle
            Seconds to let the page render after it is ready.
        read_js
            A JS expression evaluated (by value; a promise is awaited) after the page has
            rendered, just before the screenshot: its value is :attr:`PageShot.value`.
        """
        start = time.monotonic()
        target = self.send("Target.createTarget", {"url": "about:blank"})["targetId"]
        sid = self.send("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        for domain in ("Page", "Runtime", "Network"):
            self.send(f"{domain}.enable", session=sid)
        self.send(
            "Emulation.setDeviceMetricsOverride",
            {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": False},
            session=sid,
        )
        self.send("Page.navigate", {"url": url}, session=sid)
        self.wait_event("Page.loadEventFired", sid)
        while True:
            res = self.send(
                "Runtime.evaluate", {"expression": ready_js, "returnByValue": True}, session=sid
            )
            if res.get("result", {}).get("value") is True:
                break
            self._remaining()
            time.sleep(0.2)
        if script is not None:
            self.send("Runtime.evaluate", {"expression": script}, session=sid)
        time.sleep(settle)
        self.send(
            "Runtime.evaluate",
            {
                "expression": "new Promise(r => requestAnimationFrame(() => "
                "requestAnimationFrame(() => r(true))))",
                "awaitPromise": True,
            },
            session=sid,
        )
        value = None
        if read_js is not None:
            res = self.send(
                "Runtime.evaluate",
                {"expression": read_js, "returnByValue": True, "awaitPromise": True},
                session=sid,
            )
            value = res.get("result", {}).get("value")
        data = self.send("Page.captureScreenshot", {"format": "png"}, session=sid)["data"]
        requests = [p["request"]["url"] for p in self._drain("Network.requestWillBeSent", sid)]
        exceptions = [
            p.get("exceptionDetails", {}).get("text", "")
            + " "
            + str(p.get("exceptionDetails", {}).get("exception", {}).get("description", ""))
            for p in self._drain("Runtime.exceptionThrown", sid)
        ]
        self.send("Target.closeTarget", {"targetId": target})
        return PageShot(
            base64.b64decode(data), requests, exceptions, time.monotonic() - start, value
        )

    # ----------------------------------------------------------------------------- lifetime
    def close(self) -> None:
        """Kill the browser and remove its profile directory."""
        if self.proc.poll() is None:
            self.proc.kill()
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            pass
        for fd in (self._to_child, self._from_child):
            try:
                os.close(fd)
            except OSError:
                pass
        shutil.rmtree(self.profile, ignore_errors=True)

    def __enter__(self) -> Chromium:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
