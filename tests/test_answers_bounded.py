"""Issue 12, item 7: the answer parser does bounded work on hostile text and refuses it in one clear line.

Reproduced from a plain tab: a 1,999-digit number cost about a second of the GIL per Check (and then read as
inf), 999 nested brackets raised RecursionError into the page guard. These tests failed on the regular-
expression parser; the speed itself is measured in benchmarks/bench_answers.py, not here.
"""

from __future__ import annotations

import sys

import numpy as np
import pytest

from screwlab.lessons.answers import MAX_DEPTH, MAX_LENGTH, MAX_NUMBER, AnswerError, parse_answer
from screwlab.lessons.exercise import Exercise


def test_a_1999_digit_number_is_refused_naming_the_limit():
    with pytest.raises(AnswerError) as err:
        parse_answer("1" * 1999)
    assert f"at most {MAX_NUMBER} characters" in str(err.value)


def test_a_number_that_overflows_is_refused_not_read_as_infinity():
    with pytest.raises(AnswerError, match="too large"):
        parse_answer("1e400")
    with pytest.raises(AnswerError, match="too large"):
        parse_answer("1e300 * 1e300")


def test_999_nested_brackets_are_refused_with_the_nesting_limit():
    for text in ("(" * 999 + "1" + ")" * 999, "[" * 999 + "1" + "]" * 999, "sqrt(" * 300 + "2" + ")" * 300):
        with pytest.raises(AnswerError) as err:
            parse_answer(text)
        assert f"at most {MAX_DEPTH}" in str(err.value)


def test_long_chains_of_signs_do_not_recurse():
    assert parse_answer("-" * 1000 + "1") == 1.0  # an even number of minus signs
    assert parse_answer("+-" * 500 + "2") == 2.0


def test_input_longer_than_the_limit_is_refused_before_any_parsing():
    with pytest.raises(AnswerError, match=f"more than {MAX_LENGTH} characters"):
        parse_answer("(" * (MAX_LENGTH + 1))


def test_unicode_digits_are_not_numbers():
    for text in ("٣", "１", "1٣"):
        with pytest.raises(AnswerError, match="unexpected"):
            parse_answer(text)


class _Scalar(Exercise):
    key, title = "s", "s"

    def params(self, rng):
        return {}

    def answer(self, p):
        return np.float64(1.0)


@pytest.mark.parametrize(
    "text",
    ["1" * 1999, "(" * 999 + "1" + ")" * 999, "9" * 5000, "1e99999", "(1," * 600, "sqrt(-1)"],
)
def test_check_answers_hostile_text_with_feedback(text):
    fb = _Scalar().check(text, {})
    assert not fb.correct and fb.message.startswith("Could not read")


def _line_events(text: str) -> int:
    """How many Python lines the parser runs for this text: its work, counted (not timed)."""
    count = 0

    def tracer(frame, event, arg):
        nonlocal count
        if event == "line":
            count += 1
        return tracer

    sys.settrace(tracer)
    try:
        parse_answer(text)
    except AnswerError:
        pass
    finally:
        sys.settrace(None)
    return count


@pytest.mark.parametrize(
    "unit",
    ["1 ", "-1, ", "sqrt(2)/2 ", "2*pi/3 ", "(1) ", "60 deg, ", "1-", "((", "1e5,", ";1 "],
)
def test_work_grows_linearly_with_the_length(unit):
    n = 150
    small, large = _line_events(unit * n), _line_events(unit * 2 * n)
    assert large <= 2.3 * small + 50, (small, large)
