"""Product-of-exponentials kinematics: forward kinematics, Jacobians, inverse kinematics,
manipulability and statics. S (space) and B (body) screws have shape (n, 6); theta (..., n)."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ._checks import as_array, as_transform
from .se3 import _apply_adjoint, _exp_rp, _log_rp
from .so3 import _cross, _matvec, _norm, _sin_versin, _skew


class _Screws(NamedTuple):
    """Constants of a screw list S (n, 6), so that exp([S_i]θ_i) = Σ_k c_k X_ik with
    c = (1, sin t, 1 - cos t, t - sin t), t = scale_i θ_i and, for Ŝ = S_i/scale_i,
    X_i = (I, [Ŝ], [Ŝ]², [Ŝ]³ + [Ŝ])  (Modern Robotics eq. 3.88 for |ω̂| = 1; for ω = 0 it is I + θ[S])."""

    S: np.ndarray  # (n, 6)
    scale: np.ndarray  # (n,): |ω_i|, or 1 for a prismatic joint
    X: np.ndarray  # (n, 4, 16): the four X_ik, flattened
    WV: np.ndarray  # (n, 4, 2): columns (ω_i, 0) and (v_i, 0), so that T @ WV = (Rω_i, Rv_i)
    X_diag: np.ndarray | None  # (4n, 16n): X as one block-diagonal matrix (for n ≤ 16)


_TABLES: dict = {}  # (shape, bytes of S) -> _Screws; a hot loop with one robot builds its table once
_TABLES_MAX = 64
_BLOCK = 1024  # configurations per pass: temporaries stay in cache and every BLAS call small enough
# to run on one thread (OpenBLAS threads a product of m·n·k ≥ 262144, and threads fare badly on a busy machine)
_I4 = np.eye(4)
_EPS = np.zeros((3, 3, 3))  # (p ⊗ w).reshape(9) @ _EPS = p × w: _EPS[b, c, a] = ε_abc
_EPS[1, 2, 0] = _EPS[2, 0, 1] = _EPS[0, 1, 2] = 1.0
_EPS[2, 1, 0] = _EPS[0, 2, 1] = _EPS[1, 0, 2] = -1.0
_EPS = _EPS.reshape(9, 3)


def _build_screws(S: np.ndarray) -> _Screws:
    n = S.shape[0]
    k = _norm(S[:, :3])
    scale = np.where(k > 1e-150, k, 1.0)  # ω = 0: a prismatic joint
    U = S / scale[:, None]
    X1 = np.zeros((n, 4, 4))
    X1[:, :3, :3], X1[:, :3, 3] = _skew(U[:, :3]), U[:, 3:]
    X2 = X1 @ X1
    X = np.stack([np.broadcast_to(np.eye(4), X1.shape), X1, X2, X2 @ X1 + X1], axis=1)
    WV = np.zeros((n, 4, 2))
    WV[:, :3, 0], WV[:, :3, 1] = S[:, :3], S[:, 3:]
    X = X.reshape(n, 4, 16)
    X_diag = None
    if n <= 16:
        X_diag = np.zeros((n, 4, n, 16))
        for i in range(n):
            X_diag[i, :, i, :] = X[i]
        X_diag = X_diag.reshape(4 * n, 16 * n)
    table = _Screws(S, scale, X, WV, X_diag)
    for a in table:
        if a is not None:
            a.flags.writeable = False  # shared by every call with the same S
    return table


def _screws(S, name: str) -> _Screws:
    """The validated screw list S (n, 6) with its constants (cached by value)."""
    try:
        a = np.asarray(S, dtype=np.float64)
        key = (a.shape, a.tobytes())
    except (TypeError, ValueError):
        key = None
    table = _TABLES.get(key)
    if table is None:
        S = as_array(S, name, (6,))
        if S.ndim != 2:
            raise ValueError(f"{name} must have shape (n, 6), got {S.shape}")
        table = _build_screws(S.copy())
        if key is not None:
            if len(_TABLES) >= _TABLES_MAX:
                _TABLES.clear()
            _TABLES[key] = table
    return table


def _exps(table: _Screws, theta: np.ndarray, m: int) -> np.ndarray:
    """exp([S_i]θ_i) of the first m joints, joint-major: (m, B, 4, 4) for theta (B, n)."""
    if theta.shape[0] == 1 and table.X_diag is not None:  # one configuration: scalars, then a single product
        c = []
        for ti in (theta[0, :m] * table.scale[:m]).tolist():
            si = math.sin(ti)
            c += (1.0, si, 1.0 - math.cos(ti), ti - si)
        return (np.array(c) @ table.X_diag[: 4 * m, : 16 * m]).reshape(m, 1, 4, 4)
    t = np.ascontiguousarray(theta[:, :m].T) * table.scale[:m, None]
    s, vers = _sin_versin(t)
    c = np.empty((m, 4, t.shape[1]))
    c[:, 0], c[:, 1], c[:, 2] = 1.0, s, vers
    np.subtract(t, s, out=c[:, 3])
    return (np.swapaxes(c, 1, 2) @ table.X[:m]).reshape(t.shape + (4, 4))


def _product(E: np.ndarray) -> np.ndarray:
    """E[0] @ E[1] @ ⋯ @ E[n-1] for E (n, B, 4, 4): (B, 4, 4)."""
    if E.shape[1] == 1:  # one configuration: ndarray.dot is the cheapest call for a single 4 × 4
        T = E[0, 0]
        for Ei in E[1:, 0]:
            T = T.dot(Ei)
        return T[None]
    T = E[0]
    for Ei in E[1:]:
        T = T @ Ei
    return T


def _prefixes(E: np.ndarray, upto: int) -> np.ndarray:
    """P[i] = E[0] @ ⋯ @ E[i-1] (P[0] = I) for i < upto: (upto, B, 4, 4)."""
    if E.shape[1] == 1:  # one configuration: ndarray.dot on single 4 × 4 matrices
        Q = [_I4, E[0, 0]] if upto > 1 else [_I4]
        for Ei in E[1 : upto - 1, 0]:
            Q.append(Q[-1].dot(Ei))
        return np.array(Q)[:, None]
    P = np.empty((upto,) + E.shape[1:])
    P[0] = _I4
    if upto > 1:
        P[1] = E[0]
    for i in range(2, upto):
        np.matmul(P[i - 1], E[i - 1], out=P[i])
    return P


def _columns(table: _Screws, P: np.ndarray, J: np.ndarray) -> None:
    """J (B, 6, n) ← columns Ad_{P_i} S_i = (Rω_i, Rv_i + p × Rω_i), (R, p) of P_i."""
    n, B = P.shape[:2]
    Y = (P.reshape(n, 4 * B, 4) @ table.WV).reshape(n, B, 4, 2)  # Rω_i and Rv_i
    Jt = J.transpose(1, 2, 0)  # (6, n, B)
    Jt[:3] = Y[:, :, :3, 0].transpose(2, 0, 1)
    if B == 1:  # few calls: p × Rω = (p ⊗ Rω) contracted with the Levi-Civita symbol
        p_x_Rw = (P[:, 0, :3, 3, None] * Y[:, 0, None, :3, 0]).reshape(n, 9) @ _EPS
        J[0, 3:] = (Y[:, 0, :3, 1] + p_x_Rw).T
        return
    w0, w1, w2 = Y[:, :, 0, 0], Y[:, :, 1, 0], Y[:, :, 2, 0]
    p0, p1, p2 = P[:, :, 0, 3], P[:, :, 1, 3], P[:, :, 2, 3]
    np.add(Y[:, :, 0, 1], p1 * w2 - p2 * w1, out=Jt[3])
    np.add(Y[:, :, 1, 1], p2 * w0 - p0 * w2, out=Jt[4])
    np.add(Y[:, :, 2, 1], p0 * w1 - p1 * w0, out=Jt[5])


def _identity(batch: tuple) -> np.ndarray:
    return np.broadcast_to(_I4, batch + (4, 4)).copy()


def _joint_exps(S: np.ndarray, theta: np.ndarray):
    """R (..., n, 3, 3) and p (..., n, 3) of exp([S_i] θ_i)."""
    return _exp_rp(S * theta[..., None])


def _space_product(R, p, upto: int):
    """(R, p) of exp([S_1]θ_1) ⋯ exp([S_upto]θ_upto), yielding every prefix along the way."""
    Ra, pa = np.broadcast_to(np.eye(3), R.shape[:-3] + (3, 3)), np.zeros(p.shape[:-2] + (3,))
    yield Ra, pa
    for i in range(upto):
        pa = pa + _matvec(Ra, p[..., i, :])
        Ra = Ra @ R[..., i, :, :]
        yield Ra, pa


def _blocks(theta: np.ndarray, n: int):
    """theta flattened to (B, n) and the slices of at most _BLOCK configurations covering it."""
    flat = theta.reshape(math.prod(theta.shape[:-1]), n)
    if flat.shape[0] <= _BLOCK:
        return flat, [slice(None)]
    return flat, [slice(i, i + _BLOCK) for i in range(0, flat.shape[0], _BLOCK)]


def _poses(table: _Screws, theta: np.ndarray, M: np.ndarray | None, body: bool) -> np.ndarray:
    """exp([S_1]θ_1) ⋯ exp([S_n]θ_n), times M on the right (space) or left (body) when M is one (4, 4)."""
    n = table.S.shape[0]
    flat, blocks = _blocks(theta, n)
    T = np.empty((flat.shape[0], 4, 4)) if len(blocks) > 1 else None
    for b in blocks:
        P = _product(_exps(table, flat[b], n)) if n else _identity(flat[b].shape[:1])
        if M is not None:
            P = M @ P if body else (P.reshape(-1, 4) @ M).reshape(-1, 4, 4)
        if T is None:
            return P.reshape(theta.shape[:-1] + (4, 4))
        T[b] = P
    return T.reshape(theta.shape[:-1] + (4, 4))


def fk_space(M, S, theta) -> np.ndarray:
    """T(θ) = exp([S_1]θ_1) ⋯ exp([S_n]θ_n) M."""
    M = as_transform(M, "M")
    table = _screws(S, "S")
    theta = as_array(theta, "theta", (table.S.shape[0],))
    if M.ndim == 2:
        return _poses(table, theta, M, body=False)
    return _poses(table, theta, None, body=False) @ M


def fk_body(M, B, theta) -> np.ndarray:
    """T(θ) = M exp([B_1]θ_1) ⋯ exp([B_n]θ_n)."""
    M = as_transform(M, "M")
    table = _screws(B, "B")
    theta = as_array(theta, "theta", (table.S.shape[0],))
    if M.ndim == 2:
        return _poses(table, theta, M, body=True)
    return M @ _poses(table, theta, None, body=True)


def _jacobian(table: _Screws, theta: np.ndarray, T: np.ndarray | None = None, M=None) -> np.ndarray:
    """(B, 6, n) columns Ad_{P_i} S_i, blockwise; also fills T (B, 4, 4) with the full product (times a
    single M on the right, if given) when T is given."""
    n = table.S.shape[0]
    flat, blocks = _blocks(theta, n)
    J = np.empty((flat.shape[0], 6, n))
    for b in blocks:
        P = _prefixes(_exps(table, flat[b], n - 1 + (T is not None)), n + (T is not None))
        _columns(table, P[:n], J[b])
        if T is not None:
            T[b] = P[n] if M is None else (P[n].reshape(-1, 4) @ M).reshape(-1, 4, 4)
    return J


def jacobian_space(S, theta) -> np.ndarray:
    """J_s(θ), shape (..., 6, n): column i = Ad_{exp([S_1]θ_1)⋯exp([S_{i-1}]θ_{i-1})} S_i."""
    table = _screws(S, "S")
    n = table.S.shape[0]
    theta = as_array(theta, "theta", (n,))
    if n == 0:
        return np.zeros(theta.shape[:-1] + (6, 0))
    return _jacobian(table, theta).reshape(theta.shape[:-1] + (6, n))


def jacobian_body(B, theta) -> np.ndarray:
    """J_b(θ), shape (..., 6, n): column i = Ad_{exp(-[B_n]θ_n)⋯exp(-[B_{i+1}]θ_{i+1})} B_i."""
    table = _screws(B, "B")
    n = table.S.shape[0]
    theta = as_array(theta, "theta", (n,))
    if n == 0:
        return np.zeros(theta.shape[:-1] + (6, 0))
    reverse = _screws(table.S[::-1], "B")
    J = _jacobian(reverse, -theta[..., ::-1])
    return J[..., ::-1].reshape(theta.shape[:-1] + (6, n))


def fk_jacobian_space(M, S, theta) -> tuple[np.ndarray, np.ndarray]:
    """fk_space and jacobian_space in one pass over the joint exponentials."""
    M = as_transform(M, "M")
    table = _screws(S, "S")
    n = table.S.shape[0]
    theta = as_array(theta, "theta", (n,))
    batch = theta.shape[:-1]
    if n == 0:
        return _identity(batch) @ M, np.zeros(batch + (6, 0))
    T = np.empty((int(np.prod(batch)), 4, 4))
    if M.ndim == 2:
        J = _jacobian(table, theta, T, M)
        return T.reshape(batch + (4, 4)), J.reshape(batch + (6, n))
    J = _jacobian(table, theta, T)
    return T.reshape(batch + (4, 4)) @ M, J.reshape(batch + (6, n))


def jacobian_tool(M, S, theta) -> np.ndarray:
    """(ω, ṗ) of the end-effector origin in space axes: rows (J_s,ω ; J_s,v − [p] J_s,ω), p = tool position."""
    T, J = fk_jacobian_space(M, S, theta)
    p = T[..., None, :3, 3]
    Jw = np.swapaxes(J[..., :3, :], -1, -2)
    lin = J[..., 3:, :] - np.swapaxes(_cross(p, Jw), -1, -2)
    return np.concatenate(np.broadcast_arrays(J[..., :3, :], lin), axis=-2)


class IKResult(NamedTuple):
    """theta (..., n); converged (...,) bool; iterations (...,) int; error (...,): |V_b| of the
    remaining body twist log(T(θ)⁻¹ T_target)."""

    theta: np.ndarray
    converged: np.ndarray
    iterations: np.ndarray
    error: np.ndarray


def _ik(fk_twist, theta0, eomg, ev, max_iterations, damping, max_step):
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
        e = np.hypot(wn, vn)
        lam2 = damping**2 * np.minimum(1.0, e) + 0.1 * e * e  # λ² fades with the error |V| (Levenberg–
        # Marquardt with λ² ∝ |V|², after Yamashita and Fukushima): large steps near a singular start are
        # damped, the last steps are Gauss–Newton's
        A = Jt @ J + lam2[..., None, None] * np.eye(theta.shape[-1])
        step = np.linalg.solve(A, np.einsum("...ij,...j->...i", Jt, V)[..., None])[..., 0]
        norm = np.linalg.norm(step, axis=-1, keepdims=True)
        step = step * np.minimum(1.0, max_step / np.maximum(norm, 1e-300))
        theta = theta + np.where(done[..., None], 0.0, step)
        iterations = iterations + ~done
    err = np.hypot(wn, vn)
    return IKResult(theta, done, iterations, err)


def _ik_inputs(S, M, T_target, theta0, name):
    M = as_transform(M, "M")
    S = _screws(S, name).S
    theta0 = as_array(theta0, "theta", (S.shape[0],))
    T_target = as_transform(T_target, "T_target")
    shape = np.broadcast_shapes(theta0.shape[:-1], T_target.shape[:-2])
    return S, M, np.broadcast_to(T_target, shape + (4, 4)), np.broadcast_to(theta0, shape + theta0.shape[-1:])


def ik_space(S, M, T_target, theta0, eomg=1e-10, ev=1e-10, max_iterations=100, damping=1e-4, max_step=1.0):
    """Damped Newton on θ ← θ + (J_sᵀJ_s + λ²I)⁻¹ J_sᵀ V_s with V_s = Ad_T log(T(θ)⁻¹ T_target),
    λ² = damping²·min(1, |V|) + 0.1·|V|², each step at most max_step long."""
    S, M, T_target, theta0 = _ik_inputs(S, M, T_target, theta0, "S")

    def fk_twist(theta):
        T, J = fk_jacobian_space(M, S, theta)
        Vb = _error_twist(T, T_target)
        return _apply_adjoint(T[..., :3, :3], T[..., :3, 3], Vb), J

    return _ik(fk_twist, theta0, eomg, ev, max_iterations, damping, max_step)


def ik_body(B, M, T_target, theta0, eomg=1e-10, ev=1e-10, max_iterations=100, damping=1e-4, max_step=1.0):
    """Damped Newton on θ ← θ + (J_bᵀJ_b + λ²I)⁻¹ J_bᵀ V_b with V_b = log(T(θ)⁻¹ T_target),
    λ² = damping²·min(1, |V|) + 0.1·|V|², each step at most max_step long."""
    B, M, T_target, theta0 = _ik_inputs(B, M, T_target, theta0, "B")

    def fk_twist(theta):
        T = fk_body(M, B, theta)
        return _error_twist(T, T_target), jacobian_body(B, theta)

    return _ik(fk_twist, theta0, eomg, ev, max_iterations, damping, max_step)


def _error_twist(T, T_target):
    Rt = np.swapaxes(T[..., :3, :3], -1, -2)
    R = Rt @ T_target[..., :3, :3]
    p = _matvec(Rt, T_target[..., :3, 3] - T[..., :3, 3])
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
