"""Grasps: contact wrenches, the grasp map, and form- and force-closure tests with a closure margin.

Everything is in the object frame. Contact i is at point c_i with unit inward normal n_i (pointing into
the object); a finger pushing with force f at c_i applies the wrench (c_i × f, f). Each contact model
contributes primitive wrenches (columns) whose non-negative combinations are the wrenches it can apply,
each normalised to a unit normal force:

- "frictionless": f = n (one column);
- "friction" (point contact with Coulomb friction μ, the cone replaced by an inscribed pyramid of k
  edges): f_j = n + μ(cos θ_j t₁ + sin θ_j t₂), θ_j = 2πj/k (k columns), with t₁ = normalise(e × n)
  for e the coordinate axis least aligned with n and t₂ = n × t₁ (so the pyramid's turn about n
  follows the object axes);
- "soft" (soft finger: friction plus a torsional moment about the normal, |τ| ≤ γ f_n with the
  torsion coefficient γ in metres): f_j as above with couple ±γ n (2k columns).

Two antipodal point contacts with friction never give force closure, however large μ: every force
they apply acts along a line through one of the two contact points, so its moment about the line
joining them is zero and no torque about that line can be resisted. Soft fingers (torsion γ > 0 about
the normals, which lie along that line) supply the missing moment, so two antipodal soft fingers with
μ > 0 are in force closure. In the plane, by contrast, two antipodal point contacts with friction do suffice.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from . import tolerances
from ._checks import as_array

CONTACT_MODELS = ("frictionless", "friction", "soft")


def _tangents(n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit t₁, t₂ with (t₁, t₂, n) right-handed: t₁ = normalise(e × n), e the axis least aligned with n."""
    e = np.eye(3)[np.argmin(np.abs(n), axis=-1)]
    t1 = np.cross(e, n)
    t1 = t1 / np.linalg.norm(t1, axis=-1, keepdims=True)
    return t1, np.cross(n, t1)


def _check_model(contact: str, mu, edges, torsion) -> None:
    if contact not in CONTACT_MODELS:
        raise ValueError(f"contact must be one of {CONTACT_MODELS}, got {contact!r}")
    if not (isinstance(mu, int | float | np.floating) and math.isfinite(mu) and mu >= 0):
        raise ValueError(f"mu must be a finite number ≥ 0, got {mu!r}")
    if isinstance(edges, bool) or not isinstance(edges, int | np.integer) or edges < 3:
        raise ValueError(f"edges must be an integer ≥ 3, got {edges!r}")
    if not (isinstance(torsion, int | float | np.floating) and math.isfinite(torsion) and torsion >= 0):
        raise ValueError(f"torsion must be a finite number ≥ 0, got {torsion!r}")


def contact_wrenches(point, normal, contact: str = "frictionless", mu=0.0, edges: int = 4, torsion=0.0):
    """Primitive wrenches of one contact (see the module docstring) as columns: (..., 6, c) with c = 1,
    edges or 2·edges for "frictionless", "friction", "soft". point, normal (..., 3); normal is normalised."""
    _check_model(contact, mu, edges, torsion)
    c = as_array(point, "point", (3,))
    n = as_array(normal, "normal", (3,))
    norm = np.linalg.norm(n, axis=-1, keepdims=True)
    if np.any(norm == 0):
        raise ValueError("normal must be a non-zero vector")
    n = n / norm
    c, n = np.broadcast_arrays(c, n)
    if contact == "frictionless":
        f = n[..., None, :]
        couple = np.zeros_like(f)
    else:
        t1, t2 = _tangents(n)
        theta = 2 * math.pi * np.arange(edges) / edges
        f = n[..., None, :] + mu * (
            np.cos(theta)[:, None] * t1[..., None, :] + np.sin(theta)[:, None] * t2[..., None, :]
        )
        couple = np.zeros_like(f)
        if contact == "soft":
            f = np.concatenate([f, f], axis=-2)
            sign = np.repeat([1.0, -1.0], edges)[:, None]
            couple = sign * torsion * n[..., None, :]
    m = np.cross(c[..., None, :], f) + couple
    return np.swapaxes(np.concatenate([m, f], axis=-1), -1, -2)


def grasp_map(points, normals, contact: str = "frictionless", mu=0.0, edges: int = 4, torsion=0.0):
    """G = [W_1 … W_N] (..., 6, N·c): the primitive wrenches of all N contacts side by side, so that the
    object receives the wrench G α for contact intensities α ≥ 0. points, normals (..., N, 3)."""
    c = as_array(points, "points", (None, 3))
    n = as_array(normals, "normals", (None, 3))
    if c.shape[-2] != n.shape[-2]:
        raise ValueError(f"points and normals must list the same contacts, got {c.shape} and {n.shape}")
    W = contact_wrenches(c, n, contact, mu, edges, torsion)  # (..., N, 6, c)
    W = np.swapaxes(W, -3, -2)  # (..., 6, N, c)
    return W.reshape(W.shape[:-2] + (-1,))


class Closure(NamedTuple):
    """closed: whether the contact wrenches positively span ℝ⁶; margin: the Ferrari–Canny ε (0 if not closed)."""

    closed: bool | np.ndarray
    margin: float | np.ndarray


def _scipy():
    try:
        from scipy.optimize import linprog
        from scipy.spatial import ConvexHull, QhullError
    except ImportError as exc:  # scipy is a declared dependency
        raise ImportError("force_closure needs scipy (pip install scipy)") from exc
    return linprog, ConvexHull, QhullError


def _closure(W: np.ndarray, tol: float) -> tuple[bool, float]:
    linprog, ConvexHull, QhullError = _scipy()
    m = W.shape[1]
    if m < 7 or np.linalg.matrix_rank(W, tol=tol * max(1.0, np.abs(W).max())) < 6:
        return False, 0.0
    # max d  s.t.  W α = 0, Σα = 1, α_i ≥ d, α ≥ 0.
    cost = np.zeros(m + 1)
    cost[-1] = -1.0
    A_eq = np.zeros((7, m + 1))
    A_eq[:6, :m] = W
    A_eq[6, :m] = 1.0
    b_eq = np.zeros(7)
    b_eq[6] = 1.0
    A_ub = np.hstack([-np.eye(m), np.ones((m, 1))])
    res = linprog(cost, A_ub=A_ub, b_ub=np.zeros(m), A_eq=A_eq, b_eq=b_eq, bounds=[(0, None)] * m + [(None, 1)])
    if res.status != 0 or -res.fun <= tol:
        return False, 0.0
    try:
        hull = ConvexHull(W.T)
    except QhullError:
        return True, 0.0
    return True, float(max(0.0, np.min(-hull.equations[:, -1])))


def force_closure(G, length: float = 1.0, tol: float = tolerances.CLOSURE) -> Closure:
    """Decide whether the columns w_j of G (..., 6, m) positively span ℝ⁶ (every wrench on the object
    can be balanced by contact forces inside the friction cones), and measure by how much.

    The moment rows are divided by the characteristic length L first, w_j = (m_j / L, f_j), so both
    halves are forces. Closure holds iff rank G = 6 and some α > 0 has G α = 0; this is decided by the
    linear program max d s.t. G α = 0, Σα = 1, α_j ≥ d (closed iff d* > tol). The margin is the
    Ferrari–Canny ε: the radius of the largest ball about 0 inside the convex hull of the w_j, i.e. the
    smallest distance from 0 to a facet of that hull (computed with qhull). With unit normal force
    per primitive, a grasp of margin ε resists every wrench of norm ≤ ε·(total normal force)."""
    G = as_array(G, "G", (6, None))
    if not (math.isfinite(length) and length > 0):
        raise ValueError(f"length must be a positive finite number, got {length}")
    W = G * np.array([1 / length] * 3 + [1.0] * 3)[:, None]
    batch = W.shape[:-2]
    closed = np.zeros(batch, dtype=bool)
    margin = np.zeros(batch)
    for idx in np.ndindex(batch):
        closed[idx], margin[idx] = _closure(W[idx], tol)
    if not batch:
        return Closure(bool(closed), float(margin))
    return Closure(closed, margin)


def form_closure(points, normals, length: float = 1.0) -> Closure:
    """Force closure with frictionless contacts only (form closure): force_closure(grasp_map(points,
    normals, "frictionless"), length). Needs at least 7 contacts on a rigid body in space."""
    return force_closure(grasp_map(points, normals, "frictionless"), length)
