"""se(3) and SE(3): twists as 4×4 matrices, the exponential and logarithm, inverse, adjoints.

Twists are V = (ω, v) ∈ ℝ⁶; the matrix form is [V] = [[[ω], v], [0, 0]].
"""

from __future__ import annotations

import numpy as np

from . import _core
from ._checks import as_array, as_transform


def hat(V) -> np.ndarray:
    """[V] = [[[ω], v], [0, 0]] ∈ se(3) for V = (ω, v)."""
    V = as_array(V, "V", (6,))
    out = np.zeros(V.shape[:-1] + (4, 4))
    out[..., :3, :3] = _core.skew(V[..., :3])
    out[..., :3, 3] = V[..., 3:]
    return out


def vee(X) -> np.ndarray:
    """V = (ω, v) of a matrix [V] ∈ se(3) (the antisymmetric part of its rotation block is used)."""
    X = as_array(X, "X", (4, 4))
    return np.concatenate([_core.unskew(X[..., :3, :3]), X[..., :3, 3]], axis=-1)


def exp_se3(V) -> np.ndarray:
    """T = exp([V]) for exponential coordinates V = Sθ:
    R = exp([ω]), p = (I + ((1 - cosθ)/θ²)[ω] + ((θ - sinθ)/θ³)[ω]²) v, θ = |ω|."""
    V = as_array(V, "V", (6,))
    return _core.compose(*_core.exp_rp(V))


def log_se3(T) -> np.ndarray:
    """V = (ω, v) with exp([V]) = T, |ω| ∈ [0, π]:
    v = (I - ½[ω] + ((1 - (θ/2)cot(θ/2))/θ²)[ω]²) p."""
    T = as_transform(T, "T", entry_major=True)
    return _core.log_rp(T[..., :3, :3], T[..., :3, 3])


def inv_se3(T) -> np.ndarray:
    """T⁻¹ = [[Rᵀ, -Rᵀp], [0, 1]]."""
    T = as_transform(T, "T")
    return _core.compose(*_core.inverse_rp(T[..., :3, :3], T[..., :3, 3]))


def adjoint(T) -> np.ndarray:
    """Ad_T = [[R, 0], [[p]R, R]], so that [Ad_T V] = T [V] T⁻¹."""
    T = as_transform(T, "T")
    return _core.adjoint_matrix(T[..., :3, :3], T[..., :3, 3])


def ad(V) -> np.ndarray:
    """ad_V = [[[ω], 0], [[v], [ω]]], so that ad_V1 V2 = [V1, V2] = [V1][V2] - [V2][V1]."""
    V = as_array(V, "V", (6,))
    W, Vv = _core.skew(V[..., :3]), _core.skew(V[..., 3:])
    out = np.zeros(V.shape[:-1] + (6, 6))
    out[..., :3, :3] = W
    out[..., 3:, 3:] = W
    out[..., 3:, :3] = Vv
    return out


def exp_se3_series(V, terms: int) -> np.ndarray:
    """The partial sum I + [V] + [V]²/2! + ⋯ + [V]^terms/terms! of exp([V]) (terms ≥ 0).

    terms = 1 is the small-angle approximation I + [V]; its rotation block is not a rotation."""
    if not (isinstance(terms, int | np.integer) and not isinstance(terms, bool) and terms >= 0):
        raise ValueError(f"terms must be a non-negative integer, got {terms!r}")
    X = hat(V)
    out = np.broadcast_to(np.eye(4), X.shape).copy()
    power = out.copy()
    for k in range(1, int(terms) + 1):
        power = power @ X / k
        out = out + power
    return out
