"""A learner's progress through the course, kept in the app's learner records (screwlab.records).

`Progress(records, learner)` reads the learner's solved exercises once (when a page opens) and writes each
checked answer, each hint and solution opened, and where the learner is (lesson, section, exercise), each
committed as it happens. `resume` is the home screen's Continue (screwlab.extensions.register_resume);
`rows` / `write_table` / `write_csv` are `screwlab progress`.
"""

from __future__ import annotations

import csv
import time
from dataclasses import dataclass

from screwlab.extensions import Resume, register_resume
from screwlab.learners import printable
from screwlab.records import Learner, Records, spreadsheet_safe

from . import catalog

SECTIONS = ("text", "scene", "exercises")


class Progress:
    """One learner's solved exercises, and the writes of what they do (see the module docstring)."""

    def __init__(self, records: Records, learner: Learner):
        self.records = records
        self.learner = learner
        self.solved: set[tuple[str, str]] = set(records.solved(learner))
        self._place: dict | None = None

    def is_solved(self, lesson_id: str, key: str) -> bool:
        return (lesson_id, key) in self.solved

    def check(self, lesson_id: str, key: str, answer: str, params: dict, correct: bool) -> None:
        """Record one checked answer (and the exercise as solved, if it is right)."""
        self.records.record_answer(self.learner, lesson_id, key, answer, params, correct)
        if correct:
            self.solved.add((lesson_id, key))

    def reveal(self, lesson_id: str, key: str, kind: str) -> None:
        self.records.record_reveal(self.learner, lesson_id, key, kind)

    def visit(self, lesson_id: str, section: str = "text", exercise: str | None = None) -> None:
        """The learner is at this lesson's section (and exercise); written only when it changes."""
        place = {"id": lesson_id, "section": section} | ({"exercise": exercise} if exercise else {})
        if place != self._place:
            self.records.set_place(self.learner, "lesson", place)
            self._place = place

    def which(self, lesson_id: str) -> list[int]:
        """The numbers (1, 2, …) of the lesson's solved exercises."""
        cls = catalog.get(lesson_id)
        return [i + 1 for i, e in enumerate(cls.exercises) if (cls.id, e.key) in self.solved]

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
        return f"{here}{a} of {b} in the course"


def for_tab(client, app) -> Progress:
    """The progress of the tab's learner (the default learner, in memory, without an app)."""
    if app is None:
        records = Records(None)
        return Progress(records, records.default_learner())
    return Progress(app.records, app.learner(client))


def solved_text(progress: Progress, lesson_id: str) -> str:
    """'2 of 3 solved (1, 3)', '0 of 3 solved'."""
    k, n = progress.count(lesson_id)
    which = progress.which(lesson_id)
    return f"{k} of {n} solved" + (f" ({', '.join(map(str, which))})" if which else "")


@register_resume
def resume(app, learner: Learner) -> Resume | None:
    """Continue where the learner was (lesson, exercise); a new learner starts at lesson 1."""
    progress = Progress(app.records, learner)
    place = app.records.place(learner)
    cls = None
    if place is not None and place.page == "lesson":
        try:
            cls = catalog.get(str(place.params.get("id")))
        except ValueError:  # a lesson that is no longer in the course
            cls = None
    if cls is None:
        first = catalog.lessons()[0]
        n = len(catalog.lessons())
        return Resume(
            f"Start: lesson {first.number}",
            f"**{first.title}**: the first of {n} lessons with live scenes and checked exercises.",
            "lesson",
            {"id": first.id},
        )
    params = {"id": cls.id}
    where = ""
    keys = [e.key for e in cls.exercises]
    if place.params.get("exercise") in keys:
        i = keys.index(place.params["exercise"])
        params["exercise"] = keys[i]
        where = f" · you were on exercise {i + 1}, {cls.exercises[i].title}"
    elif place.params.get("section") in SECTIONS:
        where = f" · you were on the {place.params['section']}"
    k, n = progress.count()
    detail = f"**{cls.title}**: {solved_text(progress, cls.id)} in this lesson, {k} of {n} in the course{where}."
    return Resume(f"Continue: lesson {cls.number}", detail, "lesson", params, place.at)


# -- `screwlab progress` -----------------------------------------------------------------------------------------
COLUMNS = ("learner", "lesson", "solved", "of", "which", "attempts", "right", "hints", "solutions", "last active")


@dataclass(frozen=True)
class Row:
    learner: Learner
    lesson: str  # "12. Statics", "" for a learner with no work yet, or the lesson id of one not in the course
    lesson_id: str
    solved: int
    total: int
    which: tuple[int, ...]
    attempts: int
    right: int
    hints: int
    solutions: int
    last: float


def rows(records: Records) -> list[Row]:
    """One row per learner and lesson worked on (named learners with no work get one empty row)."""
    order = {c.id: i for i, c in enumerate(catalog.lessons())}
    found: dict[tuple[str, str], dict] = {}
    learners: dict[str, Learner] = {}
    for a in records.activity():
        learners[a.learner.id] = a.learner
        r = found.setdefault((a.learner.id, a.lesson), {"att": 0, "right": 0, "hints": 0, "sol": 0, "last": 0.0})
        r["att"] += a.attempts
        r["right"] += a.correct
        r["hints"] += a.hints
        r["sol"] += a.solutions
        r["last"] = max(r["last"], a.last_at)
    out = []
    for learner in records.learners():
        mine = sorted((lid for (who, lid) in found if who == learner.id), key=lambda i: (order.get(i, 1e9), i))
        if not mine:
            if learner.name:
                out.append(Row(learner, "", "", 0, 0, (), 0, 0, 0, 0, 0.0))
            continue
        progress = Progress(records, learner)
        for lid in mine:
            r = found[(learner.id, lid)]
            if lid in order:
                cls = catalog.get(lid)
                k, n = progress.count(lid)
                title, which = f"{cls.number}. {cls.title}", tuple(progress.which(lid))
            else:
                k = n = 0
                title, which = lid, ()
            out.append(Row(learner, title, lid, k, n, which, r["att"], r["right"], r["hints"], r["sol"], r["last"]))
    return out


def _when(t: float) -> str:
    return time.strftime("%Y-%m-%d %H:%M", time.localtime(t)) if t else ""


def _cells(r: Row) -> list[str]:
    return [
        printable(r.learner.label),
        printable(r.lesson) if r.lesson else "(nothing yet)",
        str(r.solved) if r.lesson else "",
        str(r.total) if r.lesson else "",
        " ".join(map(str, r.which)),
        *(str(x) if r.lesson else "" for x in (r.attempts, r.right, r.hints, r.solutions)),
        _when(r.last),
    ]


def write_table(table: list[Row], out) -> None:
    """The rows as an aligned text table (learner names with control characters escaped)."""
    cells = [list(COLUMNS)] + [_cells(r) for r in table]
    widths = [max(len(row[i]) for row in cells) for i in range(len(COLUMNS))]
    numeric = {2, 3, 5, 6, 7, 8}
    for j, row in enumerate(cells):
        line = "  ".join(c.rjust(w) if i in numeric else c.ljust(w) for i, (c, w) in enumerate(zip(row, widths)))
        print(line.rstrip(), file=out)
        if j == 0:
            print("  ".join("-" * w for w in widths), file=out)


def write_csv(table: list[Row], path) -> None:
    """The rows as CSV (UTF-8, one header line): learner, learner id, lesson number, id and title, solved,
    total, which, attempts, right, hints, solutions, last active (ISO 8601, local time)."""
    header = ["learner", "learner_id", "lesson", "lesson_id", "solved", "total", "which"]
    header += ["attempts", "right", "hints", "solutions", "last_active"]
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(header)
        for r in table:
            last = time.strftime("%Y-%m-%dT%H:%M:%S", time.localtime(r.last)) if r.last else ""
            name, lesson = spreadsheet_safe(r.learner.name or r.learner.label), spreadsheet_safe(r.lesson)
            which = " ".join(map(str, r.which))
            counts = [r.solved, r.total, which, r.attempts, r.right, r.hints, r.solutions]
            w.writerow([name, r.learner.id, lesson, r.lesson_id, *counts, last])
