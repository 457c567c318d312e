"""The answer parser, the feedback of Exercise.check, and the LaTeX → MathML conversion."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from screwlab.lessons import mathtext
from screwlab.lessons.answers import AnswerError, parse_answer
from screwlab.lessons.exercise import Exercise
from screwlab.lessons.latexfmt import TWIST, typed


@pytest.mark.parametrize(
    "text,expected",
    [
        ("1.5", 1.5),
        ("-2e-3", -0.002),
        (".5", 0.5),
        ("+3", 3.0),
        ("−4", -4.0),  # unicode minus
        ("pi", math.pi),
        ("-pi/2", -math.pi / 2),
        ("2pi", 2 * math.pi),
        ("3*pi/4", 3 * math.pi / 4),
        ("π/3", math.pi / 3),
        ("inf", math.inf),
        ("-Infinity", -math.inf),
        ("∞", math.inf),
        ("(1, 2, 3)", [1.0, 2.0, 3.0]),
        ("[1 2 3]", [1.0, 2.0, 3.0]),
        ("1 2 3", [1.0, 2.0, 3.0]),
        ("1,2,3", [1.0, 2.0, 3.0]),
        ("( 0 , -6e0 ,pi )", [0.0, -6.0, math.pi]),
        ("[[1,0],[0,1]]", [[1.0, 0.0], [0.0, 1.0]]),
        ("1,2;3,4", [[1.0, 2.0], [3.0, 4.0]]),
        ("[1 2; 3 4]", [[1.0, 2.0], [3.0, 4.0]]),
        ("[1 2; 3 4;]", [[1.0, 2.0], [3.0, 4.0]]),
        ("[1, 2]; [3, 4]", [[1.0, 2.0], [3.0, 4.0]]),
        # arithmetic (issue 17): + − × ÷, sqrt, pi, deg
        ("sqrt(2)/2", math.sqrt(2) / 2),
        ("2*pi/3", 2 * math.pi / 3),
        ("60 deg", math.pi / 3),
        ("60°", math.pi / 3),
        ("-90deg", -math.pi / 2),
        ("1/3", 1 / 3),
        ("1+2", 3.0),
        ("1 - 2", -1.0),
        ("2 × 3 ÷ 4", 1.5),
        ("2·3", 6.0),
        ("(1 + 2)/3", 1.0),
        ("-sqrt(3)/2", -math.sqrt(3) / 2),
        ("1/sqrt(2)", 1 / math.sqrt(2)),
        ("3sqrt(2)", 3 * math.sqrt(2)),
        ("√(4)", 2.0),
        ("1.2 rad", 1.2),
        ("30 + 30 deg", math.pi / 3),  # the unit applies to the whole entry
        ("2*inf", math.inf),
        ("1 -2", [1.0, -2.0]),  # a space before a sign starts a new entry (as in MATLAB)
        ("1 - 2 3", [-1.0, 3.0]),
        ("(sqrt(2)/2, -sqrt(2)/2, 0)", [math.sqrt(2) / 2, -math.sqrt(2) / 2, 0.0]),
        ("0 pi/2 0", [0.0, math.pi / 2, 0.0]),
        ("(90 deg, 0 deg, -45 deg)", [math.pi / 2, 0.0, -math.pi / 4]),
        ("[1/2 0; 0 1/3]", [[0.5, 0.0], [0.0, 1 / 3]]),
        ("(0)", [0.0]),
        ("0", 0.0),
    ],
)
def test_accepts(text, expected):
    np.testing.assert_array_equal(parse_answer(text), np.array(expected))


@pytest.mark.parametrize(
    "text,words",
    [
        ("__import__('os')", "unexpected `_` at position 1"),
        ("exec('1')", "unexpected `e`"),
        ("os.system('ls')", "unexpected `o`"),
        ("nan", "unexpected `n`"),
        ("sin(1)", "the only words are pi, inf, sqrt and deg"),
        ("2^3", "powers"),
        ("sqrt 2", "needs brackets"),
        ("sqrt(-1)", "negative"),
        ("sqrt(1, 2)", "takes one number"),
        ("inf - inf", "not a number"),
        ("1/0", "division by zero"),
        ("(1, 2) + 1", "not to a whole vector"),
        ("(1, 2) deg", "applies to one number"),
        ("deg", "needs a number before it"),
        ("2 *", "missing at the end"),
        ("* 2", "a number is missing"),
        ("1(2)", "separate entries by commas or spaces"),
        ("1.2.3", "separate entries"),
        ("x", "unexpected `x`"),
        ("", "empty answer"),
        ("   ", "empty answer"),
        ("()", "empty brackets"),
        ("(1, 2", "never closed"),
        ("(1, 2]", "unbalanced"),
        ("1, 2)", "unbalanced"),
        ("1,,2", "empty entry"),
        ("1, 2,", "nothing after the comma"),
        ("[[1, 2], [3]]", "different lengths"),
        ("[1, [2, 3]]", "mixing numbers and rows"),
        ("[[[1, 2]], [[3, 4]]]", "nested"),
        ("pi/0", "division by zero"),
        ("1e", "the exponent at position 2 needs digits"),
        (".", "a lone `.`"),
        ("<b>1</b>", "unexpected `<`"),
        ("1`2", "a backtick"),
    ],
)
def test_rejects_with_a_clear_message(text, words):
    with pytest.raises(AnswerError) as err:
        parse_answer(text)
    assert words in str(err.value)
    assert isinstance(err.value, ValueError)


def test_rejects_very_long_input():
    with pytest.raises(AnswerError, match="too long"):
        parse_answer("1 " * 5000)


@given(st.lists(st.floats(allow_nan=False, allow_infinity=False, width=64), min_size=1, max_size=8))
def test_round_trip_of_printed_vectors(xs):
    text = "(" + ", ".join(repr(x) for x in xs) + ")"
    np.testing.assert_array_equal(parse_answer(text), np.array(xs))


@given(st.text(max_size=30))
def test_arbitrary_text_parses_or_raises_answer_error(text):
    try:
        out = parse_answer(text)
    except AnswerError:
        return
    assert out.dtype == np.float64 and out.ndim <= 2
    assert not np.isnan(out).any()


class _TwistExercise(Exercise):
    key, title, labels = "t", "t", TWIST

    def params(self, rng):
        return {}

    def answer(self, p):
        return np.array([0.0, 0.0, 3.0, 0.0, -6.0, 0.0])


class _MatrixExercise(_TwistExercise):
    def answer(self, p):
        return np.eye(2)


def test_feedback_names_the_wrong_component_without_the_value():
    ex = _TwistExercise()
    assert ex.check("(0, 0, 3, 0, -6, 0)", {}).correct
    assert ex.check("0 0 3 0 -6.001 0", {}).correct  # within the tolerance
    fb = ex.check("(0, 0, 3, 0, -6, 1)", {})
    assert not fb.correct and fb.wrong == (5,) and "$v_z$" in fb.message and "-6" not in fb.message
    fb = ex.check("(0, 0, 3, 0, 6, 0)", {})
    assert fb.wrong == (4,) and "wrong sign" in fb.message
    fb = ex.check("(0, 0, 3)", {})
    assert "Expected a vector of 6 numbers, got a vector of 3 numbers" in fb.message
    fb = ex.check("[0 0 3; 0 -6 0]", {})
    assert not fb.correct and "Expected" in fb.message
    assert ex.check("[[0, 0, 3, 0, -6, 0]]", {}).correct  # a 1×6 row counts as the vector


def test_matrix_feedback_names_row_and_column():
    ex = _MatrixExercise()
    assert ex.check("[1 0; 0 1]", {}).correct
    fb = ex.check("[1 0; 2 1]", {})
    assert fb.wrong == (2,) and "row 2, column 1" in fb.message
    assert "Expected a 2×2 matrix" in ex.check("1 0 0 1", {}).message


def test_infinite_answers_must_match_exactly():
    class Inf(_TwistExercise):
        labels = ()

        def answer(self, p):
            return np.float64(math.inf)

    assert Inf().check("inf", {}).correct
    assert not Inf().check("1e300", {}).correct
    assert not Inf().check("-inf", {}).correct


def test_typed_values_parse_back():
    for v in (1.25, [1.0, -2.0, math.inf], np.eye(3)):
        np.testing.assert_allclose(parse_answer(typed(v)), np.asarray(v, float))


def test_mathtext_inline_display_code_and_escaped_dollars():
    out = mathtext.render(r"Price \$5, inline $x_1$, `code $y$`, and $$V = (\omega, v)$$")
    assert "$5" in out and "`code $y$`" in out
    assert out.count('display="inline"') == 1 and out.count('display="block"') == 1
    assert "<msub><mi>x</mi><mn>1</mn></msub>" in out
    assert "_" not in out.split("`")[0].split("inline")[1]  # underscores inside MathML are entities


def test_mathtext_refuses_bad_latex():
    with pytest.raises(mathtext.MathError):
        mathtext.latex(r"\frac{1}{")
    with pytest.raises(mathtext.MathError, match="unknown LaTeX command"):
        mathtext.latex(r"\notacommand x")
    with pytest.raises(mathtext.MathError):
        mathtext.render(r"a matrix $\begin{bmatrix} [1 \\ 2 \end{bmatrix}$")
    assert "<math" in mathtext.render(r"$\begin{bmatrix} \lbrack 1 \\ 2 \end{bmatrix}$")


def test_a_row_of_display_equations_is_set_one_per_line():
    tex = r"a = 1, \qquad \begin{bmatrix} b \qquad c \end{bmatrix} = \text{x \qquad y}, \qquad \qquadish"
    assert mathtext.display_parts(tex) == [
        r"a = 1,",
        r"\begin{bmatrix} b \qquad c \end{bmatrix} = \text{x \qquad y},",
        r"\qquadish",
    ]
    html = mathtext.render(r"$$x \qquad y$$")
    assert html.count('display="block"') == 2 and html.count("overflow-x:auto") == 2
