"""The App: one viser server, one Page per browser tab, one learner per tab (the records').

The server refuses websockets from a foreign Origin, checks every value and upload a tab sends against the
control's own bounds (screwlab.viser_adapter, screwlab.controls), and closes a tab's page when the tab goes
away, whenever that happens (also while the page is still being built).
"""

from __future__ import annotations

import contextlib
import logging
import threading
import time
from typing import Any

import viser

from . import viser_adapter
from .learners import Learners
from .origins import machine_names
from .page import PAGES, Page, guarded, notify_error
from .records import Learner, Records
from .robot_upload import MAX_BYTES as MAX_UPLOAD_BYTES

log = logging.getLogger("screwlab")

DEFAULT_HOST = "127.0.0.1"
DEFAULT_PORT = 8080


def _load_pages() -> None:
    """Import the modules that register pages: the app's own, then every extension's."""
    from . import pages  # noqa: F401
    from .extensions import load_extensions

    load_extensions()


class App:
    """Owns the ViserServer and the learner records; every new tab finds its learner (app.learner(client))
    and opens `start` (a PAGES key) with `start_params`. Without `records` nothing outlasts the process."""

    def __init__(
        self,
        host: str = DEFAULT_HOST,
        port: int = DEFAULT_PORT,
        start: str = "home",
        start_params: dict[str, Any] | None = None,
        verbose: bool = False,
        share_port: bool = False,
        records: Records | None = None,
    ):
        _load_pages()
        if start not in PAGES:
            raise ValueError(f"start: no page {start!r} (known: {', '.join(sorted(PAGES))})")
        self.start = start
        self.start_params = dict(start_params or {})
        self.requested_port = port
        self.records = records if records is not None else Records(None)
        self.learners = Learners(self.records)
        self._told: dict[int, int] = {}  # tab -> the number of records faults it has been told about
        self.records.subscribe(lambda _: self._tell_everyone())
        with viser_adapter.sharing_port() if share_port else contextlib.nullcontext():  # one of several workers
            self.server = viser.ViserServer(host=host, port=port, verbose=verbose)
        try:
            names = machine_names() | {str(host).lower()}
            viser_adapter.install_origin_check(self.server, names)
            viser_adapter.guard_gui(self.server.gui, self._refuse, MAX_UPLOAD_BYTES, self._touch)
        except Exception:
            self.server.stop()
            raise
        self.pages: dict[int, Page] = {}
        self._nav: dict[int, Any] = {}
        self._opening: dict[int, threading.Lock] = {}
        self._last_input: dict[int, float] = {}
        self._lock = threading.Lock()
        self.decorators: list = []  # fn(client, page), called after a page opens in a tab (in its atomic batch)
        self.gate = None  # fn(client, key) -> bool: may this tab open that page (None: every tab, every page)
        self.classroom = None  # the classroom role of this server (screwlab.classroom), if it serves a class
        self.server.on_client_connect(self._on_connect)
        self.server.on_client_disconnect(self._on_disconnect)

    @property
    def host(self) -> str:
        return self.server.get_host()

    @property
    def port(self) -> int:
        return self.server.get_port()

    @property
    def url(self) -> str:
        return f"http://{self.host}:{self.port}"

    def nav_button(self, client):
        """The tab's Home button (None on the home page)."""
        return self._nav.get(client.client_id)

    def learner(self, client) -> Learner:
        """The tab's learner."""
        return self.learners.of(client)

    def _tell(self, client) -> None:
        """Show the records' current fault to this tab, once."""
        notice, serial = self.records.notice, self.records.faults
        if notice is None or self._told.get(client.client_id, 0) >= serial:
            return
        self._told[client.client_id] = serial
        try:
            client.add_notification(
                title="Progress is not being saved to disk", body=notice, color="yellow", auto_close_seconds=30.0
            )
        except Exception:  # the tab may have gone away
            log.debug("could not tell client %s", client.client_id, exc_info=True)

    def _tell_everyone(self) -> None:
        for client in self.server.get_clients().values():
            self._tell(client)

    @staticmethod
    def _theme(client: viser.ClientHandle, control_width: str) -> None:
        client.gui.configure_theme(show_share_button=False, control_width=control_width)

    def _on_connect(self, client: viser.ClientHandle) -> None:
        viser_adapter.guard_gui(client.gui, self._refuse, MAX_UPLOAD_BYTES, self._touch)
        self._last_input[client.client_id] = time.monotonic()
        client.camera.on_update(lambda _: self._touch(client.client_id))
        self._theme(client, "medium")
        client.scene.configure_environment_map(None)
        try:
            self.learners.identify(client)  # (a pool thread: it may wait for the browser's answer)
        except Exception:
            log.exception("could not find the learner of client %s", client.client_id)
        if not self._connected(client):  # the tab closed while its learner was being found
            self._forget(client.client_id)
            return
        self._tell(client)
        try:
            self.open(client, self.start, **self.start_params)
        except Exception as exc:
            log.exception("opening %r failed", self.start)
            notify_error(client, f"Could not open {self.start}", exc)
            if self.start != "home" and (self.gate is None or self.gate(client, "home")):
                self.open(client, "home")

    def _on_disconnect(self, client: viser.ClientHandle) -> None:
        self._forget(client.client_id)

    def _forget(self, cid: int) -> None:
        """Drop and close what a tab that has gone away left (its page stops its animations)."""
        with self._lock:
            page = self.pages.pop(cid, None)
            self._nav.pop(cid, None)
            self._opening.pop(cid, None)
            self._told.pop(cid, None)
            self._last_input.pop(cid, None)
        self.learners.drop(cid)
        if page is not None:
            page.close()

    def _connected(self, client) -> bool:
        """Is this tab still there? (A stand-in object for a tab, as tests use, always is.)"""
        return not isinstance(client, viser.ClientHandle) or client.client_id in self.server.get_clients()

    def _touch(self, cid: int) -> None:
        if cid in self._last_input:  # (a tab that has gone is not added back)
            self._last_input[cid] = time.monotonic()

    def idle_seconds(self, client: viser.ClientHandle | int) -> float:
        """Seconds since the tab last sent a control value, an upload or a camera move."""
        cid = client if isinstance(client, int) else client.client_id
        last = self._last_input.get(cid)
        return 0.0 if last is None else time.monotonic() - last

    def _refuse(self, cid: int, title: str, body: str) -> None:
        client = self.server.get_clients().get(cid)
        if client is not None:
            notify_error(client, title, body)

    def page(self, client: viser.ClientHandle | int) -> Page | None:
        """The page open in a tab."""
        cid = client if isinstance(client, int) else client.client_id
        return self.pages.get(cid)

    def open(self, client: viser.ClientHandle, key: str, **params: Any) -> Page:
        """Close the tab's current page and open PAGES[key](client, self, **params)."""
        if key not in PAGES:
            raise ValueError(f"key: no page {key!r}")
        if self.gate is not None and not self.gate(client, key):
            raise PermissionError(f"page {key!r} is not open to this tab")
        cid = client.client_id
        with self._lock:
            opening = self._opening.setdefault(cid, threading.Lock())
        with opening:  # one page change at a time per tab
            old, nav = self.pages.get(cid), self._nav.pop(cid, None)
            if old is not None:
                old.close()
            if nav is not None:
                nav.remove()
            with client.atomic():
                width = PAGES[key].control_width
                if width != (old.control_width if old is not None else "medium"):
                    self._theme(client, width)  # a lesson reads in a wider panel
                if key != "home" and (self.gate is None or self.gate(client, "home")):
                    nav = client.gui.add_button("Home", icon=viser.Icon.HOME)
                    nav.on_click(guarded(client, lambda _: self.open(client, "home"), title="Could not go home"))
                else:
                    nav = None
                try:
                    page = PAGES[key](client, self, **params)
                except Exception:
                    if nav is not None:
                        nav.remove()
                    raise
                with self._lock:
                    if nav is not None:
                        self._nav[cid] = nav
                for decorate in self.decorators:  # e.g. a classroom's panel on every page of a tab
                    decorate(client, page)
            self._aim(client, page)
            with self._lock:
                self.pages[cid] = page
                gone = not self._connected(client)  # viser forgets a tab before it says so: see _forget
            if gone:  # the tab closed while its page was being built
                self._forget(cid)
            return page

    @staticmethod
    def _aim(client: viser.ClientHandle, page: Page) -> None:
        view = page.camera()
        if view is None:
            return
        try:
            client.camera.position = view[0]
            client.camera.look_at = view[1]
        except Exception:  # a tab that has not reported its camera yet keeps viser's default
            log.debug("could not aim the camera", exc_info=True)

    def stop(self) -> None:
        self.server.stop()
        self.records.close()
