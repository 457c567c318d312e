"""Parse a student's typed answer into a number, vector or matrix — explicitly, never as code.

Accepted: numbers (`1.5`, `-2e-3`, `.5`), `pi` / `π` with an optional coefficient and divisor
(`pi`, `-pi/2`, `2pi`, `3*pi/4`), `inf` / `infinity` / `∞`; vectors `(1, 2, 3)`, `[1 2 3]`, `1 2 3`,
`1, 2, 3`; matrices `[[1,0],[0,1]]`, `[1 0; 0 1]`, `1,2;3,4`. Entries are separated by commas or
spaces, rows by `;`. Nothing else is evaluated: `1+2`, `2/3`, names and calls are refused with an
AnswerError (a ValueError) that says what was unexpected and where.
"""

from __future__ import annotations

import math
import re

import numpy as np

_REAL = r"(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?"
_NUMBER = re.compile(
    rf"(?P<sign>[+-]?)(?:(?P<inf>infinity|inf|∞)|(?P<coef>{_REAL})?\s*(?P<star>\*)?\s*(?P<pi>pi|π)(?:\s*/\s*(?P<den>{_REAL}))?"
    rf"|(?P<real>{_REAL}))",
    re.IGNORECASE,
)
_OPEN = {"(": ")", "[": "]"}
_SEPARATORS = set(",;)]") | {" ", "\t", "\n"}
FORMS = "a number (1.5, -2e-3, pi/2, inf), a vector (1, 2, 3) or a matrix [1 0; 0 1]"


class AnswerError(ValueError):
    """The typed text is not a number, vector or matrix; the message says why (markdown-safe)."""


def _show(ch: str) -> str:
    """A character quoted for a markdown message (student text is never echoed beyond one char)."""
    if ch == "`":
        return "a backtick"
    if ch.isspace():
        return "a space"
    return f"`{ch}`" if ch.isprintable() else f"the character U+{ord(ch):04X}"


def _number(m: re.Match) -> float:
    sign = -1.0 if m.group("sign") == "-" else 1.0
    if m.group("inf"):
        return sign * math.inf
    if m.group("pi"):
        coef = float(m.group("coef")) if m.group("coef") else 1.0
        den = float(m.group("den")) if m.group("den") else 1.0
        if den == 0:
            raise AnswerError("division by zero in a multiple of pi")
        return sign * coef * math.pi / den
    if m.group("star"):
        raise AnswerError("`*` is only allowed before pi, as in 2*pi")
    return sign * float(m.group("real"))


def _tokens(text: str) -> list[tuple[str, object, int]]:
    """(kind, value, position) with kind 'num', an opening/closing bracket, ',' or ';'."""
    out, i, n = [], 0, len(text)
    while i < n:
        ch = text[i]
        if ch.isspace():
            i += 1
        elif ch in "([)],;":
            out.append((ch, None, i))
            i += 1
        else:
            m = _NUMBER.match(text, i)
            if not m or m.end() == i:
                raise AnswerError(f"unexpected {_show(ch)} at position {i + 1}: type {FORMS}")
            value = _number(m)
            j = m.end()
            if j < n and text[j] not in _SEPARATORS:
                raise AnswerError(
                    f"unexpected {_show(text[j])} at position {j + 1} after a number: "
                    "separate entries by commas or spaces (no arithmetic, no names)"
                )
            out.append(("num", value, i))
            i = j
    return out


def _sequence(toks, k: int, close: str | None):
    """Parse entries up to `close` (None: the end). Returns (nested list, next index)."""
    rows: list[list] = [[]]
    expect_entry = True  # after ',' an entry must follow
    while k < len(toks):
        kind, value, pos = toks[k]
        if kind == close:
            break
        if kind in ")]":
            raise AnswerError(f"unbalanced {_show(kind)} at position {pos + 1}")
        if kind == ",":
            if expect_entry:
                raise AnswerError(f"empty entry before the comma at position {pos + 1}")
            expect_entry = True
            k += 1
        elif kind == ";":
            if not rows[-1]:
                raise AnswerError(f"empty row before the `;` at position {pos + 1}")
            rows.append([])
            expect_entry = False
            k += 1
        elif kind == "num":
            rows[-1].append(value)
            expect_entry = False
            k += 1
        else:  # an opening bracket
            inner, k = _sequence(toks, k + 1, _OPEN[kind])
            if k >= len(toks):
                raise AnswerError(f"the {_show(kind)} at position {pos + 1} is never closed")
            rows[-1].append(inner)
            expect_entry = False
            k += 1
    if close is None and k < len(toks):
        raise AnswerError(f"unexpected {_show(toks[k][0])} at position {toks[k][2] + 1}")
    if k > 0 and toks[k - 1][0] == ",":
        raise AnswerError(f"nothing after the comma at position {toks[k - 1][2] + 1}")
    if len(rows) > 1 and not rows[-1]:
        rows.pop()  # a trailing ';'
    if len(rows) == 1:
        return rows[0], k
    return [r[0] if len(r) == 1 and isinstance(r[0], list) else r for r in rows], k


def _depth(x) -> int:
    return 1 + max((_depth(e) for e in x), default=0) if isinstance(x, list) else 0


def parse_answer(text: str) -> np.ndarray:
    """The typed number, vector or matrix as a float64 array of shape (), (n,) or (m, n).

    Raises AnswerError (a ValueError) with a message naming the problem and its position.
    """
    if not isinstance(text, str):
        raise AnswerError("the answer must be text")
    text = text.replace("−", "-").strip()
    if not text:
        raise AnswerError(f"empty answer: type {FORMS}")
    if len(text) > 2000:
        raise AnswerError("the answer is too long (more than 2000 characters)")
    toks = _tokens(text)
    if not toks:
        raise AnswerError(f"empty answer: type {FORMS}")
    nested, _ = _sequence(toks, 0, None)
    while isinstance(nested, list) and len(nested) == 1 and isinstance(nested[0], list):
        nested = nested[0]
    if isinstance(nested, list) and len(nested) == 1 and not isinstance(nested[0], list) and toks[0][0] == "num":
        nested = nested[0]  # a bare number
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
