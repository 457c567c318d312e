"""so(3) and SO(3): the skew map, Rodrigues' exponential and the matrix logarithm.

The hot paths are written component by component (a cross product is six products, not a call to
np.cross), which keeps small batches cheap and large ones free of temporaries of shape (..., 3, 3).
"""

from __future__ import annotations

import numpy as np

from ._checks import as_array, check_rotation

_SMALL = 0.1  # below this angle the Taylor series are used (truncation < 1e-17)
_PI_NOISE = 1e-14  # |sinθ·n_k| below this is rounding noise: the rotation is by π exactly

_A_SERIES = (1.0, -1 / 6, 1 / 120, -1 / 5040, 1 / 362880)  # sinθ/θ
_B_SERIES = (0.5, -1 / 24, 1 / 720, -1 / 40320, 1 / 3628800)  # (1 - cosθ)/θ²
_C_SERIES = (1 / 6, -1 / 120, 1 / 5040, -1 / 362880, 1 / 39916800)  # (θ - sinθ)/θ³


def skew(w) -> np.ndarray:
    """[w] = [[0, -w3, w2], [w3, 0, -w1], [-w2, w1, 0]], so that [w] p = w × p."""
    w = as_array(w, "w", (3,))
    return _skew(w)


def _skew(w: np.ndarray) -> np.ndarray:
    out = np.zeros(w.shape + (3,), dtype=np.float64)
    out[..., 0, 1], out[..., 0, 2] = -w[..., 2], w[..., 1]
    out[..., 1, 0], out[..., 1, 2] = w[..., 2], -w[..., 0]
    out[..., 2, 0], out[..., 2, 1] = -w[..., 1], w[..., 0]
    return out


def unskew(W) -> np.ndarray:
    """The vector w of a skew-symmetric matrix [w] (the antisymmetric part is used)."""
    W = as_array(W, "W", (3, 3))
    return _unskew(W)


def _unskew(W: np.ndarray) -> np.ndarray:
    out = np.empty(W.shape[:-1])
    out[..., 0] = 0.5 * (W[..., 2, 1] - W[..., 1, 2])
    out[..., 1] = 0.5 * (W[..., 0, 2] - W[..., 2, 0])
    out[..., 2] = 0.5 * (W[..., 1, 0] - W[..., 0, 1])
    return out


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a × b over the last axis (length 3), broadcasting."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    out[..., 0] = a1 * b2 - a2 * b1
    out[..., 1] = a2 * b0 - a0 * b2
    out[..., 2] = a0 * b1 - a1 * b0
    return out


def _matvec(R: np.ndarray, v: np.ndarray) -> np.ndarray:
    """R v over the last axes: (..., 3, 3) times (..., 3), broadcasting."""
    v0, v1, v2 = v[..., None, 0], v[..., None, 1], v[..., None, 2]
    return R[..., 0] * v0 + R[..., 1] * v1 + R[..., 2] * v2


def _norm(v: np.ndarray) -> np.ndarray:
    return np.sqrt(v[..., 0] * v[..., 0] + v[..., 1] * v[..., 1] + v[..., 2] * v[..., 2])


def _series(t2: np.ndarray, coeffs: tuple[float, ...]) -> np.ndarray:
    """Σ coeffs[k] t2^k by Horner's rule."""
    out = np.full_like(t2, coeffs[-1])
    for c in coeffs[-2::-1]:
        out = out * t2 + c
    return out


def _sin_versin(theta: np.ndarray):
    """sinθ and 1 - cosθ, accurate for every θ.

    For many angles both come from one np.tan, several times faster per element than np.sin:
    u = tan(θ/2), sinθ = 2u/(1 + u²), 1 - cosθ = u sinθ (no cancellation near 0). For a few angles
    the fewer calls of np.sin and np.cos win; there 1 - cosθ is accurate to ε in absolute terms."""
    if theta.size <= 64:
        return np.sin(theta), 1.0 - np.cos(theta)
    u = np.tan(0.5 * theta)
    s = (u + u) / (1.0 + u * u)
    return s, u * s


def rodrigues_coefficients(theta: np.ndarray):
    """A = sinθ/θ, B = (1 - cosθ)/θ², C = (θ - sinθ)/θ³ and cosθ, exact near θ = 0 (Taylor series below 0.1)."""
    theta = np.asarray(theta, dtype=np.float64)
    if theta.ndim == 0:
        return tuple(x.reshape(()) for x in rodrigues_coefficients(theta[None]))
    s, vers = _sin_versin(theta)
    safe = np.maximum(theta, _SMALL)  # the closed forms are replaced below 0.1
    A, B, C = s / safe, vers / (safe * safe), (safe - s) / (safe * safe * safe)
    small = theta < _SMALL
    if small.any():
        t2 = theta[small] * theta[small]
        A[small], B[small], C[small] = _series(t2, _A_SERIES), _series(t2, _B_SERIES), _series(t2, _C_SERIES)
    return A, B, C, 1.0 - vers


def _exp_so3(w: np.ndarray, A, B, c) -> np.ndarray:
    """R = cosθ I + A [w] + B w wᵀ  (equal to I + A[w] + B[w]²)."""
    w0, w1, w2 = w[..., 0], w[..., 1], w[..., 2]
    Bw0, Bw1, Bw2 = B * w0, B * w1, B * w2
    Aw0, Aw1, Aw2 = A * w0, A * w1, A * w2
    R = np.empty(w.shape + (3,))
    R[..., 0, 0] = c + Bw0 * w0
    R[..., 1, 1] = c + Bw1 * w1
    R[..., 2, 2] = c + Bw2 * w2
    R[..., 0, 1] = Bw0 * w1 - Aw2
    R[..., 1, 0] = Bw0 * w1 + Aw2
    R[..., 0, 2] = Bw0 * w2 + Aw1
    R[..., 2, 0] = Bw0 * w2 - Aw1
    R[..., 1, 2] = Bw1 * w2 - Aw0
    R[..., 2, 1] = Bw1 * w2 + Aw0
    return R


def exp_so3(w) -> np.ndarray:
    """R = exp([w]) = I + (sinθ/θ)[w] + ((1 - cosθ)/θ²)[w]², θ = |w| (Rodrigues)."""
    w = as_array(w, "w", (3,))
    A, B, _, c = rodrigues_coefficients(_norm(w))
    return _exp_so3(w, A, B, c)


_FAR = -0.8  # cosθ below this (θ > 143°): the axis comes from the symmetric part of R


def _log_so3(R: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Return (w, θ) with exp([w]) = R, |w| = θ ∈ [0, π].

    With a = unskew(R) = sinθ·n and cosθ = (tr R - 1)/2:
    sinθ not small (cosθ ≥ -0.8): w = a θ/|a| (accurate down to θ = 0, where w = 0);
    θ near π: Q = (R + Rᵀ)/2 - cosθ I = (1 - cosθ) n nᵀ, and n is the column k of Q with the largest
    diagonal divided by sqrt(Q_kk (1 - cosθ)), its sign that of a_k (positive when a_k is rounding noise).
    """
    a0, a1, a2 = R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0], R[..., 1, 0] - R[..., 0, 1]  # 2a
    sin2 = np.sqrt(a0 * a0 + a1 * a1 + a2 * a2)  # 2 sinθ
    cos2 = R[..., 0, 0] + R[..., 1, 1] + R[..., 2, 2] - 1.0  # 2 cosθ
    theta = np.arctan2(sin2, cos2)
    scale = theta / np.where(sin2 > 0, sin2, 1.0)
    w = np.empty(R.shape[:-1])
    w[..., 0], w[..., 1], w[..., 2] = a0 * scale, a1 * scale, a2 * scale
    cos_t = 0.5 * cos2
    far = np.flatnonzero(cos_t < _FAR)
    if far.size:
        w.reshape(-1, 3)[far] = _axis_near_pi(R.reshape(-1, 3, 3), far, cos_t.reshape(-1)[far], theta.reshape(-1)[far])
    return w, theta


def _axis_near_pi(R: np.ndarray, far: np.ndarray, cos_t: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """θ n for the rotations R[far] (R (N, 3, 3)) near θ = π: n from the column of
    Q = (R + Rᵀ)/2 - cosθ I = (1 - cosθ) n nᵀ with the largest diagonal."""
    r = [[R[:, i, j][far] for j in range(3)] for i in range(3)]
    d0, d1, d2 = r[0][0] - cos_t, r[1][1] - cos_t, r[2][2] - cos_t
    q01, q02, q12 = 0.5 * (r[0][1] + r[1][0]), 0.5 * (r[0][2] + r[2][0]), 0.5 * (r[1][2] + r[2][1])
    k0 = (d0 >= d1) & (d0 >= d2)
    k1 = ~k0 & (d1 >= d2)
    col = np.empty(cos_t.shape + (3,))
    col[:, 0] = np.where(k0, d0, np.where(k1, q01, q02))
    col[:, 1] = np.where(k0, q01, np.where(k1, d1, q12))
    col[:, 2] = np.where(k0, q02, np.where(k1, q12, d2))
    dk = np.where(k0, d0, np.where(k1, d1, d2))
    ak = np.where(k0, r[2][1] - r[1][2], np.where(k1, r[0][2] - r[2][0], r[1][0] - r[0][1]))  # 2 sinθ n_k
    scale = np.where(ak < -2 * _PI_NOISE, -theta, theta) / np.sqrt(np.maximum(dk * (1.0 - cos_t), 1e-300))
    return col * scale[:, None]


def log_so3(R) -> np.ndarray:
    """w with exp([w]) = R and |w| ∈ [0, π].

    At θ = π (sinθ below 1e-14) the axis ±n is ambiguous; the sign is chosen so that n_k > 0 for the k of
    the largest diagonal entry of (R + Rᵀ)/2, i.e. the axis component of largest magnitude is positive."""
    R = as_array(R, "R", (3, 3))
    check_rotation(R, "R")
    return _log_so3(R)[0]
