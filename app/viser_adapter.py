"""viser's internals, fenced: the one module of screwlab that touches viser's private modules and attributes.

- `Assigner`: assigns scene-node properties, through a fast path that sends the changed props of a node in one
  message without viser's per-assignment type matching (about half an assignment's cost), or through viser's
  public setters. The fast path is on when viser's version is one it was written against (TESTED_VERSIONS)
  and the private names it uses exist; SCREWLAB_VISER_FAST=0 switches it off (the scene tests run once so).
- `atomic(scene)`: the scene's batch of updates that the browser applies together.
- `quiet()`: what viser prints (its banner, "Server stopped") goes nowhere, in a terminal and in Jupyter.
- `stop_server(server)`: stop a ViserServer and wait for its callback threads.
- `is_removed(handle)`, `gui_uuid(handle)`, `scene_nodes(scene)`, `node_state(handle)`: what the page
  life cycle and the tests read of a handle.
- `on_update(handle, from_browser, from_server)`: one callback that viser awaits on its event loop for a change
  made in a browser and calls at once, in the assigning thread, for an assignment made on the server.
- `reconnect(server, client)`: close a tab's connection so that its browser connects again.
- `gui_inputs(container)`: every value control below a GUI folder, by the path of labels above it.
- `install_origin_check(server)`: a websocket handshake from a foreign Origin (screwlab.origins) is answered 403,
  and a tab's largest message is MAX_MESSAGE.
- `guard_gui(gui, ...)`: every value and upload a browser sends is checked (screwlab.controls) before viser
  stores it; these two raise, rather than let the app run unguarded, when viser's hooks are not there.
- `sharing_port()`: servers started inside it bind with SO_REUSEPORT, so that several worker processes listen
  on one host:port (screwlab.workers).
"""

from __future__ import annotations

import asyncio
import contextlib
import functools
import http
import inspect
import io
import logging
import os
import threading
from collections.abc import Callable

import numpy as np
import viser
import websockets

from .controls import Refused, checked
from .origins import machine_names, origin_allowed

log = logging.getLogger("screwlab")

TESTED_VERSIONS = ("1.1.1",)


def _private_api():
    """viser's private pieces the fast path uses, or None when any is missing."""
    try:
        from viser import _messages
        from viser._assignable_props_api import AssignablePropsBase, colors_to_uint8
        from viser._scene_handles import SceneNodeHandle
    except ImportError:
        return None
    needed = (
        hasattr(_messages, "SetPositionMessage"),
        hasattr(_messages, "SetOrientationMessage"),
        hasattr(_messages, "SceneNodeUpdateMessage"),
        hasattr(AssignablePropsBase, "_on_prop_assigned"),
    )
    return (_messages, AssignablePropsBase, colors_to_uint8, SceneNodeHandle) if all(needed) else None


def _fast_enabled() -> bool:
    if os.environ.get("SCREWLAB_VISER_FAST", "1").strip() in ("0", "false", "no", "off"):
        return False
    if viser.__version__ not in TESTED_VERSIONS:
        log.info(
            "viser %s is not one of %s: scene updates use viser's public setters",
            viser.__version__,
            ", ".join(TESTED_VERSIONS),
        )
        return False
    return _private_api() is not None


FAST = _fast_enabled()
if FAST:
    _viser_messages, AssignablePropsBase, colors_to_uint8, SceneNodeHandle = _private_api()


def atomic(scene):
    """The scene's `atomic()` context (its websocket's): the browser applies the updates inside together."""
    interface = getattr(scene, "_websock_interface", None)
    return interface.atomic() if hasattr(interface, "atomic") else contextlib.nullcontext()


_SERVE_LOCK = threading.Lock()


@contextlib.contextmanager
def sharing_port():
    """While inside, a ViserServer created in this thread binds its socket with SO_REUSEPORT. viser 1.1.1 has
    no option for it: its server thread calls websockets.asyncio.server.serve(...) (which passes extra keyword
    arguments on to loop.create_server), and ViserServer() returns only once that thread has bound."""
    import websockets.asyncio.server as ws_server

    with _SERVE_LOCK:
        serve = ws_server.serve
        ws_server.serve = functools.partial(serve, reuse_port=True)
        try:
            yield
        finally:
            ws_server.serve = serve


_FOLLOWED_INPUTS = (
    viser.GuiSliderHandle,
    viser.GuiNumberHandle,
    viser.GuiCheckboxHandle,
    viser.GuiDropdownHandle,
    viser.GuiMultiSliderHandle,
    viser.GuiVector2Handle,
    viser.GuiVector3Handle,
    viser.GuiRgbHandle,
    viser.GuiRgbaHandle,
)


def gui_inputs(container) -> list[tuple[str, object]]:
    """(path, handle) of every slider, number, checkbox, dropdown, vector and colour input below a GUI folder,
    in the order they were added; path = the labels of the folders and tabs between them and the input's own
    label, joined by '/', with '#k' added to the k-th repeat of a path. Text fields and buttons are left out
    (what a person types or clicks is theirs)."""
    out: list[tuple[str, object]] = []
    seen: dict[str, int] = {}

    def walk(node, prefix: str) -> None:
        children = getattr(node, "_children", None)
        if children is None:
            return
        for child in list(children.values()):
            if isinstance(child, viser.GuiTabGroupHandle):
                for tab in list(child._tab_handles):
                    walk(tab, f"{prefix}{tab._label}/")
            elif isinstance(child, viser.GuiFolderHandle):
                walk(child, f"{prefix}{child.label}/")
            elif isinstance(child, _FOLLOWED_INPUTS):
                path = f"{prefix}{child.label}"
                k = seen.get(path, 0)
                seen[path] = k + 1
                out.append((path if k == 0 else f"{path}#{k}", child))

    walk(container, "")
    return out


async def _done() -> None:
    return None


class _EitherWay:
    """A GUI callback viser counts as `async def` (inspect.iscoroutinefunction: it awaits it on its event loop
    for a browser's change, with no hop to its thread pool) that runs at once when called for an assignment
    on the server (viser's setter calls every callback synchronously and schedules what returns a
    coroutine). Python 3.11's inspect recognises a coroutine function by its code object's flags, read from
    any function-like object: hence the borrowed __code__ of an async def."""

    __code__ = _done.__code__
    __defaults__ = None
    __kwdefaults__ = None
    __annotations__: dict = {}

    def __init__(self, from_browser, from_server):
        self.__name__ = getattr(from_browser, "__name__", "callback")
        self._from_browser, self._from_server = from_browser, from_server

    def __call__(self, event):
        if event.client is None:
            self._from_server(event)
            return None
        self._from_browser(event)
        return _done()


def on_update(handle, from_browser, from_server) -> None:
    """Register from_browser(event) for a change made in a browser (run on viser's event loop: it must not
    wait for the loop) and from_server(event) for an assignment made on the server (run in the assigning
    thread). With the fast path off, from_server alone is registered, as a plain callback (viser then runs a
    browser's change on its thread pool)."""
    register = handle.on_click if isinstance(handle, viser.GuiButtonHandle) else handle.on_update
    cb = _EitherWay(from_browser, from_server)
    if FAST and inspect.iscoroutinefunction(cb):
        register(cb)
        return

    register(from_server)  # then viser runs browser changes on its thread pool: from_server is safe there


@contextlib.contextmanager
def quiet():
    """Silence viser's messages while inside: it prints them with rich's global console (which in Jupyter
    displays them as cell output, past any redirection of stdout), so that console is made quiet."""
    try:
        import rich

        console = rich.get_console()
    except ImportError:
        console = None
    was = getattr(console, "quiet", False)
    with contextlib.redirect_stdout(io.StringIO()):
        if console is not None:
            console.quiet = True
        try:
            yield
        finally:
            if console is not None:
                console.quiet = was


def stop_server(server: viser.ViserServer, timeout: float = 5.0) -> None:
    """server.stop(), then wait (up to `timeout` s each) for the threads of its callback pool, which stop()
    shuts down without waiting for them; the calling thread is skipped when it is one of them."""
    pool = getattr(server, "_thread_executor", None)
    server.stop()
    threads = list(getattr(pool, "_threads", ()))
    if pool is not None:
        pool.shutdown(wait=False, cancel_futures=True)
    for t in threads:
        if t is not threading.current_thread():
            t.join(timeout)


def reconnect(server: viser.ViserServer, client) -> bool:
    """Close one tab's websocket (code 1013, "try again later"); its browser reconnects by itself (viser's
    client does after any close). False when the connection is not there."""
    infra = getattr(server, "_websock_server", None)
    conn = getattr(infra, "_live_connections", {}).get(client.client_id)
    if conn is None:
        return False
    import asyncio

    asyncio.run_coroutine_threadsafe(conn.close(1013, "rebalancing"), server.get_event_loop())
    return True


def is_removed(handle) -> bool:
    """Whether a scene or GUI handle's node has been removed (False when viser does not say)."""
    return bool(getattr(getattr(handle, "_impl", None), "removed", False))


def gui_uuid(handle) -> str:
    """The id a browser names a GUI control by in its GuiUpdateMessage."""
    return handle._impl.uuid


def scene_nodes(scene) -> dict:
    """name -> handle of every scene node of `scene` (a copy)."""
    return dict(scene._handle_from_node_name)


def node_state(handle):
    """A scene node's stored state (props, wxyz, position, visible) as viser keeps it for the browser."""
    return handle._impl


# viser's own messages for a scene node's pose (what its position / wxyz setters queue)
_POSE_MESSAGES = (
    {"position": (_viser_messages.SetPositionMessage, 3), "wxyz": (_viser_messages.SetOrientationMessage, 4)}
    if FAST
    else {"position": (None, 3), "wxyz": (None, 4)}
)
_PLAIN_TYPES = (str, bool, float, int)


def _live_node(handle):
    """The state of a live viser scene node handle whose queueing this module knows, else None (always None
    when the fast path is off)."""
    if not FAST:
        return None
    impl = getattr(handle, "_impl", None)
    queue = getattr(getattr(impl, "api", None), "_queue_scene_message", None)
    if queue is None or getattr(impl, "removed", True) or not isinstance(handle, SceneNodeHandle):
        return None
    return impl


def _set_pose(handle, name: str, value) -> bool:
    """handle.position / handle.wxyz = value as viser's setter does it (store the value, queue the same
    message through the node's scene, skip it when np.allclose(value, old value)), with that test written
    out for 3 or 4 floats (np.allclose took about a third of the setter's time). False, and nothing done,
    when the handle is not a live scene node of the shape this relies on (then the setter is used)."""
    impl = _live_node(handle)
    current = getattr(impl, name, None)
    if impl is None or not isinstance(current, np.ndarray):
        return False
    make, size = _POSE_MESSAGES[name]
    v = tuple(map(float, np.ravel(value)))
    if len(v) != size or current.shape != (size,):
        return False
    if all(abs(a - b) <= 1e-8 + 1e-5 * abs(b) for a, b in zip(v, current.tolist())):
        return True  # what the setter's np.allclose(value, current) skips
    current[:] = v
    impl.api._queue_scene_message(make(impl.name, v))
    return True


def _same_plain_type(value, current) -> bool:
    """value and current are both str, bool, float or int (the same one), or tuples of as many floats."""
    if type(value) is not type(current):
        return False
    if type(value) is tuple:
        return len(value) == len(current) and all(type(x) is float for x in (*value, *current))
    return type(value) in _PLAIN_TYPES


def _set_props(handle, values: dict) -> bool:
    """handle.<name> = value for each plain props field of a scene node in `values` (points, colors,
    scales, text, ...), as viser's generic props assignment does it: an array is cast to the stored
    array's dtype (colours to uint8 by viser's own rule) and stored, a str / bool / number of the stored
    type is stored; then ONE SceneNodeUpdateMessage carries private copies of the changed values (viser
    sends one message per assignment, and skips nothing cheaper: its per-call matching of type hints was
    most of an assignment's cost). False, and nothing done, where that rule may not be what the handle
    does (a property setter, an assignment hook, a type change, a removed node): then setattr is used."""
    impl = _live_node(handle)
    cls = type(handle)
    if impl is None or cls._on_prop_assigned is not AssignablePropsBase._on_prop_assigned:
        return False
    props = impl.props
    for name, value in values.items():
        if isinstance(getattr(cls, name, None), property) or name not in handle._prop_hints:
            return False
        current = getattr(props, name)
        if not (isinstance(current, np.ndarray) or _same_plain_type(value, current)):
            return False
    updates = {}
    for name, value in values.items():
        current = getattr(props, name)
        if isinstance(current, np.ndarray):
            v = np.asarray(value)
            if current.dtype == np.uint8 and "color" in name:
                v = colors_to_uint8(v)
            v = v.astype(current.dtype)  # a copy: neither the caller's array nor the stored one
            if v.shape == current.shape:
                current[:] = v
            else:
                setattr(props, name, v.copy())
        elif value == current:
            continue
        else:
            v = value
            setattr(props, name, v)
        updates[name] = v
    if updates:
        impl.api._queue_scene_message(_viser_messages.SceneNodeUpdateMessage(impl.name, updates))
    return True


def _token(value):
    return value if isinstance(value, str | bool) else np.asarray(value, dtype=np.float64).tobytes()


class Assigner:
    """put(handle, name, value): assign a handle property unless it equals the last value put there
    (a bytes comparison, cheaper than viser's own check; viser sends nothing for unchanged values either).
    A scene node's position and wxyz go through _set_pose, its other plain props through _set_props;
    put.props(handle, name=value, ...) sends the changed ones of several props in one message."""

    def __init__(self):
        self._last: dict[tuple[int, str], object] = {}

    def __call__(self, handle, name: str, value) -> None:
        self.props(handle, **{name: value})

    def props(self, handle, **values) -> None:
        changed, tokens = {}, {}
        for name, value in values.items():
            key, token = (id(handle), name), _token(value)
            if self._last.get(key) != token:
                changed[name], tokens[key] = value, token
        if not changed:
            return
        poses = {k: changed.pop(k) for k in _POSE_MESSAGES if k in changed}
        for name, value in poses.items():
            if not _set_pose(handle, name, value):
                setattr(handle, name, value)
        if changed and not _set_props(handle, changed):
            for name, value in changed.items():
                setattr(handle, name, value)
        self._last.update(tokens)


# -- guards: the Origin of a handshake, the values and uploads a browser sends ---------------------------------
MAX_MESSAGE = 2 * 1024 * 1024  # bytes: the largest websocket message a tab may send (an upload part is 512 KB)
MAX_UPLOAD_NAME = 1000  # characters of an uploaded file's name as the browser sends it
Refuse = Callable[[int, str, str], None]  # (client id, title, body)

from viser import _messages as _wire  # noqa: E402  (the guards need viser's messages, fast path or not)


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
        async def handle(client_id, message: _wire.GuiUpdateMessage) -> None:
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
                        _wire.GuiUpdateMessage(message.uuid, {"value": handle._impl.value})
                    )
                return
            await original(client_id, _wire.GuiUpdateMessage(message.uuid, {"value": value}))

        return handle

    transfers = gui._current_file_upload_states

    def start(original):
        def handle(client_id, message: _wire.FileTransferStartUpload) -> None:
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
        def handle(client_id, message: _wire.FileTransferPart) -> None:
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

    _replace_handler(gui, _wire.GuiUpdateMessage, updates)
    _replace_handler(gui, _wire.FileTransferStartUpload, start)
    _replace_handler(gui, _wire.FileTransferPart, part)
