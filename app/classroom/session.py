"""A class session as the teacher's process keeps it: its id and join code, who joined, who follows, the
question put to the class and every answer, and the results the console shows (plain data; no drawing)."""

from __future__ import annotations

import secrets
import threading
import time
from dataclasses import dataclass, field

CODE_ALPHABET = "ABCDEFGHJKLMNPQRSTUVWXYZ23456789"  # no 0/O, 1/I: read off a projector
CODE_LENGTH = 5
TOP_WRONG = 6  # wrong answers shown as bars; the rest are counted as "other"


def new_code() -> str:
    return "".join(secrets.choice(CODE_ALPHABET) for _ in range(CODE_LENGTH))


@dataclass
class Student:
    sid: str  # the learner's key (it survives a reload or a worker's restart), else "<worker>:<tab>"
    name: str
    worker: str
    following: bool = True


@dataclass
class Answer:
    sid: str
    name: str
    text: str
    correct: bool
    kind: str = ""
    at: float = field(default_factory=time.time)


@dataclass
class Posed:
    """A question put to the class: `seed` the same numbers for all, or None for fresh numbers each."""

    qid: int
    page: str
    params: dict
    key: str
    title: str
    seed: int | None
    revealed: bool = False

    def message(self) -> dict:
        return {
            "t": "question",
            "qid": self.qid,
            "page": self.page,
            "params": self.params,
            "key": self.key,
            "title": self.title,
            "seed": self.seed,
            "revealed": self.revealed,
        }


@dataclass
class Results:
    joined: int
    answered: int
    right: int
    wrong: list[tuple[str, int]]  # (answer as typed, normalised, or the mistake's name; count), most first
    missing: list[str]  # names of joined students who have not answered


def _normalise(text: str) -> str:
    return " ".join(text.replace(",", " , ").split()).strip()


class Session:
    """Thread-safe: the hub's reader threads and the console's callbacks both use it."""

    def __init__(self, session_id: str | None = None, code: str | None = None):
        self.id = session_id or time.strftime("%Y%m%d-%H%M%S")
        self.code = code or new_code()
        self.locked = False
        self.share_camera = False
        self.projector = False
        self._lock = threading.Lock()
        self._students: dict[str, Student] = {}
        self._answers: dict[int, dict[str, Answer]] = {}
        self._next_qid = 1
        self.question: Posed | None = None

    # -- the roster ------------------------------------------------------------------------------------
    def set_roster(self, worker: str, students: list[dict]) -> None:
        """The students a worker serves now, each {"tab", "name", "learner", "following"} (replaces what that
        worker said before)."""
        with self._lock:
            for sid in [sid for sid, s in self._students.items() if s.worker == worker]:
                del self._students[sid]
            for s in students:
                sid = str(s.get("learner") or f"{worker}:{s['tab']}")
                self._students[sid] = Student(sid, str(s["name"]), worker, bool(s.get("following", True)))

    def drop_worker(self, worker: str) -> None:
        self.set_roster(worker, [])

    def students(self) -> list[Student]:
        with self._lock:
            return sorted(self._students.values(), key=lambda s: (s.name.casefold(), s.sid))

    def counts(self) -> tuple[int, int]:
        """(joined, following)."""
        with self._lock:
            return len(self._students), sum(s.following for s in self._students.values())

    # -- questions -------------------------------------------------------------------------------------
    def pose(self, page: str, params: dict, key: str, title: str, same_numbers: bool) -> Posed:
        with self._lock:
            q = Posed(
                self._next_qid, page, dict(params), key, title, secrets.randbelow(2**31) if same_numbers else None
            )
            self._next_qid += 1
            self._answers[q.qid] = {}
            self.question = q
            return q

    def record(self, qid: int, answer: Answer) -> bool:
        """Keep a student's latest answer to question qid (False for an unknown question)."""
        with self._lock:
            if qid not in self._answers:
                return False
            self._answers[qid][answer.sid] = answer
            return True

    def answers(self, qid: int) -> list[Answer]:
        with self._lock:
            return sorted(self._answers.get(qid, {}).values(), key=lambda a: a.at)

    def results(self, qid: int) -> Results:
        with self._lock:
            answers = dict(self._answers.get(qid, {}))
            students = dict(self._students)
        groups: dict[str, int] = {}
        for a in answers.values():
            if not a.correct:
                label = a.kind or _normalise(a.text) or "(empty)"
                groups[label] = groups.get(label, 0) + 1
        wrong = sorted(groups.items(), key=lambda kv: (-kv[1], kv[0]))
        if len(wrong) > TOP_WRONG:
            other = sum(c for _, c in wrong[TOP_WRONG - 1 :])
            wrong = [*wrong[: TOP_WRONG - 1], ("other answers", other)]
        missing = sorted((s.name for sid, s in students.items() if sid not in answers), key=str.casefold)
        right = sum(a.correct for a in answers.values())
        return Results(len(students), len(answers), right, wrong, missing)
