"""The answer parser on typical and hostile input: CPU time per parse (µs), best of many rounds.

Issue 12 (item 7) measured about 1 s of the GIL per Check for a 1,999-digit number with the regular-
expression parser; the grammar of screwlab.lessons.answers makes one pass over at most MAX_LENGTH
characters, so every row stays under TARGET_US.
"""

from __future__ import annotations

from benchmarks.bench_kinematics import best_seconds
from screwlab.lessons.answers import MAX_LENGTH, AnswerError, parse_answer

TARGET_US = 20_000.0  # 20 ms: a Check must never hold the server noticeably
CASES = {
    "a number": "1.5",
    "sqrt(2)/2": "sqrt(2)/2",
    "a twist": "(0, 0, 3, 0, -6, 0)",
    "a 4×4 matrix": "[1 0 0 1; 0 1 0 2; 0 0 1 3; 0 0 0 1]",
    "1,999 digits": "1" * 1999,
    "999 nested (": "(" * 999 + "1" + ")" * 999,
    "1,999 signs": "-" * 1999 + "1",
    "666 entries": "1, " * 666,
    "400 sums": "1+" * 400 + "1",
    "too long": "1" * (MAX_LENGTH + 1),
}


def _parse(text):
    try:
        parse_answer(text)
    except AnswerError:
        pass


def table():
    rows = []
    for name, text in CASES.items():
        us = best_seconds(lambda text=text: _parse(text), budget=0.3) * 1e6
        rows.append([name, len(text), us, TARGET_US, "ok" if us <= TARGET_US else "SLOW"])
    return "answer parser (CPU µs per parse)", ["input", "chars", "µs", "target µs", ""], rows
