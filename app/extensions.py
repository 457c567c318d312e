"""The app's public registry for extensions: pages and `screwlab` subcommands.

An extension is a module named by an entry point of the group "screwlab.extensions" (pyproject.toml);
importing it registers its pages (`register_page`, in screwlab.page) and its subcommands
(`register_subcommand`). The lessons are one: screwlab itself never imports them by name.
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Callable
from importlib import import_module
from importlib.metadata import entry_points

log = logging.getLogger("screwlab")

GROUP = "screwlab.extensions"
SUBCOMMANDS: list[Callable] = []  # each adds its parser(s) to the `screwlab` subparsers
_loaded: list[str] = []
_lock = threading.Lock()


def register_subcommand(add: Callable) -> Callable:
    """Decorator: add(subparsers) adds one or more subcommands to `screwlab`."""
    if add not in SUBCOMMANDS:
        SUBCOMMANDS.append(add)
    return add


def load_extensions() -> list[str]:
    """Import every module named in the "screwlab.extensions" entry points (once); their names."""
    with _lock:
        if not _loaded:
            for ep in sorted(entry_points(group=GROUP), key=lambda e: e.name):
                import_module(ep.value.split(":")[0])
                _loaded.append(ep.name)
        return list(_loaded)
