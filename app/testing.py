"""A browser stand-in for headless tests and benchmarks: a raw websocket client that viser counts as a tab.

It speaks viser's subprotocol (`viser-v<version>`), sends the ViewerCameraMessage a real browser sends
first (viser only then calls on_client_connect), and reads (and counts) whatever the server sends.
"""

from __future__ import annotations

import asyncio
import contextlib
import os
import shutil
import socket
import subprocess
import sys
import threading
import time
import urllib.request
from pathlib import Path

import msgspec
import viser
import websockets
from websockets.asyncio.client import connect

from . import viser_adapter

ROOT = Path(__file__).resolve().parent.parent

CAMERA = {
    "type": "ViewerCameraMessage",
    "wxyz": (1.0, 0.0, 0.0, 0.0),
    "position": (3.0, 3.0, 3.0),
    "fov": 1.0,
    "near": 0.01,
    "far": 1000.0,
    "image_height": 720,
    "image_width": 1280,
    "look_at": (0.0, 0.0, 0.0),
    "up_direction": (0.0, 0.0, 1.0),
}


class FakeBrowser:
    """One websocket connection to a viser server on 127.0.0.1:port, run on its own thread."""

    def __init__(self, port: int, host: str = "127.0.0.1", timeout: float = 10.0):
        self.url = f"ws://{host}:{port}"
        self.bytes_received = 0
        self.messages_received = 0
        self._loop = asyncio.new_event_loop()
        self._ready = threading.Event()
        self._error: BaseException | None = None
        self._ws = None
        self._thread = threading.Thread(target=self._run, daemon=True, name="fake-browser")
        self._thread.start()
        if not self._ready.wait(timeout):
            raise TimeoutError(f"could not connect to {self.url}")
        if self._error is not None:
            raise self._error

    def _run(self) -> None:
        asyncio.set_event_loop(self._loop)
        self._loop.run_until_complete(self._main())

    async def _main(self) -> None:
        try:
            self._ws = await connect(
                self.url, subprotocols=[f"viser-v{viser.__version__}"], max_size=None, close_timeout=0.2
            )
            await self._ws.send(msgspec.msgpack.encode(CAMERA))
        except BaseException as exc:  # reported to the constructor
            self._error = exc
            self._ready.set()
            return
        self._ready.set()
        try:
            async for raw in self._ws:
                self.bytes_received += len(raw)
                self.messages_received += 1
        except websockets.exceptions.ConnectionClosed:
            pass

    def send(self, message: dict) -> None:
        """Send one message (a dict with "type") as the browser would."""
        data = msgspec.msgpack.encode(message)
        asyncio.run_coroutine_threadsafe(self._ws.send(data), self._loop).result(5)

    def set_gui(self, handle, value) -> None:
        """Change a GUI input (or click a button with value=True) as the browser's panel would."""
        self.send({"type": "GuiUpdateMessage", "uuid": viser_adapter.gui_uuid(handle), "updates": {"value": value}})

    def close(self) -> None:
        """Close the connection; the reading loop then ends and so does the thread."""
        if self._ws is not None and self._loop.is_running():
            asyncio.run_coroutine_threadsafe(self._ws.close(), self._loop)
        self._thread.join(5)


def open_tab(server: viser.ViserServer, timeout: float = 10.0) -> tuple[FakeBrowser, viser.ClientHandle]:
    """Connect a FakeBrowser and return it with the server's ClientHandle for it (after on_client_connect)."""
    before = set(server.get_clients())
    browser = FakeBrowser(server.get_port())
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        new = set(server.get_clients()) - before
        if new:
            return browser, server.get_clients()[min(new)]
        time.sleep(0.01)
    browser.close()
    raise TimeoutError("the server never counted the fake browser as a client")


def wait_for(predicate, timeout: float = 10.0, interval: float = 0.01):
    """Poll until predicate() is truthy; return its value (raise TimeoutError otherwise)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(interval)
    raise TimeoutError("condition not met in time")


# -- the app as a subprocess, as a user starts it (the browser test and the app benchmark) --------------------
def app_command(*args: str) -> list[str]:
    """`screwlab ARGS` as a user types it, or `python3 -m app.cli ARGS` when the console script is absent."""
    exe = shutil.which("screwlab")
    return [exe, *args] if exe else [sys.executable, "-m", "screwlab.cli", *args]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@contextlib.contextmanager
def serving(*args: str, timeout: float = 120):
    """Run `screwlab ARGS --port P` as a user would (output to a log file) until its page answers on
    127.0.0.1:P; yield (url, process); stop it."""
    port = free_port()
    log = open(os.path.join(os.environ.get("TMPDIR", "/tmp"), f"screwlab_app_{port}.log"), "w+")  # noqa: SIM115
    proc = subprocess.Popen(
        [*app_command(*args), "--port", str(port)],
        cwd=ROOT,
        stdout=log,
        stderr=subprocess.STDOUT,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
    )
    url = f"http://127.0.0.1:{port}/"
    try:
        deadline = time.monotonic() + timeout
        while True:
            if proc.poll() is not None:
                log.seek(0)
                raise RuntimeError(f"`screwlab {' '.join(args)}` exited with {proc.returncode}:\n{log.read()[-3000:]}")
            try:
                with urllib.request.urlopen(url, timeout=2) as r:
                    if r.status == 200:
                        break
            except OSError:
                pass
            if time.monotonic() > deadline:
                raise RuntimeError(f"`screwlab {' '.join(args)}` did not answer on {url} within {timeout:.0f} s")
            time.sleep(0.3)
        yield url, proc
    finally:
        proc.terminate()
        try:
            proc.wait(15)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(15)
        log.close()
