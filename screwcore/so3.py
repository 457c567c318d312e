"""so(3) and SO(3): the skew map, Rodrigues' exponential and the matrix logarithm (formulas in _core)."""

from __future__ import annotations

import numpy as np

from . import _core
from ._checks import as_array, check_rotation


def skew(w) -> np.ndarray:
    """[w] = [[0, -w3, w2], [w3, 0, -w1], [-w2, w1, 0]], so that [w] p = w × p."""
    return _core.skew(as_array(w, "w", (3,)))


def unskew(W) -> np.ndarray:
    """The vector w of a skew-symmetric matrix [w] (the antisymmetric part is used)."""
    return _core.unskew(as_array(W, "W", (3, 3)))


def exp_so3(w) -> np.ndarray:
    """R = exp([w]) = I + (sinθ/θ)[w] + ((1 - cosθ)/θ²)[w]², θ = |w| (Rodrigues)."""
    w = as_array(w, "w", (3,))
    A, B, _, c = _core.rodrigues_coefficients(_core.norm(w))
    return _core.exp_rotation(w, A, B, c)


def log_so3(R) -> np.ndarray:
    """w with exp([w]) = R and |w| ∈ [0, π].

    At θ = π (sinθ below 1e-14) the axis ±n is ambiguous; the sign is chosen so that n_k > 0 for the k of
    the largest diagonal entry of (R + Rᵀ)/2, i.e. the axis component of largest magnitude is positive."""
    R = as_array(R, "R", (3, 3))
    check_rotation(R, "R")
    return _core.log_rotation(R)[0]
