"""Product-of-exponentials kinematics: forward kinematics, Jacobians, inverse kinematics,
manipulability and statics. S (space) and B (body) screws have shape (n, 6); theta (..., n)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from . import _core, _poe
from ._checks import as_array, as_transform


def fk_space(M, S, theta) -> np.ndarray:
    """T(θ) = exp([S_1]θ_1) ⋯ exp([S_n]θ_n) M."""
    M = as_transform(M, "M")
    table = _poe.screws(S, "S")
    theta = as_array(theta, "theta", (table.S.shape[0],))
    if M.ndim == 2:
        return _poe.poses(table, theta, M, body=False)
    return _poe.poses(table, theta, None, body=False) @ M


def fk_body(M, B, theta) -> np.ndarray:
    """T(θ) = M exp([B_1]θ_1) ⋯ exp([B_n]θ_n)."""
    M = as_transform(M, "M")
    table = _poe.screws(B, "B")
    theta = as_array(theta, "theta", (table.S.shape[0],))
    if M.ndim == 2:
        return _poe.poses(table, theta, M, body=True)
    return M @ _poe.poses(table, theta, None, body=True)


def jacobian_space(S, theta) -> np.ndarray:
    """J_s(θ), shape (..., 6, n): column i = Ad_{exp([S_1]θ_1)⋯exp([S_{i-1}]θ_{i-1})} S_i."""
    table = _poe.screws(S, "S")
    n = table.S.shape[0]
    theta = as_array(theta, "theta", (n,))
    if n == 0:
        return np.zeros(theta.shape[:-1] + (6, 0))
    return _poe.jacobian(table, theta).reshape(theta.shape[:-1] + (6, n))


def jacobian_body(B, theta) -> np.ndarray:
    """J_b(θ), shape (..., 6, n): column i = Ad_{exp(-[B_n]θ_n)⋯exp(-[B_{i+1}]θ_{i+1})} B_i."""
    table = _poe.screws(B, "B")
    n = table.S.shape[0]
    theta = as_array(theta, "theta", (n,))
    if n == 0:
        return np.zeros(theta.shape[:-1] + (6, 0))
    reverse = _poe.screws(table.S[::-1], "B")
    J = _poe.jacobian(reverse, -theta[..., ::-1])
    return J[..., ::-1].reshape(theta.shape[:-1] + (6, n))


def fk_jacobian_space(M, S, theta) -> tuple[np.ndarray, np.ndarray]:
    """fk_space and jacobian_space in one pass over the joint exponentials."""
    M = as_transform(M, "M")
    table = _poe.screws(S, "S")
    n = table.S.shape[0]
    theta = as_array(theta, "theta", (n,))
    batch = theta.shape[:-1]
    if n == 0:
        return _poe.identity(batch) @ M, np.zeros(batch + (6, 0))
    T, J = _poe.fk_jacobian(table, theta, M if M.ndim == 2 else None)
    T, J = T.reshape(batch + (4, 4)), J.reshape(batch + (6, n))
    return (T, J) if M.ndim == 2 else (T @ M, J)


def jacobian_tool(M, S, theta) -> np.ndarray:
    """(ω, ṗ) of the end-effector origin in space axes: rows (J_s,ω ; J_s,v − [p] J_s,ω), p = tool position."""
    T, J = fk_jacobian_space(M, S, theta)
    p = T[..., None, :3, 3]
    Jw = np.swapaxes(J[..., :3, :], -1, -2)
    lin = J[..., 3:, :] - np.swapaxes(_core.cross(p, Jw), -1, -2)
    return np.concatenate(np.broadcast_arrays(J[..., :3, :], lin), axis=-2)


class IKResult(NamedTuple):
    """theta (..., n); converged (...,) bool; iterations (...,) int; error (...,): |V_b| of the
    remaining body twist log(T(θ)⁻¹ T_target) (what is left when the target cannot be reached)."""

    theta: np.ndarray
    converged: np.ndarray
    iterations: np.ndarray
    error: np.ndarray


def _dls_step(J: np.ndarray, V: np.ndarray, damping: float) -> np.ndarray:
    """δθ = Σ_i σ_i/(σ_i² + λ²) (u_iᵀV) v_i: the damped least-squares step (JᵀJ + λ²I)⁻¹JᵀV = Jᵀ(JJᵀ + λ²I)⁻¹V
    from the thin SVD J = U diag(σ) Vᵀ, defined for every rank and every n: directions with σ_i at rounding
    level (≤ max(6, n)·ε·σ_max, numpy's pseudo-inverse cut) get no step even when λ has faded to 0.

    λ² = damping²·min(1, e) + 0.1·e² fades with e = |U Uᵀ V|, the part of the error twist that J can
    reduce (Levenberg–Marquardt with λ² ∝ e², after Yamashita and Fukushima): large steps near a singular
    start are damped, the last steps are Gauss–Newton's, also when the rest of V cannot be reached."""
    U, sv, Vt = np.linalg.svd(J, full_matrices=False)
    live = sv > max(J.shape[-2:]) * np.finfo(np.float64).eps * sv[..., :1]
    c = np.where(live, np.einsum("...ji,...j->...i", U, V), 0.0)
    e = np.sqrt(np.einsum("...i,...i->...", c, c))
    lam2 = damping**2 * np.minimum(1.0, e) + 0.1 * e * e
    gain = np.where(live, sv / np.maximum(sv * sv + lam2[..., None], 1e-300), 0.0)
    return np.einsum("...ij,...i->...j", Vt, gain * c)


def _ik(fk_twist, theta0, eomg, ev, max_iterations, damping, max_step, limits):
    lower, upper = limits
    theta = np.clip(theta0, lower, upper)
    batch = theta.shape[:-1]
    done = np.zeros(batch, dtype=bool)
    iterations = np.zeros(batch, dtype=np.int64)
    for it in range(max_iterations + 1):
        V, J = fk_twist(theta)
        wn, vn = np.linalg.norm(V[..., :3], axis=-1), np.linalg.norm(V[..., 3:], axis=-1)
        done = (wn <= eomg) & (vn <= ev)
        if done.all() or it == max_iterations:
            break
        step = _dls_step(J, V, damping)
        if limits is not _NO_LIMITS:
            # a joint at a limit that the step pushes further out is held there, the others solve without it
            pinned = ((theta <= lower) & (step < 0)) | ((theta >= upper) & (step > 0))
            if pinned.any():
                step = np.where(pinned, 0.0, _dls_step(np.where(pinned[..., None, :], 0.0, J), V, damping))
        norm = np.linalg.norm(step, axis=-1, keepdims=True)
        step = step * np.minimum(1.0, max_step / np.maximum(norm, 1e-300))
        theta = np.clip(theta + np.where(done[..., None], 0.0, step), lower, upper)
        iterations = iterations + ~done
    err = np.hypot(wn, vn)
    return IKResult(theta, done, iterations, err)


_NO_LIMITS = (-np.inf, np.inf)


def _limits(limits, n: int):
    """(lower, upper), each (n,), from a pair of bound arrays (or numbers) or an (n, 2) array of rows
    (lower, upper) such as Robot.limits; ±inf for no bound."""
    if limits is None:
        return _NO_LIMITS
    if isinstance(limits, tuple | list) and len(limits) == 2:
        lower, upper = (np.broadcast_to(np.asarray(b, dtype=np.float64), (n,)) for b in limits)
    else:
        L = np.asarray(limits, dtype=np.float64)
        if L.shape != (n, 2):
            raise ValueError(f"limits must be (lower, upper) or an array of shape ({n}, 2), got shape {L.shape}")
        lower, upper = L[:, 0], L[:, 1]
    if np.isnan(lower).any() or np.isnan(upper).any():
        raise ValueError("limits contains nan")
    if np.any(lower > upper):
        i = int(np.flatnonzero(lower > upper)[0])
        raise ValueError(f"limits: joint {i + 1} has lower {lower[i]:g} > upper {upper[i]:g}")
    return lower, upper


def _ik_inputs(S, M, T_target, theta0, name, limits):
    M = as_transform(M, "M")
    S = _poe.screws(S, name).S
    theta0 = as_array(theta0, "theta", (S.shape[0],))
    T_target = as_transform(T_target, "T_target")
    shape = np.broadcast_shapes(theta0.shape[:-1], T_target.shape[:-2])
    T_target = np.broadcast_to(T_target, shape + (4, 4))
    return S, M, T_target, np.broadcast_to(theta0, shape + theta0.shape[-1:]), _limits(limits, S.shape[0])


def ik_space(S, M, T_target, theta0, eomg=1e-10, ev=1e-10, max_iterations=100, damping=1e-4, max_step=1.0, limits=None):
    """Damped least squares on θ ← θ + (J_sᵀJ_s + λ²I)⁻¹ J_sᵀ V_s with V_s = Ad_T log(T(θ)⁻¹ T_target),
    λ² = damping²·min(1, e) + 0.1·e², e the part of |V| that J can reduce, each step at most max_step long
    (see _dls_step: any n, any rank).
    limits: (lower, upper) or Robot.limits; θ stays inside them (joints at a bound are held there). A target
    that cannot be reached gives converged = False and the remaining error, after max_iterations."""
    S, M, T_target, theta0, limits = _ik_inputs(S, M, T_target, theta0, "S", limits)

    def fk_twist(theta):
        T, J = fk_jacobian_space(M, S, theta)
        Vb = _error_twist(T, T_target)
        return _core.apply_adjoint(T[..., :3, :3], T[..., :3, 3], Vb), J

    return _ik(fk_twist, theta0, eomg, ev, max_iterations, damping, max_step, limits)


def ik_body(B, M, T_target, theta0, eomg=1e-10, ev=1e-10, max_iterations=100, damping=1e-4, max_step=1.0, limits=None):
    """Damped least squares on θ ← θ + (J_bᵀJ_b + λ²I)⁻¹ J_bᵀ V_b with V_b = log(T(θ)⁻¹ T_target),
    λ² as in ik_space, each step at most max_step long; limits as in ik_space."""
    B, M, T_target, theta0, limits = _ik_inputs(B, M, T_target, theta0, "B", limits)

    def fk_twist(theta):
        T = fk_body(M, B, theta)
        return _error_twist(T, T_target), jacobian_body(B, theta)

    return _ik(fk_twist, theta0, eomg, ev, max_iterations, damping, max_step, limits)


def _error_twist(T, T_target):
    Rt = np.swapaxes(T[..., :3, :3], -1, -2)
    R = Rt @ T_target[..., :3, :3]
    p = _core.matvec(Rt, T_target[..., :3, 3] - T[..., :3, 3])
    return _core.log_rp(R, p)


class Manipulability(NamedTuple):
    """singular_values (..., min(6, n)) descending; yoshikawa = σ_1⋯σ_k (= sqrt(det JJᵀ) for n ≥ 6);
    condition = σ_max/σ_min (inf when singular); linear_axes, angular_axes (..., 3, 3): columns are the
    semi-axes (direction × length) of the ellipsoids {J_v θ̇ : |θ̇| ≤ 1} and {J_ω θ̇ : |θ̇| ≤ 1},
    J_ω = rows 0–2 and J_v = rows 3–5 of J; rank (...): of J with unit-length columns; singular (...):
    rank < min(6, n) (the one rule, see is_singular)."""

    singular_values: np.ndarray
    yoshikawa: np.ndarray
    condition: np.ndarray
    linear_axes: np.ndarray
    angular_axes: np.ndarray
    rank: np.ndarray
    singular: np.ndarray


def _ellipsoid(Jpart: np.ndarray) -> np.ndarray:
    lam, vec = np.linalg.eigh(Jpart @ np.swapaxes(Jpart, -1, -2))
    return vec * np.sqrt(np.maximum(lam, 0.0))[..., None, :]


def jacobian_rank(J) -> np.ndarray:
    """Rank of J (..., 6, n) with every column scaled to unit length: its singular values above
    tolerances.SINGULAR (a column shorter than that is a zero twist). Independent of units and screw lengths."""
    return _core.column_rank(as_array(J, "J", (6, None)))


def is_singular(J) -> np.ndarray:
    """The one rule for a singular Jacobian J (..., 6, n): jacobian_rank(J) < min(6, n)."""
    J = as_array(J, "J", (6, None))
    return _core.column_rank(J) < min(6, J.shape[-1])


def condition_number(singular_values, singular) -> np.ndarray:
    """σ_max/σ_min, inf where `singular` (by is_singular) or for no singular values."""
    sv = np.asarray(singular_values, dtype=np.float64)
    if sv.shape[-1] == 0:
        return np.full(sv.shape[:-1], np.inf)
    smax, smin = sv[..., 0], sv[..., -1]
    bad = np.asarray(singular) | (smin <= 0)
    return np.where(bad, np.inf, smax / np.where(bad, 1.0, smin))


def manipulability(J) -> Manipulability:
    """Singular values, Yoshikawa's measure, condition number and velocity ellipsoids of J (..., 6, n).

    J counts as singular (condition = inf) by the one rule, is_singular(J)."""
    J = as_array(J, "J", (6, None))
    sv = np.linalg.svd(J, compute_uv=False)
    rank = _core.column_rank(J)
    singular = rank < min(6, J.shape[-1])
    cond = condition_number(sv, singular)
    lin, ang = _ellipsoid(J[..., 3:, :]), _ellipsoid(J[..., :3, :])
    return Manipulability(sv, np.prod(sv, axis=-1), cond, lin, ang, rank, singular)


def joint_torques(J, F) -> np.ndarray:
    """τ = Jᵀ F: the joint torques (forces) that balance the wrench F at the end-effector."""
    J = as_array(J, "J", (6, None))
    F = as_array(F, "F", (6,))
    return np.einsum("...ji,...j->...i", J, F)
