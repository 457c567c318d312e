"""Spatial inertia of one rigid body, its momentum, the co-adjoint bracket and the Newton–Euler equation.

V, N and W must share one frame. In a frame fixed to the body N is constant; in the fixed frame
N = Ad_{T⁻¹}ᵀ G Ad_{T⁻¹} changes as the body moves (T its pose, G its inertia in its own frame) and
V is its spatial twist: N V̇ + {V, N V} = W holds in both.
"""

from __future__ import annotations

import numpy as np

from .. import _core, tolerances
from .._checks import as_array


def spatial_inertia(mass, inertia_com, com=(0.0, 0.0, 0.0)) -> np.ndarray:
    """N = [[I_c + m[c]ᵀ[c], m[c]], [m[c]ᵀ, m·1]] (6×6, ordering (ω, v)).

    mass m > 0; inertia_com I_c (3×3, symmetric, about the centre of mass, in this frame's axes);
    com c: the centre of mass in this frame. N·(ω, v) = (angular momentum about the origin,
    linear momentum). With c = 0 this is Modern Robotics' G = [[I_c, 0], [0, m·1]].
    """
    m = as_array(mass, "mass")
    Ic = as_array(inertia_com, "inertia_com", (3, 3))
    c = as_array(com, "com", (3,))
    if np.any(m <= 0):
        raise ValueError(f"mass must be positive, got {m.min()}")
    if np.abs(Ic - np.swapaxes(Ic, -1, -2)).max(initial=0.0) > tolerances.INERTIA * max(
        1.0, np.abs(Ic).max(initial=0.0)
    ):
        raise ValueError("inertia_com must be symmetric")
    shape = np.broadcast_shapes(m.shape, Ic.shape[:-2], c.shape[:-1])
    m = np.broadcast_to(m, shape)[..., None, None]
    C = _core.skew(np.broadcast_to(c, shape + (3,)))
    Ct = np.swapaxes(C, -1, -2)
    out = np.zeros(shape + (6, 6))
    out[..., :3, :3] = Ic + m * (Ct @ C)
    out[..., :3, 3:] = m * C
    out[..., 3:, :3] = m * Ct
    out[..., 3:, 3:] = m * np.eye(3)
    return out


def momentum(N, V) -> np.ndarray:
    """P = N V = (angular momentum about the origin, linear momentum)."""
    N = as_array(N, "N", (6, 6))
    V = as_array(V, "V", (6,))
    return np.einsum("...ij,...j->...i", N, V)


def coadjoint_bracket(V, P) -> np.ndarray:
    """{(ω, v), (J, l)} = (ω × J + v × l, ω × l) = -ad_Vᵀ P: the rate of change of a momentum P
    carried along by the motion V (a twist acting on a wrench-like quantity)."""
    V = as_array(V, "V", (6,))
    P = as_array(P, "P", (6,))
    w, v, J, l = V[..., :3], V[..., 3:], P[..., :3], P[..., 3:]
    return np.concatenate([np.cross(w, J) + np.cross(v, l), np.cross(w, l)], axis=-1)


def body_wrench(N, V, dV) -> np.ndarray:
    """W = N V̇ + {V, N V}: the total wrench that gives a body of inertia N the twist V and the
    acceleration V̇ (Newton–Euler in screw form; W = Ṗ, the rate of change of the momentum P = N V)."""
    N = as_array(N, "N", (6, 6))
    V = as_array(V, "V", (6,))
    dV = as_array(dV, "dV", (6,))
    return np.einsum("...ij,...j->...i", N, dV) + coadjoint_bracket(V, np.einsum("...ij,...j->...i", N, V))
