"""Screw systems: the span of a set of screws, its reciprocal system, and 1- and 2-systems by pitch.

Screws are given as twists V = (ω, v) unless a name says wrenches F = (m, f). A twist and a wrench
with the same axis and pitch have their halves swapped: the twist (ŝ, q × ŝ + hŝ) and the wrench
(q × ŝ + hŝ, ŝ); twist_to_wrench / wrench_to_twist make that swap explicit. Because
reciprocal_product(V, F) = ω·m + v·f is a plain dot product, the wrenches reciprocal to a set of
twists are the null space of the twist matrix (and the other way round).

These functions take one set of screws (k, 6) at a time: the dimension of a span varies from set to set.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from . import _core, tolerances
from ._checks import as_array
from .screws import reciprocal_basis


def twist_to_wrench(V) -> np.ndarray:
    """(ω, v) ↦ (m, f) = (v, ω): the wrench on the same screw (same axis and pitch) as the twist V."""
    V = as_array(V, "V", (6,))
    return np.concatenate([V[..., 3:], V[..., :3]], axis=-1)


def wrench_to_twist(F) -> np.ndarray:
    """(m, f) ↦ (ω, v) = (f, m): the twist on the same screw as the wrench F; screw_axis(wrench_to_twist(F))
    gives the wrench's line of action (point, direction) and pitch h = m·f / f·f."""
    F = as_array(F, "F", (6,))
    return np.concatenate([F[..., 3:], F[..., :3]], axis=-1)


def _screw_matrix(screws, name: str) -> np.ndarray:
    S = as_array(screws, name, (6,))
    if S.ndim > 2:
        raise ValueError(f"{name} must be one set of screws (k, 6), got {S.shape}")
    return S.reshape(-1, 6)


class ScrewSpan(NamedTuple):
    """dimension: rank of the set; basis: (dimension, 6) orthonormal rows (Euclidean in ℝ⁶) spanning it."""

    dimension: int
    basis: np.ndarray


def screw_span(screws, tol: float = tolerances.SPAN) -> ScrewSpan:
    """The screw system spanned by the rows of screws (k, 6): rank r (singular values above
    tol·max(1, σ_max)) and the first r right singular vectors as an orthonormal basis.
    Rows keep their type: a span of twists has twist rows, a span of wrenches wrench rows."""
    S = _screw_matrix(screws, "screws")
    if S.shape[0] == 0:
        return ScrewSpan(0, np.zeros((0, 6)))
    _, sv, vt = np.linalg.svd(S)
    r = _core.rank(sv, tol)
    return ScrewSpan(r, vt[:r].copy())


def reciprocal_wrenches(twists, tol: float = tolerances.SPAN) -> np.ndarray:
    """Wrenches F = (m, f) with ω·m + v·f = 0 for every twist row: the null space of the twist matrix,
    (6 - rank, 6) orthonormal rows. These are the wrenches a joint system with these twists cannot
    move against (constraint wrenches)."""
    return reciprocal_basis(_screw_matrix(twists, "twists"), tol)


def reciprocal_twists(wrenches, tol: float = tolerances.SPAN) -> np.ndarray:
    """Twists V = (ω, v) with ω·m + v·f = 0 for every wrench row: the null space of the wrench matrix,
    (6 - rank, 6) orthonormal rows (the motions on which these wrenches do no work, e.g. the freedoms
    left by a set of contact or leg forces)."""
    return reciprocal_basis(_screw_matrix(wrenches, "wrenches"), tol)


class ScrewSystemClass(NamedTuple):
    """A screw system's dimension, kind, and its principal screws as unit twists with their pitches.

    Kinds: 1-systems "line" (h = 0), "screw" (finite h ≠ 0), "free vector" (h = inf);
    2-systems "cylindroid" (two independent rotations, h_a ≠ h_b), "planar pencil" (h_a = h_b: every
    screw has that pitch and passes through one point, in one plane), "parallel screws" (one rotation
    direction and a translation t with t not ⟂ ω: parallel axes in a plane, pitch varying with the offset;
    "coaxial screws" when t ∥ ω: one axis with every pitch), "parallel pencil" (t ⟂ ω: parallel axes
    in a plane, all of one pitch, plus the free vector t), "free vectors" (two translations);
    other dimensions "k-system" (principal = the span basis, pitches empty).
    principal: (m, 6) twists normalised to |ω| = 1 (|v| = 1 for a free vector); pitches: (m,), ascending
    for a cylindroid, inf for free vectors.
    """

    dimension: int
    kind: str
    principal: np.ndarray
    pitches: np.ndarray


class Cylindroid(NamedTuple):
    """The 2-system of the screws cos φ·principal[0] + sin φ·principal[1].

    center: the point where the two principal screw axes cross at right angles; nodal_axis: unit
    direction ω_a × ω_b of the common perpendicular (every screw of the pencil meets this line at right
    angles); principal: (2, 6) unit twists (|ω| = 1, ω_a ⟂ ω_b); pitches: (h_a, h_b) with h_a ≤ h_b.
    """

    center: np.ndarray
    nodal_axis: np.ndarray
    principal: np.ndarray
    pitches: np.ndarray


def _rank(M: np.ndarray, tol: float) -> tuple[int, np.ndarray]:
    _, sv, vt = np.linalg.svd(M)
    return _core.rank(sv, tol), vt


def _principal_pair(B: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Principal screws of span(B), B (2, 6) with independent ω rows. With P = W Wᵀ, Q = sym(W Uᵀ)
    (W the ω rows, U the v rows), the pitch of xᵀB is xᵀQx / xᵀPx, so the principal pitches are the
    generalised eigenvalues Q x = h P x; the eigenvectors are P-orthogonal: |ω| = 1, ω_a ⟂ ω_b."""
    W, U = B[:, :3], B[:, 3:]
    P = W @ W.T
    C = W @ U.T
    Q = 0.5 * (C + C.T)
    L = np.linalg.cholesky(P)
    Li = np.linalg.inv(L)
    h, Y = np.linalg.eigh(Li @ Q @ Li.T)
    X = Li.T @ Y
    return X.T @ B, h


def cylindroid(screws, tol: float = tolerances.SPAN) -> Cylindroid:
    """Principal screws, principal pitches and centre of the 2-system spanned by two (or more) twists
    whose rotational parts are independent. Every screw of the pencil is V(φ) = cos φ·V_a + sin φ·V_b,
    with pitch h(φ) = h_a cos²φ + h_b sin²φ (see cylindroid_screws)."""
    S = _screw_matrix(screws, "screws")
    dim, B = screw_span(S, tol)
    if dim != 2:
        raise ValueError(f"screws must span a 2-system to form a cylindroid, they span {dim} dimension(s)")
    if _rank(B[:, :3], tolerances.SPAN_ROTATION)[0] < 2:
        raise ValueError("screws contain a pure translation (ω parts dependent): no cylindroid, see classify_screws")
    principal, h = _principal_pair(B)
    wa, wb = principal[0, :3], principal[1, :3]
    qa, qb = _core.axis_point(principal[:, :3], principal[:, 3:])
    t = np.linalg.lstsq(np.stack([wa, -wb], axis=1), qb - qa, rcond=None)[0]
    center = qa + t[0] * wa
    n = np.cross(wa, wb)
    return Cylindroid(center, n / np.linalg.norm(n), principal, h)


class PencilScrews(NamedTuple):
    """Screws of a cylindroid at angles φ (...): twist (..., 6) with |ω| = 1, the axis point on the nodal
    line (..., 3), the axis direction (..., 3) and the pitch (...). To draw generator φ, draw the segment
    point ± L·direction; the surface is swept as φ runs over [0, π)."""

    twist: np.ndarray
    point: np.ndarray
    direction: np.ndarray
    pitch: np.ndarray


def cylindroid_screws(cyl: Cylindroid, phi) -> PencilScrews:
    """V(φ) = cos φ V_a + sin φ V_b; direction cos φ ω_a + sin φ ω_b; pitch h(φ) = h_a cos²φ + h_b sin²φ;
    axis point center + z(φ)·n on the nodal axis, z(φ) = (h_b - h_a) sin φ cos φ (Plücker's conoid)."""
    if not isinstance(cyl, Cylindroid):
        raise ValueError(f"cyl must be a Cylindroid (from cylindroid()), got {type(cyl).__name__}")
    phi = as_array(phi, "phi")
    c, s = np.cos(phi)[..., None], np.sin(phi)[..., None]
    Va, Vb = cyl.principal
    ha, hb = cyl.pitches
    twist = c * Va + s * Vb
    z = (hb - ha) * s * c
    return PencilScrews(
        twist=twist,
        point=cyl.center + z * cyl.nodal_axis,
        direction=c * Va[:3] + s * Vb[:3],
        pitch=ha * c[..., 0] ** 2 + hb * s[..., 0] ** 2,
    )


def _unit(V: np.ndarray) -> np.ndarray:
    nw = np.linalg.norm(V[:3])
    return V / (nw if nw > tolerances.SPAN * np.linalg.norm(V) else np.linalg.norm(V))


def classify_screws(screws, tol: float = tolerances.SPAN) -> ScrewSystemClass:
    """Dimension, kind and principal screws of the system spanned by twists (k, 6) (pass wrenches
    through wrench_to_twist first). See ScrewSystemClass for the kinds; 2-systems with independent
    rotations are classified by their principal pitches (cylindroid)."""
    S = _screw_matrix(screws, "screws")
    dim, B = screw_span(S, tol)
    inf = np.inf
    if dim == 1:
        V = _unit(B[0] * np.sign(B[0] @ S[np.argmax(np.linalg.norm(S, axis=1))]))  # oriented like the input
        w, v = V[:3], V[3:]
        if np.linalg.norm(w) < 0.5:
            return ScrewSystemClass(1, "free vector", V[None], np.array([inf]))
        h = float(w @ v)
        return ScrewSystemClass(1, "line" if abs(h) <= tol else "screw", V[None], np.array([h]))
    if dim != 2:
        return ScrewSystemClass(dim, f"{dim}-system", B, np.zeros(0))
    rank_w, wt = _rank(B[:, :3], tolerances.SPAN_ROTATION)
    if rank_w == 2:
        principal, h = _principal_pair(B)
        same = abs(h[1] - h[0]) <= tol * (1.0 + abs(h[0]) + abs(h[1]))
        return ScrewSystemClass(2, "planar pencil" if same else "cylindroid", principal, h)
    if rank_w == 0:
        return ScrewSystemClass(2, "free vectors", B, np.array([inf, inf]))
    # One rotation direction: x picks the combination with ω = 0 (the free vector t), the other has ω ≠ 0.
    _, _, vt = np.linalg.svd(B[:, :3].T)
    Vt = vt[1] @ B
    t = Vt[3:] / np.linalg.norm(Vt[3:])
    V1 = vt[0] @ B
    V1 = V1 - (V1[3:] @ t) * np.concatenate([np.zeros(3), t])
    V1 = V1 / np.linalg.norm(V1[:3])
    w = V1[:3]
    h1 = float(w @ V1[3:])
    along = abs(w @ t)
    kind = (
        "parallel pencil"
        if along <= tolerances.SPAN_ROTATION
        else "coaxial screws"
        if along >= 1 - tolerances.SPAN
        else "parallel screws"
    )
    return ScrewSystemClass(2, kind, np.stack([V1, np.concatenate([np.zeros(3), t])]), np.array([h1, inf]))
