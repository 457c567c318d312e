"""Exercises: random parameters, a prompt, an answer computed by screwcore, and a checker.

A subclass defines `params(rng)`, `prompt(p)`, `answer(p)` (via screwcore, from the parameters
alone), `hint(p)` and `solution(p)`; `check(text, p)` parses the typed text (lessons.answers,
never eval) and compares it component by component with `answer(p)`:
|typed − answer| ≤ atol + rtol·|answer| (infinities must match exactly).
Prompts, hints and solutions are markdown with LaTeX (rendered by lessons.mathtext).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .answers import AnswerError, describe_shape, parse_answer
from .latexfmt import TWIST, WRENCH, vec

Params = dict[str, Any]


@dataclass(frozen=True)
class Feedback:
    """The verdict on one typed answer. `message` is trusted markdown with LaTeX (it never echoes
    the student's text beyond one quoted character); `wrong` lists flat indices of wrong components;
    `kind` names a recognised common mistake (a key of MISTAKES), or is empty (a classroom groups answers by it)."""

    correct: bool
    message: str
    wrong: tuple[int, ...] = ()
    kind: str = ""


# The common mistakes the checker recognises, each with its own sentence (markdown with LaTeX).
MISTAKES = {
    "swapped-twist": (
        "The two halves are swapped: you wrote $(v, \\omega)$, but a twist is $V = (\\omega, v)$, the angular "
        "velocity first."
    ),
    "swapped-wrench": (
        "The two halves are swapped: you wrote $(f, m)$, but a wrench is $F = (m, f)$, the moment first."
    ),
    "swapped": "The two halves of the vector are swapped: its first three numbers belong last.",
    "sign": (
        "Every sign is flipped: you have the right numbers with the opposite sign. Check the order of a cross "
        "product ($a\\times b = -b\\times a$), the sense of turning, or which body acts on which."
    ),
    "transposed": ("This is the transpose of the answer: rows and columns are swapped. Type the matrix row by row."),
    "degrees": (
        "That looks like degrees: the answer is in radians. Convert ($180° = \\pi$) or type the unit, "
        "as in `60 deg` or `pi/3`."
    ),
    "per-degree": (
        "That looks like a division by an angle in degrees: the pitch is per radian. Use the angle in radians "
        "($180° = \\pi$)."
    ),
    "pitch-for-advance": (
        "That is the pitch $h$, the slide per radian; one full turn is $2\\pi$ radians, so the advance per turn "
        "is $2\\pi h$."
    ),
    "advance-for-pitch": (
        "That is the advance per turn $2\\pi h$; the pitch $h$ is the slide per radian: divide by $2\\pi$."
    ),
    "not-unit": (
        "Your vector points the right way but is not of unit length: the question asks for a unit one. Divide "
        "it by its length (for a screw: by $|\\omega|$, or by $|v|$ when $\\omega = 0$)."
    ),
    "scaled": (
        "Your answer points the right way but has the wrong size: check the magnitudes (a rate, a length, a mass)."
    ),
    "want-infinity": "{names} infinite here: type `inf`.",
    "want-finite": "{names} finite here, not $\\infty$.",
    "infinity-sign": "{names} $\\infty$ with the other sign: check the sign.",
}


class Exercise:
    """One checked exercise. Override params, prompt, answer, hint, solution; set key and title.

    `labels`: LaTeX names of the answer's components in flat order (e.g. latexfmt.TWIST), used in
    feedback ("$v_x$ is off"); empty means "component 2". Matrices are named by row and column.
    The checker recognises common mistakes (MISTAKES); an exercise says which of its components are angles
    in radians (`angles`), slides per radian (`per_radian`: typing the advance per turn, or dividing by
    degrees) or advances per turn (`per_turn`), whether a unit vector or screw is asked (`unit`), and
    whether an infinite answer has no sign (`unsigned_infinity`, a pitch).
    """

    key: str = ""
    title: str = ""
    labels: tuple[str, ...] = ()
    atol: float = 5e-3
    rtol: float = 1e-3
    angles: tuple[int, ...] = ()
    per_radian: tuple[int, ...] = ()
    per_turn: tuple[int, ...] = ()
    unit: bool = False
    unsigned_infinity: bool = False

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

    def trivial(self, p: Params) -> str:
        """Why these parameters make a trivial question ('' if they do not): the answer is 0 (every component),
        the identity, or an array the prompt shows, unchanged. Exercises may add their own reasons."""
        want = np.asarray(self.answer(p), dtype=float)
        if want.size and np.all(np.abs(want) < 1e-9):
            return "the answer is zero"
        if want.ndim == 2 and want.shape[0] == want.shape[1] and np.allclose(want, np.eye(want.shape[0])):
            return "the answer is the identity"
        if want.ndim:
            prompt = self.prompt(p)
            for k, v in p.items():
                v = np.asarray(v)
                if v.shape == want.shape and v.dtype.kind in "fi" and np.allclose(v, want) and vec(v) in prompt:
                    return f"the answer is the given {k}"
        return ""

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

    def _close(self, got, want) -> np.ndarray:
        ok = np.isclose(got, want, rtol=self.rtol, atol=self.atol)
        inf = np.isinf(want) & np.isinf(got)
        return ok | (inf if self.unsigned_infinity else inf & (got == want))

    def _mistake(self, got: np.ndarray, want: np.ndarray, wrong: np.ndarray) -> tuple[str, list[int]]:
        """(key of MISTAKES, the components it concerns) for the first recognised mistake, or ('', [])."""
        g, w = got.ravel(), want.ravel()
        idx = [int(i) for i in np.flatnonzero(wrong)]
        inf_w, inf_g = np.isinf(w), np.isinf(g)
        if (inf_w | inf_g)[idx].any():
            want_inf = [i for i in idx if inf_w[i] and not inf_g[i]]
            want_fin = [i for i in idx if inf_g[i] and not inf_w[i]]
            sign = [i for i in idx if inf_g[i] and inf_w[i]]
            for key, which in (("want-infinity", want_inf), ("want-finite", want_fin), ("infinity-sign", sign)):
                if which:
                    return key, which
        if not np.all(np.isfinite(g)) or not np.all(np.isfinite(w)):
            return "", []

        def close(x):
            return bool(np.all(self._close(x, w)))

        if w.shape == (6,) and np.any(w[:3] != w[3:]) and close(np.concatenate([g[3:], g[:3]])):
            labels = tuple(self.labels)
            kind = "twist" if labels == TWIST else "wrench" if labels == WRENCH else ""
            return ("swapped-" + kind if kind else "swapped"), idx
        if w.size > 1 and np.any(np.abs(w) > self.atol) and close(-g):
            return "sign", idx
        if want.ndim == 2 and want.shape[0] == want.shape[1] and close(got.T.ravel()):
            return "transposed", idx
        for attr, key, factor in (
            ("angles", "degrees", 180.0 / math.pi),
            ("per_radian", "per-degree", math.pi / 180.0),
            ("per_radian", "advance-for-pitch", 2 * math.pi),
            ("per_turn", "pitch-for-advance", 1 / (2 * math.pi)),
        ):
            comps = set(getattr(self, attr))
            if comps and set(idx) <= comps:
                fixed = g.copy()
                fixed[idx] = g[idx] / factor
                if close(fixed):
                    return key, idx
        if w.size > 1 and np.linalg.norm(w) > self.atol and np.linalg.norm(g) > self.atol:
            k = float(g @ w) / float(w @ w)
            if k > 0 and abs(k - 1) > 1e-6 and close(g / k):
                return ("not-unit" if self.unit else "scaled"), idx
        return "", []

    def check(self, text: str, p: Params) -> Feedback:
        """Parse `text` and compare with answer(p); the message names wrong components (and a recognised
        common mistake), never their values."""
        try:
            got = parse_answer(text)
        except AnswerError as exc:
            return Feedback(False, f"Could not read the answer: {exc}.")
        want = np.asarray(self.answer(p), dtype=np.float64)
        if want.ndim <= 1 and got.size == max(want.size, 1) and np.squeeze(got).ndim <= 1:
            got = got.reshape(want.shape)
        if got.shape != want.shape:
            message = f"Expected {describe_shape(want.shape)}, got {describe_shape(got.shape)}."
            if got.ndim == 2 and got.shape == want.shape[::-1]:
                return Feedback(False, message + " " + MISTAKES["transposed"], kind="transposed")
            return Feedback(False, message)
        ok = self._close(got, want)
        if ok.all():
            return Feedback(True, "Correct.")
        wrong = tuple(int(i) for i in np.flatnonzero(~ok.ravel()))
        mistake, which = self._mistake(got, want, ~ok.ravel())
        if mistake:
            sentence = MISTAKES[mistake]
            if "{names}" in sentence:
                names = [self._name(i, want.shape) for i in which]
                subject = names[0] if len(names) == 1 else ", ".join(names[:-1]) + " and " + names[-1]
                verb = "is" if len(names) == 1 else "are"
                sentence = sentence.replace("{names}", f"{subject[0].upper()}{subject[1:]} {verb}")
            return Feedback(False, f"Not yet. {sentence}", wrong, mistake)
        flip = np.isclose(-got, want, rtol=self.rtol, atol=self.atol).ravel()
        names = [self._name(i, want.shape) + (" (wrong sign)" if flip[i] else "") for i in wrong]
        verb = "is" if len(names) == 1 else "are"
        tail = f" ({want.size - len(wrong)} of {want.size} right)" if want.size > 1 else ""
        return Feedback(False, f"Not yet: {', '.join(names)} {verb} off.{tail}", wrong)
