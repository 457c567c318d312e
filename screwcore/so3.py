"""so(3) and SO(3): the skew map, Rodrigues' exponential and the matrix logarithm."""

from __future__ import annotations

import numpy as np

from ._checks import as_array, check_rotation

_SMALL = 0.1  # below this angle the Taylor series are used (truncation < 1e-17)
_PI_NOISE = 1e-14  # |sinθ·n_k| below this is rounding noise: the rotation is by π exactly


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
    return 0.5 * np.stack(
        [W[..., 2, 1] - W[..., 1, 2], W[..., 0, 2] - W[..., 2, 0], W[..., 1, 0] - W[..., 0, 1]], axis=-1
    )


def _series(t2: np.ndarray, coeffs: tuple[float, ...]) -> np.ndarray:
    out = np.full_like(t2, coeffs[-1])
    for c in coeffs[-2::-1]:
        out = out * t2 + c
    return out


def rodrigues_coefficients(theta: np.ndarray):
    """A = sinθ/θ, B = (1 - cosθ)/θ², C = (θ - sinθ)/θ³ and cosθ, exact near θ = 0."""
    t2 = theta * theta
    small = theta < _SMALL
    safe = np.where(small, 1.0, theta)
    s, c = np.sin(safe), np.cos(theta)
    half = np.sin(0.5 * safe)
    A = np.where(small, _series(t2, (1.0, -1 / 6, 1 / 120, -1 / 5040, 1 / 362880)), s / safe)
    B = np.where(small, _series(t2, (0.5, -1 / 24, 1 / 720, -1 / 40320, 1 / 3628800)), 2 * half * half / (safe * safe))
    C = np.where(
        small, _series(t2, (1 / 6, -1 / 120, 1 / 5040, -1 / 362880, 1 / 39916800)), (safe - s) / (safe * safe * safe)
    )
    return A, B, C, c


def _exp_so3(w: np.ndarray, A, B, c) -> np.ndarray:
    """R = cosθ I + A [w] + B w wᵀ  (equal to I + A[w] + B[w]²)."""
    R = B[..., None, None] * w[..., :, None] * w[..., None, :]
    Aw = A[..., None] * w
    R[..., 0, 0] += c
    R[..., 1, 1] += c
    R[..., 2, 2] += c
    R[..., 0, 1] -= Aw[..., 2]
    R[..., 0, 2] += Aw[..., 1]
    R[..., 1, 0] += Aw[..., 2]
    R[..., 1, 2] -= Aw[..., 0]
    R[..., 2, 0] -= Aw[..., 1]
    R[..., 2, 1] += Aw[..., 0]
    return R


def exp_so3(w) -> np.ndarray:
    """R = exp([w]) = I + (sinθ/θ)[w] + ((1 - cosθ)/θ²)[w]², θ = |w| (Rodrigues)."""
    w = as_array(w, "w", (3,))
    A, B, _, c = rodrigues_coefficients(np.linalg.norm(w, axis=-1))
    return _exp_so3(w, A, B, c)


def _log_so3(R: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Return (w, θ) with exp([w]) = R, |w| = θ ∈ [0, π]."""
    a = _unskew(R)  # sinθ · axis
    sin_t = np.linalg.norm(a, axis=-1)
    cos_t = 0.5 * (R[..., 0, 0] + R[..., 1, 1] + R[..., 2, 2] - 1.0)
    theta = np.arctan2(sin_t, cos_t)
    # θ ≤ π/2: w = a θ / sinθ, with θ/sinθ from its series near 0.
    A = rodrigues_coefficients(theta)[0]
    w_near = a / A[..., None]
    # θ > π/2: (R + Rᵀ)/2 - cosθ I = (1 - cosθ) n nᵀ; take the column of the largest diagonal.
    S = 0.5 * (R + np.swapaxes(R, -1, -2))
    diag = np.stack([S[..., 0, 0], S[..., 1, 1], S[..., 2, 2]], axis=-1) - cos_t[..., None]
    k = np.argmax(diag, axis=-1)
    col = np.take_along_axis(S, k[..., None, None], axis=-1)[..., 0]
    col = col - cos_t[..., None] * (np.arange(3) == k[..., None])
    dk = np.take_along_axis(diag, k[..., None], axis=-1)[..., 0]
    n = col / np.sqrt(np.maximum(dk * (1.0 - cos_t), 1e-300))[..., None]
    # The sign of n_k comes from sinθ·n_k; when that is rounding noise (θ = π), n_k > 0 by convention.
    ak = np.take_along_axis(a, k[..., None], axis=-1)[..., 0]
    n = n * np.where(ak < -_PI_NOISE, -1.0, 1.0)[..., None]
    w = np.where((cos_t < 0)[..., None], n * theta[..., None], w_near)
    return w, theta


def log_so3(R) -> np.ndarray:
    """w with exp([w]) = R and |w| ∈ [0, π].

    At θ = π (sinθ below 1e-14) the axis ±n is ambiguous; the sign is chosen so that n_k > 0 for the k of
    the largest diagonal entry of (R + Rᵀ)/2, i.e. the axis component of largest magnitude is positive."""
    R = as_array(R, "R", (3, 3))
    check_rotation(R, "R")
    return _log_so3(R)[0]
