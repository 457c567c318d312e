"""Pages: one screen in one browser tab, and the guard every GUI callback goes through.

A page runs one callback at a time (Serial), and no thread ever waits to get in: a callback that arrives
while another runs is left for the running one to do next, so a burst from one tab cannot fill viser's
thread pool with threads waiting for that tab's page.
"""

from __future__ import annotations

import asyncio
import functools
import logging
import threading
from typing import TYPE_CHECKING, Any

import viser

from . import viser_adapter
from .ticker import TICKER

if TYPE_CHECKING:
    from .server import App

log = logging.getLogger("screwlab")

PAGES: dict[str, type[Page]] = {}
IDLE_PAUSE = 120.0  # s without input from a tab after which its animations pause (an idle tab costs nothing)
NOTE_CHARS = 400  # the longest notification body (a message never carries a file's contents)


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


def short(text: str, limit: int = NOTE_CHARS) -> str:
    """One line of at most `limit` characters."""
    text = " ".join(str(text).split())
    return text if len(text) <= limit else text[: limit - 1] + "…"


def notify_error(client: viser.ClientHandle, title: str, exc: BaseException | str) -> None:
    """Show a red notification to this tab only (one line, at most NOTE_CHARS characters)."""
    body = exc if isinstance(exc, str) else (f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__)
    try:
        client.add_notification(title=short(title, 120), body=short(body), color="red", auto_close_seconds=10.0)
    except Exception:  # the tab may have gone away
        log.exception("could not notify client %s", getattr(client, "client_id", "?"))


class Serial:
    """One thread at a time inside a page, and no thread ever waits behind another.

    `with serial:` (or acquire / release) enters, waiting as a lock does: for building and closing a page.
    `run(key, fn)` runs fn now when the page is free or this thread is already inside; otherwise it leaves
    fn for the thread inside, which runs it before it leaves, and returns at once. Only the latest fn per key
    is kept: callbacks recompute from the controls' current values, so the last of a burst is the one that
    matters, and what waits is bounded by the page's number of callbacks."""

    def __init__(self):
        self._lock = threading.RLock()
        self._mutex = threading.Lock()
        self._pending: dict[Any, Any] = {}
        self._depth = 0  # entries of the thread inside (changed only by it)

    def acquire(self, blocking: bool = True, timeout: float = -1) -> bool:
        if not self._lock.acquire(blocking, timeout):
            return False
        self._depth += 1
        return True

    def release(self) -> None:
        if self._depth > 1:
            self._depth -= 1
            self._lock.release()
            return
        while True:  # the outermost exit: do what was left, then leave
            with self._mutex:
                if not self._pending:
                    self._depth = 0
                    self._lock.release()
                    return
                key = next(iter(self._pending))
                fn = self._pending.pop(key)
            fn()

    def __enter__(self):
        self.acquire()
        return self

    def __exit__(self, *exc) -> None:
        self.release()

    def run(self, key, fn) -> None:
        if self.acquire(blocking=False):
            try:
                fn()
            finally:
                self.release()
            return
        with self._mutex:
            self._pending[key] = fn
        if self.acquire(blocking=False):  # the thread inside left before it could see fn
            self.release()


def guarded(client: viser.ClientHandle, fn=None, *, title: str = "Something went wrong", lock=None):
    """Wrap a GUI callback so an exception is logged and shown to `client` as a notification.

    Usable as guarded(client, fn) or as a decorator @guarded(client). With `lock` (a Serial), the call runs
    inside it, or is left to the thread inside (see Serial.run; it then returns None at once): callbacks
    recompute from the current `.value`s, so a late thread cannot leave a stale picture. A value assigned on
    the server (an event without a client) runs at once instead, waiting for the page if another thread is
    inside: server code may rely on the redraw being done when its assignment returns. What the callback
    changes is sent as one atomic batch.
    """
    if fn is None:
        return lambda f: guarded(client, f, title=title, lock=lock)

    def call(*args, **kwargs):
        try:
            with client.atomic():  # the tab applies the whole redraw at once
                return fn(*args, **kwargs)
        except Exception as exc:
            log.exception("callback %s failed for client %s", getattr(fn, "__name__", fn), client.client_id)
            notify_error(client, title, exc)
            return None
        finally:
            client.flush()  # send what the callback queued now, not at viser's next 1/60 s message window

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        if lock is None:
            return call(*args, **kwargs)
        if args and getattr(args[0], "client", True) is None:  # a value assigned on the server, not a browser's:
            with lock:  # it runs before the assignment returns (as viser runs it), waiting for a busy page
                return call(*args, **kwargs)
        result = []
        lock.run(fn, lambda: result.append(call(*args, **kwargs)))
        return result[0] if result else None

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
        self.lock = Serial()
        self.closed = False  # set first by close(): callbacks still waiting do nothing
        self._removed = False
        self._clock = None  # the ticker subscription of a playing animation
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
        """guarded() for this page's client, run inside the page's Serial (nothing runs once the page is
        closed). Usable as a decorator."""
        if fn is None:
            return lambda f: self.guard(f, title=title)

        @functools.wraps(fn)
        def unless_closed(*args, **kwargs):
            return None if self.closed else fn(*args, **kwargs)

        return guarded(self.client, unless_closed, title=title or f"{self.title or self.key}: error", lock=self.lock)

    def idle_seconds(self) -> float:
        """Seconds since this page's tab last sent anything (a control, the camera); 0 without an app."""
        return self.app.idle_seconds(self.client) if self.app is not None else 0.0

    # -- animation ---------------------------------------------------------------------------------------
    def start_clock(self, period: float, step, on_idle) -> None:
        """Call step() every `period` s (from the process's one ticker thread, inside this page's Serial) until
        stop_clock(), the page closes, or the tab has sent nothing for IDLE_PAUSE s: then the clock stops and
        on_idle() runs (it resets the page's play control; nothing is sent to an idle tab after that)."""
        if self._clock is not None and self._clock.active:
            return

        def tick() -> None:
            if self.closed:
                self.stop_clock()
            elif self.idle_seconds() > IDLE_PAUSE:
                self.stop_clock()
                on_idle()
                self.notify(
                    "Animation paused",
                    f"nothing was moved in this tab for {IDLE_PAUSE:.0f} s; press play to go on",
                    color="blue",
                )
            else:
                step()

        self._clock = TICKER.every(period, self.guard(tick))

    def stop_clock(self) -> None:
        clock, self._clock = self._clock, None
        if clock is not None:
            clock.cancel()

    @property
    def playing(self) -> bool:
        return self._clock is not None and self._clock.active

    def on(self, handle, fn, *, on_loop: bool = False):
        """Register fn as the guarded, serialized on_update / on_click callback of a GUI handle.

        on_loop=True, for callbacks that only recompute and redraw from the controls' current values: a
        change that comes from the browser runs fn on viser's event loop instead of its thread pool (that
        hop cost about 0.4 ms of a robot view's 4–5 ms per slider move); when another thread is inside this
        page, fn is left to it (Serial), so the loop never waits; changes of one control that pile up while
        the loop is busy are drawn once, with the latest value (fn is queued behind the changes already
        received, and a change finding it queued adds nothing); an assignment made on the server still runs
        fn at once in the assigning thread, as viser runs plain callbacks. fn must not wait for the event
        loop."""
        cb = self.guard(fn)
        if not on_loop:
            register = handle.on_click if isinstance(handle, viser.GuiButtonHandle) else handle.on_update
            register(cb)
            return handle

        def redraw(event):  # on viser's event loop, after the changes already received
            self._pending.discard(id(handle))
            cb(event)  # now, or left to the thread inside this page (Serial): the loop never waits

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
        self.client.add_notification(title=short(title, 120), body=short(body), color=color, auto_close_seconds=8.0)

    def close(self) -> None:
        # Wait (briefly) for a running callback of this page; a callback that itself opens another page
        # holds this lock, hence the timeout instead of a deadlock.
        self.closed = True  # callbacks still waiting in the Serial do nothing now
        self.stop_clock()
        locked = self.lock.acquire(timeout=2.0)
        try:
            if self._removed:
                return
            self._removed = True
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
