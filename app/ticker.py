"""One clock for every animation in the process: a single thread calls each subscriber at its own period.

The thread runs only while something subscribes (no animation, no thread) and does not catch up on missed
ticks: when the machine is busy every animation slows down together instead of piling up frames. A
subscriber must return quickly (a page's step goes through its Serial, which never waits).
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable

log = logging.getLogger("screwlab")


class Subscription:
    def __init__(self, ticker: Ticker, period: float, fn: Callable[[], None]):
        self.ticker, self.period, self.fn = ticker, float(period), fn
        self.due = time.monotonic() + self.period

    def cancel(self) -> None:
        self.ticker._remove(self)

    @property
    def active(self) -> bool:
        return self.ticker._has(self)


class Ticker:
    def __init__(self, name: str = "screwlab-tick"):
        self.name = name
        self._subs: dict[int, Subscription] = {}
        self._lock = threading.Lock()
        self._changed = threading.Event()
        self._thread: threading.Thread | None = None

    def every(self, period: float, fn: Callable[[], None]) -> Subscription:
        """Call fn() every `period` s from the ticker's thread until the subscription is cancelled."""
        sub = Subscription(self, period, fn)
        with self._lock:
            self._subs[id(sub)] = sub
            if self._thread is None:
                self._thread = threading.Thread(target=self._run, daemon=True, name=self.name)
                self._thread.start()
        self._changed.set()
        return sub

    def _remove(self, sub: Subscription) -> None:
        with self._lock:
            self._subs.pop(id(sub), None)
        self._changed.set()

    def _has(self, sub: Subscription) -> bool:
        with self._lock:
            return self._subs.get(id(sub)) is sub

    @property
    def count(self) -> int:
        with self._lock:
            return len(self._subs)

    def _run(self) -> None:
        while True:
            with self._lock:
                subs = list(self._subs.values())
                if not subs:
                    self._thread = None
                    return
            now = time.monotonic()
            for sub in subs:
                if sub.due <= now and self._has(sub):
                    sub.due = max(sub.due + sub.period, now)
                    try:
                        sub.fn()
                    except Exception:
                        log.exception("an animation step failed; it is stopped")
                        sub.cancel()
            self._changed.clear()
            with self._lock:
                wait = min((s.due for s in self._subs.values()), default=now) - time.monotonic()
            if wait > 0:
                self._changed.wait(wait)


TICKER = Ticker()
