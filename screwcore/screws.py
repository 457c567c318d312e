"""Screw geometry: pitch and axis of a twist, twists from axes, wrenches, reciprocity."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from . import _core, tolerances
from ._checks import as_array, as_transform

ZERO_TOL = tolerances.ZERO_ROTATION  # |ω| ≤ ZERO_TOL·|V| counts as ω = 0


class ScrewAxis(NamedTuple):
    """The screw of a twist (or wrench): its axis, pitch and magnitude.

    point: the axis point closest to the origin (the origin for a pure translation, whose
    axis is a line at infinity: draw it as a free direction); direction: unit vector;
    pitch: h in m/rad (inf for a pure translation); magnitude: |ω|, or |v| when ω = 0.
    """

    point: np.ndarray
    direction: np.ndarray
    pitch: np.ndarray | float
    magnitude: np.ndarray | float


def _scalar(x: np.ndarray):
    return float(x) if np.ndim(x) == 0 else x


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a · b over the last axis (length 3), summed left to right (as _screw_axis_one does)."""
    return a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1] + a[..., 2] * b[..., 2]


def _split(V: np.ndarray, name: str):
    w, v = V[..., :3], V[..., 3:]
    nw, nv = np.sqrt(_dot(w, w)), np.sqrt(_dot(v, v))
    translation = nw <= ZERO_TOL * np.hypot(nw, nv)
    if np.any(nw + nv == 0):
        raise ValueError(f"{name} is the zero twist: it has no axis or pitch")
    return w, v, nw, nv, translation


def pitch(V):
    """h = ωᵀv / ωᵀω, or math.inf for ω = 0, v ≠ 0. Raises ValueError for V = 0."""
    V = as_array(V, "V", (6,))
    w, v, nw, _, translation = _split(V, "V")
    h = _dot(w, v) / np.where(translation, 1.0, nw * nw)
    return _scalar(np.where(translation, math.inf, h))


def screw_axis(V) -> ScrewAxis:
    """Axis of V = (ω, v): point q = ω × v / |ω|², direction ω/|ω|, pitch h, magnitude |ω|;
    for ω = 0: direction v/|v|, pitch inf, magnitude |v|, point the origin."""
    V = as_array(V, "V", (6,))
    if V.shape == (6,):
        return _screw_axis_one(*V.tolist())
    w, v, nw, nv, translation = _split(V, "V")
    nw_safe = np.where(translation, 1.0, nw)
    point = _core.axis_point(np.where(translation[..., None], 1.0, w), v)
    t = translation[..., None]
    return ScrewAxis(
        point=np.where(t, 0.0, point),
        direction=np.where(t, v / np.where(nv == 0, 1.0, nv)[..., None], w / nw_safe[..., None]),
        pitch=_scalar(np.where(translation, math.inf, _dot(w, v) / (nw_safe * nw_safe))),
        magnitude=_scalar(np.where(translation, nv, nw)),
    )


def _screw_axis_one(w0: float, w1: float, w2: float, v0: float, v1: float, v2: float) -> ScrewAxis:
    """screw_axis of one twist, in floats (the same formulas, without the batch machinery)."""
    nw, nv = math.sqrt(w0 * w0 + w1 * w1 + w2 * w2), math.sqrt(v0 * v0 + v1 * v1 + v2 * v2)
    if nw + nv == 0:
        raise ValueError("V is the zero twist: it has no axis or pitch")
    if nw <= ZERO_TOL * math.hypot(nw, nv):
        return ScrewAxis(np.zeros(3), np.array([v0 / nv, v1 / nv, v2 / nv]), math.inf, nv)
    nw2 = nw * nw
    point = _core.axis_point(np.array([w0, w1, w2]), np.array([v0, v1, v2]))
    return ScrewAxis(point, np.array([w0 / nw, w1 / nw, w2 / nw]), (w0 * v0 + w1 * v1 + w2 * v2) / nw2, nw)


def twist_from_screw(point, direction, pitch, magnitude=1.0) -> np.ndarray:
    """V = M·(ŝ, -ŝ × q + hŝ) for the axis through q along ŝ with pitch h; h = inf gives (0, M·ŝ)."""
    q = as_array(point, "point", (3,))
    d = as_array(direction, "direction", (3,))
    h = np.asarray(pitch, dtype=np.float64)
    if np.isnan(h).any():
        raise ValueError("pitch contains nan")
    mag = as_array(magnitude, "magnitude")
    n = np.linalg.norm(d, axis=-1)
    if np.any(n == 0):
        raise ValueError("direction must be a non-zero vector")
    s = d / n[..., None]
    inf = np.isinf(h)[..., None]
    v = np.where(inf, s, -_core.cross(s, q) + np.where(inf, 0.0, h[..., None]) * s)
    w, v = np.broadcast_arrays(np.where(inf, 0.0, s), v)
    return mag[..., None] * np.concatenate([w, v], axis=-1)


def point_velocity(V, points) -> np.ndarray:
    """v_p = v + ω × p: the velocity of the body point at p (space coordinates)."""
    V = as_array(V, "V", (6,))
    p = as_array(points, "points", (3,))
    return V[..., 3:] + _core.cross(V[..., :3], p)


def wrench_from_force(force, point, couple=0.0) -> np.ndarray:
    """F = (m, f) = (q × f + c, f) for force f applied at q plus a pure couple c."""
    f = as_array(force, "force", (3,))
    q = as_array(point, "point", (3,))
    c = as_array(np.broadcast_to(couple, np.shape(couple) or (3,)), "couple", (3,))
    m = _core.cross(q, f) + c
    return np.concatenate([m, f * np.ones_like(m)], axis=-1)


def force_couple(F, point) -> tuple[np.ndarray, np.ndarray]:
    """(f, c): the force f through `point` q and the couple c = m − q × f that make up F = (m, f), so that
    wrench_from_force(f, q, c) = F. At a point of F's axis (geometry.wrench_axis) c = h f, h the pitch."""
    F = as_array(F, "F", (6,))
    q = as_array(point, "point", (3,))
    m, f = np.broadcast_arrays(F[..., :3], F[..., 3:])
    return f.copy(), m - _core.cross(q, f)


def reciprocal_product(V, F):
    """V ∘ F = ω·m + v·f: the power of wrench F on twist V (zero when they are reciprocal)."""
    V = as_array(V, "V", (6,))
    F = as_array(F, "F", (6,))
    return _scalar(np.einsum("...i,...i->...", V, F))


def transform_twist(T_ab, V_b) -> np.ndarray:
    """V_a = Ad_Tab V_b = (Rω, p × Rω + Rv)."""
    T = as_transform(T_ab, "T_ab")
    V = as_array(V_b, "V_b", (6,))
    return _core.apply_adjoint(T[..., :3, :3], T[..., :3, 3], V)


def transform_wrench(T_ab, F_b) -> np.ndarray:
    """F_a = Ad_Tab⁻ᵀ F_b = (Rm + p × Rf, Rf), so that V_a ∘ F_a = V_b ∘ F_b."""
    T = as_transform(T_ab, "T_ab")
    F = as_array(F_b, "F_b", (6,))
    R, p = T[..., :3, :3], T[..., :3, 3]
    Rm = np.einsum("...ij,...j->...i", R, F[..., :3])
    Rf = np.einsum("...ij,...j->...i", R, F[..., 3:])
    return np.concatenate([Rm + _core.cross(p, Rf), Rf], axis=-1)


def reciprocal_basis(screws, tol: float = tolerances.SPAN) -> np.ndarray:
    """Rows F = (m, f) spanning every wrench reciprocal to all the given screws (k, 6):
    the null space of the screw matrix, so that reciprocal_product(S_i, F_j) = 0.
    Shape (6 - rank, 6); orthonormal rows."""
    S = as_array(screws, "screws", (6,))
    S = S.reshape(-1, 6)
    if S.shape[0] == 0:
        return np.eye(6)
    _, sv, vt = np.linalg.svd(S)
    return vt[_core.rank(sv, tol) :].copy()
