"""Pages: one screen in one browser tab, and the guard every GUI callback goes through."""

from __future__ import annotations

import asyncio
import functools
import logging
import threading
from typing import TYPE_CHECKING, Any

import viser

from . import viser_adapter

if TYPE_CHECKING:
    from .server import App

log = logging.getLogger("screwlab")

PAGES: dict[str, type[Page]] = {}


def register_page(cls: type[Page]) -> type[Page]:
    """Class decorator: add a Page subclass to PAGES under its `key` (one page per key: a second class under
    a key already taken is an error, not a silent replacement)."""
    if not getattr(cls, "key", ""):
        raise ValueError(f"page class {cls.__name__} has no key")
    old = PAGES.get(cls.key)
    if old is not None and (old.__module__, old.__qualname__) != (cls.__module__, cls.__qualname__):
        raise ValueError(f"page key {cls.key!r} is taken by {old.__module__}.{old.__qualname__}")
    PAGES[cls.key] = cls
    return cls


def notify_error(client: viser.ClientHandle, title: str, exc: BaseException | str) -> None:
    """Show a red notification to this tab only."""
    body = exc if isinstance(exc, str) else (f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__)
    try:
        client.add_notification(title=title, body=body, color="red", auto_close_seconds=10.0)
    except Exception:  # the tab may have gone away
        log.exception("could not notify client %s", getattr(client, "client_id", "?"))


def guarded(client: viser.ClientHandle, fn=None, *, title: str = "Something went wrong", lock=None):
    """Wrap a GUI callback so an exception is logged and shown to `client` as a notification.

    Usable as guarded(client, fn) or as a decorator @guarded(client). With `lock`, the call runs under it
    (callbacks then recompute from the current `.value`s, so a late thread cannot leave a stale picture).
    What the callback changes is sent as one atomic batch.
    """
    if fn is None:
        return lambda f: guarded(client, f, title=title, lock=lock)

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        try:
            if lock is None:
                with client.atomic():
                    return fn(*args, **kwargs)
            with lock, client.atomic():  # the tab applies the whole redraw at once
                return fn(*args, **kwargs)
        except Exception as exc:
            log.exception("callback %s failed for client %s", getattr(fn, "__name__", fn), client.client_id)
            notify_error(client, title, exc)
            return None
        finally:
            client.flush()  # send what the callback queued now, not at viser's next 1/60 s message window

    return wrapper


class Page:
    """One screen in ONE browser tab.

    `__init__` builds the GUI under `client.gui` (inside `self.panel`, a folder) and the scene under
    `client.scene` (below the node `self.root`, named "/<key>"). `close()` removes both, plus anything
    registered with `own(...)`, so another page can open in the same tab.
    """

    key: str = ""
    title: str = ""
    menu: bool = False
    order: int = 100
    description: str = ""
    shared: bool = True  # False: a page of the teacher's console, never opened in a student's tab
    control_width: str = "medium"  # viser's panel width while this page is open: "small", "medium" or "large"

    def __init__(self, client: viser.ClientHandle, app: App | None = None, **params: Any):
        self.client = client
        self.app = app
        self.params = params
        self.scene = client.scene
        self.gui = client.gui
        self.lock = threading.RLock()
        self.closed = False
        self._owned: list[Any] = []
        self._pending: set[int] = set()  # controls whose browser change has a redraw queued on the loop
        self.root_name = "/" + (self.key or "page")
        self.root = self.scene.add_frame(self.root_name, show_axes=False)
        self.panel = self.gui.add_folder(self.title or self.key or "Page")

    def camera(self) -> tuple[tuple[float, float, float], tuple[float, float, float]] | None:
        """(position, look_at) for the tab's camera when the page opens; None leaves the camera alone."""
        return None

    def follow_params(self) -> dict:
        """The parameters that open this page again in another tab (a student's, following the teacher): the
        JSON-plain ones it was opened with. A page opened with other objects (a Robot) says how to name them."""
        return {k: v for k, v in self.params.items() if isinstance(v, str | int | float | bool)}

    def name(self, *parts: str) -> str:
        """A scene-node name below this page's root."""
        return "/".join((self.root_name, *parts))

    def guard(self, fn=None, *, title: str | None = None):
        """guarded() for this page's client, run under the page lock. Usable as a decorator."""
        return guarded(self.client, fn, title=title or f"{self.title or self.key}: error", lock=self.lock)

    def on(self, handle, fn, *, on_loop: bool = False):
        """Register fn as the guarded, locked on_update / on_click callback of a GUI handle.

        on_loop=True, for callbacks that only recompute and redraw from the controls' current values: a
        change that comes from the browser runs fn on viser's event loop instead of its thread pool (that
        hop cost about 0.4 ms of a robot view's 4–5 ms per slider move), unless another thread is inside this
        page (then fn goes to a pool thread, so the loop never waits for the page lock); changes of one
        control that pile up while the loop is busy are drawn once, with the latest value (fn is queued
        behind the changes already received, and a change finding it queued adds nothing); an assignment
        made on the server still runs fn at once in the assigning thread, as viser runs plain callbacks.
        fn must not wait for the event loop."""
        cb = self.guard(fn)
        if not on_loop:
            register = handle.on_click if isinstance(handle, viser.GuiButtonHandle) else handle.on_update
            register(cb)
            return handle

        def redraw(event):  # on viser's event loop, after the changes already received
            self._pending.discard(id(handle))
            if not self.lock.acquire(blocking=False):
                asyncio.get_running_loop().run_in_executor(None, cb, event)
                return
            try:
                cb(event)
            finally:
                self.lock.release()

        def from_browser(event):
            if id(handle) in self._pending:
                return  # a redraw for this control is already due: it reads the latest value
            self._pending.add(id(handle))
            asyncio.get_running_loop().call_soon(redraw, event)

        viser_adapter.on_update(handle, from_browser, cb)
        return handle

    def own(self, handle):
        """Register an extra handle (created outside self.root / self.panel) for removal on close()."""
        self._owned.append(handle)
        return handle

    def notify(self, title: str, body: str, color: str = "red") -> None:
        self.client.add_notification(title=title, body=body, color=color, auto_close_seconds=8.0)

    def close(self) -> None:
        # Wait (briefly) for a running callback of this page; a callback that itself opens another page
        # holds this lock, hence the timeout instead of a deadlock.
        locked = self.lock.acquire(timeout=2.0)
        try:
            if self.closed:
                return
            self.closed = True
            for h in [*reversed(self._owned), self.panel, self.root]:
                try:
                    if not viser_adapter.is_removed(h):
                        h.remove()
                except Exception:
                    log.debug("remove failed for %r", h, exc_info=True)
            self._owned.clear()
        finally:
            if locked:
                self.lock.release()
