"""Who is learning in each tab: a random key the browser keeps (client.local_storage), never the records.

When a tab connects, the key under STORAGE_KEY is read from the browser (get_item waits for the browser's
answer: identify runs on viser's thread pool, with a timeout); a browser without a key gets a new one; a
browser that keeps nothing (storage blocked, no answer in time) is the data directory's default learner.
"Who is learning?" on the home screen calls sign_in and leave.

Names and answers are the learners' own text: `printable` shows them in a terminal, `markdown_text` in the panel.
"""

from __future__ import annotations

import logging
import re
import secrets
import threading
import unicodedata

from .markup import plain
from .records import Learner, Records

log = logging.getLogger("screwlab")

STORAGE_KEY = "screwlab-learner"
KEY_RE = re.compile(r"[A-Za-z0-9_-]{22,64}")
TIMEOUT_S = 3.0
_BIDI = set("\u200e\u200f\u202a\u202b\u202c\u202d\u202e\u2066\u2067\u2068\u2069")


def printable(text: str) -> str:
    """Control and bidi-override characters written as escapes (\\x1b, \\u202e): safe for a terminal."""
    return "".join(
        (f"\\x{ord(c):02x}" if ord(c) < 256 else f"\\u{ord(c):04x}")
        if unicodedata.category(c) == "Cc" or c in _BIDI
        else c
        for c in str(text)
    )


def markdown_text(text: str) -> str:
    """Learner text for a GUI markdown element, shown as the characters typed: `printable`, then
    `markup.plain` (which makes it Markdown that creates no element)."""
    return plain(printable(text))


def new_key() -> str:
    return secrets.token_urlsafe(24)


class Learners:
    """The learner of every connected tab, and the browser key it came with."""

    def __init__(self, records: Records, timeout: float = TIMEOUT_S):
        self.records = records
        self.timeout = timeout
        self._tabs: dict[int, tuple[str | None, Learner]] = {}
        self._lock = threading.Lock()

    def identify(self, client) -> Learner:
        """Read (or give) the browser's key and find its learner; blocks up to `timeout` for the browser."""
        key = None
        storage = getattr(client, "local_storage", None)
        if storage is not None:
            try:
                key = storage.get_item(STORAGE_KEY, timeout=self.timeout)
                if key is None or not KEY_RE.fullmatch(key):
                    key = new_key()
                    storage.set_item(STORAGE_KEY, key)
            except (RuntimeError, TimeoutError) as exc:  # storage blocked, or no answer in time
                log.info("tab %s keeps no learner key (%s): the default learner", client.client_id, exc)
                key = None
        learner = self.records.for_browser(key) if key else self.records.default_learner()
        with self._lock:
            self._tabs[client.client_id] = (key, learner)
        return learner

    def of(self, client) -> Learner:
        """The tab's learner (the default learner for a tab never identified)."""
        entry = self._tabs.get(client.client_id)
        return entry[1] if entry else self.records.default_learner()

    def key(self, client) -> str | None:
        entry = self._tabs.get(client.client_id)
        return entry[0] if entry else None

    def sign_in(self, client, name: str, pin: str = "") -> tuple[Learner, str]:
        """The tab (and its browser) learn as `name` from now on; RecordsError / PinError if not."""
        key = self.key(client)
        learner, said = self.records.sign_in(self.of(client), name, pin, browser=key)
        with self._lock:
            self._tabs[client.client_id] = (key, learner)
        return learner, said

    def leave(self, client) -> Learner:
        """The browser forgets its learner: the tab goes on with a new unnamed one (or the default one)."""
        key = self.key(client)
        if key is not None:
            self.records.leave(key)
        learner = self.records.for_browser(key) if key else self.records.default_learner()
        with self._lock:
            self._tabs[client.client_id] = (key, learner)
        return learner

    def drop(self, client_id: int) -> None:
        with self._lock:
            self._tabs.pop(client_id, None)
