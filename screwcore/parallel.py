"""Parallel mechanisms: the Stewart–Gough platform in line (Plücker) coordinates, and mobility counts.

The platform pose is T ∈ SE(3) (platform frame in the base frame). Leg i runs from base point b_i (base
frame) to platform point p_i (platform frame), i.e. to P_i = R p_i + t in the base frame; its unit
direction is u_i = (P_i - b_i)/l_i with length l_i = |P_i - b_i|. Each leg can only push or pull along
its line, so it applies to the platform the zero-pitch wrench f_i·(b_i × u_i, u_i) (unit force along
the leg, moment about the base origin = point × force).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ._checks import as_array, as_transform


class StewartPlatform(NamedTuple):
    """base_points (6, 3) in the base frame, platform_points (6, 3) in the platform frame (leg i joins
    base_points[i] to platform_points[i]), and home (4, 4), a regular pose of the platform."""

    base_points: np.ndarray
    platform_points: np.ndarray
    home: np.ndarray


def stewart_platform(
    base_radius: float = 1.0,
    platform_radius: float = 0.6,
    base_angle: float = math.radians(10.0),
    platform_angle: float = math.radians(10.0),
    height: float = 1.0,
) -> StewartPlatform:
    """The semi-regular 6-6 demo design: base points at angles 120°k ± base_angle on the circle of
    radius base_radius (z = 0); platform points at 120°k ± (60° - platform_angle) on the circle of
    radius platform_radius, so that each base pair feeds two neighbouring platform pairs. Home: the
    platform parallel to the base at the given height, unrotated.

    With this symmetry the line matrix is singular whenever the platform is turned by ψ = ±90° about the
    vertical axis, at any height z: under the screw motion (ẑ, λẑ) about the vertical axis,
    l_i l̇_i = r_b r_p sin(ψ ± β) + λz with β = 60° - base_angle - platform_angle (sign alternating within
    a pair), equal for all six legs at ψ = ±90°, so the pitch λ = ∓r_b r_p cos β / z leaves every length
    stationary (Fichter's singularity)."""
    for name, value in [("base_radius", base_radius), ("platform_radius", platform_radius), ("height", height)]:
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"{name} must be a positive finite number, got {value}")
    for name, value in [("base_angle", base_angle), ("platform_angle", platform_angle)]:
        if not (math.isfinite(value) and 0 <= value < math.pi / 3):
            raise ValueError(f"{name} must lie in [0, π/3), got {value}")
    k = np.repeat(np.arange(3) * (2 * math.pi / 3), 2)
    sign = np.tile([-1.0, 1.0], 3)
    ab = k + sign * base_angle
    ap = k + sign * (math.pi / 3 - platform_angle)
    base = base_radius * np.stack([np.cos(ab), np.sin(ab), np.zeros(6)], axis=-1)
    plat = platform_radius * np.stack([np.cos(ap), np.sin(ap), np.zeros(6)], axis=-1)
    home = np.eye(4)
    home[2, 3] = height
    return StewartPlatform(base, plat, home)


def _legs(base_points, platform_points, T):
    b = as_array(base_points, "base_points", (6, 3))
    p = as_array(platform_points, "platform_points", (6, 3))
    T = as_transform(T, "T")
    P = np.einsum("...ij,...kj->...ki", T[..., :3, :3], p) + T[..., None, :3, 3]
    d = P - b
    length = np.linalg.norm(d, axis=-1)
    if np.any(length == 0):
        raise ValueError("a leg has zero length at this pose T: its line is undefined")
    return b, P, length, d / length[..., None]


def leg_lengths(base_points, platform_points, T) -> np.ndarray:
    """Inverse kinematics: l_i = |R p_i + t - b_i| for the platform pose T (..., 4, 4); shape (..., 6)."""
    return _legs(base_points, platform_points, T)[2]


class StewartLegs(NamedTuple):
    """Everything needed to draw the legs at a pose: start (..., 6, 3) base points, end (..., 6, 3)
    platform points in the base frame, lengths (..., 6), unit directions (..., 6, 3), and wrenches
    (..., 6, 6) with row i the unit wrench (b_i × u_i, u_i) of leg i (the columns of line_matrix)."""

    start: np.ndarray
    end: np.ndarray
    lengths: np.ndarray
    directions: np.ndarray
    wrenches: np.ndarray


def stewart_legs(base_points, platform_points, T) -> StewartLegs:
    """Leg endpoints, lengths, directions and Plücker wrenches at the pose T (..., 4, 4)."""
    b, P, length, u = _legs(base_points, platform_points, T)
    b = np.broadcast_to(b, P.shape).copy()
    return StewartLegs(b, P, length, u, np.concatenate([np.cross(b, u), u], axis=-1))


def line_matrix(base_points, platform_points, T) -> np.ndarray:
    """L = [$_1 … $_6] (..., 6, 6), column i the unit leg wrench $_i = (b_i × u_i, u_i).

    Statics: leg forces f (positive pushes the platform away from the base) give the platform the wrench
    F = L f. Kinematics: for the platform's spatial twist V (Ṫ T⁻¹ = [V]) the leg rates are l̇ = Lᵀ V,
    since l̇_i = u_i · (v + ω × P_i) = (b_i × u_i)·ω + u_i·v."""
    return np.swapaxes(stewart_legs(base_points, platform_points, T).wrenches, -1, -2)


class Singularity(NamedTuple):
    """determinant of the (scaled) line matrix and its condition number σ_max/σ_min (inf when singular)."""

    determinant: np.ndarray | float
    condition: np.ndarray | float


def singularity_measure(base_points, platform_points, T, length: float = 1.0) -> Singularity:
    """det and condition number of diag(I/length, I)·L, the line matrix with moments divided by a
    characteristic length (so that both halves are in newtons per newton). Both are frame-dependent
    numbers, but det = 0 and condition = inf exactly at the singular poses, where some platform twist
    leaves every leg length stationary and some wrench cannot be resisted by any leg forces."""
    if not (math.isfinite(length) and length > 0):
        raise ValueError(f"length must be a positive finite number, got {length}")
    L = line_matrix(base_points, platform_points, T)
    L = L * np.array([1 / length] * 3 + [1.0] * 3)[:, None]
    sv = np.linalg.svd(L, compute_uv=False)
    cond = np.where(sv[..., -1] > 0, sv[..., 0] / np.where(sv[..., -1] > 0, sv[..., -1], 1.0), np.inf)
    det = np.linalg.det(L)
    return Singularity(float(det) if det.ndim == 0 else det, float(cond) if cond.ndim == 0 else cond)


def actuator_forces(base_points, platform_points, T, wrench) -> np.ndarray:
    """Leg forces f (..., 6) solving L f = F, where F (..., 6) = (m, f) is the wrench (base frame,
    moments about the base origin) the legs must apply to the platform, e.g. minus the external load.
    Positive f pushes the platform away from the base. The forces grow without bound near a singularity."""
    L = line_matrix(base_points, platform_points, T)
    F = as_array(wrench, "wrench", (6,))
    L, F = np.broadcast_arrays(L, F[..., None])
    try:
        return np.linalg.solve(L, F)[..., 0]
    except np.linalg.LinAlgError:
        raise ValueError("T is a singular pose: the line matrix is not invertible") from None


def mobility(n_links: int, joint_freedoms, spatial: bool = True) -> int:
    """Grübler–Kutzbach count M = λ(N - 1 - J) + Σ f_i, with λ = 6 (spatial) or 3 (planar), N links
    including the ground, J joints and f_i the freedoms of joint i. It ignores special geometry
    (e.g. a spatial four-bar with parallel axes) and counts idle freedoms: a Stewart platform with
    S-P-S legs gives 12, six of them the spins of the legs about their own lines; with U-P-S legs, 6."""
    if isinstance(n_links, bool) or not isinstance(n_links, int | np.integer) or n_links < 1:
        raise ValueError(f"n_links must be a positive integer (links including the ground), got {n_links!r}")
    f = np.asarray(joint_freedoms)
    f = f.astype(int) if f.size == 0 else f
    lam = 6 if spatial else 3
    if f.ndim != 1 or not np.issubdtype(f.dtype, np.integer) or np.any(f < 1) or np.any(f > lam):
        raise ValueError(f"joint_freedoms must be a list of integers in 1..{lam}, got {joint_freedoms!r}")
    return int(lam * (n_links - 1 - f.size) + f.sum())
