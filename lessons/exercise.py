"""Exercises: random parameters, a prompt, an answer computed by screwcore, and a checker.

A subclass defines `params(rng)`, `prompt(p)`, `answer(p)` (via screwcore, from the parameters
alone), `hint(p)` and `solution(p)`; `check(text, p)` parses the typed text (lessons.answers,
never eval) and compares it component by component with `answer(p)`:
|typed − answer| ≤ atol + rtol·|answer| (infinities must match exactly).
Prompts, hints and solutions are markdown with LaTeX (rendered by lessons.mathtext).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .answers import AnswerError, describe_shape, parse_answer

Params = dict[str, Any]


@dataclass(frozen=True)
class Feedback:
    """The verdict on one typed answer. `message` is trusted markdown with LaTeX (it never echoes
    the student's text beyond one quoted character); `wrong` lists flat indices of wrong components."""

    correct: bool
    message: str
    wrong: tuple[int, ...] = ()


class Exercise:
    """One checked exercise. Override params, prompt, answer, hint, solution; set key and title.

    `labels`: LaTeX names of the answer's components in flat order (e.g. latexfmt.TWIST), used in
    feedback ("$v_x$ is off"); empty means "component 2". Matrices are named by row and column.
    """

    key: str = ""
    title: str = ""
    labels: tuple[str, ...] = ()
    atol: float = 5e-3
    rtol: float = 1e-3

    def params(self, rng: np.random.Generator) -> Params:
        """Fresh random parameters (plain numbers / arrays), drawn from rng only."""
        raise NotImplementedError

    def prompt(self, p: Params) -> str:
        raise NotImplementedError

    def answer(self, p: Params) -> np.ndarray:
        """The exact answer, computed with screwcore from p."""
        raise NotImplementedError

    def hint(self, p: Params) -> str:
        raise NotImplementedError

    def solution(self, p: Params) -> str:
        raise NotImplementedError

    def expected(self, p: Params) -> str:
        """What to type: 'a vector of 6 numbers (ω_x, …)' (markdown with LaTeX)."""
        shape = np.shape(self.answer(p))
        text = describe_shape(shape)
        if self.labels and len(shape) == 1 and len(self.labels) == shape[0]:
            text += " $(" + ", ".join(self.labels) + ")$"
        return text

    def _name(self, i: int, shape: tuple[int, ...]) -> str:
        if len(shape) == 2:
            r, c = divmod(i, shape[1])
            return f"the entry in row {r + 1}, column {c + 1}"
        if self.labels and i < len(self.labels):
            return f"${self.labels[i]}$"
        return f"component {i + 1}" if shape else "the value"

    def check(self, text: str, p: Params) -> Feedback:
        """Parse `text` and compare with answer(p); the message names wrong components, not their values."""
        try:
            got = parse_answer(text)
        except AnswerError as exc:
            return Feedback(False, f"Could not read the answer: {exc}.")
        want = np.asarray(self.answer(p), dtype=np.float64)
        if want.ndim <= 1 and got.size == max(want.size, 1) and np.squeeze(got).ndim <= 1:
            got = got.reshape(want.shape)
        if got.shape != want.shape:
            return Feedback(False, f"Expected {describe_shape(want.shape)}, got {describe_shape(got.shape)}.")
        ok = np.isclose(got, want, rtol=self.rtol, atol=self.atol) | ((got == want) & np.isinf(want))
        if ok.all():
            return Feedback(True, "Correct.")
        wrong = tuple(int(i) for i in np.flatnonzero(~ok.ravel()))
        flip = np.isclose(-got, want, rtol=self.rtol, atol=self.atol).ravel()
        names = [self._name(i, want.shape) + (" (wrong sign)" if flip[i] else "") for i in wrong]
        verb = "is" if len(names) == 1 else "are"
        tail = f" ({want.size - len(wrong)} of {want.size} right)" if want.size > 1 else ""
        return Feedback(False, f"Not yet: {', '.join(names)} {verb} off.{tail}", wrong)
