"""Feedback that teaches: the checker names the common mistakes, each with its own sentence."""

from __future__ import annotations

import math

import numpy as np
import pytest

from screwlab.lessons.exercise import MISTAKES, Exercise
from screwlab.lessons.latexfmt import TWIST, WRENCH, typed


def _exercise(value, **attrs) -> Exercise:
    class One(Exercise):
        key, title = "x", "x"

        def params(self, rng):
            return {}

        def answer(self, p):
            return np.asarray(value, dtype=float)

    for k, v in attrs.items():
        setattr(One, k, v)
    return One()


V = np.array([0.0, 0.0, 3.0, 0.0, -6.0, 1.0])


@pytest.mark.parametrize(
    "value,attrs,typed_text,mistake",
    [
        (V, {"labels": TWIST}, "(0, -6, 1, 0, 0, 3)", "swapped-twist"),
        (V, {"labels": WRENCH}, "(0, -6, 1, 0, 0, 3)", "swapped-wrench"),
        (V, {}, "(0, -6, 1, 0, 0, 3)", "swapped"),
        (V, {"labels": TWIST}, "(0, 0, -3, 0, 6, -1)", "sign"),
        ([[1.0, 2.0], [3.0, 4.0]], {}, "[1 3; 2 4]", "transposed"),
        ([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]], {}, "[1 4; 2 5; 3 6]", "transposed"),
        (math.pi / 3, {"angles": (0,)}, "60", "degrees"),
        ([math.pi / 2, 0.5], {"angles": (0,)}, "(90, 0.5)", "degrees"),
        (0.5 / (math.pi / 3), {"per_radian": (0,)}, "0.5/60", "per-degree"),
        (0.25, {"per_radian": (0,)}, "2*pi*0.25", "advance-for-pitch"),
        (2 * math.pi * 0.25, {"per_turn": (0,)}, "0.25", "pitch-for-advance"),
        ([0.6, 0.8, 0.0], {"unit": True}, "(3, 4, 0)", "not-unit"),
        ([0.6, 0.8, 0.0], {}, "(3, 4, 0)", "scaled"),
        (math.inf, {}, "1e6", "want-infinity"),
        (2.0, {}, "inf", "want-finite"),
        (math.inf, {}, "-inf", "infinity-sign"),
    ],
)
def test_each_common_mistake_gets_its_own_sentence(value, attrs, typed_text, mistake):
    ex = _exercise(value, **attrs)
    assert ex.check(typed(value, 12), {}).correct
    fb = ex.check(typed_text, {})
    assert not fb.correct and fb.kind == mistake, fb
    sentence = MISTAKES[mistake].split("{names}")[-1]
    assert sentence in fb.message


def test_the_sentences_are_all_different_and_render():
    from screwlab.lessons import mathtext

    assert len(set(MISTAKES.values())) == len(MISTAKES)
    for text in MISTAKES.values():
        mathtext.render(text.replace("{names}", "The value is"))


def test_an_infinite_pitch_has_no_sign():
    ex = _exercise(math.inf, unsigned_infinity=True)
    assert ex.check("inf", {}).correct and ex.check("-inf", {}).correct and ex.check("∞", {}).correct
    assert ex.check("1e9", {}).kind == "want-infinity"


def test_a_plain_wrong_answer_names_components_and_no_mistake():
    ex = _exercise(V, labels=TWIST)
    fb = ex.check("(0, 0, 3, 0, -6, 2)", {})
    assert fb.kind == "" and "$v_z$" in fb.message and fb.wrong == (5,)
    # a symmetric matrix's transpose is itself: nothing to say about transposing
    fb = _exercise(np.eye(2), **{}).check("[1 0; 0 2]", {})
    assert fb.kind == ""


def test_mistakes_never_accept_a_wrong_answer_nor_reveal_values():
    ex = _exercise(V, labels=TWIST)
    for text in ("(0, -6, 1, 0, 0, 3)", "(0, 0, -3, 0, 6, -1)", "(0, 0, 6, 0, -12, 2)"):
        fb = ex.check(text, {})
        assert not fb.correct and "-6" not in fb.message and "3" not in fb.message.replace("$", "")
