"""Parse a student's typed answer into a number, vector or matrix — by an explicit grammar, never as code.

One left-to-right pass over at most MAX_LENGTH characters (linear work, no backtracking, no recursion
deeper than MAX_DEPTH brackets):

    answer   := sequence                        entries separated by `,` or spaces, rows by `;`
    entry    := sum [unit]                      unit: deg | ° | rad  (the whole entry is in that unit)
    sum      := product (('+' | '-') product)*
    product  := signed (('*' | '×' | '·' | '/' | '÷') signed | name)*   `2pi`, `3sqrt(2)`: no space
    signed   := ('+' | '-')* primary
    primary  := number | pi | π | inf | infinity | ∞ | sqrt '(' sum ')' | '(' sequence ')' | '[' sequence ']'

A number is ASCII digits with an optional decimal point and exponent (`1.5`, `.5`, `-2e-3`), at most
MAX_NUMBER characters. Round brackets around one entry group (`(1 + 2)/3`); otherwise brackets make a vector
`(1, 2, 3)`, `[1 2 3]` or a matrix `[1 0; 0 1]`, `[[1, 0], [0, 1]]`. Between entries a space separates, so
`1 -2` is two entries and `1 - 2` one (as in MATLAB). Anything else is refused with an AnswerError
(a ValueError) that says what was unexpected, where, and what is accepted.
"""

from __future__ import annotations

import math

import numpy as np

MAX_LENGTH = 2000  # characters of typed text
MAX_DEPTH = 10  # nested brackets (a matrix needs 2, grouping a few more)
MAX_NUMBER = 40  # characters of one number
FORMS = (
    "a number (1.5, -2e-3, 1/3, sqrt(2)/2, 2*pi/3, 60 deg, inf) with + − × ÷, a vector (1, 2, 3) or a matrix [1 0; 0 1]"
)

_DIGITS = frozenset("0123456789")
_NAMES = {"pi": "pi", "π": "pi", "inf": "inf", "infinity": "inf", "∞": "inf", "sqrt": "sqrt", "√": "sqrt"}
_UNITS = {"deg": math.pi / 180, "degree": math.pi / 180, "degrees": math.pi / 180, "°": math.pi / 180, "rad": 1.0}
_OPERATORS = {"+": "+", "-": "-", "−": "-", "*": "*", "×": "*", "·": "*", "/": "/", "÷": "/"}
_PUNCTUATION = frozenset("()[],;")
_CLOSE = {"(": ")", "[": "]"}


class AnswerError(ValueError):
    """The typed text is not a number, vector or matrix; the message says why (markdown-safe)."""


def _show(ch: str) -> str:
    """A character quoted for a markdown message (student text is never echoed beyond one char)."""
    if ch == "`":
        return "a backtick"
    if ch.isspace():
        return "a space"
    return f"`{ch}`" if ch.isprintable() and ch.isascii() or ch in "π∞°×÷·−√" else f"the character U+{ord(ch):04X}"


class _Token:
    __slots__ = ("kind", "value", "pos", "space_before", "space_after")

    def __init__(self, kind: str, value, pos: int, space_before: bool):
        self.kind, self.value, self.pos, self.space_before, self.space_after = kind, value, pos, space_before, False


def _number_end(text: str, i: int) -> int:
    """End of the number starting at i (digits, one point, an optional exponent); AnswerError if malformed."""
    n, j = len(text), i
    while j < n and text[j] in _DIGITS:
        j += 1
    if j < n and text[j] == ".":
        j += 1
        while j < n and text[j] in _DIGITS:
            j += 1
    if j == i + 1 and text[i] == ".":
        raise AnswerError(f"a lone `.` at position {i + 1}: type {FORMS}")
    if j < n and text[j] in "eE":
        k = j + 1
        if k < n and text[k] in "+-":
            k += 1
        if k >= n or text[k] not in _DIGITS:
            raise AnswerError(f"the exponent at position {j + 1} needs digits, as in 2e-3")
        while k < n and text[k] in _DIGITS:
            k += 1
        j = k
    if j - i > MAX_NUMBER:
        raise AnswerError(f"the number at position {i + 1} is too long: at most {MAX_NUMBER} characters per number")
    return j


def _tokens(text: str) -> list[_Token]:
    out: list[_Token] = []
    i, n, space = 0, len(text), False
    while i < n:
        ch = text[i]
        if ch.isspace():
            space = True
            if out:
                out[-1].space_after = True
            i += 1
            continue
        if ch in _DIGITS or ch == ".":
            j = _number_end(text, i)
            value = float(text[i:j])
            if math.isinf(value):
                raise AnswerError(f"the number at position {i + 1} is too large")
            out.append(_Token("num", value, i, space))
        elif ch in _OPERATORS:
            out.append(_Token("op", _OPERATORS[ch], i, space))
            j = i + 1
        elif ch in _PUNCTUATION:
            out.append(_Token(ch, None, i, space))
            j = i + 1
        elif ch in _NAMES or ch in _UNITS:
            word = ch
            out.append(_Token("unit" if word in _UNITS else "name", _UNITS.get(word) or _NAMES[word], i, space))
            j = i + 1
        elif ch.isascii() and ch.isalpha():
            j = i
            while j < n and text[j].isascii() and text[j].isalpha() and j - i <= 12:
                j += 1
            word = text[i:j].lower()
            if word in _NAMES:
                out.append(_Token("name", _NAMES[word], i, space))
            elif word in _UNITS:
                out.append(_Token("unit", _UNITS[word], i, space))
            else:
                raise AnswerError(
                    f"unexpected {_show(ch)} at position {i + 1}: the only words are pi, inf, sqrt and deg; "
                    f"type {FORMS}"
                )
        elif ch == "^":
            raise AnswerError(f"powers (`^` at position {i + 1}) are not accepted: write sqrt(…) or multiply out")
        else:
            raise AnswerError(f"unexpected {_show(ch)} at position {i + 1}: type {FORMS}")
        space = False
        i = j
    return out


class _List:
    """A bracketed (or top-level) sequence: rows of entries, each a float or a nested _List."""

    __slots__ = ("rows", "pos")

    def __init__(self, rows: list[list], pos: int):
        self.rows, self.pos = rows, pos


def _finite(x: float, pos: int) -> float:
    if math.isnan(x):
        raise AnswerError(f"the expression at position {pos + 1} is not a number (such as inf - inf)")
    return x


class _Parser:
    def __init__(self, text: str, toks: list[_Token]):
        self.text, self.toks, self.k, self.depth = text, toks, 0, 0

    # -- helpers ----------------------------------------------------------------------------------
    def peek(self) -> _Token | None:
        return self.toks[self.k] if self.k < len(self.toks) else None

    def scalar(self, x, tok: _Token) -> float:
        if isinstance(x, _List):
            raise AnswerError(f"+ − × ÷ apply to numbers, not to a whole vector or matrix (at position {tok.pos + 1})")
        return x

    # -- grammar ----------------------------------------------------------------------------------
    def sequence(self, close: str | None, opener: _Token | None) -> tuple[_List, bool]:
        """Entries up to `close` (None: the end), and whether a `,` or `;` separated them."""
        rows: list[list] = [[]]
        after_comma: _Token | None = None
        separated = False
        while True:
            tok = self.peek()
            if tok is None:
                if close is not None:
                    raise AnswerError(f"the {_show(opener.kind)} at position {opener.pos + 1} is never closed")
                break
            if tok.kind == close:
                break
            if tok.kind in ")]":
                raise AnswerError(f"unbalanced {_show(tok.kind)} at position {tok.pos + 1}")
            if tok.kind == ",":
                if after_comma is not None or not rows[-1]:
                    raise AnswerError(f"empty entry before the comma at position {tok.pos + 1}")
                after_comma, separated = tok, True
                self.k += 1
                continue
            if tok.kind == ";":
                if after_comma is not None:
                    raise AnswerError(f"nothing after the comma at position {after_comma.pos + 1}")
                if not rows[-1]:
                    raise AnswerError(f"empty row before the `;` at position {tok.pos + 1}")
                rows.append([])
                separated = True
                self.k += 1
                continue
            if rows[-1] and after_comma is None and not tok.space_before:
                raise AnswerError(
                    f"unexpected {_show(self.text[tok.pos])} at position {tok.pos + 1}: separate entries by commas "
                    "or spaces"
                )
            rows[-1].append(self.entry())
            after_comma = None
        if after_comma is not None:
            raise AnswerError(f"nothing after the comma at position {after_comma.pos + 1}")
        if len(rows) > 1 and not rows[-1]:
            rows.pop()  # a trailing ';'
        return _List(rows, opener.pos if opener is not None else 0), separated

    def entry(self):
        first = self.peek()
        value = self.sum()
        tok = self.peek()
        if tok is not None and tok.kind == "unit":
            if isinstance(value, _List):
                raise AnswerError(f"the unit at position {tok.pos + 1} applies to one number: write 30 deg, 60 deg")
            value = value * tok.value
            self.k += 1
        return _finite(value, first.pos) if not isinstance(value, _List) else value

    def sum(self):
        left = self.product()
        while True:
            tok = self.peek()
            if tok is None or tok.kind != "op" or tok.value not in "+-":
                return left
            if tok.space_before and not tok.space_after:
                return left  # `1 -2`: a new entry with a sign
            self.k += 1
            right = self.product()
            a, b = self.scalar(left, tok), self.scalar(right, tok)
            left = _finite(a + b if tok.value == "+" else a - b, tok.pos)
            if math.isinf(left) and not (math.isinf(a) or math.isinf(b)):
                raise AnswerError(f"the sum at position {tok.pos + 1} is too large")

    def product(self):
        left = self.signed()
        while True:
            tok = self.peek()
            if tok is None:
                return left
            if tok.kind == "op" and tok.value in "*/":
                self.k += 1
                right = self.signed()
            elif tok.kind == "name" and not tok.space_before and self.toks[self.k - 1].kind == "num":
                right = self.signed()  # 2pi, 3sqrt(2)
            else:
                return left
            a, b = self.scalar(left, tok), self.scalar(right, tok)
            if tok.kind == "op" and tok.value == "/":
                if b == 0:
                    raise AnswerError(f"division by zero at position {tok.pos + 1}")
                out = a / b
            else:
                out = a * b
            left = _finite(out, tok.pos)
            if math.isinf(left) and not (math.isinf(a) or math.isinf(b)):
                raise AnswerError(f"the product at position {tok.pos + 1} is too large")

    def signed(self):
        sign, first = 1.0, self.peek()
        while (tok := self.peek()) is not None and tok.kind == "op" and tok.value in "+-":
            if tok.value == "-":
                sign = -sign
            self.k += 1
        value = self.primary()
        if sign < 0:
            value = -self.scalar(value, first)
        return value

    def primary(self):
        tok = self.peek()
        if tok is None:
            raise AnswerError(f"a number is missing at the end: type {FORMS}")
        self.k += 1
        if tok.kind == "num":
            return tok.value
        if tok.kind == "name":
            if tok.value == "pi":
                return math.pi
            if tok.value == "inf":
                return math.inf
            nxt = self.peek()  # sqrt
            if nxt is None or nxt.kind != "(":
                raise AnswerError(f"sqrt at position {tok.pos + 1} needs brackets, as in sqrt(2)")
            self.k += 1
            inner = self.group(nxt)
            if isinstance(inner, _List):
                raise AnswerError(f"sqrt at position {tok.pos + 1} takes one number")
            if inner < 0:
                raise AnswerError(f"the square root at position {tok.pos + 1} is of a negative number")
            return math.sqrt(inner)
        if tok.kind in _CLOSE:
            return self.group(tok)
        if tok.kind == "unit":
            raise AnswerError(f"a unit at position {tok.pos + 1} needs a number before it, as in 60 deg")
        if tok.kind in ",;":
            raise AnswerError(f"unexpected {_show(tok.kind)} at position {tok.pos + 1}: a number is missing")
        if tok.kind == "op":
            raise AnswerError(f"unexpected {_show(self.text[tok.pos])} at position {tok.pos + 1}: a number is missing")
        raise AnswerError(f"unbalanced {_show(tok.kind)} at position {tok.pos + 1}")

    def group(self, opener: _Token):
        """The bracket opened by `opener` (already consumed): one entry groups, several make a list."""
        if self.depth >= MAX_DEPTH:
            raise AnswerError(f"too many nested brackets at position {opener.pos + 1}: at most {MAX_DEPTH}")
        self.depth += 1
        inner, separated = self.sequence(_CLOSE[opener.kind], opener)
        self.k += 1  # the closing bracket
        self.depth -= 1
        if not inner.rows[0]:
            raise AnswerError(f"empty brackets at position {opener.pos + 1}: type {FORMS}")
        if opener.kind == "(" and len(inner.rows) == 1 and len(inner.rows[0]) == 1 and not separated:
            return inner.rows[0][0]  # grouping: (1 + 2)/3; square brackets always make a list
        return inner


def _plain(x):
    """Nested Python lists from a parsed value (rows of one list collapse as the old parser did)."""
    if not isinstance(x, _List):
        return x
    rows = [[_plain(e) for e in row] for row in x.rows]
    if len(rows) == 1:
        return rows[0]
    return [r[0] if len(r) == 1 and isinstance(r[0], list) else r for r in rows]


def _depth(x) -> int:
    return 1 + max((_depth(e) for e in x), default=0) if isinstance(x, list) else 0


def parse_answer(text: str) -> np.ndarray:
    """The typed number, vector or matrix as a float64 array of shape (), (n,) or (m, n).

    Raises AnswerError (a ValueError) with a message naming the problem and its position.
    """
    if not isinstance(text, str):
        raise AnswerError("the answer must be text")
    if len(text) > MAX_LENGTH:
        raise AnswerError(f"the answer is too long (more than {MAX_LENGTH} characters)")
    text = text.strip()
    if not text:
        raise AnswerError(f"empty answer: type {FORMS}")
    toks = _tokens(text)
    top, _ = _Parser(text, toks).sequence(None, None)
    if not top.rows[0]:
        raise AnswerError(f"empty answer: type {FORMS}")
    nested = _plain(top)
    while isinstance(nested, list) and len(nested) == 1 and isinstance(nested[0], list):
        nested = nested[0]
    if isinstance(nested, list) and len(nested) == 1 and not isinstance(nested[0], list):
        nested = nested[0] if toks[0].kind not in _CLOSE else nested
    if _depth(nested) > 2:
        raise AnswerError("too many nested brackets: at most a matrix (rows of numbers)")
    if isinstance(nested, list):
        if not nested:
            raise AnswerError(f"empty brackets: type {FORMS}")
        if _depth(nested) == 2:
            if any(not isinstance(r, list) for r in nested):
                raise AnswerError("mixing numbers and rows: write every row in brackets, or separate rows by `;`")
            lengths = sorted({len(r) for r in nested})
            if len(lengths) > 1 or lengths[0] == 0:
                raise AnswerError(f"the rows have different lengths ({', '.join(map(str, lengths))})")
    return np.array(nested, dtype=np.float64)


def describe_shape(shape: tuple[int, ...]) -> str:
    """'a number', 'a vector of 3 numbers', 'a 4×4 matrix'."""
    if len(shape) == 0 or shape == (1,):
        return "a number"
    if len(shape) == 1:
        return f"a vector of {shape[0]} numbers"
    return f"a {shape[0]}×{shape[1]} matrix"
