"""A browser stand-in for headless tests and benchmarks: a raw websocket client that viser counts as a tab.

It speaks viser's subprotocol (`viser-v<version>`), sends the ViewerCameraMessage a real browser sends
first (viser only then calls on_client_connect), reads (and counts) whatever the server sends, keeps the
GUI it was sent (`gui`, `find`) and the notifications, and answers localStorage requests from `storage`
(a dict shared by the FakeBrowsers that stand for tabs of one browser; None for a browser whose storage
is blocked). With record=True it also keeps the GUI, notification and file-transfer messages in order
(`messages`), for tests that read exactly what a tab was told; `origin`, `headers` and `address` shape its
handshake as a page from some site would, and `upload` sends a file as the panel's upload button does.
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
import zstandard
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


def decode_frame(frame: bytes) -> tuple[dict, list[memoryview]]:
    """One server frame -> (its msgpack payload, its binary buffers).

    A frame is [8 B msgpack size][8 B compressed size][zstd msgpack][binary buffers, 8-byte aligned]."""
    inner_len = int.from_bytes(frame[:8], "little")
    comp_len = int.from_bytes(frame[8:16], "little")
    payload = msgspec.msgpack.decode(
        zstandard.ZstdDecompressor().decompress(frame[16 : 16 + comp_len], max_output_size=inner_len)
    )
    buffers, offset, view = [], 16 + comp_len, memoryview(frame)
    for n in payload["binaryBufferLengths"]:
        offset += (8 - offset % 8) % 8
        buffers.append(view[offset : offset + n])
        offset += n
    return payload, buffers


_NO_STORAGE = "The operation is insecure."  # what a browser with blocked storage answers
KEPT = ("Gui", "Notification", "RemoveNotification", "FileTransfer")  # what a recording FakeBrowser keeps


class FakeBrowser:
    """One websocket connection to a viser server on 127.0.0.1:port, run on its own thread.

    origin / headers: what the handshake sends (a real browser always sends its page's Origin); address: the
    IP to connect to when `host` is a name (as a browser does once a name resolves to this machine)."""

    def __init__(
        self,
        port: int,
        host: str = "127.0.0.1",
        timeout: float = 10.0,
        storage: dict[str, str] | None = ...,
        answer_storage: bool = True,
        record: bool = False,
        origin: str | None = None,
        headers: dict | None = None,
        address: str | None = None,
    ):
        self.url = f"ws://{host}:{port}"
        self.origin, self.headers, self.address, self.record = origin, dict(headers or {}), address, record
        self.messages: list[dict] = []  # with record=True: the GUI, notification and transfer messages, in order
        self.closed = threading.Event()
        self.storage: dict[str, str] | None = {} if storage is ... else storage
        self.answer_storage = answer_storage  # False: a browser that never answers a localStorage request
        self.gui: dict[str, dict] = {}  # uuid -> {"type", "label", "value", "container", "props"}
        self.notifications: list[dict] = []
        self._gui_lock = threading.Lock()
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
                self.url,
                subprotocols=[f"viser-v{viser.__version__}"],
                max_size=None,
                close_timeout=0.2,
                origin=self.origin,
                additional_headers=self.headers or None,
                **({"host": self.address} if self.address else {}),
            )
            await self._ws.send(msgspec.msgpack.encode(CAMERA))
        except BaseException as exc:  # reported to the constructor
            self._error = exc
            self._ready.set()
            self.closed.set()
            return
        self._ready.set()
        try:
            async for raw in self._ws:
                self.bytes_received += len(raw)
                self.messages_received += 1
                for m in decode_frame(raw)[0]["messages"]:
                    await self._apply(m)
                    if self.record and str(m.get("type", "")).startswith(KEPT):
                        self.messages.append(m)
        except websockets.exceptions.ConnectionClosed:
            pass
        finally:
            self.closed.set()

    @property
    def close_code(self) -> int | None:
        """The close code the server sent, once the connection is closed."""
        return None if self._ws is None else self._ws.close_code

    async def _apply(self, m: dict) -> None:
        t = m["type"]
        if t == "LocalStorageGetItemRequestMessage" and self.answer_storage:
            value, error = (None, _NO_STORAGE) if self.storage is None else (self.storage.get(m["key"]), None)
            reply = {"type": "LocalStorageGetItemResponseMessage", "value": value, "error": error}
            await self._ws.send(msgspec.msgpack.encode({**reply, "request_uuid": m["request_uuid"]}))
        elif t == "LocalStorageSetItemMessage" and self.storage is not None:
            self.storage[m["key"]] = m["value"]
        elif t == "LocalStorageRemoveItemMessage" and self.storage is not None:
            self.storage.pop(m["key"], None)
        elif t == "NotificationShowMessage":
            self.notifications.append(dict(m["props"]))
        with self._gui_lock:
            if t.startswith("Gui") and "props" in m and "uuid" in m:
                props = dict(m["props"])
                self.gui[m["uuid"]] = {
                    "type": t,
                    "label": props.get("label") or "",
                    "value": m.get("value"),
                    "container": m.get("container_uuid"),
                    "props": props,
                }
            elif t == "GuiUpdateMessage" and m["uuid"] in self.gui:
                entry = self.gui[m["uuid"]]
                for k, v in m["updates"].items():
                    if k == "value":
                        entry["value"] = v
                    else:
                        entry["props"][k] = v
                        if k == "label":
                            entry["label"] = v
            elif t == "GuiRemoveMessage":
                self.gui.pop(m["uuid"], None)

    def find(self, kind: str, label: str = "", exact: bool = False, inside: str | None = None) -> list[dict]:
        """The GUI elements of a kind ("button", "text", "markdown", "folder", ...) whose label contains (or,
        exact, is) `label`, in panel order, optionally only those inside the container of uuid `inside` (at
        any depth); each a dict with "uuid", "label", "value", "container", "props"."""
        want = f"Gui{kind.capitalize()}Message"
        with self._gui_lock:
            gui = dict(self.gui)

        def within(e) -> bool:
            c = e["container"]
            while c is not None and c != inside:
                c = gui[c]["container"] if c in gui else None
            return c == inside

        items = [{"uuid": u, **e} for u, e in gui.items() if e["type"] == want]
        items = [e for e in items if (e["label"] == label if exact else label in e["label"])]
        if inside is not None:
            items = [e for e in items if within(e)]
        return sorted(items, key=lambda e: e["props"].get("order", 0))

    def markdown(self, inside: str | None = None) -> list[str]:
        """The content of every markdown element shown (inside a container), in panel order."""
        return [e["props"].get("_markdown", "") for e in self.find("markdown", inside=inside)]

    def set_value(self, uuid: str, value) -> None:
        """Change a GUI input (or click a button with value=True), by uuid, as the browser's panel would."""
        self.send({"type": "GuiUpdateMessage", "uuid": uuid, "updates": {"value": value}})

    def send(self, message: dict) -> None:
        """Send one message (a dict with "type") as the browser would."""
        data = msgspec.msgpack.encode(message)
        asyncio.run_coroutine_threadsafe(self._ws.send(data), self._loop).result(5)

    def set_gui(self, handle, value) -> None:
        """Change a GUI input (or click a button with value=True) as the browser's panel would. `handle` is a
        server-side GUI handle or the uuid of a control."""
        uuid = handle if isinstance(handle, str) else viser_adapter.gui_uuid(handle)
        self.send({"type": "GuiUpdateMessage", "uuid": uuid, "updates": {"value": value}})

    def control(self, label: str, timeout: float = 30.0) -> dict:
        """The GUI element labelled exactly `label` ("uuid", "type", "label", "value", "container", "props"),
        waiting up to `timeout` s for it to arrive."""

        def found():
            with self._gui_lock:
                return next(({"uuid": u, **e} for u, e in self.gui.items() if e["label"] == label), None)

        try:
            return wait_for(found, timeout=timeout)
        except TimeoutError:
            raise KeyError(f"no control labelled {label!r} among {len(self.gui)} GUI elements") from None

    def notes(self) -> list[tuple[str, str]]:
        """(title, body) of every notification shown to this tab."""
        return [(n.get("title", ""), n.get("body", "")) for n in list(self.notifications)]

    def upload(self, uuid: str, name: str, content: bytes, size: int | None = None, part: int = 512 * 1024) -> str:
        """Send a file to an upload button as viser's panel does (FileTransferStartUpload, then its parts);
        `size` is the size declared at the start (default: the real one). Returns the transfer id."""
        import uuid as uuid_module

        transfer = str(uuid_module.uuid4())
        parts = [content[i : i + part] for i in range(0, len(content), part)]
        start = {"source_component_uuid": uuid, "transfer_uuid": transfer, "filename": name}
        self.send(
            {
                "type": "FileTransferStartUpload",
                **start,
                "mime_type": "application/octet-stream",
                "part_count": len(parts),
                "size_bytes": len(content) if size is None else int(size),
            }
        )
        for i, chunk in enumerate(parts):
            if self.closed.is_set():
                break
            message = {"type": "FileTransferPart", "transfer_uuid": transfer, "part_index": i, "content": chunk}
            self.send({**message, "source_component_uuid": uuid})
        return transfer

    def close(self) -> None:
        """Close the connection; the reading loop then ends and so does the thread."""
        if self._ws is not None and self._loop.is_running():
            asyncio.run_coroutine_threadsafe(self._ws.close(), self._loop)
        self._thread.join(5)


def open_tab(
    server: viser.ViserServer, timeout: float = 10.0, storage: dict[str, str] | None = ..., **browser_options
) -> tuple[FakeBrowser, viser.ClientHandle]:
    """Connect a FakeBrowser (with `storage` and other options, see FakeBrowser) and return it with the
    server's ClientHandle for it (after on_client_connect)."""
    before = set(server.get_clients())
    browser = FakeBrowser(server.get_port(), storage=storage, **browser_options)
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
    """`screwlab ARGS` as a user types it: the console script installed beside this Python (a `screwlab`
    elsewhere on PATH may be another installation), or `python -m screwlab.cli ARGS` when there is none."""
    beside = Path(sys.executable).parent / "screwlab"
    exe = str(beside) if beside.exists() else shutil.which("screwlab")
    return [exe, *args] if exe else [sys.executable, "-m", "screwlab.cli", *args]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _limit_memory(limit: int):
    def apply() -> None:
        import resource

        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))

    return apply


@contextlib.contextmanager
def serving(*args: str, timeout: float = 120, memory: int | None = None):
    """Run `screwlab ARGS --port P` as a user would (output to a log file) until its page answers on
    127.0.0.1:P; yield (url, process); stop it. memory: a limit (bytes of address space) for the process."""
    port = free_port()
    log = open(os.path.join(os.environ.get("TMPDIR", "/tmp"), f"screwlab_app_{port}.log"), "w+")  # noqa: SIM115
    proc = subprocess.Popen(
        [*app_command(*args), "--port", str(port)],
        cwd=ROOT,
        stdout=log,
        stderr=subprocess.STDOUT,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
        preexec_fn=_limit_memory(memory) if memory else None,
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
