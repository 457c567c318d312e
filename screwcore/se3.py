"""se(3) and SE(3): twists as 4×4 matrices, the exponential and logarithm, inverse, adjoints.

Twists are V = (ω, v) ∈ ℝ⁶; the matrix form is [V] = [[[ω], v], [0, 0]].
"""

from __future__ import annotations

import numpy as np

from ._checks import as_array, as_transform
from .so3 import _SMALL, _cross, _exp_so3, _log_so3, _matvec, _norm, _series, _skew, _unskew, rodrigues_coefficients


def hat(V) -> np.ndarray:
    """[V] = [[[ω], v], [0, 0]] ∈ se(3) for V = (ω, v)."""
    V = as_array(V, "V", (6,))
    out = np.zeros(V.shape[:-1] + (4, 4))
    out[..., :3, :3] = _skew(V[..., :3])
    out[..., :3, 3] = V[..., 3:]
    return out


def vee(X) -> np.ndarray:
    """V = (ω, v) of a matrix [V] ∈ se(3) (the antisymmetric part of its rotation block is used)."""
    X = as_array(X, "X", (4, 4))
    return np.concatenate([_unskew(X[..., :3, :3]), X[..., :3, 3]], axis=-1)


def _exp_rp(V: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(R, p) of exp([V]): R = exp([ω]), p = (I + B[ω] + C[ω]²) v."""
    w, v = V[..., :3], V[..., 3:]
    A, B, C, c = rodrigues_coefficients(_norm(w))
    R = _exp_so3(w, A, B, c)
    wxv = _cross(w, v)
    p = v + B[..., None] * wxv + C[..., None] * _cross(w, wxv)
    return R, p


def _compose(R: np.ndarray, p: np.ndarray) -> np.ndarray:
    T = np.zeros(R.shape[:-2] + (4, 4))
    T[..., :3, :3] = R
    T[..., :3, 3] = p
    T[..., 3, 3] = 1.0
    return T


def exp_se3(V) -> np.ndarray:
    """T = exp([V]) for exponential coordinates V = Sθ:
    R = exp([ω]), p = (I + ((1 - cosθ)/θ²)[ω] + ((θ - sinθ)/θ³)[ω]²) v, θ = |ω|."""
    V = as_array(V, "V", (6,))
    return _compose(*_exp_rp(V))


_D_SERIES = (1 / 12, 1 / 720, 1 / 30240, 1 / 1209600)  # (1 - (θ/2)cot(θ/2))/θ²


def _log_rp(R: np.ndarray, p: np.ndarray) -> np.ndarray:
    """V = (ω, v) with v = (I - ½[ω] + D[ω]²) p = (1 - Dθ²) p - ½ ω × p + D (ω·p) ω, D = (1 - (θ/2)cot(θ/2))/θ²."""
    w, theta = _log_so3(R)
    safe = np.maximum(theta, _SMALL)  # the closed forms are replaced below 0.1
    f = 0.5 * safe / np.tan(0.5 * safe)  # (θ/2)cot(θ/2) = 1 - Dθ²
    D = (1.0 - f) / (safe * safe)
    small = theta < _SMALL
    if small.any():
        D = np.where(small, _series(theta * theta, _D_SERIES), D)
        f = np.where(small, 1.0 - D * (theta * theta), f)
    w0, w1, w2 = w[..., 0], w[..., 1], w[..., 2]
    p0, p1, p2 = p[..., 0], p[..., 1], p[..., 2]
    g = D * (w0 * p0 + w1 * p1 + w2 * p2)
    V = np.empty(np.broadcast_shapes(w.shape, p.shape)[:-1] + (6,))
    V[..., :3] = w
    V[..., 3] = f * p0 - 0.5 * (w1 * p2 - w2 * p1) + g * w0
    V[..., 4] = f * p1 - 0.5 * (w2 * p0 - w0 * p2) + g * w1
    V[..., 5] = f * p2 - 0.5 * (w0 * p1 - w1 * p0) + g * w2
    return V


def log_se3(T) -> np.ndarray:
    """V = (ω, v) with exp([V]) = T, |ω| ∈ [0, π]:
    v = (I - ½[ω] + ((1 - (θ/2)cot(θ/2))/θ²)[ω]²) p."""
    T = as_transform(T, "T", entry_major=True)
    return _log_rp(T[..., :3, :3], T[..., :3, 3])


def inv_se3(T) -> np.ndarray:
    """T⁻¹ = [[Rᵀ, -Rᵀp], [0, 1]]."""
    T = as_transform(T, "T")
    Rt = np.swapaxes(T[..., :3, :3], -1, -2)
    return _compose(Rt, -_matvec(Rt, T[..., :3, 3]))


def _adjoint(R: np.ndarray, p: np.ndarray) -> np.ndarray:
    out = np.zeros(R.shape[:-2] + (6, 6))
    out[..., :3, :3] = R
    out[..., 3:, 3:] = R
    out[..., 3:, :3] = _skew(p) @ R
    return out


def adjoint(T) -> np.ndarray:
    """Ad_T = [[R, 0], [[p]R, R]], so that [Ad_T V] = T [V] T⁻¹."""
    T = as_transform(T, "T")
    return _adjoint(T[..., :3, :3], T[..., :3, 3])


def ad(V) -> np.ndarray:
    """ad_V = [[[ω], 0], [[v], [ω]]], so that ad_V1 V2 = [V1, V2] = [V1][V2] - [V2][V1]."""
    V = as_array(V, "V", (6,))
    W, Vv = _skew(V[..., :3]), _skew(V[..., 3:])
    out = np.zeros(V.shape[:-1] + (6, 6))
    out[..., :3, :3] = W
    out[..., 3:, 3:] = W
    out[..., 3:, :3] = Vv
    return out


def _apply_adjoint(R: np.ndarray, p: np.ndarray, V: np.ndarray) -> np.ndarray:
    """Ad_(R,p) V = (Rω, p × Rω + Rv) without forming the 6×6 matrix."""
    Rw = _matvec(R, V[..., :3])
    return np.concatenate(np.broadcast_arrays(Rw, _cross(p, Rw) + _matvec(R, V[..., 3:])), axis=-1)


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
