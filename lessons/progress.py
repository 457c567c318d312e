"""Per-tab progress: which exercises this browser tab has solved (kept on the server, per client id)."""

from __future__ import annotations

import threading
from dataclasses import dataclass, field

from . import catalog


@dataclass
class Progress:
    """The set of solved (lesson id, exercise key) pairs of one tab."""

    solved: set[tuple[str, str]] = field(default_factory=set)

    def mark(self, lesson_id: str, key: str) -> None:
        self.solved.add((lesson_id, key))

    def is_solved(self, lesson_id: str, key: str) -> bool:
        return (lesson_id, key) in self.solved

    def count(self, lesson_id: str | None = None) -> tuple[int, int]:
        """(solved, total) exercises in one lesson, or in the whole course for None."""
        course = catalog.lessons() if lesson_id is None else (catalog.get(lesson_id),)
        keys = [(c.id, e.key) for c in course for e in c.exercises]
        return sum(k in self.solved for k in keys), len(keys)

    def summary(self, lesson_id: str | None = None) -> str:
        here = ""
        if lesson_id is not None:
            a, b = self.count(lesson_id)
            here = f"{a} of {b} exercises solved here, "
        a, b = self.count()
        return f"{here}{a} of {b} in the course (this tab)"


_lock = threading.Lock()
_by_client: dict[int, Progress] = {}
_servers: set[int] = set()


def for_tab(client, server=None) -> Progress:
    """The progress of this tab; with `server`, it is forgotten when the tab disconnects."""
    with _lock:
        if server is not None and id(server) not in _servers:
            _servers.add(id(server))
            server.on_client_disconnect(lambda c: forget(c.client_id))
        return _by_client.setdefault(client.client_id, Progress())


def forget(client_id: int) -> None:
    with _lock:
        _by_client.pop(client_id, None)
