"""The app's public registry for extensions: pages, `screwlab` subcommands, questions for a class and the home
screen's Continue.

An extension is a module named by an entry point of the group "screwlab.extensions" (pyproject.toml);
importing it registers its pages (`register_page`, in screwlab.page), its subcommands
(`register_subcommand`), the questions its pages can put to a class (`register_questions`) and where a
learner can pick up (`register_resume`). The lessons are one: screwlab itself never imports them by name.
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Callable
from dataclasses import dataclass, field
from importlib import import_module
from importlib.metadata import entry_points

log = logging.getLogger("screwlab")

GROUP = "screwlab.extensions"
SUBCOMMANDS: list[Callable] = []  # each adds its parser(s) to the `screwlab` subparsers
QUESTION_SOURCES: list[Callable] = []  # each maps (page key, page params) to the questions of that page
RESUMES: list[Callable] = []  # each fn(app, learner) -> Resume | None
_loaded: list[str] = []
_lock = threading.Lock()


def register_subcommand(add: Callable) -> Callable:
    """Decorator: add(subparsers) adds one or more subcommands to `screwlab`."""
    if add not in SUBCOMMANDS:
        SUBCOMMANDS.append(add)
    return add


@dataclass(frozen=True)
class Verdict:
    """One checked answer: `message` is trusted markdown; `kind` names a common mistake ("" when none)."""

    correct: bool
    message: str
    kind: str = ""


@dataclass(frozen=True)
class Question:
    """A question a page can put to a class. `pose(seed)` draws its numbers from the seed (the same seed gives
    the same numbers in every process) and returns (prompt markdown, what to type); `check(text, seed)` a
    Verdict; `solution(seed)` markdown. Markdown here is trusted: the source renders its own math."""

    key: str
    title: str
    pose: Callable[[int], tuple[str, str]]
    check: Callable[[str, int], Verdict]
    solution: Callable[[int], str]


def register_questions(source: Callable) -> Callable:
    """Decorator: source(page_key, params) -> list[Question] (empty when that page has none)."""
    if source not in QUESTION_SOURCES:
        QUESTION_SOURCES.append(source)
    return source


def questions_for(page_key: str, params: dict) -> list[Question]:
    """Every registered source's questions for one page."""
    out: list[Question] = []
    for source in QUESTION_SOURCES:
        out += list(source(page_key, params) or ())
    return out


@dataclass(frozen=True)
class Resume:
    """Where a learner can pick up, offered first on the home screen: the button's label, one line of
    Markdown under it, the page (a PAGES key) and its parameters, and when the learner was there (the
    most recent Resume is offered; 0 for a first start)."""

    label: str
    detail: str
    page: str
    params: dict = field(default_factory=dict)
    at: float = 0.0


def register_resume(fn: Callable) -> Callable:
    """Decorator: fn(app, learner) -> Resume | None, asked each time a home screen opens."""
    if fn not in RESUMES:
        RESUMES.append(fn)
    return fn


def load_extensions() -> list[str]:
    """Import every module named in the "screwlab.extensions" entry points (once); their names."""
    with _lock:
        if not _loaded:
            for ep in sorted(entry_points(group=GROUP), key=lambda e: e.name):
                import_module(ep.value.split(":")[0])
                _loaded.append(ep.name)
        return list(_loaded)
