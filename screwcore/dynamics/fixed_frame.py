"""A chain's Newton–Euler terms in the fixed (space) frame, link by link: what the reciprocity argument sums.

Link i has the fixed-frame twist s_i = Σ_{k≤i} S_k(θ) θ̇_k, acceleration
ṡ_i = Σ_{k≤i} (S_k(θ) θ̈_k + [s_{k-1}, S_k(θ)] θ̇_k) + (0, -g) (gravity as an upward acceleration of the
base), and inertia N_i = Ad_{T_i⁻¹}ᵀ G_i Ad_{T_i⁻¹}; the wrench that changes its momentum is
W_i = N_i ṡ_i + {s_i, N_i s_i}. Joint j transmits F_j = Σ_{i≥j} W_i + F_tip (the tip's wrench on the
environment, in the fixed frame); the reaction part of F_j is reciprocal to S_j(θ), so τ_j = S_j(θ)ᵀ F_j.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .._checks import as_array
from ..kinematics import jacobian_space
from ..screws import transform_wrench
from ..se3 import ad, adjoint, inv_se3
from .inertia import coadjoint_bracket
from .newton_euler import GRAVITY, check_robot


class LinkWrenches(NamedTuple):
    """Fixed-frame terms at one state; arrays (..., n, 6) unless noted, row i for link/joint i + 1."""

    screws: np.ndarray  # S_j(θ): the joint screws now (columns of J_s, as rows)
    twists: np.ndarray  # s_i
    accelerations: np.ndarray  # ṡ_i, with (0, -g) added
    inertias: np.ndarray  # N_i (..., n, 6, 6)
    wrenches: np.ndarray  # W_i = N_i ṡ_i + {s_i, N_i s_i}
    transmitted: np.ndarray  # F_j = Σ_{i≥j} W_i + F_tip
    torques: np.ndarray  # τ_j = S_j(θ)ᵀ F_j (..., n)


def link_wrenches(robot, theta, dtheta, ddtheta, gravity=GRAVITY, f_tip=None) -> LinkWrenches:
    """The fixed-frame Newton–Euler terms of every link (see the module docstring); torques equals
    inverse_dynamics(robot, theta, dtheta, ddtheta, gravity, f_tip)."""
    robot = check_robot(robot)
    n = robot.dof
    th = as_array(theta, "theta", (n,))
    dth = as_array(dtheta, "dtheta", (n,))
    ddth = as_array(ddtheta, "ddtheta", (n,))
    g = as_array(gravity, "gravity", (3,))
    shape = np.broadcast_shapes(th.shape[:-1], dth.shape[:-1], ddth.shape[:-1], g.shape[:-1])
    th = np.broadcast_to(th, shape + (n,))
    dth = np.broadcast_to(dth, shape + (n,))
    ddth = np.broadcast_to(ddth, shape + (n,))
    S = np.swapaxes(jacobian_space(robot.screws, th), -1, -2)  # (..., n, 6)
    frames = robot.com_frames_at(th)
    T_inv = inv_se3(frames[..., :n, :, :])
    Ad = adjoint(T_inv)
    N = np.swapaxes(Ad, -1, -2) @ robot.link_inertias @ Ad
    base = np.concatenate(np.broadcast_arrays(np.zeros(shape + (3,)), -np.broadcast_to(g, shape + (3,))), -1)
    twists, accels = np.zeros(shape + (n, 6)), np.zeros(shape + (n, 6))
    s, ds = np.zeros(shape + (6,)), base
    for k in range(n):
        Sk = S[..., k, :]
        ds = ds + Sk * ddth[..., k, None] + np.einsum("...ij,...j->...i", ad(s), Sk) * dth[..., k, None]
        s = s + Sk * dth[..., k, None]
        twists[..., k, :], accels[..., k, :] = s, ds
    P = np.einsum("...ij,...j->...i", N, twists)
    W = np.einsum("...ij,...j->...i", N, accels) + coadjoint_bracket(twists, P)
    F = np.flip(np.cumsum(np.flip(W, -2), axis=-2), -2)
    if f_tip is not None:
        ft = as_array(f_tip, "f_tip", (6,))
        F = F + transform_wrench(frames[..., n, :, :], ft)[..., None, :]
    tau = np.einsum("...i,...i->...", S, F)
    return LinkWrenches(S, twists, accels, N, W, F, tau)
