"""Numbers, vectors and matrices written as LaTeX, for prompts, solutions and readouts."""

from __future__ import annotations

import math

import numpy as np

TWIST = (r"\omega_x", r"\omega_y", r"\omega_z", "v_x", "v_y", "v_z")
WRENCH = ("m_x", "m_y", "m_z", "f_x", "f_y", "f_z")
XYZ = ("x", "y", "z")


def num(x: float, digits: int = 4) -> str:
    """A short decimal: 3, -0.5, 0.7071, \\infty (never -0)."""
    x = float(x)
    if math.isinf(x):
        return r"\infty" if x > 0 else r"-\infty"
    if abs(x) < 0.5 * 10.0**-digits:
        return "0"
    s = f"{x:.{digits}f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def vec(v, digits: int = 4) -> str:
    """(1, 0, -2)"""
    return "(" + ", ".join(num(x, digits) for x in np.ravel(v)) + ")"


def mat(M, digits: int = 4) -> str:
    """A bmatrix (cells never start with '[', which latex2mathml refuses)."""
    rows = [" & ".join(num(x, digits) for x in row) for row in np.atleast_2d(M)]
    return r"\begin{bmatrix}" + r" \\ ".join(rows) + r"\end{bmatrix}"


def typed(v, digits: int = 4) -> str:
    """How a student would type the value: 1.5, (1, 0, -2) or [1 0; 0 1] (plain text, no LaTeX)."""
    a = np.asarray(v, dtype=float)

    def t(x):
        return "inf" if np.isposinf(x) else "-inf" if np.isneginf(x) else num(x, digits)

    if a.ndim == 0:
        return t(a)
    if a.ndim == 1:
        return "(" + ", ".join(t(x) for x in a) + ")"
    return "[" + "; ".join(" ".join(t(x) for x in row) for row in a) + "]"
