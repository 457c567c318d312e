"""The lessons' exercises as questions a teacher can put to a class (screwlab.extensions.register_questions):
the same seed draws the same numbers in every process, so "the same numbers for all" sends only a seed."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from screwlab.extensions import Question, Verdict, register_questions

from . import catalog


@lru_cache(maxsize=512)
def _params(lesson_id: str, index: int, seed: int):
    exercise = catalog.get(lesson_id).exercises[index]
    return exercise, exercise.params(np.random.default_rng(seed))


def _question(lesson_id: str, index: int) -> Question:
    exercise = catalog.get(lesson_id).exercises[index]

    def pose(seed: int) -> tuple[str, str]:
        ex, p = _params(lesson_id, index, seed)
        return catalog.render(ex.prompt(p)), catalog.render(f"Type {ex.expected(p)}.")

    def check(text: str, seed: int) -> Verdict:
        ex, p = _params(lesson_id, index, seed)
        fb = ex.check(text, p)
        return Verdict(fb.correct, catalog.render(fb.message), fb.kind)

    def solution(seed: int) -> str:
        ex, p = _params(lesson_id, index, seed)
        return catalog.render("**Solution.** " + ex.solution(p))

    return Question(f"{lesson_id}/{exercise.key}", exercise.title, pose, check, solution)


@register_questions
def lesson_questions(page_key: str, params: dict) -> list[Question]:
    """The exercises of the lesson page `params["id"]`."""
    if page_key != "lesson" or "id" not in params:
        return []
    try:
        cls = catalog.get(str(params["id"]))
    except ValueError:
        return []
    return [_question(cls.id, i) for i in range(len(cls.exercises))]
