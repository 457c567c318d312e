"""The course: every Lesson subclass defined in a module of lessons/course/, ordered by number."""

from __future__ import annotations

import importlib
import pkgutil
import re
from functools import lru_cache

from . import mathtext
from .lesson import Lesson


@lru_cache(maxsize=1)
def lessons() -> tuple[type[Lesson], ...]:
    """All lessons, found by importing every module in lessons.course, sorted by number.

    Raises ValueError if two lessons share an id or a number, or a lesson lacks id/title/number.
    """
    from . import course

    found: list[type[Lesson]] = []
    for info in sorted(pkgutil.iter_modules(course.__path__), key=lambda i: i.name):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"{course.__name__}.{info.name}")
        for obj in vars(module).values():
            if isinstance(obj, type) and issubclass(obj, Lesson) and obj.__module__ == module.__name__ and obj.id:
                found.append(obj)
    for cls in found:
        if not (cls.title and cls.number > 0):
            raise ValueError(f"lesson {cls.id!r} ({cls.__module__}) needs a title and a number > 0")
    for attr in ("id", "number"):
        seen: dict = {}
        for cls in found:
            other = seen.setdefault(getattr(cls, attr), cls)
            if other is not cls:
                raise ValueError(
                    f"lessons {other.__module__} and {cls.__module__} share the {attr} {getattr(cls, attr)!r}"
                )
    return tuple(sorted(found, key=lambda c: c.number))


def get(lesson_id: str) -> type[Lesson]:
    """The lesson with this id; ValueError listing the known ids otherwise."""
    for cls in lessons():
        if cls.id == lesson_id:
            return cls
    raise ValueError(f"lesson_id: no lesson {lesson_id!r} (known: {', '.join(c.id for c in lessons())})")


def find(key: str) -> type[Lesson]:
    """The lesson named by its id ("pitch") or its number in the course ("3", as `screwlab lessons` prints it);
    ValueError listing the known ones otherwise."""
    key = str(key).strip()
    if key.isascii() and key.isdigit():
        for cls in lessons():
            if cls.number == int(key):
                return cls
        raise ValueError(
            f"no lesson number {key} (the course has lessons {lessons()[0].number}–{lessons()[-1].number})"
        )
    return get(key)


def neighbours(lesson_id: str) -> tuple[type[Lesson] | None, type[Lesson] | None]:
    """(previous, next) lesson in course order."""
    all_ = lessons()
    i = [c.id for c in all_].index(get(lesson_id).id)
    return (all_[i - 1] if i > 0 else None, all_[i + 1] if i + 1 < len(all_) else None)


_REFERENCE = re.compile(r"\{([Ll])esson:([a-z0-9-]+)\}")


def references(text: str) -> list[str]:
    """The ids named by `{lesson:ID}` references in a text, in order."""
    return [m.group(2) for m in _REFERENCE.finditer(text)]


def expand(text: str) -> str:
    """`{lesson:ID}` → "lesson N" (`{Lesson:ID}` → "Lesson N"), N the lesson's number; ValueError for an
    unknown id. Lessons refer to each other by id, so renumbering the course cannot leave a wrong number."""

    def number(m: re.Match) -> str:
        return f"{m.group(1)}esson {get(m.group(2)).number}"

    return _REFERENCE.sub(number, text)


def needs_line(cls: type[Lesson]) -> str:
    """The "You need" line that opens a lesson: the earlier lessons it builds on (markdown)."""
    parts = [cls.prerequisites] if cls.prerequisites else []
    parts += [f"lesson {get(i).number} ({get(i).title})" for i in cls.needs]
    if not parts:
        return ""
    listed = parts[0] if len(parts) == 1 else ", ".join(parts[:-1]) + " and " + parts[-1]
    return f"**You need:** {listed}."


def render(markdown: str) -> str:
    """Trusted lesson markdown (a text, a prompt, a solution, feedback) as the browser gets it: references
    numbered, LaTeX as MathML. Never for student input."""
    return mathtext.render(expand(markdown))
