"""Unit dual quaternions for rigid motions, and screw-linear interpolation (ScLERP).

A dual quaternion is stored as (..., 8) = (r, d): real part r = (w, x, y, z) (scalar first) and
dual part d, meaning Q = r + ε d with ε² = 0. The pose T = (R, p) is Q = r + ε ½ p r, with r the unit
quaternion of R and p read as the pure quaternion (0, p). The twist V = (ω, v) corresponds to the
pure dual vector ξ = ½(ω + ε v), and exp(ξ) is the dual quaternion of exp_se3(V).
"""

from __future__ import annotations

import numpy as np

from . import _core, tolerances
from ._checks import as_array, as_transform


def _qmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product of quaternions (w, x, y, z)."""
    aw, av = a[..., :1], a[..., 1:]
    bw, bv = b[..., :1], b[..., 1:]
    w = aw * bw - np.einsum("...i,...i->...", av, bv)[..., None]
    v = aw * bv + bw * av + np.cross(av, bv)
    return np.concatenate([w, v], axis=-1)


def _qconj(q: np.ndarray) -> np.ndarray:
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def _rotation_from_quat(q: np.ndarray) -> np.ndarray:
    """R = (w² - |u|²) I + 2 u uᵀ + 2 w [u] for the unit quaternion (w, u)."""
    w, u = q[..., 0], q[..., 1:]
    R = 2.0 * u[..., :, None] * u[..., None, :]
    c = w * w - np.einsum("...i,...i->...", u, u)
    for i in range(3):
        R[..., i, i] += c
    wu = 2.0 * w[..., None] * u
    R[..., 0, 1] -= wu[..., 2]
    R[..., 0, 2] += wu[..., 1]
    R[..., 1, 0] += wu[..., 2]
    R[..., 1, 2] -= wu[..., 0]
    R[..., 2, 0] -= wu[..., 1]
    R[..., 2, 1] += wu[..., 0]
    return R


def _pure(p: np.ndarray) -> np.ndarray:
    return np.concatenate([np.zeros(p.shape[:-1] + (1,)), p], axis=-1)


def dualquat_from_se3(T) -> np.ndarray:
    """Q = (r, d) with r the unit quaternion of R (scalar part w ≥ 0) and d = ½ (0, p) r."""
    T = as_transform(T, "T")
    r = _core.quaternion(T[..., :3, :3])
    return np.concatenate([r, 0.5 * _qmul(_pure(T[..., :3, 3]), r)], axis=-1)


def _as_dualquat(Q, name: str) -> np.ndarray:
    Q = as_array(Q, name, (8,))
    n = np.linalg.norm(Q[..., :4], axis=-1)
    if np.any(n < tolerances.REAL_PART):
        raise ValueError(f"{name} has a zero real part: it is not a rigid motion")
    return Q


def dualquat_to_se3(Q) -> np.ndarray:
    """T = (R(r), p) with (0, p) = 2 d r*, after scaling Q so that |r| = 1.

    The part of d that violates the unit constraint r·d = 0 is ignored (it only scales the
    motion and is dropped by taking the vector part), so ±Q give the same T."""
    Q = _as_dualquat(Q, "Q")
    n = np.linalg.norm(Q[..., :4], axis=-1, keepdims=True)
    r, d = Q[..., :4] / n, Q[..., 4:] / n
    p = 2.0 * _qmul(d, _qconj(r))[..., 1:]
    return _core.compose(_rotation_from_quat(r), p)


def dualquat_mul(A, B) -> np.ndarray:
    """AB = (r_a r_b, r_a d_b + d_a r_b): the dual quaternion of T_A T_B."""
    A = as_array(A, "A", (8,))
    B = as_array(B, "B", (8,))
    return _dq_mul(A, B)


def _dq_mul(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    ra, da, rb, db = A[..., :4], A[..., 4:], B[..., :4], B[..., 4:]
    return np.concatenate([_qmul(ra, rb), _qmul(ra, db) + _qmul(da, rb)], axis=-1)


def dualquat_conj(Q) -> np.ndarray:
    """Q* = (r*, d*) (quaternion conjugate of both parts); for a unit Q, Q Q* = 1 so Q* represents T⁻¹."""
    Q = as_array(Q, "Q", (8,))
    return _dq_conj(Q)


def _dq_conj(Q: np.ndarray) -> np.ndarray:
    return Q * np.array([1.0, -1.0, -1.0, -1.0, 1.0, -1.0, -1.0, -1.0])


def _sinc_k(phi: np.ndarray):
    """sinc φ = sin φ / φ and k(φ) = (cos φ - sinc φ)/φ², with series near 0."""
    small = phi < 0.1
    safe = np.where(small, 1.0, phi)
    t2 = phi * phi
    sinc = np.where(small, _core.series(t2, _core.A_SERIES), np.sin(safe) / safe)
    k = np.where(
        small,
        _core.series(t2, (-1 / 3, 1 / 30, -1 / 840, 1 / 45360, -1 / 3991680)),
        (np.cos(safe) - np.sin(safe) / safe) / (safe * safe),
    )
    return sinc, k


def _dq_exp(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """exp(a + ε b) for 3-vectors a, b (pure dual vector), φ = |a|:
    real = (cos φ, sinc φ · a), dual = (-(a·b) sinc φ, sinc φ · b + (a·b) k(φ) a)."""
    phi = np.linalg.norm(a, axis=-1)
    sinc, k = _sinc_k(phi)
    ab = np.einsum("...i,...i->...", a, b)
    real = np.concatenate([np.cos(phi)[..., None], sinc[..., None] * a], axis=-1)
    dual = np.concatenate([(-ab * sinc)[..., None], sinc[..., None] * b + (ab * k)[..., None] * a], axis=-1)
    return np.concatenate([real, dual], axis=-1)


def _dq_log(Q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(a, b) with exp(a + ε b) = ±Q for a unit Q, taking the sign with w ≥ 0 so that |a| ≤ π/2:
    φ = atan2(|u|, w), a = φ û, a·b = -d_w / sinc φ, b = (d_u - (a·b) k(φ) a) / sinc φ."""
    Q = Q * np.where(Q[..., :1] < 0, -1.0, 1.0)
    w, u, dw, du = Q[..., 0], Q[..., 1:4], Q[..., 4], Q[..., 5:]
    nu = np.linalg.norm(u, axis=-1)
    phi = np.arctan2(nu, w)
    sinc, k = _sinc_k(phi)
    a = u / sinc[..., None]
    ab = -dw / sinc
    b = (du - (ab * k)[..., None] * a) / sinc[..., None]
    return a, b


def sclerp(T0, T1, s) -> np.ndarray:
    """Screw-linear interpolation T(s) = T0 · exp_se3(s · log_se3(T0⁻¹ T1)), computed with dual quaternions:
    D = Q0* Q1 (sign chosen with scalar part ≥ 0, the shorter way), T(s) = T0 · D^s, D^s = exp(s log D).

    The motion is a screw motion about one fixed axis (see sclerp_axis) at constant rate. T0, T1
    (..., 4, 4) and s (...) broadcast together; the result is (..., 4, 4).
    When T0⁻¹T1 is a half turn (rotation by π) the two ways round are equally short and either may be taken."""
    Q0 = dualquat_from_se3(T0)
    Q1 = dualquat_from_se3(T1)
    s = as_array(s, "s")
    a, b = _dq_log(_dq_mul(_dq_conj(Q0), Q1))
    D = _dq_exp(s[..., None] * a, s[..., None] * b)
    return dualquat_to_se3(_dq_mul(Q0, D))


def sclerp_axis(T0, T1):
    """The fixed screw of the ScLERP motion, in the space frame: V_s = Ad_T0 log_se3(T0⁻¹T1), so that
    T(s) = exp_se3(s V_s) · T0. Returns (V_s, screw_axis(V_s)) with V_s (..., 6); the axis point,
    direction and pitch are for drawing (pitch inf for a pure translation)."""
    from .screws import screw_axis
    from .se3 import inv_se3, log_se3

    T0 = as_transform(T0, "T0")
    T1 = as_transform(T1, "T1")
    V = _core.apply_adjoint(T0[..., :3, :3], T0[..., :3, 3], log_se3(inv_se3(T0) @ T1))
    return V, screw_axis(V)


def decoupled_interp(T0, T1, s) -> np.ndarray:
    """Decoupled interpolation: R(s) = R0 exp([s log(R0ᵀ R1)]) (slerp) and p(s) = (1 - s) p0 + s p1 (lerp).

    The frame's origin moves on a straight line whatever the rotation. This equals sclerp exactly when the
    relative screw (sclerp_axis) has no rotation or its axis passes through p0, the origin of the moving
    frame at s = 0 (e.g. T0 = I and a rotation about an axis through the space origin, with any pitch);
    otherwise sclerp moves p on a helix and the two differ. Broadcasting as in sclerp."""
    T0 = as_transform(T0, "T0")
    T1 = as_transform(T1, "T1")
    s = as_array(s, "s")
    R0, p0, R1, p1 = T0[..., :3, :3], T0[..., :3, 3], T1[..., :3, :3], T1[..., :3, 3]
    w, _ = _core.log_rotation(np.swapaxes(R0, -1, -2) @ R1)
    w = s[..., None] * w
    A, B, _, c = _core.rodrigues_coefficients(np.linalg.norm(w, axis=-1))
    R = R0 @ _core.exp_rotation(w, A, B, c)
    p = (1.0 - s)[..., None] * p0 + s[..., None] * p1
    return _core.compose(R, p)
