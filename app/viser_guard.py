"""The hooks into viser 1.1.1's private parts that hardening needs (to be folded into screwlab.viser_adapter,
the one module allowed to touch viser's privates). Three places, nothing else:

- the websocket handshake (`install_origin_check`): viser serves its websocket with `websockets.serve` and no
  Origin check, so a page on another site could drive the app. The `websockets.asyncio.server.Server` is found
  through the task viser's server thread runs (its coroutine's local `serve_future`), and its `process_request`
  is wrapped: a handshake whose Origin is foreign is answered 403, and every accepted connection gets a smaller
  largest-message size (viser allows 50 MB).
- incoming GUI updates (`guard_gui`): viser stores whatever a GuiUpdateMessage says, for any attribute of the
  control's state (value, bounds, callbacks). The handler viser registered for GuiUpdateMessage on a GuiApi is
  replaced by one that lets through only {"value": v} with v accepted by screwlab.controls.checked, stored as
  the control's own type; anything else is refused (`on_refused` tells the tab, the tab's control is set back).
- incoming uploads (same function): viser buffers every part of a transfer until the declared part count is
  reached. The start of a transfer whose declared size is over the limit is refused before any part is kept,
  and a transfer whose parts run past its declared size (or the limit) is dropped as soon as they do.

`origin_allowed` is the Origin policy alone (no viser in it).
"""

from __future__ import annotations

import asyncio
import http
import ipaddress
import logging
import socket
from collections.abc import Callable
from urllib.parse import urlsplit

import viser
import websockets
from viser import _messages

from .controls import Refused, checked

log = logging.getLogger("screwlab")

MAX_MESSAGE = 2 * 1024 * 1024  # bytes: the largest websocket message a tab may send (an upload part is 512 KB)
MAX_UPLOAD_NAME = 1000  # characters of an uploaded file's name as the browser sends it
LOOPBACK_NAMES = frozenset({"localhost", "localhost.localdomain", "ip6-localhost"})


# -- the Origin of a websocket handshake -------------------------------------------------------------------------
def _split_host(host: str) -> tuple[str, int | None]:
    """('name or address', port) of a Host header value such as 'a:80' or '[::1]:8080'."""
    parts = urlsplit(f"//{host}")
    try:
        return (parts.hostname or "").lower(), parts.port
    except ValueError:
        return "", None


def _is_address(name: str) -> bool:
    try:
        ipaddress.ip_address(name)
        return True
    except ValueError:
        return False


def _is_loopback(name: str) -> bool:
    try:
        return ipaddress.ip_address(name).is_loopback
    except ValueError:
        return name in LOOPBACK_NAMES


def origin_allowed(origin: str | None, host: str | None, port: int, names=frozenset()) -> bool:
    """May a browser whose page has `origin` use this server (listening on `port`, reached as `host`)?

    No Origin: not a browser (a browser always sends one on a websocket), allowed. Otherwise the page must be
    this server's own (http or https, the Host the browser connected to, the server's port; any loopback name
    or address stands for any other), and that host must be an IP address, a loopback name or one of `names`
    (this machine's names): a foreign name that resolves here (DNS rebinding) is refused, and so are other
    sites, other ports and opaque origins ("null")."""
    if origin is None:
        return True
    try:
        o = urlsplit(origin)
        o_port = o.port or {"http": 80, "https": 443}.get(o.scheme)
    except ValueError:
        return False
    if o.scheme not in ("http", "https") or not o.hostname or o.username or o.password or o.path not in ("", "/"):
        return False
    o_host = o.hostname.lower()
    h_host, h_port = _split_host(host or "")
    h_port = h_port or o_port
    same_host = o_host == h_host or (_is_loopback(o_host) and _is_loopback(h_host))
    if not same_host or o_port != h_port or o_port != port:
        return False
    return _is_address(o_host) or o_host in LOOPBACK_NAMES or o_host in {n.lower() for n in names}


def machine_names() -> frozenset[str]:
    """This machine's host name, short and with ".local" (mDNS), for origin_allowed; no DNS lookup."""
    name = socket.gethostname().lower()
    short = name.split(".")[0]
    return frozenset(n for n in (name, short, f"{short}.local") if n)


async def _websockets_server(server: viser.ViserServer):
    for task in asyncio.all_tasks():
        frame = getattr(task.get_coro(), "cr_frame", None)
        found = frame.f_locals.get("serve_future") if frame is not None else None  # `async with serve(...) as`
        if isinstance(found, websockets.asyncio.server.Server):
            return found
    return None


def install_origin_check(server: viser.ViserServer, names: frozenset[str] | None = None) -> None:
    """Refuse (HTTP 403) websocket handshakes from a foreign Origin (see origin_allowed); limit message sizes."""
    names = machine_names() if names is None else names
    port = server.get_port()
    loop = server._websock_server._background_event_loop

    async def install() -> bool:
        ws = await _websockets_server(server)
        if ws is None or getattr(ws.process_request, "screwlab_origin_check", False):
            return ws is not None
        original = ws.process_request

        def process_request(connection, request):
            if request.headers.get("Upgrade", "").lower() == "websocket":
                origin, host = request.headers.get("Origin"), request.headers.get("Host")
                if not origin_allowed(origin, host, port, names):
                    log.warning("refused a websocket from origin %r (host %r)", origin, host)
                    return connection.respond(http.HTTPStatus.FORBIDDEN, "a page from another site may not connect\n")
                connection.protocol.max_message_size = MAX_MESSAGE
            return original(connection, request) if original is not None else None

        process_request.screwlab_origin_check = True
        ws.process_request = process_request
        return True

    if not asyncio.run_coroutine_threadsafe(install(), loop).result(10):
        raise RuntimeError("viser's websocket server was not found: cannot check the Origin of connections")


# -- values and uploads a browser sends ----------------------------------------------------------------------------
Refuse = Callable[[int, str, str], None]  # (client id, title, body)


def _replace_handler(gui, message_cls, make) -> None:
    handlers = gui._websock_interface._incoming_handlers.get(message_cls, [])
    for i, cb in enumerate(handlers):
        if getattr(cb, "__self__", None) is gui and not getattr(cb, "screwlab_guard", False):
            replacement = make(cb)
            replacement.screwlab_guard = True
            handlers[i] = replacement
            return
    raise RuntimeError(f"no viser handler for {message_cls.__name__} to guard")


def _label(handle) -> str:
    label = str(getattr(handle, "label", "") or type(handle).__name__)
    return label if len(label) <= 80 else label[:80] + "…"


def guard_gui(
    gui,
    refuse: Refuse,
    max_upload_bytes: int,
    on_input: Callable[[int], None] | None = None,
) -> None:
    """Check every GUI value and upload a browser sends to this GuiApi (a tab's client.gui, or server.gui)."""
    inputs = gui._gui_input_handle_from_uuid

    def updates(original):
        async def handle(client_id, message: _messages.GuiUpdateMessage) -> None:
            if on_input is not None:
                on_input(client_id)
            handle = inputs.get(message.uuid)
            if handle is None or handle._impl.removed:
                return
            updates = message.updates
            try:
                if not isinstance(updates, dict) or set(updates) != {"value"}:
                    raise Refused("a browser may only send a control's value")
                value = checked(handle, updates["value"])
            except Refused as why:
                refuse(client_id, "Refused a value", f"{_label(handle)}: {why}")
                if not handle._impl.is_button:  # set the tab's control back to the server's value
                    gui._websock_interface.queue_message(
                        _messages.GuiUpdateMessage(message.uuid, {"value": handle._impl.value})
                    )
                return
            await original(client_id, _messages.GuiUpdateMessage(message.uuid, {"value": value}))

        return handle

    transfers = gui._current_file_upload_states

    def start(original):
        def handle(client_id, message: _messages.FileTransferStartUpload) -> None:
            if on_input is not None:
                on_input(client_id)
            handle = inputs.get(message.source_component_uuid)
            if handle is None:
                return
            name = str(message.filename)[:80]
            size, parts = message.size_bytes, message.part_count
            problem = None
            if not isinstance(handle, viser.GuiUploadButtonHandle) or getattr(handle, "disabled", False):
                problem = "this control takes no file"
            elif len(str(message.filename)) > MAX_UPLOAD_NAME:
                problem = f"the file's name is longer than {MAX_UPLOAD_NAME} characters"
            elif not isinstance(size, int) or size < 0 or size > max_upload_bytes:
                problem = f"the file has {size} bytes, more than the {max_upload_bytes / 1e6:g} MB allowed"
            elif not isinstance(parts, int) or parts < 0 or parts > 1 + size // 1024:
                problem = "the upload is split into more parts than its size needs"
            elif any(t["client_id"] == client_id for t in transfers.values()):
                problem = "another upload from this tab is still arriving"
            if problem is not None:
                refuse(client_id, f"Could not load {name}", problem)
                return
            original(client_id, message)

        return handle

    def part(original):
        def handle(client_id, message: _messages.FileTransferPart) -> None:
            state = transfers.get(message.transfer_uuid)
            if state is None or state["client_id"] != client_id:
                return
            limit = min(int(state["total_bytes"]), max_upload_bytes)
            if state["transferred_bytes"] + len(message.content) > limit:
                transfers.pop(message.transfer_uuid, None)
                refuse(
                    client_id,
                    f"Could not load {str(state['filename'])[:80]}",
                    f"the file sent more than the {limit} bytes it declared; the upload was stopped",
                )
                return
            original(client_id, message)

        return handle

    _replace_handler(gui, _messages.GuiUpdateMessage, updates)
    _replace_handler(gui, _messages.FileTransferStartUpload, start)
    _replace_handler(gui, _messages.FileTransferPart, part)
