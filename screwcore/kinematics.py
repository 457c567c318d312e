"""Product-of-exponentials kinematics: forward kinematics, Jacobians, inverse kinematics,
manipulability and statics. S (space) and B (body) screws have shape (n, 6); theta (..., n)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ._checks import as_array, as_transform
from .se3 import _apply_adjoint, _compose, _exp_rp, _log_rp


def _screws_theta(S, theta, name: str):
    S = as_array(S, name, (6,))
    if S.ndim != 2:
        raise ValueError(f"{name} must have shape (n, 6), got {S.shape}")
    theta = as_array(theta, "theta", (S.shape[0],)) if S.shape[0] else as_array(theta, "theta", (0,))
    return S, theta


def _joint_exps(S: np.ndarray, theta: np.ndarray):
    """R (..., n, 3, 3) and p (..., n, 3) of exp([S_i] θ_i)."""
    return _exp_rp(S * theta[..., None])


def _space_product(R, p, upto: int):
    """(R, p) of exp([S_1]θ_1) ⋯ exp([S_upto]θ_upto), yielding every prefix along the way."""
    Ra, pa = np.broadcast_to(np.eye(3), R.shape[:-3] + (3, 3)), np.zeros(p.shape[:-2] + (3,))
    yield Ra, pa
    for i in range(upto):
        pa = pa + np.einsum("...ij,...j->...i", Ra, p[..., i, :])
        Ra = Ra @ R[..., i, :, :]
        yield Ra, pa


def _times_M(R, p, M):
    return R @ M[..., :3, :3], np.einsum("...ij,...j->...i", R, M[..., :3, 3]) + p


def fk_space(M, S, theta) -> np.ndarray:
    """T(θ) = exp([S_1]θ_1) ⋯ exp([S_n]θ_n) M."""
    M = as_transform(M, "M")
    S, theta = _screws_theta(S, theta, "S")
    R, p = _joint_exps(S, theta)
    *_, (Ra, pa) = _space_product(R, p, S.shape[0])
    return _compose(*_times_M(Ra, pa, M))


def fk_body(M, B, theta) -> np.ndarray:
    """T(θ) = M exp([B_1]θ_1) ⋯ exp([B_n]θ_n)."""
    M = as_transform(M, "M")
    B, theta = _screws_theta(B, theta, "B")
    R, p = _joint_exps(B, theta)
    *_, (Ra, pa) = _space_product(R, p, B.shape[0])
    Rm = np.broadcast_to(M[..., :3, :3], Ra.shape)
    return _compose(Rm @ Ra, np.einsum("...ij,...j->...i", Rm, pa) + M[..., :3, 3])


def _space_jacobian(S, R, p):
    n = S.shape[0]
    if n == 0:
        return np.zeros(R.shape[:-3] + (6, 0))
    return np.stack([_apply_adjoint(Ra, pa, S[i]) for i, (Ra, pa) in enumerate(_space_product(R, p, n - 1))], -1)


def jacobian_space(S, theta) -> np.ndarray:
    """J_s(θ), shape (..., 6, n): column i = Ad_{exp([S_1]θ_1)⋯exp([S_{i-1}]θ_{i-1})} S_i."""
    S, theta = _screws_theta(S, theta, "S")
    return _space_jacobian(S, *_joint_exps(S, theta))


def jacobian_body(B, theta) -> np.ndarray:
    """J_b(θ), shape (..., 6, n): column i = Ad_{exp(-[B_n]θ_n)⋯exp(-[B_{i+1}]θ_{i+1})} B_i."""
    B, theta = _screws_theta(B, theta, "B")
    return _space_jacobian(B[::-1], *_joint_exps(-B[::-1], theta[..., ::-1]))[..., ::-1]


def fk_jacobian_space(M, S, theta) -> tuple[np.ndarray, np.ndarray]:
    """fk_space and jacobian_space in one pass over the joint exponentials."""
    M = as_transform(M, "M")
    S, theta = _screws_theta(S, theta, "S")
    n = S.shape[0]
    R, p = _joint_exps(S, theta)
    cols = []
    for i, (Ra, pa) in enumerate(_space_product(R, p, n)):
        if i < n:
            cols.append(_apply_adjoint(Ra, pa, S[i]))
    J = np.stack(cols, axis=-1) if cols else np.zeros(theta.shape[:-1] + (6, 0))
    return _compose(*_times_M(Ra, pa, M)), J


def jacobian_tool(M, S, theta) -> np.ndarray:
    """(ω, ṗ) of the end-effector origin in space axes: rows (J_s,ω ; J_s,v − [p] J_s,ω), p = tool position."""
    T, J = fk_jacobian_space(M, S, theta)
    p = T[..., :3, 3]
    lin = J[..., 3:, :] - np.cross(p[..., None, :], np.swapaxes(J[..., :3, :], -1, -2)).swapaxes(-1, -2)
    return np.concatenate([J[..., :3, :], lin], axis=-2)


class IKResult(NamedTuple):
    """theta (..., n); converged (...,) bool; iterations (...,) int; error (...,): |V_b| of the
    remaining body twist log(T(θ)⁻¹ T_target)."""

    theta: np.ndarray
    converged: np.ndarray
    iterations: np.ndarray
    error: np.ndarray


def _ik(fk_twist, T_target, theta0, eomg, ev, max_iterations, damping, max_step):
    theta = theta0.copy()
    batch = theta.shape[:-1]
    done = np.zeros(batch, dtype=bool)
    iterations = np.zeros(batch, dtype=np.int64)
    for it in range(max_iterations + 1):
        V, J = fk_twist(theta)
        wn, vn = np.linalg.norm(V[..., :3], axis=-1), np.linalg.norm(V[..., 3:], axis=-1)
        done = (wn <= eomg) & (vn <= ev)
        if done.all() or it == max_iterations:
            break
        Jt = np.swapaxes(J, -1, -2)
        A = Jt @ J + damping**2 * np.eye(theta.shape[-1])
        step = np.linalg.solve(A, np.einsum("...ij,...j->...i", Jt, V)[..., None])[..., 0]
        norm = np.linalg.norm(step, axis=-1, keepdims=True)
        step = step * np.minimum(1.0, max_step / np.maximum(norm, 1e-300))
        theta = theta + np.where(done[..., None], 0.0, step)
        iterations = iterations + ~done
    err = np.hypot(wn, vn)
    return IKResult(theta, done, iterations, err)


def _ik_inputs(S, M, T_target, theta0, name):
    M = as_transform(M, "M")
    S, theta0 = _screws_theta(S, theta0, name)
    T_target = as_transform(T_target, "T_target")
    shape = np.broadcast_shapes(theta0.shape[:-1], T_target.shape[:-2])
    return S, M, np.broadcast_to(T_target, shape + (4, 4)), np.broadcast_to(theta0, shape + theta0.shape[-1:])


def ik_space(S, M, T_target, theta0, eomg=1e-10, ev=1e-10, max_iterations=100, damping=1e-4, max_step=1.0):
    """Damped Newton on θ ← θ + (J_sᵀJ_s + λ²I)⁻¹ J_sᵀ V_s with V_s = Ad_T log(T(θ)⁻¹ T_target)."""
    S, M, T_target, theta0 = _ik_inputs(S, M, T_target, theta0, "S")

    def fk_twist(theta):
        T, J = fk_jacobian_space(M, S, theta)
        Vb = _error_twist(T, T_target)
        return _apply_adjoint(T[..., :3, :3], T[..., :3, 3], Vb), J

    res = _ik(fk_twist, T_target, theta0, eomg, ev, max_iterations, damping, max_step)
    return res


def ik_body(B, M, T_target, theta0, eomg=1e-10, ev=1e-10, max_iterations=100, damping=1e-4, max_step=1.0):
    """Damped Newton on θ ← θ + (J_bᵀJ_b + λ²I)⁻¹ J_bᵀ V_b with V_b = log(T(θ)⁻¹ T_target)."""
    B, M, T_target, theta0 = _ik_inputs(B, M, T_target, theta0, "B")

    def fk_twist(theta):
        T = fk_body(M, B, theta)
        return _error_twist(T, T_target), jacobian_body(B, theta)

    return _ik(fk_twist, T_target, theta0, eomg, ev, max_iterations, damping, max_step)


def _error_twist(T, T_target):
    Rt = np.swapaxes(T[..., :3, :3], -1, -2)
    R = Rt @ T_target[..., :3, :3]
    p = np.einsum("...ij,...j->...i", Rt, T_target[..., :3, 3] - T[..., :3, 3])
    return _log_rp(R, p)


class Manipulability(NamedTuple):
    """singular_values (..., min(6, n)) descending; yoshikawa = σ_1⋯σ_k (= sqrt(det JJᵀ) for n ≥ 6);
    condition = σ_max/σ_min (inf when singular); linear_axes, angular_axes (..., 3, 3): columns are the
    semi-axes (direction × length) of the ellipsoids {J_v θ̇ : |θ̇| ≤ 1} and {J_ω θ̇ : |θ̇| ≤ 1},
    J_ω = rows 0–2 and J_v = rows 3–5 of J."""

    singular_values: np.ndarray
    yoshikawa: np.ndarray
    condition: np.ndarray
    linear_axes: np.ndarray
    angular_axes: np.ndarray


def _ellipsoid(Jpart: np.ndarray) -> np.ndarray:
    lam, vec = np.linalg.eigh(Jpart @ np.swapaxes(Jpart, -1, -2))
    return vec * np.sqrt(np.maximum(lam, 0.0))[..., None, :]


def manipulability(J) -> Manipulability:
    """Singular values, Yoshikawa's measure, condition number and velocity ellipsoids of J (..., 6, n).

    J counts as singular (condition = inf) when σ_min ≤ max(6, n)·ε·σ_max, numpy's rank tolerance."""
    J = as_array(J, "J", (6, None))
    sv = np.linalg.svd(J, compute_uv=False)
    smax, smin = sv[..., 0], sv[..., -1]
    singular = smin <= max(J.shape[-2:]) * np.finfo(np.float64).eps * smax
    cond = np.where(singular, np.inf, smax / np.where(singular, 1.0, smin))
    return Manipulability(sv, np.prod(sv, axis=-1), cond, _ellipsoid(J[..., 3:, :]), _ellipsoid(J[..., :3, :]))


def joint_torques(J, F) -> np.ndarray:
    """τ = Jᵀ F: the joint torques (forces) that balance the wrench F at the end-effector."""
    J = as_array(J, "J", (6, None))
    F = as_array(F, "F", (6,))
    return np.einsum("...ji,...j->...i", J, F)
