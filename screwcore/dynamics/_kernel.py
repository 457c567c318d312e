"""Component-wise Newton–Euler kernels: recursive Newton–Euler, the mass matrix, a Cholesky solve, and the
constants of a chain they run on (Model, build_model).

Every quantity is a list of components (see screwcore._components): Python floats for one configuration,
arrays of shape (N,) for a batch, or symbols when newton_euler records a kernel as a tape (screwcore._tape).
The zeros and ones of the model are the constants ZERO and ONE, so a kernel does only the arithmetic a
particular robot needs.
"""

from __future__ import annotations

import numpy as np

from .. import _core, tolerances
from .._components import (
    ONE,
    ZERO,
    ZEROS6,
    add_coadjoint_bracket,
    add_lie_bracket,
    adjoint,
    adjoint_t,
    dot,
    known_constants,
    matvec,
    scale,
    sdot,
    sparse,
    vadd,
)


def _sin_cos(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """sin x and cos x from u = tan(x/2): 2u/(1 + u²) and 1 - u·sin x (accurate to rounding everywhere)."""
    u = np.tan(0.5 * x)
    s = (u + u) / (1.0 + u * u)
    return s, 1.0 - u * s


def _snap(a: np.ndarray) -> np.ndarray:
    """a with rounding residue (|a_k| ≤ 1e-15·max(1, |a|)) set to exact zero."""
    return np.where(np.abs(a) <= tolerances.MODEL_ZERO * max(1.0, np.abs(a).max(initial=0.0)), 0.0, a)


class Model:
    """The constants of a chain as Python floats, with ZERO where the model has exact zeros.

    Link frame {i} is link i's centre-of-mass frame; T_{i,i-1}(θ_i) = exp(-[A_i]θ_i) M_{i,i-1}
    is written as C_i0 + C_i1 θ_i + C_i2 sin(w_i θ_i) + C_i3 cos(w_i θ_i) (w_i = |ω_i|), entry by
    entry, so that evaluating it costs a few products and no matrix exponential.
    """

    def __init__(self, A: np.ndarray, w: np.ndarray, coef: np.ndarray, G: np.ndarray, tip: np.ndarray):
        self.n = A.shape[0]
        self.A = known_constants(_snap(A).tolist())
        self.w = w.tolist()
        # T_{i,i-1} entries R00..R22, p0..p2 as sparse rows over the basis (1, θ, sin, cos)
        self.coef = [[sparse(e) for e in c] for c in known_constants(_snap(coef).tolist())]
        self.G = [[sparse(row) for row in Gi] for Gi in known_constants(G.tolist())]
        self.A_terms = [sparse(a) for a in self.A]
        # G_i = [[I, 0], [0, m·1]]: frame {i} is at the centre of mass
        self.com_frame = [not G_i[:3, 3:].any() and (G_i[3:, 3:] == G_i[3, 3] * np.eye(3)).all() for G_i in G]
        self.tip = (known_constants(tip[:3, :3].reshape(9).tolist()), known_constants(tip[:3, 3].tolist()))  # T_{n+1,n}
        self.tapes: dict = {}  # recorded kernels (see newton_euler._tape_for), by kernel and pattern of inputs

    def bases(self, theta):
        """[(1, θ_i, sin(w_i θ_i), cos(w_i θ_i))]: all that T_{i,i-1}(θ_i) depends on, for θ as Python floats
        or as an array (n, N) (its rows the components). Both take sin and cos from one tangent,
        u = tan(x/2): sin x = 2u/(1 + u²), cos x = 1 - u sin x (numpy's tan is vectorized, its sin and cos
        are not, here 20 times slower), so that a batch and one configuration get the same numbers."""
        if isinstance(theta, np.ndarray):
            s, c = _sin_cos(theta * np.array(self.w)[:, None])
            sin, cos = list(s), list(c)
        else:
            s, c = _sin_cos(np.array([w * t for w, t in zip(self.w, theta)]))
            sin, cos = s.tolist(), c.tolist()
        return [(ONE, t, ZERO, ZERO) if w == 0.0 else (ONE, t, s, c) for w, t, s, c in zip(self.w, theta, sin, cos)]

    def transform(self, i: int, bases):
        """T_{i,i-1}(θ_i) as (R, p) component lists: link i's frame from the one before it
        (links counted from 0, the base before link 0; i = n gives the end-effector's T_{n+1,n})."""
        if i == self.n:
            return self.tip
        e = [sdot(c, bases[i]) for c in self.coef[i]]
        return e[:9], e[9:]


def _transform_coefficients(A: np.ndarray, M_back: np.ndarray) -> tuple[float, np.ndarray]:
    """w = |ω| and C (12, 4) with [R | p] of exp(-[A]θ) M_back = C0 + C1 θ + C2 sin(wθ) + C3 cos(wθ).

    For A = (ω, v), w > 0, K = [ω/w], u = v/w: exp(-[A]θ) has
    R = (I + K²) - sin(wθ) K - cos(wθ) K²  and  p = K u - wθ (I + K²) u + sin(wθ) K² u - cos(wθ) K u;
    for w = 0 (a translation): R = I, p = -v θ.
    """
    w_vec, v = A[:3], A[3:]
    w = float(np.linalg.norm(w_vec))
    I3 = np.eye(3)
    if w == 0.0:
        Rk = [I3, 0 * I3, 0 * I3, 0 * I3]
        pk = [np.zeros(3), -v, np.zeros(3), np.zeros(3)]
    else:
        K = _core.skew(w_vec / w)
        K2 = K @ K
        u = v / w
        Rk = [I3 + K2, 0 * I3, -K, -K2]
        pk = [K @ u, -w * (u + K2 @ u), K2 @ u, -(K @ u)]
    Rm, pm = M_back[:3, :3], M_back[:3, 3]
    C = np.zeros((12, 4))
    for j in range(4):
        C[:9, j] = (Rk[j] @ Rm).reshape(9)
        C[9:, j] = Rk[j] @ pm + pk[j]
    return w, C


def build_model(S: np.ndarray, com_frames: np.ndarray, G: np.ndarray) -> Model:
    """The Model of a chain with space screws S (n, 6), centre-of-mass frames at home com_frames (n + 1, 4, 4)
    (the last the end-effector) and inertias G (n, 6, 6) in those frames: A_i = Ad_{M_{0,i}⁻¹} S_i is joint i's
    screw in frame {i}, and T_{i,i-1}(θ_i) = exp(-[A_i]θ_i) M_{i,i-1} with M_{i,i-1} = M_{0,i}⁻¹ M_{0,i-1}."""
    n = S.shape[0]
    inv = [_core.compose(*_core.inverse_rp(F[:3, :3], F[:3, 3])) for F in com_frames]
    A = np.stack([_core.apply_adjoint(inv[i][:3, :3], inv[i][:3, 3], S[i]) for i in range(n)])
    back = [inv[0]] + [inv[i] @ com_frames[i - 1] for i in range(1, n + 1)]  # M_{i,i-1}, and M_{n+1,n}
    w, C = zip(*[_transform_coefficients(A[i], back[i]) for i in range(n)])
    return Model(A, np.array(w), np.array(C), G, back[n])


def link_wrench(k: Model, i: int, V, dV):
    """G_i V̇_i + {V_i, G_i V_i}: the wrench that moves link i (Newton–Euler in its frame)."""
    G = k.G[i]
    return add_coadjoint_bracket(matvec(G, dV), V, matvec(G, V), k.com_frame[i])


def rnea(k: Model, bases, dtheta, ddtheta, gravity, f_tip):
    """τ by recursive Newton–Euler in the link frames (Modern Robotics §8.3.2):

    V_i = Ad_{T_{i,i-1}} V_{i-1} + A_i θ̇_i,   V̇_i = Ad_{T_{i,i-1}} V̇_{i-1} + [V_i, A_i] θ̇_i + A_i θ̈_i,
    F_i = Ad_{T_{i+1,i}}ᵀ F_{i+1} + G_i V̇_i + {V_i, G_i V_i},   τ_i = A_iᵀ F_i,
    with V_0 = 0, V̇_0 = (0, -g), F_{n+1} = f_tip. Pass ZERO components for a zero θ̇, θ̈, g or f_tip.
    Only the link wrenches are kept between the passes, and the transforms are evaluated twice:
    fewer live arrays is faster than fewer operations here.
    """
    n = k.n
    W = []
    V, dV = ZEROS6, [ZERO, ZERO, ZERO] + [-x for x in gravity]
    for i in range(n):
        T = k.transform(i, bases)
        a = scale(dtheta[i], k.A[i])
        X = adjoint(T, V)
        V = vadd(X, a)
        # [V_i, A_i θ̇_i] = [Ad V_{i-1}, A_i θ̇_i]
        dV = vadd(add_lie_bracket(adjoint(T, dV), X, a), scale(ddtheta[i], k.A[i]))
        W.append(link_wrench(k, i, V, dV))
    tau = [ZERO] * n
    F = f_tip
    for i in range(n - 1, -1, -1):
        F = vadd(adjoint_t(k.transform(i + 1, bases), F), W[i])
        W[i] = None
        tau[i] = sdot(k.A_terms[i], F)
    return tau


def mass_matrix(k: Model, bases):
    """M(θ) column by column: column j is τ for θ̈ = e_j, θ̇ = 0, g = 0. Only rows i ≥ j are
    computed (V̇_i = 0 for i < j, V̇_j = A_j); the rest follows from symmetry."""
    n = k.n
    T = [k.transform(i, bases) for i in range(n)]
    M = [[ZERO] * n for _ in range(n)]
    for j in range(n):
        dV = k.A[j]
        W = {j: matvec(k.G[j], dV)}
        for i in range(j + 1, n):
            dV = adjoint(T[i], dV)
            W[i] = matvec(k.G[i], dV)
        F = ZEROS6
        for i in range(n - 1, j - 1, -1):
            F = W[i] if i == n - 1 else vadd(adjoint_t(T[i + 1], F), W[i])
            M[i][j] = M[j][i] = sdot(k.A_terms[i], F)
    return M


def cholesky_solve(M, b, sqrt):
    """x with M x = b for a symmetric positive-definite M, by Cholesky M = L Lᵀ."""
    n = len(b)
    L = [[ZERO] * n for _ in range(n)]
    inv = [ZERO] * n
    for j in range(n):
        d = M[j][j] - dot(L[j][:j], L[j][:j])
        if d is ZERO or np.any(np.asarray(d) <= tolerances.MASS_MATRIX * np.abs(np.asarray(M[j][j]))):
            raise ValueError("the mass matrix is not positive definite at theta (a link inertia is singular)")
        L[j][j] = sqrt(d)
        inv[j] = 1.0 / L[j][j]
        for i in range(j + 1, n):
            L[i][j] = (M[i][j] - dot(L[i][:j], L[j][:j])) * inv[j]
    y = [ZERO] * n
    for i in range(n):
        y[i] = (b[i] - dot(L[i][:i], y[:i])) * inv[i]
    x = [ZERO] * n
    for i in range(n - 1, -1, -1):
        x[i] = (y[i] - dot([L[q][i] for q in range(i + 1, n)], x[i + 1 :])) * inv[i]
    return x
