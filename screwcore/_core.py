"""The small numerical pieces every screwcore module shares, written once (internal: no input checks).

Vectors are the last axis of an array (length 3), matrices the last two, and every function broadcasts.
The hot paths are written component by component (a cross product is six products, not a call to
np.cross), which keeps small batches cheap and large ones free of temporaries of shape (..., 3, 3).

- 3-vectors: cross, matvec (R v), norm, skew [w], unskew.
- SO(3): rodrigues_coefficients (A, B, C, cos θ), exp_rotation R = cosθ I + A[w] + B wwᵀ, log_rotation.
- SE(3): compose (R, p) → T, inverse_rp, exp_rp and log_rp (the exponential and logarithm on (R, p)),
  adjoint_matrix Ad_(R,p), apply_adjoint Ad_(R,p) V without forming the 6×6 matrix.
- Screws: axis_point q = ω × v / |ω|² (the axis point nearest the origin).
- Ranks: rank (singular values above tol·max(1, σ_max)), unit_columns and column_rank (the rank of J with
  unit-length columns: the one singular rule, see tolerances.SINGULAR).
- quaternion (w, x, y, z) of a rotation matrix.
"""

from __future__ import annotations

import numpy as np

from . import tolerances

SERIES_ANGLE = 0.1  # below this angle the Taylor series are used (their truncation is below 1e-17)
PI_NOISE = 1e-14  # |sinθ·n_k| below this is rounding noise: the rotation is by π exactly
FAR_COS = -0.8  # cosθ below this (θ > 143°): log_rotation takes the axis from the symmetric part of R

A_SERIES = (1.0, -1 / 6, 1 / 120, -1 / 5040, 1 / 362880)  # sinθ/θ
B_SERIES = (0.5, -1 / 24, 1 / 720, -1 / 40320, 1 / 3628800)  # (1 - cosθ)/θ²
C_SERIES = (1 / 6, -1 / 120, 1 / 5040, -1 / 362880, 1 / 39916800)  # (θ - sinθ)/θ³
D_SERIES = (1 / 12, 1 / 720, 1 / 30240, 1 / 1209600)  # (1 - (θ/2)cot(θ/2))/θ²


# ---------------------------------------------------------------- 3-vectors


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a × b over the last axis (length 3), broadcasting."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    out[..., 0] = a1 * b2 - a2 * b1
    out[..., 1] = a2 * b0 - a0 * b2
    out[..., 2] = a0 * b1 - a1 * b0
    return out


def matvec(R: np.ndarray, v: np.ndarray) -> np.ndarray:
    """R v over the last axes: (..., 3, 3) times (..., 3), broadcasting."""
    v0, v1, v2 = v[..., None, 0], v[..., None, 1], v[..., None, 2]
    return R[..., 0] * v0 + R[..., 1] * v1 + R[..., 2] * v2


def norm(v: np.ndarray) -> np.ndarray:
    """|v| over the last axis (length 3)."""
    return np.sqrt(v[..., 0] * v[..., 0] + v[..., 1] * v[..., 1] + v[..., 2] * v[..., 2])


def skew(w: np.ndarray) -> np.ndarray:
    """[w] = [[0, -w3, w2], [w3, 0, -w1], [-w2, w1, 0]], so that [w] p = w × p."""
    out = np.zeros(w.shape + (3,), dtype=np.float64)
    out[..., 0, 1], out[..., 0, 2] = -w[..., 2], w[..., 1]
    out[..., 1, 0], out[..., 1, 2] = w[..., 2], -w[..., 0]
    out[..., 2, 0], out[..., 2, 1] = -w[..., 1], w[..., 0]
    return out


def unskew(W: np.ndarray) -> np.ndarray:
    """w of the antisymmetric part of W (..., 3, 3)."""
    out = np.empty(W.shape[:-1])
    out[..., 0] = 0.5 * (W[..., 2, 1] - W[..., 1, 2])
    out[..., 1] = 0.5 * (W[..., 0, 2] - W[..., 2, 0])
    out[..., 2] = 0.5 * (W[..., 1, 0] - W[..., 0, 1])
    return out


# ---------------------------------------------------------------- SO(3)


def series(t2: np.ndarray, coeffs: tuple[float, ...]) -> np.ndarray:
    """Σ coeffs[k] t2^k by Horner's rule."""
    out = np.full_like(t2, coeffs[-1])
    for c in coeffs[-2::-1]:
        out = out * t2 + c
    return out


def sin_versin(theta: np.ndarray):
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
    s, vers = sin_versin(theta)
    safe = np.maximum(theta, SERIES_ANGLE)  # the closed forms are replaced below 0.1
    A, B, C = s / safe, vers / (safe * safe), (safe - s) / (safe * safe * safe)
    small = theta < SERIES_ANGLE
    if small.any():
        t2 = theta[small] * theta[small]
        A[small], B[small], C[small] = series(t2, A_SERIES), series(t2, B_SERIES), series(t2, C_SERIES)
    return A, B, C, 1.0 - vers


def exp_rotation(w: np.ndarray, A, B, c) -> np.ndarray:
    """R = cosθ I + A [w] + B w wᵀ  (equal to I + A[w] + B[w]²), from rodrigues_coefficients(|w|)."""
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


def log_rotation(R: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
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
    far = np.flatnonzero(cos_t < FAR_COS)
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
    scale = np.where(ak < -2 * PI_NOISE, -theta, theta) / np.sqrt(np.maximum(dk * (1.0 - cos_t), 1e-300))
    return col * scale[:, None]


def quaternion(R: np.ndarray) -> np.ndarray:
    """Unit quaternion (w, x, y, z), w ≥ 0, of rotation matrices R (..., 3, 3), by Shepperd's method: the
    largest of 4w², 4x², 4y², 4z² is taken as the pivot."""
    m00, m11, m22 = R[..., 0, 0], R[..., 1, 1], R[..., 2, 2]
    d = np.stack([1 + m00 + m11 + m22, 1 + m00 - m11 - m22, 1 - m00 + m11 - m22, 1 - m00 - m11 + m22], axis=-1)
    k = np.argmax(d, axis=-1)
    s = 2.0 * np.sqrt(np.maximum(np.take_along_axis(d, k[..., None], axis=-1)[..., 0], 1e-300))
    a21, a12 = R[..., 2, 1] - R[..., 1, 2], R[..., 2, 1] + R[..., 1, 2]
    a02, a20 = R[..., 0, 2] - R[..., 2, 0], R[..., 0, 2] + R[..., 2, 0]
    a10, a01 = R[..., 1, 0] - R[..., 0, 1], R[..., 1, 0] + R[..., 0, 1]
    cands = np.stack(
        [
            np.stack([s * s / 4, a21, a02, a10], axis=-1),
            np.stack([a21, s * s / 4, a01, a20], axis=-1),
            np.stack([a02, a01, s * s / 4, a12], axis=-1),
            np.stack([a10, a20, a12, s * s / 4], axis=-1),
        ],
        axis=-2,
    )
    q = np.take_along_axis(cands, k[..., None, None], axis=-2)[..., 0, :] / s[..., None]
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    return q * np.where(q[..., :1] < 0, -1.0, 1.0)


# ---------------------------------------------------------------- SE(3)


def compose(R: np.ndarray, p: np.ndarray) -> np.ndarray:
    """T = [[R, p], [0, 1]] (..., 4, 4)."""
    T = np.zeros(np.broadcast_shapes(R.shape[:-2], p.shape[:-1]) + (4, 4))
    T[..., :3, :3] = R
    T[..., :3, 3] = p
    T[..., 3, 3] = 1.0
    return T


def inverse_rp(R: np.ndarray, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(Rᵀ, -Rᵀp): the inverse of (R, p)."""
    Rt = np.swapaxes(R, -1, -2)
    return Rt, -matvec(Rt, p)


def exp_rp(V: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(R, p) of exp([V]): R = exp([ω]), p = (I + B[ω] + C[ω]²) v."""
    w, v = V[..., :3], V[..., 3:]
    A, B, C, c = rodrigues_coefficients(norm(w))
    R = exp_rotation(w, A, B, c)
    wxv = cross(w, v)
    p = v + B[..., None] * wxv + C[..., None] * cross(w, wxv)
    return R, p


def log_rp(R: np.ndarray, p: np.ndarray) -> np.ndarray:
    """V = (ω, v) with v = (I - ½[ω] + D[ω]²) p = (1 - Dθ²) p - ½ ω × p + D (ω·p) ω, D = (1 - (θ/2)cot(θ/2))/θ²."""
    w, theta = log_rotation(R)
    safe = np.maximum(theta, SERIES_ANGLE)  # the closed forms are replaced below 0.1
    f = 0.5 * safe / np.tan(0.5 * safe)  # (θ/2)cot(θ/2) = 1 - Dθ²
    D = (1.0 - f) / (safe * safe)
    small = theta < SERIES_ANGLE
    if small.any():
        D = np.where(small, series(theta * theta, D_SERIES), D)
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


def adjoint_matrix(R: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Ad_(R,p) = [[R, 0], [[p]R, R]] (..., 6, 6)."""
    out = np.zeros(R.shape[:-2] + (6, 6))
    out[..., :3, :3] = R
    out[..., 3:, 3:] = R
    out[..., 3:, :3] = skew(p) @ R
    return out


def apply_adjoint(R: np.ndarray, p: np.ndarray, V: np.ndarray) -> np.ndarray:
    """Ad_(R,p) V = (Rω, p × Rω + Rv) without forming the 6×6 matrix."""
    Rw = matvec(R, V[..., :3])
    return np.concatenate(np.broadcast_arrays(Rw, cross(p, Rw) + matvec(R, V[..., 3:])), axis=-1)


# ---------------------------------------------------------------- screws and ranks


def axis_point(w: np.ndarray, v: np.ndarray) -> np.ndarray:
    """q = ω × v / |ω|²: the point of the axis of (ω, v) nearest the origin (ω ≠ 0)."""
    nw2 = w[..., 0] * w[..., 0] + w[..., 1] * w[..., 1] + w[..., 2] * w[..., 2]
    return cross(w, v) / nw2[..., None]


def rank(singular_values: np.ndarray, tol: float) -> int:
    """The number of singular values (descending) above tol·max(1, σ_max)."""
    sv = np.asarray(singular_values)
    return int((sv > tol * max(1.0, float(sv[0]) if sv.size else 0.0)).sum())


def unit_columns(J: np.ndarray, tol: float = tolerances.SINGULAR) -> tuple[np.ndarray, np.ndarray]:
    """J (..., 6, n) with every column scaled to unit length, and the mask (..., n) of the columns shorter
    than tol (left as they are: zero twists)."""
    norms = np.sqrt(np.einsum("...ij,...ij->...j", J, J))
    short = norms < tol
    return J / np.where(short, 1.0, norms)[..., None, :], short


def column_rank(J: np.ndarray, tol: float = tolerances.SINGULAR) -> np.ndarray:
    """The rank of J (..., 6, n) with unit-length columns: singular values above tol (tolerances.SINGULAR)."""
    if J.shape[-1] == 0:
        return np.zeros(J.shape[:-2], dtype=np.int64)
    s = np.linalg.svd(unit_columns(J, tol)[0], compute_uv=False)
    return (s > tol).sum(axis=-1)
