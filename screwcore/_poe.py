"""The product-of-exponentials engine: every pose and Jacobian column of a serial chain comes from here.

A chain's screws S (n, 6) are turned once into a table (Screws, cached by value) from which
exp([S_i]θ_i) = Σ_k c_k X_ik costs one small matrix product per block of configurations; the prefix
products P_i = exp([S_1]θ_1)⋯exp([S_i]θ_i) then give
- poses: T = P_n M (space) or M P_n (body);
- jacobian: the columns Ad_{P_{i-1}} S_i of J_s (J_b from the reversed chain);
- frame_poses: P_{i+1} F_i for home frames F_i fixed to link i (the last one, fixed to the last link, P_n F).
Large batches run in blocks of BLOCK configurations so that temporaries stay in cache.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from . import _core, tolerances
from ._checks import as_array


class Screws(NamedTuple):
    """Constants of a screw list S (n, 6), so that exp([S_i]θ_i) = Σ_k c_k X_ik with
    c = (1, sin t, 1 - cos t, t - sin t), t = scale_i θ_i and, for Ŝ = S_i/scale_i,
    X_i = (I, [Ŝ], [Ŝ]², [Ŝ]³ + [Ŝ])  (Modern Robotics eq. 3.88 for |ω̂| = 1; for ω = 0 it is I + θ[S])."""

    S: np.ndarray  # (n, 6)
    scale: np.ndarray  # (n,): |ω_i|, or 1 for a prismatic joint
    X: np.ndarray  # (n, 4, 16): the four X_ik, flattened
    WV: np.ndarray  # (n, 4, 2): columns (ω_i, 0) and (v_i, 0), so that T @ WV = (Rω_i, Rv_i)
    X_diag: np.ndarray | None  # (4n, 16n): X as one block-diagonal matrix (for n ≤ 16)


TABLES: dict = {}  # (shape, bytes of S) -> Screws; a hot loop with one robot builds its table once
TABLES_MAX = 64
BLOCK = 1024  # configurations per pass: temporaries stay in cache and every BLAS call small enough
# to run on one thread (OpenBLAS threads a product of m·n·k ≥ 262144, and threads fare badly on a busy machine)
_I4 = np.eye(4)
_EPS = np.zeros((3, 3, 3))  # (p ⊗ w).reshape(9) @ _EPS = p × w: _EPS[b, c, a] = ε_abc
_EPS[1, 2, 0] = _EPS[2, 0, 1] = _EPS[0, 1, 2] = 1.0
_EPS[2, 1, 0] = _EPS[0, 2, 1] = _EPS[1, 0, 2] = -1.0
_EPS = _EPS.reshape(9, 3)


def build_table(S: np.ndarray) -> Screws:
    n = S.shape[0]
    k = _core.norm(S[:, :3])
    scale = np.where(k > 1e-150, k, 1.0)  # ω = 0 (to the last representable digits): a prismatic joint
    U = S / scale[:, None]
    X1 = np.zeros((n, 4, 4))
    X1[:, :3, :3], X1[:, :3, 3] = _core.skew(U[:, :3]), U[:, 3:]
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
    table = Screws(S, scale, X, WV, X_diag)
    for a in table:
        if a is not None:
            a.flags.writeable = False  # shared by every call with the same S
    return table


def screws(S, name: str) -> Screws:
    """The validated screw list S (n, 6) with its constants (cached by value)."""
    try:
        a = np.asarray(S, dtype=np.float64)
        key = (a.shape, a.tobytes())
    except (TypeError, ValueError):
        key = None
    table = TABLES.get(key)
    if table is None:
        S = as_array(S, name, (6,))
        if S.ndim != 2:
            raise ValueError(f"{name} must have shape (n, 6), got {S.shape}")
        table = build_table(S.copy())
        if key is not None:
            if len(TABLES) >= TABLES_MAX:
                TABLES.clear()
            TABLES[key] = table
    return table


def exps(table: Screws, theta: np.ndarray, m: int) -> np.ndarray:
    """exp([S_i]θ_i) of the first m joints, joint-major: (m, B, 4, 4) for theta (B, n)."""
    if theta.shape[0] == 1 and table.X_diag is not None:  # one configuration: scalars, then a single product
        c = []
        for ti in (theta[0, :m] * table.scale[:m]).tolist():
            si = math.sin(ti)
            c += (1.0, si, 1.0 - math.cos(ti), ti - si)
        return (np.array(c) @ table.X_diag[: 4 * m, : 16 * m]).reshape(m, 1, 4, 4)
    t = np.ascontiguousarray(theta[:, :m].T) * table.scale[:m, None]
    s, vers = _core.sin_versin(t)
    c = np.empty((m, 4, t.shape[1]))
    c[:, 0], c[:, 1], c[:, 2] = 1.0, s, vers
    np.subtract(t, s, out=c[:, 3])
    return (np.swapaxes(c, 1, 2) @ table.X[:m]).reshape(t.shape + (4, 4))


def product(E: np.ndarray) -> np.ndarray:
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


def prefixes(E: np.ndarray, upto: int) -> np.ndarray:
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


def columns(table: Screws, P: np.ndarray, J: np.ndarray) -> None:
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


def identity(batch: tuple) -> np.ndarray:
    return np.broadcast_to(_I4, batch + (4, 4)).copy()


def blocks(theta: np.ndarray, n: int):
    """theta flattened to (B, n) and the slices of at most BLOCK configurations covering it."""
    flat = theta.reshape(math.prod(theta.shape[:-1]), n)
    if flat.shape[0] <= BLOCK:
        return flat, [slice(None)]
    return flat, [slice(i, i + BLOCK) for i in range(0, flat.shape[0], BLOCK)]


def poses(table: Screws, theta: np.ndarray, M: np.ndarray | None, body: bool) -> np.ndarray:
    """exp([S_1]θ_1) ⋯ exp([S_n]θ_n), times M on the right (space) or left (body) when M is one (4, 4)."""
    n = table.S.shape[0]
    flat, parts = blocks(theta, n)
    if n and flat.shape[0] >= TAPE_MIN and (M is None or M.ndim == 2):
        return batch(table, flat, M, True, False, body)[0].reshape(theta.shape[:-1] + (4, 4))
    T = np.empty((flat.shape[0], 4, 4)) if len(parts) > 1 else None
    for b in parts:
        P = product(exps(table, flat[b], n)) if n else identity(flat[b].shape[:1])
        if M is not None:
            P = M @ P if body else (P.reshape(-1, 4) @ M).reshape(-1, 4, 4)
        if T is None:
            return P.reshape(theta.shape[:-1] + (4, 4))
        T[b] = P
    return T.reshape(theta.shape[:-1] + (4, 4))


def jacobian(table: Screws, theta: np.ndarray) -> np.ndarray:
    """(B, 6, n) columns Ad_{P_i} S_i for theta (B, n)."""
    return fk_jacobian(table, theta, None, want_T=False)[1]


def fk_jacobian(table: Screws, theta: np.ndarray, M: np.ndarray | None, want_T: bool = True):
    """(T (B, 4, 4) = P_n M (P_n when M is None), or None; J (B, 6, n)) for theta (B, n), n ≥ 1, blockwise."""
    n = table.S.shape[0]
    flat, parts = blocks(theta, n)
    if flat.shape[0] >= TAPE_MIN:
        return batch(table, flat, M, want_T, True)
    J = np.empty((flat.shape[0], 6, n))
    T = np.empty((flat.shape[0], 4, 4)) if want_T else None
    for b in parts:
        P = prefixes(exps(table, flat[b], n - 1 + want_T), n + want_T)
        columns(table, P[:n], J[b])
        if want_T:
            T[b] = P[n] if M is None else (P[n].reshape(-1, 4) @ M).reshape(-1, 4, 4)
    return T, J


def frame_poses(table: Screws, theta: np.ndarray, F: np.ndarray) -> np.ndarray:
    """(..., k, 4, 4): P_{i+1}(θ) F_i for i < k - 1 and P_n(θ) F_{k-1} last (F (k, 4, 4), k ≤ n + 1 home
    frames, frame i fixed to link i + 1: joint frames, or centre-of-mass frames, the last the end-effector)."""
    n, k = table.S.shape[0], F.shape[0]
    flat, parts = blocks(theta, n)
    out = np.empty((flat.shape[0], k, 4, 4))
    for b in parts:
        P = prefixes(exps(table, flat[b], n), n + 1) if n else identity(flat[b].shape[:1])[None]
        idx = list(range(1, k)) + [n]
        np.matmul(P[idx], F[:, None], out=out[b].transpose(1, 0, 2, 3))
    return out.reshape(theta.shape[:-1] + (k, 4, 4))


# ---------------------------------------------------------------- large batches: the product as a tape
#
# The same product, written component by component (see _components) and recorded once per chain as a tape
# (see _tape): exp([S_i]θ_i) = I + sin t·Y_i1 + (1 - cos t)·Y_i2 + t·Y_i3 with Y = ([Ŝ] - Y_i3, [Ŝ]², [Ŝ]³ + [Ŝ])
# (Y_i3 = 0 for a revolute joint of pitch 0, the only term of a prismatic one), so a joint about a coordinate
# axis costs a handful of products; the prefix P_i = P_{i-1} exp([S_i]θ_i) is kept as its rotation columns and
# position; column i of J_s is (R ω_i, R v_i + p × R ω_i) of P_{i-1}. Blocks of TAPE_BLOCK configurations keep
# the tape's work buffers in cache.

TAPE_MIN = 384  # from this many configurations on, the tape is faster than the 4 × 4 products above
TAPE_BLOCK = 2048  # at most this many per pass (equal blocks): the work buffers (≈ 90 rows) stay in L2 (2 MiB)
_TAPES: dict = {}


def _constants(a: np.ndarray) -> list:
    from ._components import known_constants

    a = np.where(np.abs(a) <= tolerances.MODEL_ZERO * max(1.0, float(np.abs(a).max(initial=0.0))), 0.0, a)
    return known_constants(a.tolist())


def _chain_program(table: Screws, M: np.ndarray | None, want_T: bool, want_J: bool, body: bool):
    """The kernel to record: inputs (s_i, vers_i, t_i) per joint, outputs the 12 top entries of T (row-major,
    T = P_n M, or M P_n when body) and/or the 6n entries of J (row-major (6, n))."""
    from ._components import ONE, ZERO, cross_add, dot, sdot, sparse

    n = table.S.shape[0]
    X = table.X.reshape(n, 4, 4, 4)  # joint, term k, row, column
    Y = np.stack([X[:, 1] - X[:, 3], X[:, 2], X[:, 3]], axis=1)  # coefficients of sin, vers, t
    E = [[[sparse([ONE if r == c else ZERO] + _constants(Y[i, :, r, c])) for c in range(4)] for r in range(3)]
         for i in range(n)]  # fmt: skip
    W = [_constants(table.S[i, :3]) for i in range(n)]
    V = [_constants(table.S[i, 3:]) for i in range(n)]
    Mc = None if M is None else _constants(M[:3])

    def kernel(inputs):
        cols = [[ONE, ZERO, ZERO], [ZERO, ONE, ZERO], [ZERO, ZERO, ONE]]  # columns of R
        p = [ZERO, ZERO, ZERO]
        J = [[None] * n for _ in range(6)]
        for i in range(n if want_T else n - 1):
            rows = [[cols[0][r], cols[1][r], cols[2][r]] for r in range(3)]
            if want_J:
                Rw = [dot(rows[r], W[i]) for r in range(3)]
                v = cross_add([dot(rows[r], V[i]) for r in range(3)], p, Rw)
                for r in range(3):
                    J[r][i], J[3 + r][i] = Rw[r], v[r]
            basis = (ONE, *inputs[3 * i : 3 * i + 3])
            seen: dict = {}
            e = [[seen.setdefault(E[i][r][c], None) or seen.__setitem__(E[i][r][c], sdot(E[i][r][c], basis))
                  or seen[E[i][r][c]] for c in range(4)] for r in range(3)]  # fmt: skip
            new = [[dot(rows[r], [e[0][c], e[1][c], e[2][c]]) for r in range(3)] for c in range(3)]
            p = [dot(rows[r], [e[0][3], e[1][3], e[2][3]]) + p[r] for r in range(3)]
            cols = new
        if want_J and not want_T:  # the last column comes from P_{n-1}, which the loop stopped at
            rows = [[cols[0][r], cols[1][r], cols[2][r]] for r in range(3)]
            Rw = [dot(rows[r], W[n - 1]) for r in range(3)]
            v = cross_add([dot(rows[r], V[n - 1]) for r in range(3)], p, Rw)
            for r in range(3):
                J[r][n - 1], J[3 + r][n - 1] = Rw[r], v[r]
        out = []
        if want_T:
            P = [[cols[0][r], cols[1][r], cols[2][r], p[r]] for r in range(3)]
            if Mc is None:
                out += [x for row in P for x in row]
            elif body:  # M P: rows of M times columns of P (P's last row is (0, 0, 0, 1))
                for r in range(3):
                    for c in range(4):
                        x = dot(Mc[r][:3], [P[0][c], P[1][c], P[2][c]])
                        out.append(x + Mc[r][3] if c == 3 else x)
            else:
                for r in range(3):
                    for c in range(4):
                        x = dot(P[r][:3], [Mc[0][c], Mc[1][c], Mc[2][c]])
                        out.append(x + P[r][3] if c == 3 else x)
        if want_J:
            out += [x for row in J for x in row]
        return out

    return kernel


def _tape(table: Screws, M, want_T: bool, want_J: bool, body: bool = False):
    from ._tape import record

    key = (id(table), None if M is None else M.tobytes(), want_T, want_J, body)
    tape = _TAPES.get(key)
    if tape is None or tape[0] is not table:
        if len(_TAPES) >= TABLES_MAX:
            _TAPES.clear()
        n = table.S.shape[0]
        tape = _TAPES[key] = (table, record(_chain_program(table, M, want_T, want_J, body), 3 * n))
    return tape[1]


def batch(table: Screws, theta: np.ndarray, M: np.ndarray | None, want_T: bool, want_J: bool, body: bool = False):
    """(T (B, 4, 4) or None, J (B, 6, n) or None) for theta (B, n), B ≥ TAPE_MIN, by the chain's tape."""
    n = table.S.shape[0]
    tape = _tape(table, M, want_T, want_J, body)
    B = theta.shape[0]
    T = np.empty((B, 4, 4)) if want_T else None
    J = np.empty((B, 6, n)) if want_J else None
    if want_T:
        T[:, 3, :3], T[:, 3, 3] = 0.0, 1.0
    t_all = np.ascontiguousarray(theta.T) * table.scale[:, None]  # (n, B)
    size = -(-B // -(-B // TAPE_BLOCK))  # equal blocks: fewer sizes of work buffers to keep
    for start in range(0, B, size):
        b = slice(start, min(start + size, B))
        t = t_all[:, b]
        s, vers = _core.sin_versin(t)
        out = tape.run([x for i in range(n) for x in (s[i], vers[i], t[i])])
        if want_T:
            T[b].reshape(-1, 16)[:, :12] = out[:12].T
        if want_J:
            J[b].reshape(-1, 6 * n)[:] = out[12 * want_T :].T
    return T, J
